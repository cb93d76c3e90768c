// Guards (MODEL.md 6): a run that goes wrong stops with an error naming the step, the
// pair or particle (stable ids) or gas cell, and the quantity.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "engine/errors.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

// Two spheres approaching head-on at v each; the linear spring's peak overlap is
// v_rel sqrt(m_eff/k_n) (undamped bound), 2 x 0.5 x sqrt(m/(2 k)) = 2.4e-5 m = 4 % R at
// 0.5 m/s and 12 % R at 1.5 m/s for the paper's particle.
std::string head_on_error(double v, double limit) {
  Scene s = test::paper_particle_scene();
  s.particle_count = 2;
  s.max_overlap = limit;
  Simulation sim(
      s, particles_at(s, {Vec3(0.009, 0.01, 0.01), Vec3(0.011, 0.01, 0.01)}, {Vec3(v, 0, 0), Vec3(-v, 0, 0)}),
      1);
  try {
    sim.advance(static_cast<std::int64_t>(0.004 / s.dt));
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

TEST(Guards, OverlapBeyondTheLimitStopsTheRunNamingThePair) {
  EXPECT_EQ(head_on_error(0.5, 0.05), "");  // 4 % < 5 %: runs through
  const std::string msg = head_on_error(1.5, 0.05);
  EXPECT_THAT(msg, testing::ContainsRegex("^step [0-9]+: particles 0 and 1 overlap by 5\\.[0-9]+ % "
                                          "of the smaller radius \\(limit 5 %"));
  EXPECT_THAT(msg, testing::HasSubstr("raise material.normal_stiffness"));
  EXPECT_EQ(head_on_error(1.5, 0.0), "");  // the guard switched off
}

TEST(Guards, WallOverlapNamesTheParticleAndWall) {
  Scene s = test::paper_particle_scene();
  s.particle_count = 1;
  Simulation sim(s, particles_at(s, {Vec3(0.01, 0.01, 0.002)}, {Vec3(0, 0, -3.0)}), 1);
  try {
    sim.advance(static_cast<std::int64_t>(0.004 / s.dt));
    FAIL() << "a 3 m/s wall impact (peak overlap ~27 % R) ran through";
  } catch (const SimulationError& e) {
    EXPECT_THAT(std::string(e.what()),
                testing::ContainsRegex("particle 0 overlaps the z wall by 5\\.[0-9]+ %"));
  }
}

// A step that fails its guard after its gather ran the next step's kick-drift stops with
// the particles put back at the step, as a run without drifting ahead stops: the same
// message and, for the state written at the failure, the same positions and velocities
// to round-off (the drift taken back, x - dt v, is exact but for a rounding or two of x:
// 1e-15 m at x ~ 0.01 m; the velocities' half-kick likewise, 1e-13 m/s at ~3 m/s).
TEST(Guards, AFailedStepThatDriftedAheadStopsAtTheStep) {
  Scene s = test::paper_particle_scene();
  s.particle_count = 1;
  const ParticleStore start = particles_at(s, {Vec3(0.01, 0.01, 0.002)}, {Vec3(0, 0, -3.0)});
  std::string msg[2];
  ParticleStore at_failure[2];
  std::int64_t step[2] = {-1, -1};
  for (int ahead = 0; ahead < 2; ++ahead) {
    Simulation sim(s, start, 1);
    sim.set_drift_ahead(ahead == 1);
    try {
      sim.advance(static_cast<std::int64_t>(0.004 / s.dt));
    } catch (const SimulationError& e) {
      msg[ahead] = e.what();
    }
    at_failure[ahead] = sim.particles();
    step[ahead] = sim.step();
    EXPECT_EQ(sim.drift_ahead_steps() > 100, ahead == 1);
  }
  EXPECT_THAT(msg[1], testing::ContainsRegex("particle 0 overlaps the z wall by 5\\.[0-9]+ %"));
  EXPECT_EQ(msg[0], msg[1]);
  EXPECT_EQ(step[0], step[1]);
  EXPECT_NEAR(at_failure[1].z[0], at_failure[0].z[0], 1e-15);
  EXPECT_NEAR(at_failure[1].vz[0], at_failure[0].vz[0], 1e-13);
  EXPECT_NEAR(at_failure[1].x[0], at_failure[0].x[0], 1e-15);
}

TEST(Guards, NonFiniteGasFieldNamesTheCell) {
  Scene s = test::paper_particle_scene(Vec3(0.012, 0.010, 0.030));
  s.gas.enabled = true;
  s.gas.cells[0] = 4;
  s.gas.cells[1] = 4;
  s.gas.cells[2] = 10;
  s.gas.inflow = {{0.0, 0.5}};
  s.gas.viscosity = std::numeric_limits<double>::quiet_NaN();
  s.particle_count = 1;
  Simulation sim(s, particles_at(s, {Vec3(0.006, 0.005, 0.01)}, {Vec3::Zero()}), 1);
  try {
    sim.advance(1);
    FAIL() << "a NaN viscosity gave a finite gas field";
  } catch (const SimulationError& e) {
    EXPECT_THAT(std::string(e.what()),
                testing::ContainsRegex("^step 0: the gas (pressure|velocity|void fraction).* not finite"));
  }
}

}  // namespace
}  // namespace wetbed
