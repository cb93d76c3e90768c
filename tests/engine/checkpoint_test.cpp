// Checkpoint state: a run saved at step k and restored into a new Simulation
// (another thread count, too) continues with the same bytes as the run never stopped, for
// a dry scene, a wet one with implicit lubrication and a wet one with gas. The stop steps
// are not multiples of anything the engine schedules (rebuilds, gas steps, reorders), so a
// missed piece of state would show.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <tbb/global_control.h>

#include "engine/analysis/bed_analysis.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

Scene agitated(double v_star, bool gas) {
  Scene s = test::agitated_lattice(7);
  s.packing.tag_by_median_height = true;
  s.liquid.relative_volume = v_star;
  s.liquid.implicit_lubrication = v_star > 0.0;
  s.analysis.enabled = true;  // the observer's accumulators are part of a checkpoint
  s.analysis.average_start = 0.0;
  s.analysis.average_end = 1.0;
  s.analysis.mixing_cells[0] = 4;
  s.analysis.mixing_cells[1] = 3;
  s.analysis.mixing_cells[2] = 8;
  if (gas) s = test::with_gas(s);
  return s;
}

template <class A>
bool same_bytes(const A& a, const A& b) {
  // (memcmp of an empty array would take a null pointer, which UBSan rejects.)
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(typename A::value_type)) == 0);
}

// Every particle array and, with gas, every gas field equal to the byte.
void expect_same_state(Simulation& a, Simulation& b) {
  ASSERT_EQ(a.step(), b.step());
  StateArchive sa, sb;
  a.save_state(sa);
  b.save_state(sb);
  ASSERT_EQ(sa.reals.size(), sb.reals.size());
  for (const auto& [name, values] : sa.reals) EXPECT_TRUE(same_bytes(values, sb.reals.at(name))) << name;
  for (const auto& [name, values] : sa.ints) EXPECT_EQ(values, sb.ints.at(name)) << name;
}

void check_restart(const Scene& s, std::int64_t stop, std::int64_t total) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 2);
  Simulation straight(s, 2);
  BedAnalysis watch_straight(s);
  Simulation first(s, 1);
  BedAnalysis watch_first(s);
  const std::int64_t frame = 97;  // an analysis frame every 97 steps
  auto run = [&](Simulation& sim, BedAnalysis& w, std::int64_t to) {
    while (sim.step() < to) {
      sim.advance(std::min(frame - sim.step() % frame, to - sim.step()));
      if (sim.step() % frame == 0) w.observe(sim.particles(), sim.diagnostics());
    }
  };
  run(straight, watch_straight, total);
  run(first, watch_first, stop);
  StateArchive saved;
  first.save_state(saved);
  watch_first.save_state(saved);
  Simulation resumed(s, saved, 2);
  BedAnalysis watch_resumed(s);
  watch_resumed.restore_state(saved);
  EXPECT_EQ(resumed.step(), stop);
  run(resumed, watch_resumed, total);
  const Diagnostics d = straight.diagnostics();
  // The comparison covers real work after the stop: rebuilds and reorders happened.
  ASSERT_GT(d.rebuilds, 4);
  expect_same_state(straight, resumed);
  const Diagnostics r = resumed.diagnostics();
  EXPECT_EQ(std::memcmp(&d.kinetic_energy, &r.kinetic_energy, sizeof(double)), 0);
  EXPECT_EQ(d.normal_force_clamps, r.normal_force_clamps);
  EXPECT_EQ(d.bridges_formed, r.bridges_formed);
  EXPECT_EQ(std::memcmp(&d.viscous_work, &r.viscous_work, sizeof(double)), 0);
  EXPECT_EQ(watch_straight.mixing_index(), watch_resumed.mixing_index());
  const BedResults ra = watch_straight.results(), rb = watch_resumed.results();
  EXPECT_EQ(ra.profile_vz.size(), rb.profile_vz.size());
  EXPECT_EQ(std::memcmp(ra.map_vz.data(), rb.map_vz.data(), ra.map_vz.size() * sizeof(double)), 0);
}

TEST(Checkpoint, DryRunRestoredGivesTheSameBytes) { check_restart(agitated(0.0, false), 1733, 4000); }

TEST(Checkpoint, WetImplicitRunRestoredGivesTheSameBytes) {
  check_restart(agitated(1e-3, false), 1733, 4000);
}

TEST(Checkpoint, WetRunWithGasRestoredGivesTheSameBytes) {
  // 1733 is not a multiple of the 27 sub-steps of a gas step: the stop falls inside one.
  check_restart(agitated(1e-4, true), 1733, 4000);
}

TEST(Checkpoint, RefusesAStateOfAnotherScene) {
  Simulation wet(agitated(1e-3, false), 1);
  StateArchive saved;
  wet.save_state(saved);
  EXPECT_THROW(Simulation(agitated(0.0, false), saved, 1), StateError);
  EXPECT_THROW(Simulation(agitated(1e-3, true), saved, 1), StateError);
  Scene fewer = agitated(1e-3, false);
  fewer.particle_count = 12 * 7 * 6;
  Simulation small(fewer, 1);
  EXPECT_THROW(small.restore_state(saved), StateError);
}

// Checkpoints written before the pair list dropped its slot index and its first members
// hold "pairs.slot" (the identity), "pairs.first" and nine wall-spring arrays: they still
// load and continue bit for bit; a slot index that is not the identity, or first members
// that are not the offsets' particles, cannot be, and are refused.
TEST(Checkpoint, LoadsTheOlderLayoutAndRefusesAPermutedSlotIndex) {
  const Scene s = agitated(0.0, false);
  Simulation run(s, 1);
  run.advance(500);
  StateArchive saved;
  run.save_state(saved);
  StateArchive old_layout = saved;
  std::vector<std::int64_t> slot(run.pairs().size());
  for (std::size_t k = 0; k < slot.size(); ++k) slot[k] = static_cast<std::int64_t>(k);
  old_layout.put_ints("pairs.slot", slot);
  std::vector<std::int64_t> first(run.pairs().size());
  run.pairs().for_each([&](std::size_t k, std::int32_t i, std::int32_t) { first[k] = i; });
  old_layout.put_ints("pairs.first", first);
  old_layout.put_reals("particle.wall_spring_xx", std::vector<double>(run.particles().size(), 0.0));
  Simulation resumed(s, old_layout, 1);
  run.advance(300);
  resumed.advance(300);
  EXPECT_EQ(std::memcmp(run.particles().x.data(), resumed.particles().x.data(),
                        run.particles().size() * sizeof(double)),
            0);
  ASSERT_GT(slot.size(), 2u);
  StateArchive wrong_first = old_layout;
  std::swap(slot[0], slot[1]);
  old_layout.put_ints("pairs.slot", slot);
  EXPECT_THROW(Simulation(s, old_layout, 1), StateError);
  first.back() += 1;
  wrong_first.put_ints("pairs.first", first);
  EXPECT_THROW(Simulation(s, wrong_first, 1), StateError);
}

// A corrupt checkpoint is refused before any pass could index past an array: offsets
// out of order, a reverse index that is not the list's, ids that are not 0..n-1, block
// partials of the wrong count. The pair state is stored entry by entry with each pair's
// key; a key that does not name the pair the list holds at that entry is refused too.
TEST(Checkpoint, RefusesMalformedPairListsIdsAndPartials) {
  const Scene s = agitated(0.0, false);
  Simulation run(s, 1);
  run.advance(200);
  StateArchive saved;
  run.save_state(saved);
  ASSERT_NO_THROW(Simulation(s, saved, 1));
  auto refused = [&](const char* name, auto change) {
    StateArchive bad = saved;
    std::vector<std::int64_t> v = bad.int_array(name);
    change(v);
    bad.put_ints(name, v);
    EXPECT_THROW(Simulation(s, bad, 1), StateError) << name;
  };
  refused("pairs.offset", [](std::vector<std::int64_t>& v) { std::swap(v[1], v[v.size() / 2]); });
  refused("pairs.offset", [](std::vector<std::int64_t>& v) { v.pop_back(); });
  refused("pairs.rev_pair", [](std::vector<std::int64_t>& v) { std::swap(v[0], v[1]); });
  refused("pairs.rev_offset", [](std::vector<std::int64_t>& v) { v[1] += 1; });
  refused("pairs.second", [](std::vector<std::int64_t>& v) { v[0] = 1 << 30; });
  refused("particle.id", [](std::vector<std::int64_t>& v) { v[0] = v[1]; });
  refused("block.pair_clamps", [](std::vector<std::int64_t>& v) { v.push_back(0); });
  refused("block.outside", [](std::vector<std::int64_t>& v) { v.pop_back(); });
  ASSERT_GT(saved.int_array("table.keys").size(), 2u);
  refused("table.keys", [](std::vector<std::int64_t>& v) { std::swap(v[0], v[1]); });
}

// Per-block partials of `width` values each, regrouped into `cut` blocks: the first holds
// the sums of the first half of the blocks, the second those of the rest, the others zero.
template <class T>
std::vector<T> regrouped(const std::vector<T>& v, std::size_t width, std::size_t cut) {
  const std::size_t blocks = v.size() / width, half = blocks / 2;
  std::vector<T> out(cut * width, T{0});
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t k = 0; k < width; ++k) out[(b < half ? 0 : width) + k] += v[b * width + k];
  return out;
}

// A checkpoint whose pair partials were cut into other blocks (pair blocks of 2048 pairs,
// before they followed the particle blocks) loads: the blocks' sums carry on, and the
// particles move as in the run that wrote it.
TEST(Checkpoint, LoadsPairPartialsCutIntoOtherBlocks) {
  const Scene s = agitated(1e-3, false);
  Simulation run(s, 1);
  run.advance(500);
  StateArchive saved;
  run.save_state(saved);
  // One block more than the run's.
  const std::size_t blocks = saved.int_array("block.pair_clamps").size();
  ASSERT_GE(blocks, 2u);
  const std::size_t cut = blocks + 1;
  StateArchive other = saved;
  other.put_ints("block.pair_clamps", regrouped(saved.int_array("block.pair_clamps"), 1, cut));
  other.put_ints("tally.pair.counts", regrouped(saved.int_array("tally.pair.counts"), 5, cut));
  other.put_reals("tally.pair.work", regrouped(saved.real_array("tally.pair.work"), 2, cut));
  other.put_reals("block.pair_overlap.fraction", std::vector<double>(cut, 0.0));
  other.put_ints("block.pair_overlap.where", std::vector<std::int64_t>(cut, -1));

  Simulation resumed(s, other, 1);
  const Diagnostics d = run.diagnostics(), r = resumed.diagnostics();
  ASSERT_GT(d.bridges_formed, 0);
  EXPECT_EQ(r.normal_force_clamps, d.normal_force_clamps);
  EXPECT_EQ(r.bridges, d.bridges);
  EXPECT_EQ(r.bridges_formed, d.bridges_formed);
  EXPECT_EQ(r.bridges_ruptured, d.bridges_ruptured);
  EXPECT_EQ(r.bridge_evaluations, d.bridge_evaluations);
  // Work summed in other groups: equal to round-off.
  EXPECT_NEAR(r.capillary_work, d.capillary_work, 1e-12 * std::abs(d.capillary_work));
  run.advance(300);
  resumed.advance(300);
  ASSERT_GT(run.diagnostics().rebuilds, d.rebuilds);
  StateArchive a, b;
  run.save_state(a);
  resumed.save_state(b);
  for (const auto& [name, values] : a.reals) {
    if (name.rfind("particle.", 0) == 0) {
      EXPECT_TRUE(same_bytes(values, b.reals.at(name))) << name;
    }
  }
  EXPECT_EQ(resumed.diagnostics().bridges_formed, run.diagnostics().bridges_formed);
}

// A refused checkpoint leaves the simulation it was restored into as it was (the strong
// guarantee): the bad key is found after the particles were read, and the run then
// continues with the bytes of a twin that never saw it.
TEST(Checkpoint, ARefusedStateLeavesTheSimulationAsItWas) {
  const Scene s = agitated(1e-3, false);
  Simulation other(s, 1);
  other.advance(300);
  StateArchive bad;
  other.save_state(bad);
  std::vector<std::int64_t> keys = bad.int_array("table.keys");
  ASSERT_GT(keys.size(), 2u);
  std::swap(keys[0], keys[1]);  // checked after the particles and the pair list are read
  bad.put_ints("table.keys", keys);

  Simulation run(s, 1), twin(s, 1);
  run.advance(700);
  twin.advance(700);
  EXPECT_THROW(run.restore_state(bad), StateError);
  expect_same_state(run, twin);
  run.advance(400);
  twin.advance(400);
  expect_same_state(run, twin);
  ASSERT_GT(run.diagnostics().rebuilds, 0);
}

}  // namespace
}  // namespace wetbed
