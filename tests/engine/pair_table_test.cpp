// PairTable and PairCarry: pair state carried over by stable ids, and history that
// survives a neighbour rebuild and a Morton reordering of the particles.
#include "engine/dem/pair_table.hpp"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <vector>

#include "engine/random.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

TEST(PairTable, KeyIsOrderFree) {
  EXPECT_EQ(PairTable::key(3, 7), PairTable::key(7, 3));
  EXPECT_NE(PairTable::key(3, 7), PairTable::key(3, 8));
  EXPECT_EQ(PairTable::key(0, 1), 1u);
}

// A pair list of n particles from (first, second) pairs sorted by first member.
PairList list_of(std::size_t n, const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs) {
  PairList l;
  l.offset.assign(n + 1, 0);
  for (const auto& [i, j] : pairs) {
    l.second.push_back(j);
    ++l.offset[static_cast<std::size_t>(i) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) l.offset[i + 1] += l.offset[i];
  index_second_members(n, l);
  index_first_members(l);
  return l;
}

// Four particles (ids 0..3) at places 0..3, a list of five pairs of which three are live.
// Then the store is permuted (places of ids 0..3 become 2, 0, 3, 1) and the new list has
// the same particles in another order, a new pair, and not one of the live ones.
TEST(PairCarry, CarriesLiveStateByIdsAndZeroesTheRest) {
  PairTable old_table;
  old_table.resize(5);
  const PairList old_list = list_of(4, {{0, 1}, {0, 2}, {1, 2}, {2, 3}, {3, 0}});
  const std::vector<std::int32_t> id = {0, 1, 2, 3};
  for (int k = 0; k < 5; ++k) {
    old_table.spring_x[k] = 1.0 + k;
    old_table.spring_y[k] = -2.0 * k;
    old_table.spring_z[k] = 0.25 * k;
  }
  old_table.flags = {pair_flag::contact, 0, 0, pair_flag::bridge, pair_flag::contact | pair_flag::bridge};
  std::vector<PairForce> buffer(5);
  PairCarry carry;
  EXPECT_EQ(carry.collect(old_table, old_list, id, buffer), 3u);  // pairs 0, 3, 4
  const std::vector<std::int32_t> place_of = {2, 0, 3, 1};        // id -> place
  const std::vector<std::int32_t> id_at = {1, 3, 0, 2};           // place -> id
  carry.sort(place_of, 4);

  // The new list, by places: ids (0,3) = places (2,1); ids (1,2) = (0,3), not live;
  // ids (3,2) = (1,3); ids (3,1) = (1,0), new.
  const std::vector<std::int32_t> new_first = {2, 0, 1, 1}, new_second = {1, 3, 3, 0};
  std::vector<bool> carried;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::int32_t i = new_first[k], j = new_second[k];
    carried.push_back(carry.find(i, j, id_at[i], id_at[j], k));
  }
  EXPECT_EQ(carried, (std::vector<bool>{true, false, true, false}));
  // The state was read from the old table only now: the buffer holds no copy of it.
  PairTable t = old_table;
  carry.carry(t);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t.spring_x[0], 5.0);  // old pair 4
  EXPECT_EQ(t.spring_y[0], -8.0);
  EXPECT_EQ(t.spring_z[0], 1.0);
  EXPECT_EQ(t.flags[0], pair_flag::contact | pair_flag::bridge);
  EXPECT_EQ(t.spring_x[2], 4.0);  // old pair 3
  EXPECT_EQ(t.flags[2], pair_flag::bridge);
  for (std::size_t k : {1u, 3u}) {
    EXPECT_EQ(t.flags[k], 0);
    EXPECT_EQ(t.spring_x[k], 0.0);
    EXPECT_EQ(t.spring_y[k], 0.0);
    EXPECT_EQ(t.spring_z[k], 0.0);
  }
  // Old pair 0 (ids 0 and 1), live, is no longer listed: the caller counts it lost as
  // live (3) minus carried (2).

  std::vector<PairForce> small(4);
  EXPECT_THROW(carry.collect(old_table, old_list, id, small), std::logic_error);
}

// Every old pair live (the buffer at its fullest: the sorted records must not overwrite
// the packed ids still to be read), all pairs of one particle in one group, ids that are
// not the places.
TEST(PairCarry, FindsEveryPairOfABusyParticleInAFullBuffer) {
  const int n = 40;
  PairTable old_table;
  old_table.resize(n - 1);
  std::vector<std::int32_t> id(n), place_of(n);
  for (int a = 0; a < n; ++a) id[a] = (7 * a + 3) % n;  // 7 and 40 are coprime
  for (int a = 0; a < n; ++a) place_of[id[a]] = a;      // not reordered
  // Place 0 pairs with every other: first member 0 for odd places, the other for even.
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (int a = 1; a < n; a += 2) pairs.emplace_back(0, a);
  for (int a = 2; a < n; a += 2) pairs.emplace_back(a, 0);
  const PairList old_list = list_of(n, pairs);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const int a = pairs[k].first + pairs[k].second;
    old_table.spring_x[k] = a;
    old_table.spring_z[k] = -a;
    old_table.flags[k] = pair_flag::contact;
  }
  std::vector<PairForce> buffer(n - 1);
  PairCarry carry;
  ASSERT_EQ(carry.collect(old_table, old_list, id, buffer), static_cast<std::size_t>(n - 1));
  carry.sort(place_of, n);
  // New pair a - 1 joins places a and 0; new pair n - 1 (places 1 and 2) was not listed.
  for (int a = n - 1; a >= 1; --a)  // any order, either member first
    ASSERT_TRUE(carry.find(a, 0, id[a], id[0], static_cast<std::size_t>(a - 1)));
  EXPECT_FALSE(carry.find(1, 2, id[1], id[2], static_cast<std::size_t>(n - 1)));
  PairTable t = old_table;
  carry.carry(t);
  ASSERT_EQ(t.size(), static_cast<std::size_t>(n));
  for (int a = 1; a < n; ++a) {
    EXPECT_EQ(t.spring_x[a - 1], a);
    EXPECT_EQ(t.spring_z[a - 1], -a);
    EXPECT_EQ(t.flags[a - 1], pair_flag::contact);
  }
  EXPECT_EQ(t.spring_x[n - 1], 0.0);
  EXPECT_EQ(t.flags[n - 1], 0);
}

// The gather of step 4 runs in blocks over threads: a table larger than one block, every
// other pair live, carried in reverse order, lands on the same entries for any split.
TEST(PairCarry, CarriesALargeTableInBlocks) {
  const int n = 100001;  // places and ids 0..n-1; old pairs (a, a + 1)
  PairTable old_table;
  old_table.resize(n - 1);
  std::vector<std::int32_t> id(n), place_of(n);
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  for (int a = 0; a < n; ++a) id[a] = place_of[a] = a;
  for (int a = 0; a + 1 < n; ++a) {
    pairs.emplace_back(a, a + 1);
    old_table.spring_x[a] = 0.5 * a;
    old_table.spring_y[a] = -a;
    old_table.spring_z[a] = a % 7;
    old_table.flags[a] = a % 2 == 0 ? pair_flag::contact : 0;
  }
  std::vector<PairForce> buffer(n - 1);
  PairCarry carry;
  ASSERT_EQ(carry.collect(old_table, list_of(n, pairs), id, buffer), static_cast<std::size_t>(n / 2));
  carry.sort(place_of, n - 1);
  // New pair k is old pair n - 2 - k, listed with its members swapped.
  for (int k = 0; k + 1 < n; ++k) {
    const int a = n - 2 - k;
    EXPECT_EQ(carry.find(a + 1, a, a + 1, a, static_cast<std::size_t>(k)), a % 2 == 0) << k;
  }
  PairTable t = old_table;
  carry.carry(t);
  for (int k = 0; k + 1 < n; ++k) {
    const int a = n - 2 - k;
    const bool live = a % 2 == 0;
    ASSERT_EQ(t.spring_x[k], live ? 0.5 * a : 0.0) << k;
    ASSERT_EQ(t.spring_y[k], live ? -a : 0.0) << k;
    ASSERT_EQ(t.spring_z[k], live ? a % 7 : 0.0) << k;
    ASSERT_EQ(t.flags[k], live ? pair_flag::contact : 0) << k;
  }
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
  const ParticleStore& p = sim.particles();

  // Scramble the store so that the next rebuild really moves particles around.
  std::vector<std::int32_t> order(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::int32_t>(order.size() - 1 - k);
  auto springs_by_key = [&] {
    std::map<PairTable::Key, Vec3> out;
    const PairTable& t = sim.pair_table();
    sim.pairs().for_each([&](std::size_t k, std::int32_t i, std::int32_t j) {
      if (!t.flags[k]) return;  // pair k's state is entry k
      out[PairTable::key(sim.particles().id[i], sim.particles().id[j])] =
          Vec3(t.spring_x[k], t.spring_y[k], t.spring_z[k]);
    });
    return out;
  };
  const auto before = springs_by_key();
  ASSERT_GT(before.size(), 100u);
  std::size_t nonzero = 0;
  for (const auto& [k, v] : before) nonzero += v.norm() > 0.0;
  ASSERT_GT(nonzero, 50u);  // the check below is only worth something with real springs

  sim.rebuild_reordered(order);  // then bins and reorders by Morton code (reorder_every = 1)
  const auto after = springs_by_key();
  EXPECT_EQ(after.size(), before.size());
  for (const auto& [k, v] : before) {
    auto it = after.find(k);
    ASSERT_NE(it, after.end());
    EXPECT_EQ(it->second, v);  // bit for bit
  }
  EXPECT_EQ(sim.diagnostics().history_lost, 0);

  // Permuting the store behind the simulation's back would carry history to wrong pairs:
  // the next rebuild refuses it, and a non-permutation is refused up front.
  sim.mutable_particles().reorder(order);
  EXPECT_THROW(sim.rebuild(), std::logic_error);
  std::vector<std::int32_t> twice(order.size(), 0);
  EXPECT_THROW(sim.rebuild_reordered(twice), std::invalid_argument);
}

}  // namespace
}  // namespace wetbed
