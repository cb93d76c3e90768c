#pragma once
// The liquid bridge as the passes meet it, chosen once per scene (Simulation::with_bridge_law):
// LiquidBridges in a wet scene, NoBridge in a dry one, whose passes then compile without
// bridge code or bridge state. A law tells the neighbour search how far past contact to
// look, and takes one pair's or one wall contact's bridge through a step with its tallies:
// the scalar pair pass, the vector epilogue and the wall contacts all call it, so each
// bridge rule and each count is written here once.
#include <cstddef>

#include "engine/liquid/bridge_model.hpp"
#include "engine/liquid/bridge_tally.hpp"
#include "engine/liquid/implicit_lubrication.hpp"

namespace wetbed {

// A dry scene: no bridge reaches past contact.
struct NoBridge {
  static constexpr bool wet = false;
  static constexpr double reach() { return 0.0; }
};

struct LiquidBridges {
  static constexpr bool wet = true;
  BridgeConstants c;
  double h_cr_max = 0.0;  // the rupture distance of the largest pair, m
  bool implicit = false;  // implicit lubrication (ImplicitLubrication) takes the viscous part

  // The law of a scene's liquid for spheres no larger than r_max (uniform_radius: every
  // sphere's radius, or -1; see BridgeConstants::from).
  static LiquidBridges of(const Liquid& q, double uniform_radius, double r_max) {
    LiquidBridges b;
    b.c = BridgeConstants::from(q, uniform_radius);
    b.h_cr_max = b.c.pair_reach(r_max);
    b.implicit = q.implicit_lubrication;
    return b;
  }

  // How far past contact a pair can stay bridged: the neighbour search must reach it.
  double reach() const { return h_cr_max; }

  // Before a pair pass over `pairs` listed pairs.
  void start(ImplicitLubrication& lubrication, std::size_t pairs) const {
    if (implicit) lubrication.clear(pairs);
  }

  // A pair beyond reach: the bridge it had, if any, has ruptured.
  static void out_of_reach(bool before, BridgeTally& tally) { tally.count(before, false); }

  // The bridge of a pair within reach (gap h between spheres r_i, r_j): whether it exists
  // after this step, counted in the tally; `volume` is set for its force.
  bool pair_exists(double r_i, double r_j, double h, bool before, BridgeTally& tally, double& volume) const {
    double h_cr = 0.0;
    c.pair_geometry(r_i, r_j, volume, h_cr);
    const bool now = c.exists(h, h_cr, before);
    tally.count(before, now);
    return now;
  }

  // The force of pair k's existing bridge, tallied for a step of dt. With implicit
  // lubrication the force is the capillary one and the viscous coefficients go to
  // `lubrication` for its update.
  BridgeForce pair_force(std::size_t k, double r_i, double r_j, double h, double volume, double v_rn,
                         const Vec3& v_rt, double dt, BridgeTally& tally,
                         ImplicitLubrication& lubrication) const {
    const double r_b = kernels::bridge_radius(r_i, r_j);
    const double r_lub = kernels::lubrication_radius(r_i, r_j, c.reduced_lubrication);
    BridgeForce bf = implicit ? bridge_force<false, false>(c, h, r_b, r_lub, volume, v_rn, v_rt)
                              : bridge_force<false>(c, h, r_b, r_lub, volume, v_rn, v_rt);
    tally.add(bf, dt, h, c.h_min);
    if (implicit) lubrication.set(k, bf.c_n, bf.c_t);
    return bf;
  }

  // A particle-wall bridge at gap h (rupture distance h_cr): whether it exists after this
  // step, counted in the tally.
  bool wall_exists(double h, double h_cr, bool before, BridgeTally& tally) const {
    const bool now = c.exists(h, h_cr, before);
    tally.count(before, now);
    return now;
  }

  // The force of an existing particle-wall bridge of a particle of radius r (the bridge
  // and lubrication radii are both r). With implicit lubrication, the capillary force only
  // (ImplicitLubrication::relax finds the wall bridges' coefficients itself).
  BridgeForce wall_force(double r, double h, double volume, double v_rn, const Vec3& v_rt, double dt,
                         BridgeTally& tally) const {
    BridgeForce bf = implicit ? bridge_force<true, false>(c, h, r, r, volume, v_rn, v_rt)
                              : bridge_force<true>(c, h, r, r, volume, v_rn, v_rt);
    tally.add(bf, dt, h, c.h_min);
    return bf;
  }
};

}  // namespace wetbed
