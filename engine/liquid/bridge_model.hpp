#pragma once
// Liquid-bridge constants of a wet scene in the form the passes use (MODEL.md 2), and the
// per-pair and per-wall evaluation shared by the pair pass and the gather. The formulas
// themselves live in kernels/bridge.hpp.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "engine/liquid/bridge_table.hpp"
#include "engine/scene.hpp"
#include "kernels/bridge.hpp"

namespace wetbed {

struct BridgeConstants {
  double liquid_per_volume = 0.0;  // V*
  double half_bridges = 12.0;      // 1 / the bridge volume fraction (12 exactly for 1/12)
  double gamma = 0.0, theta = 0.0, mu = 0.0, h_min = 0.0;
  kernels::ContactAngle angle;     // cos and sin of theta
  bool contact_formation = false;  // BridgeFormation::Contact
  bool reduced_lubrication = false;
  bool wall_bridges = false;
  // Equal spheres (every particle of radius uniform_radius) share one bridge geometry,
  // so the pair pass need not take a cube root per pair.
  double uniform_radius = -1.0, uniform_volume = 0.0, uniform_h_cr = 0.0;
  double uniform_wall_volume = 0.0, uniform_wall_h_cr = 0.0;
  // Equal spheres at gaps below H_min (every pair in contact) see the force laws at
  // H_min: the same capillary force and viscous coefficients for all of them, computed
  // once (the same calls with the same arguments, so the same bits).
  // Above H_min, up to the rupture distance, the same spheres may take the capillary force
  // and the tangential coefficient from a table (liquid.bridge_table; null without).
  struct AtHmin {
    double r_b = -1.0, r_lub = -1.0, volume = -1.0;
    double f_cap = 0.0, c_n = 0.0, c_t = 0.0;
    std::shared_ptr<const BridgeTable> table;
  } pair_at_h_min, wall_at_h_min;

  static BridgeConstants from(const Liquid& q, double uniform_radius = -1.0) {
    BridgeConstants c;
    c.liquid_per_volume = q.relative_volume;
    c.half_bridges = 1.0 / q.bridge_volume_fraction;
    c.gamma = q.surface_tension;
    c.theta = q.contact_angle;
    c.angle = kernels::ContactAngle(q.contact_angle);
    c.mu = q.viscosity;
    c.h_min = q.h_min;
    c.contact_formation = q.formation == BridgeFormation::Contact;
    c.reduced_lubrication = q.lubrication_radius == LubricationRadius::Reduced;
    c.wall_bridges = q.wall_bridges;
    if (uniform_radius > 0.0) {
      c.uniform_radius = uniform_radius;
      c.uniform_volume = c.pair_volume(uniform_radius, uniform_radius);
      c.uniform_h_cr = kernels::rupture_distance(c.theta, c.uniform_volume);
      c.uniform_wall_volume = c.wall_volume(uniform_radius);
      c.uniform_wall_h_cr = kernels::rupture_distance(c.theta, c.uniform_wall_volume);
      const double r = uniform_radius;
      c.pair_at_h_min =
          c.at_h_min<false>(kernels::bridge_radius(r, r),
                            kernels::lubrication_radius(r, r, c.reduced_lubrication), c.uniform_volume);
      c.wall_at_h_min = c.at_h_min<true>(r, r, c.uniform_wall_volume);
      if (q.bridge_table) {
        c.pair_at_h_min.table = c.table_of<false>(c.pair_at_h_min, c.uniform_h_cr);
        c.wall_at_h_min.table = c.table_of<true>(c.wall_at_h_min, c.uniform_wall_h_cr);
      }
    }
    return c;
  }

  // How far beyond contact a pair of spheres no larger than r_max can stay bridged: the
  // rupture distance of the largest pair, which the neighbour search must reach.
  double pair_reach(double r_max) const {
    return kernels::rupture_distance(theta, pair_volume(r_max, r_max));
  }

  // Liquid carried by a particle of radius r: V* V_p.
  double particle_liquid(double r) const {
    return liquid_per_volume * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  // Bridge volumes (MODEL.md 2: a particle's liquid is 12 half-bridges by default; the
  // wall is dry).
  double pair_volume(double r_i, double r_j) const {
    return (particle_liquid(r_i) + particle_liquid(r_j)) / half_bridges;
  }
  double wall_volume(double r) const { return particle_liquid(r) / half_bridges; }

  // Volume and rupture distance of the bridge between spheres of radii r_i, r_j.
  void pair_geometry(double r_i, double r_j, double& volume, double& h_cr) const {
    if (r_i == uniform_radius && r_j == uniform_radius) {
      volume = uniform_volume;
      h_cr = uniform_h_cr;
    } else {
      volume = pair_volume(r_i, r_j);
      h_cr = kernels::rupture_distance(theta, volume);
    }
  }

  // The same for a particle-wall bridge.
  void wall_geometry(double r, double& volume, double& h_cr) const {
    if (r == uniform_radius) {
      volume = uniform_wall_volume;
      h_cr = uniform_wall_h_cr;
    } else {
      volume = wall_volume(r);
      h_cr = kernels::rupture_distance(theta, volume);
    }
  }

  template <bool Wall>
  AtHmin at_h_min(double r_b, double r_lub, double volume) const {
    AtHmin a;
    a.r_b = r_b;
    a.r_lub = r_lub;
    a.volume = volume;
    a.f_cap = Wall ? kernels::capillary_force_pw(h_min, r_b, volume, gamma, angle)
                   : kernels::capillary_force_pp(h_min, r_b, volume, gamma, angle);
    a.c_n = kernels::viscous_normal_coefficient(h_min, r_lub, mu);
    a.c_t = kernels::viscous_tangential_coefficient(h_min, r_lub, mu);
    return a;
  }

  // The table of one geometry over (H_min, h_cr]; null when none meets its tolerance.
  template <bool Wall>
  std::shared_ptr<const BridgeTable> table_of(const AtHmin& at, double h_cr) const {
    const auto capillary = [&](double h) {
      return Wall ? kernels::capillary_force_pw(h, at.r_b, at.volume, gamma, angle)
                  : kernels::capillary_force_pp(h, at.r_b, at.volume, gamma, angle);
    };
    const auto tangential = [&](double h) {
      return kernels::viscous_tangential_coefficient(h, at.r_lub, mu);
    };
    auto t = std::make_shared<const BridgeTable>(h_min, h_cr, capillary, tangential);
    return t->empty() ? nullptr : t;
  }

  // Whether a bridge joins a pair at gap h, given whether one did before (MODEL.md 2).
  bool exists(double h, double h_cr, bool before) const {
    return contact_formation ? exists_rule<true>(h, h_cr, before) : exists_rule<false>(h, h_cr, before);
  }
  // The rule with the formation chosen, written without a branch (for vector code).
  template <bool ContactFormation>
  static bool exists_rule(double h, double h_cr, bool before) {
    if constexpr (ContactFormation) return (h <= 0.0) | (before & (h <= h_cr));
    else return h < h_cr;
  }
};

// The bridge force of one pair or particle-wall contact at gap h: the normal scalar
// (contact convention: positive pushes apart) and the tangential viscous force, with the
// power each part takes out of the relative motion.
struct BridgeForce {
  double f_n = 0.0;              // capillary + normal viscous, N
  Vec3 f_t = Vec3::Zero();       // tangential viscous, N
  double capillary_power = 0.0;  // -(work rate of the capillary force), W
  double viscous_power = 0.0;    // -(work rate of the viscous forces), W (>= 0)
  double c_n = 0.0, c_t = 0.0;   // the viscous coefficients at this gap, N s/m
};

// r_b the bridge radius (harmonic mean, or R_i at a wall), r_lub the lubrication radius,
// v_rn and v_rt the normal and tangential relative velocity (kernels/contact.hpp).
// Viscous = false (implicit lubrication, Simulation::relax_lubrication): the capillary
// force only, with the viscous coefficients returned for the implicit update.
template <bool Wall, bool Viscous = true>
inline BridgeForce bridge_force(const BridgeConstants& c, double h, double r_b, double r_lub, double volume,
                                double v_rn, const Vec3& v_rt) {
  const double h_eff = std::max(h, c.h_min);
  BridgeForce b;
  const BridgeConstants::AtHmin& at = Wall ? c.wall_at_h_min : c.pair_at_h_min;
  double f_cap, c_n, c_t;
  if (h <= c.h_min && r_b == at.r_b && r_lub == at.r_lub && volume == at.volume) {
    f_cap = at.f_cap;  // a pair in contact: the laws at H_min, precomputed
    c_n = at.c_n;
    c_t = at.c_t;
  } else if (at.table && at.table->covers(h) && r_b == at.r_b && r_lub == at.r_lub && volume == at.volume) {
    at.table->eval(h, f_cap, c_t);
    c_n = kernels::viscous_normal_coefficient(h_eff, r_lub, c.mu);
  } else {
    f_cap = Wall ? kernels::capillary_force_pw(h_eff, r_b, volume, c.gamma, c.angle)
                 : kernels::capillary_force_pp(h_eff, r_b, volume, c.gamma, c.angle);
    c_n = kernels::viscous_normal_coefficient(h_eff, r_lub, c.mu);
    c_t = kernels::viscous_tangential_coefficient(h_eff, r_lub, c.mu);
  }
  b.c_n = c_n;
  b.c_t = c_t;
  b.capillary_power = f_cap * v_rn;
  if constexpr (Viscous) {
    b.f_n = f_cap + c_n * v_rn;
    b.f_t = -c_t * v_rt;
    b.viscous_power = c_n * v_rn * v_rn + c_t * v_rt.squaredNorm();
  } else {
    b.f_n = f_cap;
  }
  return b;
}

}  // namespace wetbed
