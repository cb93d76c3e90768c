#pragma once
// Whole-system figures at one instant, as the time series records them.
#include <cstdint>

namespace wetbed {

struct Diagnostics {
  std::int64_t step = 0;
  double time = 0.0;                 // s
  double kinetic_energy = 0.0;       // translational, J
  double rotational_energy = 0.0;    // J
  std::int64_t pair_contacts = 0;    // overlapping particle pairs
  std::int64_t wall_contacts = 0;    // particle-wall overlaps
  double max_overlap = 0.0;          // largest overlap over pairs and walls, m
  double floor_force = 0.0;          // normal force of the floor (z = 0) on the bed, N
  double wall_support = 0.0;         // all wall forces on the bed, against gravity, N
                                     // (at rest: the weight; side walls take a share by
                                     // friction, so floor_force alone is less)
  double bed_height = 0.0;           // height below which 95 % of centres lie, m
  std::int64_t rebuilds = 0;         // neighbour-list builds so far
  std::int64_t normal_force_clamps = 0;  // times the contact normal force was clamped at 0
  std::int64_t history_lost = 0;     // live pair states not found at a rebuild (must be 0)

  // Liquid bridges (wet scenes; zero when dry). Events and work are totals since t = 0.
  bool wet = false;
  std::int64_t bridges = 0;           // particle-particle bridges alive
  std::int64_t wall_bridges = 0;      // particle-wall bridges alive
  std::int64_t bridges_formed = 0;    // particle-particle and particle-wall
  std::int64_t bridges_ruptured = 0;
  std::int64_t bridge_evaluations = 0;  // bridge force evaluations in the passes
  double capillary_work = 0.0;        // J taken out of the motion by capillary forces
  double viscous_work = 0.0;          // J dissipated by the viscous forces (>= 0)
};

}  // namespace wetbed
