// The reference protocol, so that peers (LIGGGHTS, MFiX-DEM) can run the same
// work: the Müller box (44 x 10 x 120 mm), 9240 spheres of 1.2 mm, 1000 kg/m^3,
// k_n = 800, k_t = 229 N/m, e = 0.97, mu_s = 0.1, dt = 5e-6 s, no gas. Settled from a
// simple cubic lattice of spacing 1.25 mm (35 x 8 x 33 sites) with velocities uniform in
// +-0.05 m/s per component over 60000 steps; then three timed segments of 20000 steps:
//   packed      the settled bed as it is
//   kick        every particle given a velocity uniform in +-0.5 m/s per component
//   vib         the floor oscillating vertically (amplitude 0.3 mm, period 0.02 s), timed
//               after 20000 warm-up steps
//   packed_wet  the settled bed wetted at V* = 1e-3 (MODEL.md liquid defaults, wall
//               bridges on); bridges form in the first step
// Each segment is one iteration from the same settled state (exact, from a checkpoint
// archive), repeated; report the median. Counter particle_steps_per_s = 9240 x 20000 /
// wall seconds. The settled state is cached in protocol_settled.h5 (working directory or
// $WETBED_BENCH_CACHE).
//
//   build/release/bench/wetbed_protocol_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
//
// $WETBED_BENCH_SETTLE_TIME (any value) shortens the settling to 600 steps and the
// segments to 200 (the test suite's smoke run; not a measurement).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench_options.hpp"
#include "core_round_trip.hpp"
#include "engine/random.hpp"
#include "engine/simulation.hpp"
#include "state_cache.hpp"

namespace wetbed::bench {
namespace {

enum Segment { Packed = 0, Kick = 1, Vib = 2, PackedWet = 3 };

bool smoke() { return std::getenv("WETBED_BENCH_SETTLE_TIME") != nullptr; }
std::int64_t settle_steps() { return smoke() ? 600 : 60000; }
std::int64_t segment_steps() { return smoke() ? 200 : 20000; }
constexpr double dt = 5e-6;
// The neighbour skin: 0.1 d (0.12 mm), or WETBED_PROTOCOL_SKIN (m) for the skin
// measurement of docs/performance.md (the settled state is then re-listed at the start).
constexpr double default_skin = 0.12e-3;
double skin() {
  const char* v = std::getenv("WETBED_PROTOCOL_SKIN");
  return v ? std::strtod(v, nullptr) : default_skin;
}

Scene protocol_scene(Segment seg) {
  Scene s;
  s.box = Vec3(0.044, 0.010, 0.120);
  s.gravity = Vec3(0.0, 0.0, -9.81);
  s.particle_count = 35 * 8 * 33;
  s.diameter = 1.2e-3;
  s.density = 1000.0;
  s.particle_material = Material{800.0, 229.0, 0.97, 0.10};
  s.wall_material = s.particle_material;
  s.skin = skin();
  s.dt = dt;
  s.duration = 1.0;
  s.packing.method = PackingMethod::Lattice;
  s.packing.lattice_spacing = 1.25e-3;
  s.packing.region_min = Vec3::Constant(0.625e-3);
  s.packing.region_max = Vec3(0.044 - 0.6e-3, 0.010 - 0.6e-3, 0.120 - 0.6e-3);
  s.packing.initial_speed = 0.05;
  s.packing.seed = 20261215;
  // The protocol asks for no overlap guard; the +-0.5 m/s kick drives overlaps past the
  // default 5 % of the radius (k_n = 800 N/m is soft). Keep a wide guard against blow-ups.
  s.max_overlap = 0.25;
  if (seg == PackedWet) s.liquid.relative_volume = 1e-3;  // MODEL.md defaults otherwise
  if (seg == Vib) {
    s.floor_vibration.amplitude = 0.3e-3;
    s.floor_vibration.period = 0.02;
    s.floor_vibration.start = static_cast<double>(settle_steps()) * dt;
  }
  return s;
}

std::string cache_file() {
  const std::string name = smoke() ? "protocol_settled_smoke.h5" : "protocol_settled.h5";
  if (const char* d = std::getenv("WETBED_BENCH_CACHE")) return std::string(d) + "/" + name;
  return name;
}

// The settled state: from the cache when it holds this protocol, else settled once.
const StateArchive& settled() {
  static std::unique_ptr<StateArchive> state;
  if (state) return *state;
  const std::string key =
      "wetbed reference protocol 1: lattice 35x8x33, " + std::to_string(settle_steps()) + " steps of 5e-6 s";
  const std::string what = "settling the protocol bed, " + std::to_string(settle_steps()) + " steps";
  state = std::make_unique<StateArchive>(cached_state(cache_file(), key, what.c_str(), [] {
    Scene scene = protocol_scene(Packed);
    scene.skin = default_skin;  // the cached state is the same for every skin measured
    auto sim = std::make_unique<Simulation>(scene, 0);
    sim->advance(settle_steps());
    return sim;
  }));
  return *state;
}

// WETBED_PROTOCOL_SCALAR=1 runs the scalar contact law (the reference the vector pass
// matches to the bit), for an A/B of the pair pass on the protocol's work.
std::unique_ptr<Simulation> scalar_if_asked(std::unique_ptr<Simulation> sim) {
  if (const char* v = std::getenv("WETBED_PROTOCOL_SCALAR"); v && std::string(v) == "1")
    sim->set_vector_pair_pass(false);
  apply_bench_options(*sim);
  return sim;
}

std::unique_ptr<Simulation> start(Segment seg, int threads) {
  const Scene scene = protocol_scene(seg);
  if (seg != PackedWet) {
    auto sim = std::make_unique<Simulation>(scene, settled(), threads);
    if (scene.skin != default_skin) sim->refresh_forces();  // the list for this skin
    return scalar_if_asked(std::move(sim));
  }
  // Wet: the dry settled particles with the liquid switched on (bridges form at once).
  Simulation dry(protocol_scene(Packed), settled(), 1);
  ParticleStore p = dry.particles();
  p.wall_bridge.clear();
  return scalar_if_asked(std::make_unique<Simulation>(scene, std::move(p), threads));
}

// A segment ready to be timed: started from the settled state, kicked (kick) or warmed up
// (vib), its part timers at zero.
std::unique_ptr<Simulation> prepared(Segment seg, int threads) {
  auto sim = start(seg, threads);
  if (seg == Kick) {
    Random rng(7);
    ParticleStore& p = sim->mutable_particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      p.set_velocity(i, Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)));
  }
  if (seg == Vib) sim->advance(segment_steps());  // warm-up: the bed takes up the motion
  sim->reset_phase_seconds();
  return sim;
}

void BM_Protocol(benchmark::State& state, Segment seg) {
  const int threads = static_cast<int>(state.range(0));
  const std::int64_t steps = segment_steps();
  Diagnostics d;
  PhaseSeconds phases;
  for (auto _ : state) {
    state.PauseTiming();
    auto sim = prepared(seg, threads);
    state.ResumeTiming();
    sim->advance(steps);
    state.PauseTiming();
    d = sim->diagnostics();
    phases = sim->phase_seconds();
    state.ResumeTiming();
  }
  part_counters(state, phases.parts(), steps);  // the last iteration's; a segment is one iteration
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * 9240.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = threads;
  state.counters["contacts"] = static_cast<double>(d.pair_contacts + d.wall_contacts);
  if (seg == PackedWet) state.counters["bridges"] = static_cast<double>(d.bridges + d.wall_bridges);
  core_round_trip_counter(state, threads);
}

#define WETBED_PROTOCOL(name, seg)          \
  BENCHMARK_CAPTURE(BM_Protocol, name, seg) \
      ->Arg(1)                              \
      ->Arg(2)                              \
      ->ArgName("threads")                  \
      ->Iterations(1)                       \
      ->UseRealTime()                       \
      ->Unit(benchmark::kSecond)
WETBED_PROTOCOL(packed, Packed);
WETBED_PROTOCOL(kick, Kick);
WETBED_PROTOCOL(vib, Vib);
WETBED_PROTOCOL(packed_wet, PackedWet);

// Two simulations of a segment in one process, each on its own thread with a 1-thread
// arena, side by side: the same cores and the same process as BM_Protocol on 2 threads,
// but nothing shared between the threads. particle_steps_per_s counts both beds. Against
// BM_Protocol/threads:1 it says what two cores give when the threads share no data (the
// ceiling of the 2-thread step), against threads:2 what sharing one bed costs.
void BM_ProtocolTwin(benchmark::State& state, Segment seg) {
  const std::int64_t steps = segment_steps();
  std::vector<std::pair<const char*, double>> mean;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Simulation> sims[2] = {prepared(seg, 1), prepared(seg, 1)};
    state.ResumeTiming();
    std::thread other([&] { sims[1]->advance(steps); });
    sims[0]->advance(steps);
    other.join();
    state.PauseTiming();
    // Each part's time, the mean of the two beds'.
    mean = sims[0]->phase_seconds().parts();
    const auto second = sims[1]->phase_seconds().parts();
    for (std::size_t k = 0; k < mean.size(); ++k) mean[k].second = 0.5 * (mean[k].second + second[k].second);
    state.ResumeTiming();
  }
  part_counters(state, mean, steps);
  state.counters["particle_steps_per_s"] = benchmark::Counter(2.0 * static_cast<double>(steps) * 9240.0,
                                                              benchmark::Counter::kIsIterationInvariantRate);
  core_round_trip_counter(state, 2);
}
BENCHMARK_CAPTURE(BM_ProtocolTwin, packed, Packed)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ProtocolTwin, kick, Kick)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ProtocolTwin, vib, Vib)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ProtocolTwin, packed_wet, PackedWet)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// Size: the cost per particle-step from 1e4 to 1e6 particles, on beds of the
// protocol's particles made wider and deeper (30 layers of a touching simple cubic
// lattice, nx : ny = 4 : 1, the floor under gravity, velocities +-0.05 m/s), timed over
// 200 steps after 100 (on 1e6 / n beds in turn); the bytes per particle the particle
// phase holds; and each part's us per step.
Scene size_scene(std::int64_t n) {
  Scene s = protocol_scene(Packed);
  const int layers = 30;
  const double per_layer = static_cast<double>(n) / layers;
  const int ny = std::max(1, static_cast<int>(std::lround(std::sqrt(per_layer / 4.0))));
  const int nx = static_cast<int>(std::ceil(per_layer / ny));
  const double a = 1.2e-3 * 1.0001;  // a hair over touching: no initial overlap
  s.box = Vec3(nx * a + 0.2e-3, ny * a + 0.2e-3, 2.0 * layers * a);
  s.particle_count = static_cast<int>(n);
  s.packing.lattice_spacing = a;
  s.packing.region_min = Vec3::Constant(0.6e-3 + 0.05e-3);
  s.packing.region_max = s.box - Vec3::Constant(0.6e-3);
  return s;
}

void BM_Size(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const std::int64_t steps = smoke() ? 20 : 200;
  // A bed of n particles is timed over `copies` fresh beds in turn (each its own 100
  // steps untimed, then 200 timed), so that every size times the same 2e8 particle-steps:
  // one 1e4 bed's 200 steps take about 0.1 s, which the machine's slow phases swamp
  // (identical code read 56-82 ns per particle-step).
  const std::int64_t copies = smoke() ? 1 : std::max<std::int64_t>(1, 1000000 / n);
  std::size_t bytes = 0;
  std::vector<std::pair<std::string, std::size_t>> parts;
  std::vector<std::pair<const char*, double>> part_seconds;
  for (auto _ : state) {
    part_seconds.clear();
    for (std::int64_t c = 0; c < copies; ++c) {
      state.PauseTiming();
      auto sim = std::make_unique<Simulation>(size_scene(n), threads);
      apply_bench_options(*sim);
      sim->advance(steps / 2);
      sim->reset_phase_seconds();
      state.ResumeTiming();
      sim->advance(steps);
      state.PauseTiming();
      bytes = sim->memory_bytes();
      parts = sim->memory_breakdown();
      const auto these = sim->phase_seconds().parts();
      if (part_seconds.empty()) part_seconds = these;
      else
        for (std::size_t k = 0; k < these.size(); ++k) part_seconds[k].second += these[k].second;
      sim.reset();
      state.ResumeTiming();
    }
  }
  // Where a step's time goes (us per step of each part), as BM_Protocol reports it.
  part_counters(state, part_seconds, steps * copies);
  // Bytes per particle of each part (Simulation::memory_breakdown), for
  // docs/performance.md's memory table.
  for (const auto& [name, b] : parts) {
    std::string key = "mem_" + name;
    for (char& ch : key)
      if (ch == ' ') ch = '_';
    state.counters[key] = static_cast<double>(b) / static_cast<double>(n);
  }
  state.counters["particle_steps_per_s"] = benchmark::Counter(static_cast<double>(steps * n * copies),
                                                              benchmark::Counter::kIsIterationInvariantRate);
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(static_cast<double>(steps * n * copies) * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["bytes_per_particle"] = static_cast<double>(bytes) / static_cast<double>(n);
  state.counters["beds"] = static_cast<double>(copies);
}
BENCHMARK(BM_Size)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->ArgNames({"particles", "threads"})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace wetbed::bench

BENCHMARK_MAIN();
