// The same scene gives the same bytes for 1, 2 and 8 threads (ARCHITECTURE.md: fixed
// blocks, fixed-order gather, no atomics on forces).
#include <gtest/gtest.h>

#include <cstring>

#include <tbb/global_control.h>

#include "test_support.hpp"

namespace wetbed {
namespace {

// A lattice of particles given random velocities of 0.5 m/s per component: collisions
// start at once, so a short run covers contacts, sliding, walls, rebuilds and Morton
// reorderings.
Scene agitated_lattice() {
  Scene s = test::paper_particle_scene(Vec3(0.016, 0.010, 0.030));
  s.gravity = Vec3(0, 0, -9.81);
  s.particle_count = 12 * 7 * 12;
  s.packing.method = PackingMethod::Lattice;
  s.packing.lattice_spacing = 1.25e-3;
  s.packing.region_min = Vec3::Constant(0.0006);
  s.packing.region_max = Vec3(0.0154, 0.0094, 0.0294);
  s.packing.initial_speed = 0.5;
  s.packing.seed = 99;
  s.dt = 3.7e-6;
  s.reorder_every = 2;
  return s;
}

bool same_bytes(const ParticleStore::Reals& a, const ParticleStore::Reals& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Determinism, IdenticalBytesForOneTwoAndEightThreads) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  const Scene s = agitated_lattice();
  std::vector<std::unique_ptr<Simulation>> runs;
  for (const int threads : {1, 2, 8}) {
    runs.push_back(std::make_unique<Simulation>(s, threads));
    runs.back()->advance(6000);  // 22 ms
  }
  const Diagnostics d = runs[0]->diagnostics();
  // The comparison covers real contact work: thousands of collisions ended (each ends
  // with the normal force clamped) and the store was rebuilt and reordered.
  ASSERT_GT(d.normal_force_clamps, 1000);
  ASSERT_GT(d.rebuilds, 5);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ParticleStore& a = runs[0]->mutable_particles();
    ParticleStore& b = runs[r]->mutable_particles();
    EXPECT_EQ(a.id, b.id) << "run " << r;
    for (auto field : {&ParticleStore::x, &ParticleStore::y, &ParticleStore::z,
                       &ParticleStore::vx, &ParticleStore::vy, &ParticleStore::vz,
                       &ParticleStore::wx, &ParticleStore::wy, &ParticleStore::wz,
                       &ParticleStore::fx, &ParticleStore::fy, &ParticleStore::fz})
      EXPECT_TRUE(same_bytes(a.*field, b.*field)) << "run " << r;
  }
}

}  // namespace
}  // namespace wetbed
