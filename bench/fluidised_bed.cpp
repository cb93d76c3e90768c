#include "fluidised_bed.hpp"

#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "bench_options.hpp"
#include "io/case_file.hpp"
#include "settled_bed.hpp"
#include "state_cache.hpp"

namespace wetbed::bench {
namespace {

double liquid_of(FluidBed bed) {
  switch (bed) {
    case FluidBed::Dry: return 0.0;
    case FluidBed::Wet1e5: return 1e-5;
    case FluidBed::Wet1e4: return 1e-4;
    case FluidBed::Wet1e3: return 1e-3;
  }
  return 0.0;
}

io::ResolvedCase fluidised_case(FluidBed bed) {
  std::vector<std::string> overrides;
  if (bed != FluidBed::Dry) {
    // The liquid of the wet cases (settle_wet_1e-4.toml: MODEL.md 2's water) at this V*.
    const Liquid q = muller_scene("settle_wet_1e-4").liquid;
    const auto set = [&](const char* key, double v) {
      std::ostringstream s;
      s << key << '=' << std::setprecision(17) << v;
      overrides.push_back(s.str());
    };
    set("liquid.relative_volume", liquid_of(bed));
    set("liquid.surface_tension", q.surface_tension);
    set("liquid.contact_angle", q.contact_angle);
    set("liquid.viscosity", q.viscosity);
    set("liquid.h_min", q.h_min);
  }
  return io::load_case(std::string(WETBED_SOURCE_DIR "/cases/muller/fluidise_dry.toml"), overrides);
}

std::string cache_path(FluidBed bed) {
  std::string name = std::string("fluidised_") + fluid_bed_name(bed) + "_" +
                     std::to_string(fluidised_time()) + ".checkpoint.h5";
  if (const char* p = std::getenv("WETBED_BENCH_CACHE")) return std::string(p) + "/" + name;
  return name;
}

// The bubbling state, from the cache when it holds this scene and time, else made once.
const StateArchive& fluidised_state(FluidBed bed, const io::ResolvedCase& rc) {
  static std::unique_ptr<StateArchive> states[4];
  std::unique_ptr<StateArchive>& state = states[static_cast<int>(bed)];
  if (state) return *state;
  const double t = fluidised_time();
  const std::string key = rc.resolved_toml + "\n# fluidised for " + std::to_string(t) +
                          " s from the settled " + (bed == FluidBed::Dry ? "dry" : "wet") + " bed\n";
  const auto steps = static_cast<std::int64_t>(t / rc.scene.dt + 0.5);
  const std::string what = std::string("fluidising the ") + fluid_bed_name(bed) + " bed for " +
                           std::to_string(t) + " s, " + std::to_string(steps) + " steps";
  state = std::make_unique<StateArchive>(cached_state(cache_path(bed), key, what.c_str(), [&] {
    auto sim = settled_muller(bed == FluidBed::Dry ? Bed::Dry : Bed::Wet, 0, &rc.scene);
    constexpr int parts = 10;
    for (int k = 0; k < parts; ++k) {
      sim->advance(steps * (k + 1) / parts - steps * k / parts);
      std::fprintf(stderr, "  %s: t = %.3f s\n", fluid_bed_name(bed), sim->time());
    }
    return sim;
  }));
  return *state;
}

}  // namespace

const char* fluid_bed_name(FluidBed bed) {
  switch (bed) {
    case FluidBed::Dry: return "dry";
    case FluidBed::Wet1e5: return "wet_1e-5";
    case FluidBed::Wet1e4: return "wet_1e-4";
    case FluidBed::Wet1e3: return "wet_1e-3";
  }
  return "?";
}

double fluidised_time() {
  if (const char* t = std::getenv("WETBED_BENCH_FLUID_TIME")) return std::atof(t);
  return 2.0;
}

Scene fluidised_bed_scene(FluidBed bed) { return fluidised_case(bed).scene; }

std::unique_ptr<Simulation> fluidised_muller(FluidBed bed, int threads) {
  const io::ResolvedCase rc = fluidised_case(bed);
  auto sim = std::make_unique<Simulation>(rc.scene, fluidised_state(bed, rc), threads);
  apply_bench_options(*sim);
  return sim;
}

}  // namespace wetbed::bench
