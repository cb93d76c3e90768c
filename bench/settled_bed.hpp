#pragma once
// The settled 9240-particle Müller bed that the benchmarks run on. Settling takes about
// a minute, so the state (positions, velocities, angular velocities in id order) is cached
// in a file, by default build/<preset>/bench/settled_muller.bin beside the binary, or
// $WETBED_BENCH_CACHE. The cache carries the case's resolved TOML and is ignored when the
// case changes.
#include <memory>

#include "engine/simulation.hpp"

namespace wetbed::bench {

// A fresh simulation of the settled bed with `threads` threads (0 = all).
std::unique_ptr<Simulation> settled_muller(int threads);

}  // namespace wetbed::bench
