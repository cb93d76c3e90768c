#pragma once
// The Müller bed as a study runs it: bubbling at U = 0.9 m/s, dry or wet, some seconds
// after the gas was switched on (the settled bed of bench/settled_bed.hpp, then
// fluidised_time() of the coupled step). Getting there takes minutes to tens of minutes,
// so the whole state (particles, springs, bridges, gas) is cached as a checkpoint,
// fluidised_<bed>_<t>.checkpoint.h5 in $WETBED_BENCH_CACHE (or the working directory); the
// cache carries the scene's resolved form and is rebuilt when that changes.
#include <memory>
#include <string>

#include "engine/simulation.hpp"

namespace wetbed::bench {

enum class FluidBed { Dry, Wet1e5, Wet1e4, Wet1e3 };

// "dry", "wet_1e-5", "wet_1e-4", "wet_1e-3".
const char* fluid_bed_name(FluidBed bed);

// s of bubbling before the measured steps: 2 s by default. The bed's contacts and bridges
// reach their bubbling level within about 1 s of the switch-on (the wet V* = 1e-4 bed:
// 12 631 contacts and 24 517 bridges averaged over 2-2.5 s, 12 613 and 24 493 over 5-5.5 s);
// $WETBED_BENCH_FLUID_TIME replaces it (the smoke test uses a few ms).
double fluidised_time();

// The scene: cases/muller/fluidise_dry.toml (U = 0.9 m/s), with the liquid of
// settle_wet_1e-4.toml at the bed's V* for the wet beds.
Scene fluidised_bed_scene(FluidBed bed);

// A fresh simulation of the bubbling bed with `threads` threads (0 = all), from the cache
// (made first when missing or stale).
std::unique_ptr<Simulation> fluidised_muller(FluidBed bed, int threads);

}  // namespace wetbed::bench
