// The cell-list pair list against the O(N^2) oracle, and the store reordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/dem/cell_grid.hpp"
#include "engine/dem/packing.hpp"
#include "engine/dem/pair_list.hpp"
#include "engine/random.hpp"
#include "engine/simulation.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

ParticleStore random_particles(std::size_t n, const Vec3& box, double r_min, double r_max,
                               std::uint64_t seed) {
  Random rng(seed);
  ParticleStore p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = static_cast<std::int32_t>(i);
    p.radius[i] = rng.uniform(r_min, r_max);
    p.set_position(i, Vec3(rng.uniform(0, box.x()), rng.uniform(0, box.y()), rng.uniform(0, box.z())));
  }
  p.rebuild_id_index();
  return p;
}

// The pairs as (lower, higher) index; each listed once.
std::set<std::pair<std::int32_t, std::int32_t>> as_set(const PairList& l) {
  std::set<std::pair<std::int32_t, std::int32_t>> s;
  l.for_each([&](std::size_t, std::int32_t i, std::int32_t j) {
    EXPECT_NE(i, j);
    s.insert({std::min(i, j), std::max(i, j)});
  });
  EXPECT_EQ(s.size(), l.size()) << "a pair listed twice";
  return s;
}

void check_reverse_index(const PairList& l, std::size_t n) {
  std::size_t seen = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (std::int32_t q = l.rev_offset[j]; q < l.rev_offset[j + 1]; ++q) {
      EXPECT_EQ(l.second[l.rev_pair[q]], static_cast<std::int32_t>(j));
      if (q > l.rev_offset[j]) {
        EXPECT_LT(l.rev_pair[q - 1], l.rev_pair[q]);
      }
      ++seen;
    }
  EXPECT_EQ(seen, l.size());
  // The first members are the offsets' particles.
  ASSERT_EQ(l.offset.size(), n + 1);
  EXPECT_EQ(l.offset[n], static_cast<std::int32_t>(l.size()));
  ASSERT_EQ(l.first.size(), l.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = l.offset[i]; k < l.offset[i + 1]; ++k)
      EXPECT_EQ(l.first[k], static_cast<std::int32_t>(i));
}

// In boxes whose slabs lie across each axis in turn (the search skips the neighbours one
// slab lower).
TEST(PairList, CellListMatchesBruteForce) {
  for (const Vec3& box : {Vec3(0.02, 0.008, 0.015), Vec3(0.008, 0.02, 0.015), Vec3(0.015, 0.008, 0.02)}) {
    for (const double reach : {0.0, 1e-4, 5e-4}) {
      for (const bool polydisperse : {false, true}) {
        ParticleStore p = random_particles(3000, box, polydisperse ? 0.3e-3 : 0.6e-3, 0.6e-3, 11);
        CellGrid grid;
        grid.configure(box, 2 * 0.6e-3 + reach);
        grid.bin(p);
        PairList cells, brute;
        PairListWorkspace work;
        build_pair_list(p, grid, reach, cells, work);
        build_pair_list_brute_force(p, reach, brute);
        ASSERT_GT(brute.size(), 1000u);
        EXPECT_EQ(as_set(cells), as_set(brute)) << "reach " << reach << ", box " << box.transpose();
        check_reverse_index(cells, p.size());
      }
    }
  }
}

// Cells much wider than the spheres (a few large ones set the width): a particle's 27
// cells hold thousands of candidates, more than the search's stack buffer (512), so the
// partners are found in place at the end of the block's vector instead.
TEST(PairList, CrowdedCellsMatchBruteForce) {
  const Vec3 box(0.006, 0.003, 0.003);
  ParticleStore p = random_particles(4000, box, 0.04e-3, 0.06e-3, 5);
  CellGrid grid;
  grid.configure(box, 3e-3);  // 2 x 1 x 1 cells: 2000 spheres in each
  grid.bin(p);
  PairList cells, brute;
  PairListWorkspace work;
  const double reach = 0.05e-3;
  build_pair_list(p, grid, reach, cells, work);
  build_pair_list_brute_force(p, reach, brute);
  ASSERT_GT(brute.size(), 500u);
  EXPECT_EQ(as_set(cells), as_set(brute));
  check_reverse_index(cells, p.size());
}

// First members over runs of particles without pairs at the start, the end and in between,
// across several blocks of particles (index_first_members' parallel loop), against the
// offsets' definition.
TEST(PairList, FirstMembersFollowTheOffsetsOverEmptyRuns) {
  const std::size_t n = 700;
  PairList l;
  l.offset.assign(n + 1, 0);
  Random rng(5);
  for (std::size_t i = 0; i < n; ++i) {
    int count = 0;
    if (i >= 40 && i < 650 && !(i >= 300 && i < 420)) count = static_cast<int>(rng.uniform(0.0, 6.0));
    l.offset[i + 1] = l.offset[i] + count;
  }
  const auto total = static_cast<std::size_t>(l.offset[n]);
  l.second.assign(total, 0);
  ASSERT_GT(total, 700u);
  index_first_members(l);
  ASSERT_EQ(l.first.size(), total);
  std::size_t i = 0;
  for (std::size_t k = 0; k < total; ++k) {
    while (static_cast<std::size_t>(l.offset[i + 1]) <= k) ++i;
    ASSERT_EQ(l.first[k], static_cast<std::int32_t>(i)) << "pair " << k;
  }
}

TEST(PairList, ResultDoesNotDependOnThreadCount) {
  const Vec3 box(0.02, 0.008, 0.015);
  ParticleStore p = random_particles(5000, box, 0.6e-3, 0.6e-3, 3);
  CellGrid grid;
  grid.configure(box, 1.3e-3);
  grid.bin(p);
  PairList one, two;
  PairListWorkspace w1, w2;
  tbb::task_arena(1).execute([&] { build_pair_list(p, grid, 1e-4, one, w1); });
  tbb::task_arena(2).execute([&] { build_pair_list(p, grid, 1e-4, two, w2); });
  EXPECT_EQ(one.offset, two.offset);
  EXPECT_TRUE(std::equal(one.second.begin(), one.second.end(), two.second.begin(), two.second.end()));
}

TEST(CellGrid, MortonReorderSortsParticlesByCell) {
  const Vec3 box(0.02, 0.008, 0.015);
  ParticleStore p = random_particles(2000, box, 0.6e-3, 0.6e-3, 5);
  for (std::size_t i = 0; i < p.size(); ++i) p.tag[i] = p.id[i] * 3;  // a payload to follow
  CellGrid grid;
  grid.configure(box, 1.3e-3);
  grid.bin(p);
  EXPECT_FALSE(grid.particles_sorted());
  // Binning is stable: within a cell, particles in index order.
  for (std::int32_t c = 0; c < grid.cell_count(); ++c)
    for (std::int32_t m = grid.cell_start(c) + 1; m < grid.cell_start(c + 1); ++m)
      ASSERT_LT(grid.cell_particles()[m - 1], grid.cell_particles()[m]) << "cell " << c;
  const std::vector<std::int32_t> order = grid.cell_particles();
  p.reorder(order);
  grid.bin(p);
  EXPECT_TRUE(grid.particles_sorted());
  for (std::size_t i = 1; i < p.size(); ++i)
    EXPECT_LE(grid.cell_of_point(p.x[i - 1], p.y[i - 1], p.z[i - 1]),
              grid.cell_of_point(p.x[i], p.y[i], p.z[i]));
  // Every array moved together, and the id index follows.
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.tag[i], 3 * p.id[i]);
    EXPECT_EQ(p.index_of(p.id[i]), static_cast<std::int32_t>(i));
  }
  // Cells numbered in Morton order: neighbouring ranks are close in space on average.
  std::vector<std::array<int, 3>> coords(static_cast<std::size_t>(grid.cell_count()));
  const auto dims = grid.dims();
  for (int iz = 0; iz < dims[2]; ++iz)
    for (int iy = 0; iy < dims[1]; ++iy)
      for (int ix = 0; ix < dims[0]; ++ix) coords[grid.rank(ix, iy, iz)] = {ix, iy, iz};
  double step_sum = 0.0;
  for (std::int32_t r = 1; r < grid.cell_count(); ++r) {
    const auto a = coords[r - 1], b = coords[r];
    step_sum += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
  }
  EXPECT_LT(step_sum / (grid.cell_count() - 1), 3.0);
}

// A pair's tangential spring lives in the world frame and acts on the pair's first member;
// a Morton reorder can make the other member first. Two spheres held together by a liquid
// bridge, side by side along a diagonal of the xy plane, glide along +x across cell
// boundaries (so the Morton order of their cells flips back and forth) while one spins
// against the other (so the spring is loaded). With reordering every rebuild the run must
// be the run without reordering: the same operations on the same numbers, negated where
// the pair is taken the other way round, so to the last bit.
TEST(PairHistory, SurvivesAReorderThatSwapsThePair) {
  auto run = [](int reorder_every, int& swaps) {
    Scene s = test::paper_particle_scene(Vec3(0.030, 0.010, 0.010));
    s.liquid.relative_volume = 1e-3;
    s.particle_count = 2;
    s.reorder_every = reorder_every;
    const double l = 1.199e-3 / std::sqrt(2.0);
    const std::vector<Vec3> x = {Vec3(0.003, 0.005, 0.005), Vec3(0.003 + l, 0.005 - l, 0.005)};
    const std::vector<Vec3> v = {Vec3(0.2, 0.0, 0.0), Vec3(0.2, 0.0, 0.0)};
    Simulation sim(s, particles_at(s, x, v), 1);
    ParticleStore& p = sim.mutable_particles();  // the construction may have reordered
    p.wz[p.id[0] == 1 ? 0 : 1] = 100.0;
    swaps = 0;
    std::int32_t first = sim.particles().id[0];
    for (int chunk = 0; chunk < 100; ++chunk) {
      sim.advance(1000);
      swaps += sim.particles().id[0] != first;
      first = sim.particles().id[0];
    }
    return sim;
  };
  int swaps_on = 0, swaps_off = 0;
  Simulation on = run(1, swaps_on);
  Simulation off = run(0, swaps_off);
  ASSERT_GT(swaps_on, 1) << "the scene should make the reorder swap the pair";
  EXPECT_EQ(swaps_off, 0);
  ASSERT_EQ(on.diagnostics().pair_contacts, 1) << "the bridge should hold the spheres in contact";
  const ParticleStore &a = on.particles(), &b = off.particles();
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t j = a.id[i] == b.id[i] ? i : 1 - i;
    EXPECT_EQ(a.position(i), b.position(j)) << "particle id " << a.id[i];
    EXPECT_EQ(a.velocity(i), b.velocity(j)) << "particle id " << a.id[i];
    EXPECT_EQ(a.angular_velocity(i), b.angular_velocity(j)) << "particle id " << a.id[i];
  }
}

}  // namespace
}  // namespace wetbed
