#pragma once
// The Müller bed as the study runs it: the cases of cases/muller/paper.sweep.toml (dry at
// 0.9 m/s; wet at V* = 1e-5, 1e-4, 1e-3 with the study's liquid), each from the settled dry
// bed of bench/settled_bed.hpp, bubbling fluidised_time() after the inflow began to open. Getting there takes minutes to tens of minutes,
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

// s of the case before the measured steps: 3 s by default, the inflow opened over the first
// second and 2 s at 0.9 m/s. A bed's contacts and bridges reach their bubbling level within
// about 1 s of full flow (the wet V* = 1e-4 bed under water at once: 12 631 contacts and
// 24 517 bridges averaged over 2-2.5 s, 12 613 and 24 493 over 5-5.5 s);
// $WETBED_BENCH_FLUID_TIME replaces it (the smoke test uses a few ms).
double fluidised_time();

// The scene: the study's case (cases/muller/dry_u0.9.toml, wet_1e-5.toml, ...), started
// from the bench's settled bed instead of runs/settle.
Scene fluidised_bed_scene(FluidBed bed);

// The neighbour skin the measured steps use: the case's, or $WETBED_BENCH_SKIN (m), for
// the skin measurement of docs/performance.md on a bubbling bed (the cached state, made
// with the case's skin, is then re-listed).
double fluidised_skin(const Scene& scene);

// The particle step the measured steps use: the case's, or $WETBED_BENCH_DT (s, dividing
// gas.dt into a whole number of steps), for the time-step study of docs/accuracy.md: the
// cached state, made with the case's step, carries on with this one (its clock, steps x
// dt, then reads another time, all within the case's full inflow).
double fluidised_dt(const Scene& scene);

// A fresh simulation of the bubbling bed with `threads` threads (0 = all), from the cache
// (made first when missing or stale), with fluidised_skin() and fluidised_dt().
std::unique_ptr<Simulation> fluidised_muller(FluidBed bed, int threads);

}  // namespace wetbed::bench
