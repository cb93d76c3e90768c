#include "settled_bed.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "io/case_file.hpp"

namespace wetbed::bench {
namespace {

// s of settling: the kinetic energy is below 1e-9 J by then (tests/physics/settled_bed_test;
// the viscous bridges bring the wet bed to rest sooner).
// $WETBED_BENCH_SETTLE_TIME (s) replaces it for smoke runs (ctest bench_smoke), which
// check that the benchmarks run, not how fast: a bed that has barely fallen will do.
double settle_time(Bed bed) {
  if (const char* t = std::getenv("WETBED_BENCH_SETTLE_TIME")) return std::atof(t);
  return bed == Bed::Dry ? 0.4 : 0.3;
}
const char* case_stem(Bed bed) { return bed == Bed::Dry ? "settle" : "settle_wet_1e-4"; }

std::string cache_path(Bed bed) {
  std::string name = std::string("settled_") + case_stem(bed);
  if (std::getenv("WETBED_BENCH_SETTLE_TIME"))
    name += std::string("_") + std::getenv("WETBED_BENCH_SETTLE_TIME");
  name += ".bin";
  if (const char* p = std::getenv("WETBED_BENCH_CACHE")) return std::string(p) + "/" + name;
  return name;
}

using State = std::vector<double>;  // 9 values per particle, id order

State capture(const ParticleStore& p) {
  State s(9 * p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto i = static_cast<std::size_t>(p.index_of(static_cast<std::int32_t>(k)));
    const double v[9] = {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]};
    std::copy(v, v + 9, s.begin() + static_cast<std::ptrdiff_t>(9 * k));
  }
  return s;
}

void restore(const State& s, ParticleStore& p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto i = static_cast<std::size_t>(p.index_of(static_cast<std::int32_t>(k)));
    const double* v = &s[9 * k];
    p.set_position(i, {v[0], v[1], v[2]});
    p.set_velocity(i, {v[3], v[4], v[5]});
    p.set_angular_velocity(i, {v[6], v[7], v[8]});
  }
}

bool load(const std::string& path, const std::string& toml, std::size_t n, State& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::uint64_t len = 0, count = 0;
  in.read(reinterpret_cast<char*>(&len), sizeof len);
  if (!in || len != toml.size()) return false;
  std::string stored(len, '\0');
  in.read(stored.data(), static_cast<std::streamsize>(len));
  in.read(reinterpret_cast<char*>(&count), sizeof count);
  if (!in || stored != toml || count != n) return false;
  s.resize(9 * n);
  in.read(reinterpret_cast<char*>(s.data()), static_cast<std::streamsize>(s.size() * sizeof(double)));
  return static_cast<bool>(in);
}

void save(const std::string& path, const std::string& toml, const State& s) {
  std::ofstream out(path + ".tmp", std::ios::binary);
  const std::uint64_t len = toml.size(), count = s.size() / 9;
  out.write(reinterpret_cast<const char*>(&len), sizeof len);
  out.write(toml.data(), static_cast<std::streamsize>(len));
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  out.write(reinterpret_cast<const char*>(s.data()), static_cast<std::streamsize>(s.size() * sizeof(double)));
  out.close();
  if (out) std::rename((path + ".tmp").c_str(), path.c_str());
}

}  // namespace

Scene muller_scene(const std::string& stem) {
  return io::load_case(std::string(WETBED_SOURCE_DIR "/cases/muller/") + stem + ".toml").scene;
}

std::unique_ptr<Simulation> settled_muller(Bed bed, int threads, const Scene* scene) {
  static State states[2];
  State& state = states[bed == Bed::Dry ? 0 : 1];
  const io::ResolvedCase rc =
      io::load_case(std::string(WETBED_SOURCE_DIR "/cases/muller/") + case_stem(bed) + ".toml");
  auto sim = std::make_unique<Simulation>(scene ? *scene : rc.scene, threads);
  const std::size_t n = sim->particles().size();
  const std::string cache = cache_path(bed);
  if (state.empty() && !load(cache, rc.resolved_toml, n, state)) {
    std::fprintf(stderr, "settling %s for %.1f s (once; cached in %s)...\n", case_stem(bed), settle_time(bed),
                 cache.c_str());
    Simulation settle(rc.scene, 0);
    settle.advance(static_cast<std::int64_t>(settle_time(bed) / rc.scene.dt));
    state = capture(settle.particles());
    save(cache, rc.resolved_toml, state);
  }
  restore(state, sim->mutable_particles());
  sim->refresh_forces();
  apply_bench_options(*sim);
  return sim;
}

}  // namespace wetbed::bench
