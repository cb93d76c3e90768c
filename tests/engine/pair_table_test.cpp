// PairTable: the hash index, growth, erase and compaction, and history that survives a
// neighbour rebuild and a Morton reordering of the particles.
#include "engine/pair_table.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "engine/random.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

TEST(PairTable, KeyIsOrderFree) {
  EXPECT_EQ(PairTable::key(3, 7), PairTable::key(7, 3));
  EXPECT_NE(PairTable::key(3, 7), PairTable::key(3, 8));
  EXPECT_EQ(PairTable::key(0, 1), 1u);
}

TEST(PairTable, InsertFindEraseAndGrowth) {
  PairTable t;
  EXPECT_EQ(t.find(PairTable::key(1, 2)), PairTable::npos);
  // Enough keys to force several doublings of the index.
  const int n = 20000;
  for (int a = 0; a < n; ++a) {
    const std::int32_t s = t.insert(PairTable::key(a, a + 1 + a % 7));
    EXPECT_EQ(s, a);  // dense slots in insertion order
    t.spring_x[s] = a;
  }
  EXPECT_EQ(t.size(), static_cast<std::size_t>(n));
  EXPECT_GE(t.index_capacity(), 2u * n);  // load kept at or below one half
  // Re-inserting an existing key returns its slot and keeps its state.
  EXPECT_EQ(t.insert(PairTable::key(5 + 1 + 5 % 7, 5)), 5);
  EXPECT_EQ(t.spring_x[5], 5.0);
  for (int a = 0; a < n; ++a) ASSERT_EQ(t.find(PairTable::key(a + 1 + a % 7, a)), a);
  EXPECT_EQ(t.find(PairTable::key(n + 10, n + 11)), PairTable::npos);

  // Erase every third key; the rest stay reachable (probe chains cross tombstones).
  for (int a = 0; a < n; a += 3) EXPECT_TRUE(t.erase(PairTable::key(a, a + 1 + a % 7)));
  EXPECT_FALSE(t.erase(PairTable::key(0, 1)));
  for (int a = 0; a < n; ++a) {
    const std::int32_t s = t.find(PairTable::key(a, a + 1 + a % 7));
    EXPECT_EQ(s, a % 3 == 0 ? PairTable::npos : a);
  }
}

TEST(PairTable, CompactionKeepsOrderAndState) {
  PairTable t;
  for (int a = 0; a < 100; ++a) {
    const std::int32_t s = t.insert(PairTable::key(a, 1000 + a));
    t.spring_y[s] = 0.5 * a;
    t.flags[s] = a % 2 ? pair_flag::contact : 0;  // odd pairs live
  }
  for (int a = 0; a < 100; a += 10) t.erase(PairTable::key(a, 1000 + a));
  t.compact(/*live_only=*/false);
  EXPECT_EQ(t.slots(), 90u);
  EXPECT_EQ(t.size(), 90u);
  t.compact(/*live_only=*/true);
  EXPECT_EQ(t.size(), 50u);  // the 50 odd pairs; erased ones were all even
  std::int32_t previous = -1;
  for (int a = 1; a < 100; a += 2) {
    const std::int32_t s = t.find(PairTable::key(1000 + a, a));
    ASSERT_NE(s, PairTable::npos);
    EXPECT_GT(s, previous);  // order kept
    previous = s;
    EXPECT_EQ(t.spring_y[s], 0.5 * a);
    EXPECT_EQ(t.flags[s], pair_flag::contact);
  }
}

TEST(PairTable, ClearKeepsWorking) {
  PairTable t;
  for (int a = 0; a < 1000; ++a) t.insert(PairTable::key(a, a + 1));
  t.clear();
  EXPECT_EQ(t.size(), 0u);
  EXPECT_EQ(t.find(PairTable::key(3, 4)), PairTable::npos);
  EXPECT_EQ(t.insert(PairTable::key(3, 4)), 0);
}

// A loose heap of particles squeezed by gravity: many contacts with tangential springs.
// Rebuild with a Morton reordering and check every live spring by key.
TEST(PairTable, HistorySurvivesRebuildAndReordering) {
  Scene s = test::paper_particle_scene(Vec3(0.006, 0.006, 0.02));
  s.gravity = Vec3(0, 0, -9.81);
  s.particle_count = 4 * 4 * 9;
  s.packing.method = PackingMethod::Lattice;
  s.packing.lattice_spacing = 1.25e-3;
  s.packing.region_min = Vec3::Constant(0.0006);
  s.packing.region_max = Vec3(0.0054, 0.0054, 0.0194);
  s.packing.initial_speed = 0.05;
  s.packing.seed = 7;
  s.dt = 2e-6;
  s.reorder_every = 1;  // reorder at every rebuild
  Simulation sim(s, 1);
  sim.advance(40000);  // 80 ms: the lattice collapses into a heap
  ParticleStore& p = sim.mutable_particles();

  // Scramble the store so that the next rebuild really moves particles around.
  std::vector<std::int32_t> order(p.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = static_cast<std::int32_t>(order.size() - 1 - k);
  auto springs_by_key = [&] {
    std::map<PairTable::Key, Vec3> out;
    const PairTable& t = sim.pair_table();
    const PairList& l = sim.pairs();
    for (std::size_t k = 0; k < l.size(); ++k) {
      const auto slot = static_cast<std::int32_t>(k);  // pair k's state is in slot k
      if (!t.flags[slot]) continue;
      out[PairTable::key(sim.particles().id[l.first[k]], sim.particles().id[l.second[k]])] =
          Vec3(t.spring_x[slot], t.spring_y[slot], t.spring_z[slot]);
    }
    return out;
  };
  const auto before = springs_by_key();
  ASSERT_GT(before.size(), 100u);
  std::size_t nonzero = 0;
  for (const auto& [k, v] : before) nonzero += v.norm() > 0.0;
  ASSERT_GT(nonzero, 50u);  // the check below is only worth something with real springs

  p.reorder(order);
  sim.rebuild();  // bins, reorders by Morton code (reorder_every = 1), remaps the table
  const auto after = springs_by_key();
  EXPECT_EQ(after.size(), before.size());
  for (const auto& [k, v] : before) {
    auto it = after.find(k);
    ASSERT_NE(it, after.end());
    EXPECT_EQ(it->second, v);  // bit for bit
  }
  EXPECT_EQ(sim.diagnostics().history_lost, 0);
}

}  // namespace
}  // namespace wetbed
