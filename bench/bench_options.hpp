#pragma once
// Options every benchmark binary reads from the environment.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/simulation.hpp"

namespace wetbed::bench {

// $WETBED_BENCH_GATHER=sparse|dense|reference forces the gather's mode (Simulation::GatherMode;
// auto or unset: automatic), for an A/B of the two on the same work in one binary.
// Applied by settled_muller and the protocol benchmarks.
inline void apply_gather_mode(Simulation& sim) {
  const char* v = std::getenv("WETBED_BENCH_GATHER");
  if (!v) return;
  const std::string mode(v);
  if (mode == "sparse") sim.set_gather_mode(Simulation::GatherMode::sparse);
  else if (mode == "dense") sim.set_gather_mode(Simulation::GatherMode::dense);
  else if (mode == "reference") sim.set_gather_mode(Simulation::GatherMode::reference);
  else if (mode != "auto") {
    std::fprintf(stderr, "WETBED_BENCH_GATHER: expected sparse, dense, reference or auto (got %s)\n", v);
    std::exit(2);
  }
}

// $WETBED_BENCH_FETCH_AHEAD=on|off forces whether the pair pass requests second members'
// state ahead (Simulation::FetchAhead; auto or unset: automatic, by the bed's size).
inline void apply_fetch_ahead(Simulation& sim) {
  const char* v = std::getenv("WETBED_BENCH_FETCH_AHEAD");
  if (!v) return;
  const std::string mode(v);
  if (mode == "on") sim.set_fetch_ahead(Simulation::FetchAhead::on);
  else if (mode == "off") sim.set_fetch_ahead(Simulation::FetchAhead::off);
  else if (mode != "auto") {
    std::fprintf(stderr, "WETBED_BENCH_FETCH_AHEAD: expected on, off or auto (got %s)\n", v);
    std::exit(2);
  }
}

// Both of the above.
inline void apply_bench_options(Simulation& sim) {
  apply_gather_mode(sim);
  apply_fetch_ahead(sim);
}

}  // namespace wetbed::bench
