// The Müller bed settled under gravity (MODEL.md 8: "bed at rest under gravity: total
// wall force on the floor equals the weight"). Runs the real case file.
#include <gtest/gtest.h>

#include "io/case_file.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

struct Settled {
  Diagnostics d;        // at the end
  double floor_mean;    // floor force averaged over the last window, N
  double support_mean;  // all wall support averaged over the last window, N
  double weight;
  double peak_kinetic_energy;
};

// Settles for `duration` and averages the wall forces over its last 0.1 s. The bed keeps
// a faint collective vibration (its KE is ~1e-12 J but the stiff contacts make the floor
// force swing by ~0.5 % at kHz); the time average of the floor force differs from the
// weight only by the momentum change over the window divided by 0.1 s, which is
// negligible at rest.
Settled settle(const std::vector<std::string>& overrides, double duration,
               const char* case_file = WETBED_SOURCE_DIR "/cases/muller/settle.toml") {
  const io::ResolvedCase rc = io::load_case(case_file, overrides);
  Simulation sim(rc.scene);
  const double window = 0.1;
  const auto total = static_cast<std::int64_t>(duration / rc.scene.dt);
  const auto averaged_from = static_cast<std::int64_t>((duration - window) / rc.scene.dt);
  const std::int64_t chunk = 50;
  double peak = 0.0, floor_sum = 0.0, support_sum = 0.0;
  int samples = 0;
  while (sim.step() < total) {
    sim.advance(chunk);
    const Diagnostics d = sim.diagnostics();
    peak = std::max(peak, d.kinetic_energy);
    if (sim.step() > averaged_from) {
      floor_sum += d.floor_force;
      support_sum += d.wall_support;
      ++samples;
    }
  }
  return {sim.diagnostics(), floor_sum / samples, support_sum / samples, sim.weight(), peak};
}

// At rest, the walls carry the whole weight: the floor by its normal force and the
// side walls by friction. The residual is the bed's deceleration, m dv/dt, below 1e-6 of
// the weight once the kinetic energy has died away, so 1 % is a loose bound.
TEST(SettledMullerBed, WallsCarryTheWeightAndTheBedIsAbout30mm) {
  // The bed lands by 0.15 s and its kinetic energy falls below 1e-8 J by 0.3 s.
  const Settled s = settle({}, 0.4);
  EXPECT_NEAR(s.support_mean / s.weight, 1.0, 0.01);
  // With wall friction (mu = 0.1) the 10 mm thick bed hangs a few per cent of its weight
  // on the side walls (the Janssen effect), so the floor alone carries less.
  EXPECT_GT(s.floor_mean / s.weight, 0.9);
  EXPECT_LT(s.floor_mean / s.weight, 1.0);
  // Kinetic energy decays by many orders of magnitude from the landing.
  EXPECT_LT(s.d.kinetic_energy, 1e-5 * s.peak_kinetic_energy);
  // MODEL.md 5: a settled height of about 30 mm (95 % of the centres below it).
  EXPECT_NEAR(s.d.bed_height, 0.030, 0.002);
  EXPECT_EQ(s.d.history_lost, 0);
  std::printf("settled: floor %.5f, walls %.5f of the weight; bed height %.2f mm; KE %.3g J\n",
              s.floor_mean / s.weight, s.support_mean / s.weight, 1e3 * s.d.bed_height, s.d.kinetic_energy);
}

// With frictionless walls nothing hangs on the side walls: the floor carries it all.
TEST(SettledMullerBed, FloorCarriesTheWeightWithFrictionlessWalls) {
  const Settled s = settle({"walls.friction=0.0"}, 0.4);
  EXPECT_NEAR(s.floor_mean / s.weight, 1.0, 0.01);
  EXPECT_LT(s.d.kinetic_energy, 1e-5 * s.peak_kinetic_energy);
  std::printf("frictionless walls: floor %.5f of the weight (instant %.5f); KE %.3g J\n",
              s.floor_mean / s.weight, s.d.floor_force / s.weight, s.d.kinetic_energy);
}

// The wet Müller bed (V* = 1e-4, no gas) settles stably: the kinetic energy
// decays, overlaps stay small, and the bridges reach a steady count (measured: about 6
// per particle, 28 200 in all, at this liquid content; the bed settles to 30.4 mm, looser
// than the dry 29.9 mm). At rest the walls carry the weight here too: the
// bridges are internal forces, and the wall bridges pull on the walls as much as the
// walls pull on the bed.
TEST(SettledMullerBed, WetBedSettlesStablyWithBridges) {
  const Settled s = settle({}, 0.4, WETBED_SOURCE_DIR "/cases/muller/settle_wet_1e-4.toml");
  EXPECT_TRUE(s.d.wet);
  EXPECT_LT(s.d.kinetic_energy, 1e-5 * s.peak_kinetic_energy);
  EXPECT_LT(s.d.max_overlap, 0.01 * 0.6e-3);
  EXPECT_NEAR(s.support_mean / s.weight, 1.0, 0.01);
  EXPECT_GT(s.d.bridges, 2 * 9240);
  EXPECT_GT(s.d.wall_bridges, 300);
  EXPECT_EQ(s.d.history_lost, 0);
  EXPECT_GT(s.d.viscous_work, 0.0);
  std::printf(
      "wet settled: walls %.5f of the weight; bed height %.2f mm; KE %.3g J; %lld bridges "
      "(%.2f per particle), %lld wall bridges; %lld formed, %lld ruptured\n",
      s.support_mean / s.weight, 1e3 * s.d.bed_height, s.d.kinetic_energy,
      static_cast<long long>(s.d.bridges), 2.0 * static_cast<double>(s.d.bridges) / 9240.0,
      static_cast<long long>(s.d.wall_bridges), static_cast<long long>(s.d.bridges_formed),
      static_cast<long long>(s.d.bridges_ruptured));
}

}  // namespace
}  // namespace wetbed
