#pragma once
// The time scales that bound a scene's steps (MODEL.md 6): the model's decisions about
// dt and gas.dt, which the case reader turns into keys, notes and refusals.
#include <string>

#include "engine/scene.hpp"

namespace wetbed {

// A time scale t_c and what sets it. dt = t_c / run.dt_factor when automatic; t_c/5 is
// the stability limit.
struct StepBound {
  double t_c = 0.0;  // s
  std::string which;
  bool viscous = false;  // set by the explicit lubrication force, not a contact
};

// The particle step's bounds: the fastest contact's collision time (particle-particle or
// particle-wall); and, for a wet scene, the same or the lubrication force's time scale
// 10 m/c_n at H_min where that is shorter (explicit lubrication: v' = -(c/m) v is stable
// for dt < 2 m/c, so t_v = 10 m/c puts the limit at t_v/5, like the contact's).
struct ParticleStepBounds {
  StepBound contact;
  StepBound explicit_lubrication;  // the bound when the viscous forces are explicit
};
ParticleStepBounds particle_step_bounds(const Scene& s);

// The gas step's bound: the particles hold their drag for a gas step, explicit in the
// drag, stable for dt_g < 2 tau with tau = rho_p (1 - eps)/beta, shortest in the densest
// bed (eps_min) at the fastest inflow.
struct DragRelaxation {
  double tau = 0.0;    // s
  double u_max = 0.0;  // m/s, the fastest inflow of the schedule
  double eps = 0.0;    // the void fraction it is taken at
};
DragRelaxation drag_relaxation(const Scene& s);

}  // namespace wetbed
