#pragma once
// Options every benchmark binary reads from the environment.
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include "engine/simulation.hpp"

namespace wetbed::bench {

// The value of $name when set to one of `modes` (nullptr when unset or "auto"); any other
// value stops the binary with a message naming the variable and the accepted values.
inline const char* bench_mode(const char* name, std::initializer_list<const char*> modes) {
  const char* v = std::getenv(name);
  if (!v || std::string(v) == "auto") return nullptr;
  std::string accepted;
  for (const char* m : modes) {
    if (std::string(v) == m) return m;
    accepted += std::string(m) + ", ";
  }
  std::fprintf(stderr, "%s: expected %sor auto (got %s)\n", name, accepted.c_str(), v);
  std::exit(2);
}

// $WETBED_BENCH_GATHER=sparse|dense|reference forces the gather's mode (Simulation::GatherMode;
// auto or unset: automatic), for an A/B of the two on the same work in one binary.
// Applied by settled_muller and the protocol benchmarks.
inline void apply_gather_mode(Simulation& sim) {
  const char* m = bench_mode("WETBED_BENCH_GATHER", {"sparse", "dense", "reference"});
  if (!m) return;
  const std::string mode(m);
  sim.set_gather_mode(mode == "sparse"  ? Simulation::GatherMode::sparse
                      : mode == "dense" ? Simulation::GatherMode::dense
                                        : Simulation::GatherMode::reference);
}

// $WETBED_BENCH_FETCH_AHEAD=on|off forces whether the pair pass requests second members'
// state ahead (Simulation::FetchAhead; auto or unset: automatic, by the bed's size).
inline void apply_fetch_ahead(Simulation& sim) {
  const char* m = bench_mode("WETBED_BENCH_FETCH_AHEAD", {"on", "off"});
  if (m)
    sim.set_fetch_ahead(std::string(m) == "on" ? Simulation::FetchAhead::on : Simulation::FetchAhead::off);
}

// Both of the above.
inline void apply_bench_options(Simulation& sim) {
  apply_gather_mode(sim);
  apply_fetch_ahead(sim);
}

}  // namespace wetbed::bench
