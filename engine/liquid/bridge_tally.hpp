#pragma once
// What the liquid bridges of a block of pairs or particles did: events, force evaluations
// and the energy they took out of the relative motion.
#include <cstdint>

#include "engine/liquid/bridge_model.hpp"

namespace wetbed {

// The work terms are energy taken out of the relative motion (J): viscous >= 0; capillary
// is the net work against the attraction, which a bridge that forms and ruptures at the
// same gap returns.
struct BridgeTally {
  std::int64_t formed = 0, ruptured = 0;
  std::int64_t alive = 0;         // at the last step (not summed over steps)
  std::int64_t evaluations = 0;   // bridge force evaluations (proves a dry scene has none)
  std::int64_t h_min_clamps = 0;  // evaluations at a gap below H_min (forces use H_min)
  double capillary_work = 0.0, viscous_work = 0.0;

  // One bridge's step: whether it was there before and is now.
  void count(bool before, bool now) {
    formed += now && !before;
    ruptured += before && !now;
    alive += now;
  }
  // One bridge force at gap h acting for dt.
  void add(const BridgeForce& bf, double dt, double h, double h_min) {
    add(bf.capillary_power, bf.viscous_power, dt, h, h_min);
  }
  void add(double capillary_power, double viscous_power, double dt, double h, double h_min) {
    add_work(capillary_power, viscous_power, dt);
    ++evaluations;
    h_min_clamps += h < h_min;
  }
  // The same for many bridges at once: count(before, now) of each and, for the `alive` of
  // them that exist now (below_h_min of them at a gap below H_min), add()'s counts; their
  // work goes to add_work one by one.
  void add_counts(std::int64_t formed_now, std::int64_t ruptured_now, std::int64_t alive_now,
                  std::int64_t below_h_min) {
    formed += formed_now;
    ruptured += ruptured_now;
    alive += alive_now;
    evaluations += alive_now;
    h_min_clamps += below_h_min;
  }
  void add_work(double capillary_power, double viscous_power, double dt) {
    capillary_work += dt * capillary_power;
    viscous_work += dt * viscous_power;
  }
  // One more step of the same block: events and work add up, `alive` is replaced.
  void add_step(const BridgeTally& t) {
    const std::int64_t now = t.alive;
    *this += t;
    alive = now;
  }
  // Blocks side by side: everything adds up.
  BridgeTally& operator+=(const BridgeTally& t) {
    formed += t.formed;
    ruptured += t.ruptured;
    alive += t.alive;
    evaluations += t.evaluations;
    h_min_clamps += t.h_min_clamps;
    capillary_work += t.capillary_work;
    viscous_work += t.viscous_work;
    return *this;
  }
};

}  // namespace wetbed
