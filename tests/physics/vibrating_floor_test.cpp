// The vibrating floor (walls.vibration_*, the "vib" benchmark protocol):
// z_f(t) = A (1 - cos(2 pi t / T)). A sphere resting on it follows it while the floor's
// largest acceleration A w^2 stays below g (it rides the floor, pressed by m (g + z_f'')),
// and is thrown off when A w^2 > g, as a ball on a shaker is (the classic bouncing-ball
// threshold Gamma = A w^2 / g = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"

namespace wetbed::test {
namespace {

Scene shaker(double amplitude, double period) {
  Scene s = paper_particle_scene(Vec3(0.005, 0.005, 0.010));
  s.gravity = Vec3(0.0, 0.0, -9.81);
  s.particle_count = 1;
  s.dt = 2e-6;  // t_c/40 of the floor contact
  s.floor_vibration.amplitude = amplitude;
  s.floor_vibration.period = period;
  return s;
}

struct Ride {
  double max_gap_error = 0.0;  // largest |(z - r) - (z_f - static overlap)|, m
  double max_lift = 0.0;       // largest height of the sphere's bottom above the floor, m
};

Ride ride(double amplitude, double period, double periods) {
  const Scene s = shaker(amplitude, period);
  const double r = 0.5 * s.diameter;
  const double m = particle_mass(s);
  const double sag = m * 9.81 / s.wall_material.normal_stiffness;  // static overlap
  Simulation sim(s, particles_at(s, {Vec3(0.0025, 0.0025, r - sag)}, {}), 1);
  Ride out;
  const auto steps = static_cast<std::int64_t>(periods * period / s.dt);
  for (std::int64_t k = 0; k < steps; k += 10) {
    sim.advance(10);
    const double z_f = s.floor_vibration.height(sim.time());
    const double bottom = sim.particles().z[0] - r;
    out.max_gap_error = std::max(out.max_gap_error, std::abs(bottom - (z_f - sag)));
    out.max_lift = std::max(out.max_lift, bottom - z_f);
  }
  return out;
}

TEST(VibratingFloor, HeightAndVelocityOfTheSchedule) {
  Scene::FloorVibration v{0.3e-3, 0.02, 0.01};
  EXPECT_EQ(v.height(0.005), 0.0);                    // at rest before the start
  EXPECT_NEAR(v.height(0.01 + 0.01), 0.6e-3, 1e-15);  // top at half a period: 2 A
  EXPECT_NEAR(v.velocity(0.01 + 0.005), 0.3e-3 * 2.0 * std::numbers::pi / 0.02, 1e-12);
}

TEST(VibratingFloor, ASphereRidesAGentleFloor) {
  // A = 0.1 mm, T = 50 ms: A w^2 = 1.58 m/s^2 = 0.16 g. The sphere follows within the
  // contact's extra compression m A w^2 / k_n (1.8e-9 m) plus the contact's ringing from
  // the start (t_c = 74 us, damped); 1e-7 m is 0.1 % of the stroke.
  const Ride r = ride(0.1e-3, 0.05, 3.0);
  EXPECT_LT(r.max_gap_error, 1e-7);
  EXPECT_LT(r.max_lift, 1e-7);
}

TEST(VibratingFloor, AStrongFloorThrowsTheSphereOff) {
  // A = 0.3 mm, T = 20 ms (the protocol's): A w^2 = 29.6 m/s^2 = 3 g. The floor
  // decelerates faster than gravity near its top, so the sphere flies: it rises well
  // above the floor (a free flight from the floor's top speed A w = 94 mm/s reaches
  // (A w)^2 / 2g = 0.45 mm; take a tenth of that).
  const Ride r = ride(0.3e-3, 0.02, 5.0);
  EXPECT_GT(r.max_lift, 0.045e-3);
}

}  // namespace
}  // namespace wetbed::test
