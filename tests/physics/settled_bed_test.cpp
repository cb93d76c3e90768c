// The Müller bed settled under gravity (MODEL.md 8: "bed at rest under gravity: total
// wall force on the floor equals the weight"). Runs the real case file.
#include <gtest/gtest.h>

#include "io/case_file.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

struct Settled {
  Diagnostics d;
  double weight;
  double peak_kinetic_energy;
};

Settled settle(const std::vector<std::string>& overrides) {
  const io::ResolvedCase rc = io::load_case(WETBED_SOURCE_DIR "/cases/muller/settle.toml", overrides);
  Simulation sim(rc.scene);
  double peak = 0.0;
  // 0.35 s: the bed lands by 0.15 s and its kinetic energy falls below 1e-8 J by 0.3 s.
  const auto steps = static_cast<std::int64_t>(0.35 / rc.scene.dt);
  for (int chunk = 0; chunk < 35; ++chunk) {
    sim.advance(steps / 35);
    peak = std::max(peak, sim.diagnostics().kinetic_energy);
  }
  return {sim.diagnostics(), sim.weight(), peak};
}

// At rest, the walls carry the whole weight: the floor by its normal force and the
// side walls by friction. The residual is the bed's deceleration, m dv/dt, below 1e-6 of
// the weight once the kinetic energy has died away, so 1 % is a loose bound.
TEST(SettledMullerBed, WallsCarryTheWeightAndTheBedIsAbout30mm) {
  const Settled s = settle({});
  EXPECT_NEAR(s.d.wall_support / s.weight, 1.0, 0.01);
  // With wall friction (mu = 0.1) the 10 mm thick bed hangs a few per cent of its weight
  // on the side walls (the Janssen effect), so the floor alone carries less.
  EXPECT_GT(s.d.floor_force / s.weight, 0.9);
  EXPECT_LT(s.d.floor_force / s.weight, 1.0);
  // Kinetic energy decays by many orders of magnitude from the landing.
  EXPECT_LT(s.d.kinetic_energy, 1e-5 * s.peak_kinetic_energy);
  // MODEL.md 5: a settled height of about 30 mm (95 % of the centres below it).
  EXPECT_NEAR(s.d.bed_height, 0.030, 0.002);
  EXPECT_EQ(s.d.history_lost, 0);
  std::printf("settled: floor %.5f, walls %.5f of the weight; bed height %.2f mm; KE %.3g J\n",
              s.d.floor_force / s.weight, s.d.wall_support / s.weight, 1e3 * s.d.bed_height,
              s.d.kinetic_energy);
}

// With frictionless walls nothing hangs on the side walls: the floor carries it all.
TEST(SettledMullerBed, FloorCarriesTheWeightWithFrictionlessWalls) {
  const Settled s = settle({"walls.friction=0.0"});
  EXPECT_NEAR(s.d.floor_force / s.weight, 1.0, 0.01);
  std::printf("frictionless walls: floor %.5f of the weight\n", s.d.floor_force / s.weight);
}

}  // namespace
}  // namespace wetbed
