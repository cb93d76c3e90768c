#pragma once
// The settled 9240-particle Müller beds that the benchmarks run on, dry
// (cases/muller/settle.toml) and wet (settle_wet_1e-4.toml). Settling takes one to three
// minutes, so the state (positions, velocities, angular velocities in id order) is cached
// in settled_<case>.bin in the working directory, or in the directory
// $WETBED_BENCH_CACHE. The cache carries the case's resolved TOML and is ignored when the
// case changes.
#include <memory>
#include <string>

#include "bench_options.hpp"
#include "engine/simulation.hpp"

namespace wetbed::bench {

enum class Bed { Dry, Wet };

// A fresh simulation of the settled bed with `threads` threads (0 = all). With `scene`,
// the simulation runs that scene (same particles; e.g. with gas) from the settled state.
std::unique_ptr<Simulation> settled_muller(Bed bed, int threads, const Scene* scene = nullptr);

// The scene of a case file in cases/muller/ (stem without .toml), resolved.
Scene muller_scene(const std::string& stem);

}  // namespace wetbed::bench
