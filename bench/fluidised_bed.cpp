#include "fluidised_bed.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "bench_options.hpp"
#include "io/case_file.hpp"
#include "settled_bed.hpp"
#include "state_cache.hpp"

namespace wetbed::bench {
namespace {

// The study's case of this bed (cases/muller/paper.sweep.toml): its liquid, gas and
// inflow schedule as the study runs them.
const char* study_case(FluidBed bed) {
  switch (bed) {
    case FluidBed::Dry: return "dry_u0.9";
    case FluidBed::Wet1e5: return "wet_1e-5";
    case FluidBed::Wet1e4: return "wet_1e-4";
    case FluidBed::Wet1e3: return "wet_1e-3";
  }
  return "?";
}

// The study's case with fluidise_dry.toml's [packing] in place of its run file (which a
// fresh checkout lacks): the bench's own settled dry bed (bench/settled_bed.hpp) then
// stands in for runs/settle/settle.h5, as the study's start.
io::ResolvedCase fluidised_case(FluidBed bed) {
  const std::string dir = WETBED_SOURCE_DIR "/cases/muller/";
  const std::string path = dir + study_case(bed) + ".toml";
  toml::table tbl = toml::parse_file(path);
  const toml::table base = toml::parse_file(dir + "fluidise_dry.toml");
  tbl.insert_or_assign("packing", *base["packing"].as_table());
  std::ostringstream text;
  text << tbl;
  return io::load_case_text(text.str(), path);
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
  const std::string key =
      rc.resolved_toml + "\n# run for " + std::to_string(t) + " s from the settled dry bed\n";
  const auto steps = static_cast<std::int64_t>(t / rc.scene.dt + 0.5);
  const std::string what = std::string("fluidising the ") + fluid_bed_name(bed) + " bed for " +
                           std::to_string(t) + " s, " + std::to_string(steps) + " steps";
  state = std::make_unique<StateArchive>(cached_state(cache_path(bed), key, what.c_str(), [&] {
    auto sim = settled_muller(Bed::Dry, 0, &rc.scene);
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
  return 3.0;
}

Scene fluidised_bed_scene(FluidBed bed) { return fluidised_case(bed).scene; }

double fluidised_skin(const Scene& scene) {
  const char* v = std::getenv("WETBED_BENCH_SKIN");
  if (!v) return scene.skin;
  char* end = nullptr;
  const double skin = std::strtod(v, &end);
  if (end == v || *end != '\0' || !(skin > 0.0)) {
    std::fprintf(stderr, "WETBED_BENCH_SKIN: expected a skin in m, > 0 (got %s)\n", v);
    std::exit(2);
  }
  // The case's own skin written out (0.12e-3 for 0.1 d = 1.2000000000000002e-4) is the
  // case's: no re-listing, the cached run's own trajectory.
  return std::abs(skin - scene.skin) <= 1e-9 * scene.skin ? scene.skin : skin;
}

double fluidised_dt(const Scene& scene) {
  const char* v = std::getenv("WETBED_BENCH_DT");
  if (!v) return scene.dt;
  char* end = nullptr;
  const double dt = std::strtod(v, &end);
  const double ratio = scene.gas.dt / dt;
  if (end == v || *end != '\0' || !(dt > 0.0) || !(ratio >= 1.0) ||
      std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    std::fprintf(stderr, "WETBED_BENCH_DT: expected a particle step in s dividing gas.dt = %g s (got %s)\n",
                 scene.gas.dt, v);
    std::exit(2);
  }
  // The case's own step written out is the case's.
  return std::abs(dt - scene.dt) <= 1e-9 * scene.dt ? scene.dt : scene.gas.dt / std::round(ratio);
}

std::unique_ptr<Simulation> fluidised_muller(FluidBed bed, int threads) {
  const io::ResolvedCase rc = fluidised_case(bed);
  Scene scene = rc.scene;  // the cache holds the case's own skin; another one re-lists it
  scene.skin = fluidised_skin(rc.scene);
  scene.dt = fluidised_dt(rc.scene);
  scene.gas.substeps = static_cast<int>(std::round(scene.gas.dt / scene.dt));
  auto sim = std::make_unique<Simulation>(scene, fluidised_state(bed, rc), threads);
  if (scene.skin != rc.scene.skin) sim->refresh_forces();
  apply_bench_options(*sim);
  return sim;
}

}  // namespace wetbed::bench
