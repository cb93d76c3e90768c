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
