// "Leave out what a scene does not need": a dry scene holds no bridge state and
// evaluates no bridge force; a wet one does both, and its bridge counts are consistent.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace wetbed::test {
namespace {

// 1000 particles on a lattice 1 % wider than a diameter, falling onto the floor.
Scene lattice_scene(double v_star) {
  Scene s = paper_particle_scene(Vec3(0.015, 0.015, 0.02));
  s.gravity = Vec3(0.0, 0.0, -9.81);
  s.particle_count = 1000;
  s.packing.method = PackingMethod::Lattice;
  s.packing.lattice_spacing = 1.01 * s.diameter;
  s.packing.region_min = Vec3(0.0008, 0.0008, 0.0008);
  s.packing.region_max = Vec3(0.0142, 0.0142, 0.0192);
  s.packing.initial_speed = 0.05;
  s.liquid.relative_volume = v_star;
  s.dt = 3e-6;
  return s;
}

TEST(BridgeState, DrySceneHoldsNoBridgeStateAndEvaluatesNoBridge) {
  Simulation dry(lattice_scene(0.0), 2);
  dry.advance(3000);
  const Diagnostics d = dry.diagnostics();
  EXPECT_FALSE(dry.wet());
  EXPECT_EQ(dry.bridge_state_bytes(), 0u);
  EXPECT_TRUE(dry.particles().wall_bridge.empty());
  EXPECT_EQ(d.bridge_evaluations, 0);
  EXPECT_EQ(d.bridges + d.wall_bridges + d.bridges_formed, 0);
  EXPECT_GT(d.pair_contacts, 0);  // it did collide
  for (std::size_t k = 0; k < dry.pairs().size(); ++k)
    EXPECT_EQ(dry.pair_table().flags[k] & pair_flag::bridge, 0);
}

TEST(BridgeState, WetSceneCountsItsBridgesConsistently) {
  Simulation wet(lattice_scene(1e-3), 2);
  wet.advance(3000);
  const Diagnostics d = wet.diagnostics();
  EXPECT_TRUE(wet.wet());
  EXPECT_GT(wet.bridge_state_bytes(), 0u);
  EXPECT_GT(d.bridges, 100);
  EXPECT_GT(d.wall_bridges, 10);
  EXPECT_GT(d.bridge_evaluations, 3000);
  // Alive = formed - ruptured (nothing alive at t = 0 on a 1 %-gap lattice? the lattice
  // gap 0.012 mm is below H_cr = 0.053 mm, so the bridges form in the first pass and
  // count as formed).
  EXPECT_EQ(d.bridges + d.wall_bridges, d.bridges_formed - d.bridges_ruptured);
  // Each bridge is counted at both its particles (walls once).
  std::int64_t ends = 0;
  for (const std::int32_t c : wet.bridge_counts()) ends += c;
  EXPECT_EQ(ends, 2 * d.bridges + d.wall_bridges);
  EXPECT_GE(d.viscous_work, 0.0);
  EXPECT_EQ(d.history_lost, 0);
}

}  // namespace
}  // namespace wetbed::test
