// The dry DEM passes on the settled 9240-particle Müller bed (issue 2). Every benchmark
// reports particle_steps_per_s: particles advanced (or passed over) per second of wall
// time. The argument is the thread count (0 = every core TBB offers).
//
//   build/release/bench/wetbed_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include "settled_bed.hpp"

namespace wetbed::bench {
namespace {

void set_rate(benchmark::State& state, const Simulation& sim) {
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.particles().size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs"] = static_cast<double>(sim.pairs().size());
  state.counters["threads"] = sim.threads();
}

// Contact forces of every listed pair (springs advanced by dt).
void BM_PairPass(benchmark::State& state) {
  auto sim = settled_muller(static_cast<int>(state.range(0)));
  const double dt = sim->scene().dt;
  sim->in_arena([&] {
    for (auto _ : state) sim->pair_pass(dt);
  });
  set_rate(state, *sim);
}

// Per-particle gather of the pair forces, walls and gravity (without the
// closing half kick, so that the state does not drift between iterations).
void BM_Gather(benchmark::State& state) {
  auto sim = settled_muller(static_cast<int>(state.range(0)));
  sim->in_arena([&] {
    for (auto _ : state) sim->gather(false);
  });
  set_rate(state, *sim);
}

// A full neighbour rebuild: binning, the optional Morton reorder, the pair list and the
// carrying over of the PairTable.
void BM_Rebuild(benchmark::State& state) {
  auto sim = settled_muller(static_cast<int>(state.range(0)));
  sim->in_arena([&] {
    for (auto _ : state) sim->rebuild();
  });
  set_rate(state, *sim);
}

// One whole step as advance() runs it (rebuilds included when the skin rule asks).
void BM_Step(benchmark::State& state) {
  auto sim = settled_muller(static_cast<int>(state.range(0)));
  for (auto _ : state) sim->advance(1);
  set_rate(state, *sim);
}

#define WETBED_THREADS ->Arg(1)->Arg(2)->Arg(0)->UseRealTime()->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_PairPass) WETBED_THREADS;
BENCHMARK(BM_Gather) WETBED_THREADS;
BENCHMARK(BM_Rebuild) WETBED_THREADS;
BENCHMARK(BM_Step) WETBED_THREADS;

}  // namespace
}  // namespace wetbed::bench

BENCHMARK_MAIN();
