// The DEM passes on the settled 9240-particle Müller bed, dry and wet with
// V* = 1e-4, in one binary so that the ratios come from one run. Every
// benchmark reports particle_steps_per_s: particles advanced (or passed over) per second
// of wall time. The first argument is the thread count (0 = every core TBB offers); the
// second, where present, is the bed (0 dry, 1 wet).
//
//   build/release/bench/wetbed_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include <vector>

#include "engine/liquid/bridge_model.hpp"
#include "settled_bed.hpp"

namespace wetbed::bench {
namespace {

// Bridges alive in the settled bed, read before the timed loop (a bare rebuild loop
// resets the per-step tallies).
void set_bridges(benchmark::State& state, Simulation& sim) {
  if (!sim.wet()) return;
  const Diagnostics d = sim.diagnostics();
  state.counters["bridges"] = static_cast<double>(d.bridges + d.wall_bridges);
}

void set_rate(benchmark::State& state, const Simulation& sim) {
  state.counters["particle_steps_per_s"] = benchmark::Counter(static_cast<double>(sim.particles().size()),
                                                              benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs"] = static_cast<double>(sim.pairs().size());
  state.counters["threads"] = sim.threads();
}

Bed bed_of(const benchmark::State& state) { return state.range(1) ? Bed::Wet : Bed::Dry; }

// Contact (and, wet, bridge) forces of every listed pair (springs advanced by dt); the
// contact law as vector code, or (vector = false) the scalar reference.
void run_pair_pass(benchmark::State& state, bool vector, bool bridge_lanes = true) {
  auto sim = settled_muller(bed_of(state), static_cast<int>(state.range(0)));
  sim->set_vector_pair_pass(vector);
  sim->set_bridge_lanes(bridge_lanes);
  set_bridges(state, *sim);
  const double dt = sim->scene().dt;
  sim->in_arena([&] {
    for (auto _ : state) sim->pair_pass(dt);
  });
  set_rate(state, *sim);
}
void BM_PairPass(benchmark::State& state) { run_pair_pass(state, true); }

// Per-particle gather of the pair forces, walls and gravity (without the
// closing half kick, so that the state does not drift between iterations).
void BM_Gather(benchmark::State& state) {
  auto sim = settled_muller(bed_of(state), static_cast<int>(state.range(0)));
  set_bridges(state, *sim);
  sim->in_arena([&] {
    for (auto _ : state) sim->gather(false);
  });
  set_rate(state, *sim);
}

// A full neighbour rebuild: binning, the optional Morton reorder, the pair list and the
// carrying over of the PairTable.
void BM_Rebuild(benchmark::State& state) {
  auto sim = settled_muller(bed_of(state), static_cast<int>(state.range(0)));
  set_bridges(state, *sim);
  sim->in_arena([&] {
    for (auto _ : state) sim->rebuild();
  });
  set_rate(state, *sim);
}

// Rebuilds per step over the timed loop, so that a step figure says whether it holds
// rebuilds (0 in the settled bed).
void set_rebuild_rate(benchmark::State& state, const Simulation& sim, std::int64_t before) {
  state.counters["rebuilds_per_step"] = benchmark::Counter(static_cast<double>(sim.rebuilds() - before) /
                                                           static_cast<double>(state.iterations()));
}

// One whole step as advance() runs it (rebuilds included when the skin rule asks).
void run_step(benchmark::State& state, bool vector) {
  auto sim = settled_muller(bed_of(state), static_cast<int>(state.range(0)));
  sim->set_vector_pair_pass(vector);
  set_bridges(state, *sim);
  const std::int64_t rebuilds = sim->rebuilds();
  for (auto _ : state) sim->advance(1);
  set_rate(state, *sim);
  set_rebuild_rate(state, *sim, rebuilds);
}
void BM_Step(benchmark::State& state) { run_step(state, true); }

// The pair pass and the step with the scalar contact law pair by pair, the reference the
// vector pass (the default) matches to the bit: the speed-up measured in one run.
void BM_PairPassScalar(benchmark::State& state) { run_pair_pass(state, false); }
// The vector pass with the bridges pair by pair in its epilogue (Simulation::set_bridge_lanes),
// against BM_PairPass's bridge lanes in one run.
void BM_PairPassPerPairBridges(benchmark::State& state) { run_pair_pass(state, true, false); }
void BM_StepScalar(benchmark::State& state) { run_step(state, false); }

// One pair bridge's law above H_min (capillary force and both lubrication coefficients,
// kernels/bridge.hpp), equal spheres of the Müller bed at V* = 1e-4 and mu_lb = 1e-4 Pa s,
// over 4096 gaps spread across (H_min, H_cr]: from the formulas (table:0) or from
// liquid.bridge_table (table:1). One thread; ns per bridge is 1e9 / bridges_per_s.
void BM_BridgeLaw(benchmark::State& state) {
  Liquid q;
  q.relative_volume = 1e-4;
  q.viscosity = 1e-4;
  q.bridge_table = state.range(0) != 0;
  const BridgeConstants c = BridgeConstants::from(q, 0.6e-3);
  const BridgeConstants::AtHmin& at = c.pair_at_h_min;
  std::vector<double> gaps(4096);
  for (std::size_t k = 0; k < gaps.size(); ++k)
    gaps[k] = c.h_min + (c.uniform_h_cr - c.h_min) * (static_cast<double>(k) + 0.5) / 4096.0;
  const Vec3 v_rt(0.01, -0.02, 0.0);
  for (auto _ : state) {
    double sum = 0.0;
    for (const double h : gaps) {
      const BridgeForce b = bridge_force<false>(c, h, at.r_b, at.r_lub, at.volume, 0.03, v_rt);
      sum += b.f_n + b.f_t.x();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["bridges_per_s"] =
      benchmark::Counter(static_cast<double>(gaps.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BridgeLaw)->Arg(0)->Arg(1)->ArgName("table")->Unit(benchmark::kMicrosecond);

// {threads, bed}: 1, 2 and all threads, dry and wet.
#define WETBED_THREADS               \
  ->ArgsProduct({{1, 2, 0}, {0, 1}}) \
      ->ArgNames({"threads", "wet"}) \
      ->UseRealTime()                \
      ->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_PairPass) WETBED_THREADS;
BENCHMARK(BM_Gather) WETBED_THREADS;
BENCHMARK(BM_Rebuild) WETBED_THREADS;
BENCHMARK(BM_Step) WETBED_THREADS;
BENCHMARK(BM_PairPassScalar)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "wet"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PairPassPerPairBridges)
    ->ArgsProduct({{1, 2}, {1}})
    ->ArgNames({"threads", "wet"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepScalar)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "wet"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wetbed::bench

BENCHMARK_MAIN();
