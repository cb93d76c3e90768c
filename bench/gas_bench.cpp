// The gas phase on the settled Müller bed: one gas solve on the paper's grid
// (12 x 3 x 24) and on grids 2x and 4x finer per axis (and the pressure matrix's
// factorisation alone, band against Eigen's sparse LDL^T), one whole coupling step
// (deposition, drag, solve, particle forces), and the coupled step as advance() runs it
// (one gas step + its 27 particle steps), dry and wet; and the bed as a study runs it
// (BM_Fluidised: bubbling for fluidised_time(), bench/fluidised_bed.hpp), the figure that
// predicts a study's cost (bench/study_estimate.py).
//
//   build/release/bench/wetbed_gas_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core_round_trip.hpp"
#include "engine/gas/gas_coupling.hpp"
#include "engine/gas/gas_grid.hpp"
#include "engine/gas/sparse_spd.hpp"
#include "fluidised_bed.hpp"
#include "settled_bed.hpp"
#include "state_cache.hpp"

namespace wetbed::bench {
namespace {

Scene fluidised_scene(Bed bed, int refine) {
  Scene s = muller_scene("fluidise_dry");
  if (bed == Bed::Wet) s.liquid = muller_scene("settle_wet_1e-4").liquid;
  for (int& c : s.gas.cells) c *= refine;
  return s;
}

// GasSolver::step alone (momentum predictions, pressure, correction) with the void
// fraction and drag of the settled bed; arg: refinement per axis.
void BM_GasSolve(benchmark::State& state) {
  const int refine = static_cast<int>(state.range(0));
  const Scene scene = fluidised_scene(Bed::Dry, refine);
  auto sim = settled_muller(Bed::Dry, 1, &scene);
  GasCoupling gas(scene, sim->particles().size());
  ParticleStore& p = sim->mutable_particles();
  gas.step(p, 0.0, scene.gas.dt);  // deposits eps and the drag of the settled bed
  GasSolver& solver = gas.mutable_solver();
  int iterations = 0;
  for (auto _ : state) {
    const GasStepStats st = solver.step(scene.gas.dt, 0.9);
    iterations = st.pressure_iterations;
  }
  state.counters["cells"] = solver.grid().cell_count();
  state.counters["pressure_iterations"] = iterations;
  state.counters["direct"] = solver.direct() ? 1 : 0;
}
BENCHMARK(BM_GasSolve)->Arg(1)->Arg(2)->Arg(4)->ArgName("refine")->Unit(benchmark::kMicrosecond);

// The pressure matrix's LDL^T factorisation alone (SparseSpd::factorise: the refill and the
// factorisation), the band LDL^T against Eigen's sparse one (AMD ordering), on a 7-point
// stencil of n_x x n_y x n_z cells (x fastest) with coefficients in [0.5, 2]. Args: n_x,
// n_y, n_z, band (1) or Eigen (0).
void BM_PressureFactorisation(benchmark::State& state) {
  const int cells[3] = {static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                        static_cast<int>(state.range(2))};
  const GasGrid grid(Vec3::Ones(), cells);
  const std::vector<std::pair<int, int>> edges = grid.cell_edges();
  SparseSpd s;
  const int n = grid.cell_count();
  s.set_pattern(n, edges, true, state.range(3) != 0);
  std::vector<double>& diag = s.diag();
  std::fill(diag.begin(), diag.end(), 1e-3);  // the outlet's Dirichlet row, spread thin
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const double k = 0.5 + 1.5 * static_cast<double>((e * 2654435761u) % 1000u) / 1000.0;
    s.coef()[e] = k;
    diag[static_cast<std::size_t>(edges[e].first)] += k;
    diag[static_cast<std::size_t>(edges[e].second)] += k;
  }
  for (auto _ : state) benchmark::DoNotOptimize(s.factorise());
  state.counters["cells"] = n;
  state.counters["banded"] = s.banded() ? 1 : 0;
}
BENCHMARK(BM_PressureFactorisation)
    ->Args({12, 3, 24, 1})
    ->Args({12, 3, 24, 0})
    ->Args({12, 12, 20, 1})
    ->Args({12, 12, 20, 0})
    ->ArgNames({"nx", "ny", "nz", "band"})
    ->Unit(benchmark::kMicrosecond);

// One coupling step: deposition, drag coefficients, the solve and the particle forces
// (threads: 1 and 2; the deposits run one z layer per task, summed in particle order).
void BM_CouplingStep(benchmark::State& state) {
  const Scene scene = fluidised_scene(Bed::Dry, 1);
  auto sim = settled_muller(Bed::Dry, static_cast<int>(state.range(0)), &scene);
  sim->in_arena([&] {
    for (auto _ : state) sim->gas_step();
  });
  state.counters["particles_per_s"] = benchmark::Counter(static_cast<double>(sim->particles().size()),
                                                         benchmark::Counter::kIsIterationInvariantRate);
  core_round_trip_counter(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_CouplingStep)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(benchmark::kMicrosecond);

// The coupled step: one gas step and the particle steps it spans, from the settled bed
// with U = 0.9 m/s switched on. {threads, wet}.
void BM_CoupledStep(benchmark::State& state) {
  const Bed bed = state.range(1) ? Bed::Wet : Bed::Dry;
  const Scene scene = fluidised_scene(bed, 1);
  auto sim = settled_muller(bed, static_cast<int>(state.range(0)), &scene);
  const int sub = scene.gas.substeps;
  for (auto _ : state) sim->advance(sub);
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim->particles().size()) * sub, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["substeps"] = sub;
  core_round_trip_counter(state, static_cast<int>(state.range(0)));
}
// A fixed count of gas steps: the bed evolves from the settled state (the gas lifts it),
// so a count chosen by the timer would make faster code run different work.
BENCHMARK(BM_CoupledStep)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "wet"})
    ->Iterations(16)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// 0.05 s of the bubbling bed (13500 particle steps, 500 gas steps), or one gas step for the
// smoke test; {threads}. Counters: particle steps and bed seconds per wall second, the time
// of a step by part (us_*), the contacts and bridges at the end, the steps per rebuild and
// the skin (WETBED_BENCH_SKIN).
void BM_Fluidised(benchmark::State& state, FluidBed bed) {
  const int threads = static_cast<int>(state.range(0));
  auto sim = fluidised_muller(bed, threads);
  const int sub = sim->scene().gas.substeps;
  const bool smoke = std::getenv("WETBED_BENCH_SETTLE_TIME") != nullptr;
  const std::int64_t gas_steps = smoke ? 1 : static_cast<std::int64_t>(0.05 / sim->scene().gas.dt + 0.5);
  const std::int64_t steps = gas_steps * sub;
  PhaseSeconds phases;
  Diagnostics d;
  std::int64_t rebuilds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sim = fluidised_muller(bed, threads);
    const std::int64_t rebuilds_before = sim->diagnostics().rebuilds;
    state.ResumeTiming();
    sim->advance(steps);
    state.PauseTiming();
    phases = sim->phase_seconds();
    d = sim->diagnostics();
    rebuilds = d.rebuilds - rebuilds_before;
    state.ResumeTiming();
  }
  part_counters(state, phases.parts(), steps);
  const double n = static_cast<double>(sim->particles().size());
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bed_s_per_s"] = benchmark::Counter(static_cast<double>(steps) * sim->scene().dt,
                                                     benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = threads;
  state.counters["contacts"] = static_cast<double>(d.pair_contacts + d.wall_contacts);
  state.counters["bridges"] = static_cast<double>(d.bridges + d.wall_bridges);
  state.counters["steps_per_rebuild"] =
      static_cast<double>(steps) / static_cast<double>(std::max<std::int64_t>(rebuilds, 1));
  state.counters["skin_mm"] = sim->scene().skin * 1e3;
  core_round_trip_counter(state, threads);
}
#define WETBED_FLUIDISED(name, bed)          \
  BENCHMARK_CAPTURE(BM_Fluidised, name, bed) \
      ->Arg(1)                               \
      ->Arg(2)                               \
      ->ArgName("threads")                   \
      ->Iterations(1)                        \
      ->UseRealTime()                        \
      ->Unit(benchmark::kSecond)
WETBED_FLUIDISED(dry, FluidBed::Dry);
WETBED_FLUIDISED(wet_1e5, FluidBed::Wet1e5);
WETBED_FLUIDISED(wet_1e4, FluidBed::Wet1e4);
WETBED_FLUIDISED(wet_1e3, FluidBed::Wet1e3);

}  // namespace
}  // namespace wetbed::bench

BENCHMARK_MAIN();
