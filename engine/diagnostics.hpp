#pragma once
// Whole-system figures at one instant, as the time series records them.
#include <cstdint>

namespace wetbed {

struct Diagnostics {
  std::int64_t step = 0;
  double time = 0.0;                     // s
  double kinetic_energy = 0.0;           // translational, J
  double rotational_energy = 0.0;        // J
  std::int64_t pair_contacts = 0;        // overlapping particle pairs
  std::int64_t wall_contacts = 0;        // particle-wall overlaps
  double max_overlap = 0.0;              // largest overlap over pairs and walls, m
  double floor_force = 0.0;              // normal force of the floor (z = 0) on the bed, N
  double wall_support = 0.0;             // all wall forces on the bed, against gravity, N
                                         // (at rest: the weight; side walls take a share by
                                         // friction, so floor_force alone is less)
  double bed_height = 0.0;               // height below which 95 % of centres lie, m
  std::int64_t rebuilds = 0;             // neighbour-list builds so far
  std::int64_t normal_force_clamps = 0;  // times the contact normal force was clamped at 0
  std::int64_t history_lost = 0;         // live pair states not found at a rebuild (must be 0)

  // Liquid bridges (wet scenes; zero when dry). Events and work are totals since t = 0.
  bool wet = false;
  std::int64_t bridges = 0;         // particle-particle bridges alive
  std::int64_t wall_bridges = 0;    // particle-wall bridges alive
  std::int64_t bridges_formed = 0;  // particle-particle and particle-wall
  std::int64_t bridges_ruptured = 0;
  std::int64_t bridge_evaluations = 0;  // bridge force evaluations in the passes
  std::int64_t h_min_clamps = 0;        // of those, at a gap below H_min (forces use H_min)
  double capillary_work = 0.0;          // J taken out of the motion by capillary forces
  double viscous_work = 0.0;            // J dissipated by the viscous forces (>= 0)

  // Gas (scenes with gas; zero otherwise), from the last gas step.
  bool gas = false;
  std::int64_t gas_steps = 0;
  double superficial_velocity = 0.0;      // U at the inlet, m/s
  double pressure_drop = 0.0;             // bottom minus top cell layer, Pa
  double face_pressure_drop = 0.0;        // distributor face minus outlet face, Pa
  std::int64_t momentum_iterations = 0;   // CG iterations of the three velocity solves
  double momentum_residual = 0.0;         // relative residual, largest of the three
  std::int64_t pressure_iterations = 0;   // CG iterations of the pressure solve (0: direct)
  double pressure_residual = 0.0;         // relative residual of the pressure solve
  double mass_residual = 0.0;             // max |d(eps)/dt + div(eps u)| h_z over cells, m/s
  double gas_cfl = 0.0;                   // max |u| dt_g / h over faces (of a sub-step if split)
  std::int64_t gas_cfl_substepped = 0;    // gas steps split by gas.max_cfl, since t = 0
  std::int64_t gas_solves = 0;            // gas solves since t = 0, sub-steps counted
  double min_void_fraction = 1.0;         // over cells
  std::int64_t void_fraction_clamps = 0;  // cells clamped at eps_min, since t = 0
  double drag_on_particles_z = 0.0;       // sum of particle drag forces along z, N
  double drag_imbalance = 0.0;            // |drag on particles - drag on gas| / |drag|
};

}  // namespace wetbed
