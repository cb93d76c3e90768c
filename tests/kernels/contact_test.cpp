// Unit checks of the contact kernels: signs, the Coulomb limit, the clamp, damping.
#include "kernels/contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace wetbed::kernels {
namespace {

TEST(ContactKernel, DampingGivesRestitutionOfTheFreeOscillator) {
  // For the unclamped oscillator, e = exp(-gamma t_c) with gamma = eta / (2 m).
  const double k = 800.0, m = 4.5e-7;
  for (const double e : {0.3, 0.7, 0.97, 0.999}) {
    const double eta = damping_coefficient(k, m, e);
    const double t_c = collision_time(k, m, e);
    EXPECT_NEAR(std::exp(-eta / (2.0 * m) * t_c), e, 1e-12) << "e = " << e;
  }
  EXPECT_EQ(damping_coefficient(k, m, 1.0), 0.0);
}

TEST(ContactKernel, PaperFiguresOfModelSection1) {
  // MODEL.md 1.1 quotes m = 9.048e-7 kg, t_c(pp) = 7.47e-5 s, t_c(pw) = 1.06e-4 s and
  // eta_n = 3.69e-4 N s/m (pp): each must round to the quoted figures, so the tolerance
  // is half a unit of the last quoted digit.
  const double r = 0.6e-3;
  const double m = 1000.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(m, 9.048e-7, 0.0005e-7);
  const double m_pp = effective_mass(m, m);
  EXPECT_NEAR(std::numbers::pi * std::sqrt(m_pp / 800.0), 7.47e-5, 0.005e-5);
  EXPECT_NEAR(std::numbers::pi * std::sqrt(m / 800.0), 1.06e-4, 0.005e-4);
  EXPECT_NEAR(damping_coefficient(800.0, m_pp, 0.97), 3.69e-4, 0.005e-4);
  EXPECT_EQ(effective_mass(m, INFINITY), m);
}

TEST(ContactKernel, NormalForceRepelsAndIsClampedAtZero) {
  bool clamped = true;
  EXPECT_DOUBLE_EQ(normal_contact_force(800.0, 1e-3, 1e-6, 0.0, clamped), 8e-4);
  EXPECT_FALSE(clamped);
  // Approaching (v_rn > 0) adds damping force.
  EXPECT_GT(normal_contact_force(800.0, 1e-3, 1e-6, 0.1, clamped), 8e-4);
  // Separating fast at small overlap: the dashpot would pull; the clamp stops it.
  EXPECT_EQ(normal_contact_force(800.0, 1e-3, 1e-7, -1.0, clamped), 0.0);
  EXPECT_TRUE(clamped);
}

TEST(ContactKernel, TangentialSpringOpposesSlipAndSlidesAtCoulombLimit) {
  const Vec3 n(0, 0, 1);
  Vec3 spring = Vec3::Zero();
  bool sliding = true;
  // Small slip, large normal force: the spring sticks; force opposite to slip.
  Vec3 f = tangential_contact_force(spring, n, Vec3(1e-3, 0, 0), 229.0, 0.0, 0.1, 1.0, 1e-5, sliding);
  EXPECT_FALSE(sliding);
  EXPECT_NEAR(spring.x(), 1e-8, 1e-20);
  EXPECT_NEAR(f.x(), -229.0 * 1e-8, 1e-18);
  // Large slip: force magnitude mu f_n, along -v_rt, and the spring reset to match.
  spring = Vec3::Zero();
  const double eta_t = 1e-4;
  const Vec3 v(0, 2.0, 0);
  f = tangential_contact_force(spring, n, v, 229.0, eta_t, 0.1, 1e-3, 1e-3, sliding);
  EXPECT_TRUE(sliding);
  EXPECT_NEAR(f.norm(), 1e-4, 1e-16);
  EXPECT_NEAR(f.y(), -1e-4, 1e-16);
  const Vec3 f_spring = -229.0 * spring - eta_t * v;
  EXPECT_NEAR((f_spring - f).norm(), 0.0, 1e-15);
}

TEST(ContactKernel, SpringIsRotatedIntoTheTangentPlaneKeepingItsLength) {
  Vec3 spring(1e-6, 0, 0);
  const Vec3 n = Vec3(1, 0, 1).normalized();  // the contact normal has turned by 45 deg
  bool sliding = false;
  tangential_contact_force(spring, n, Vec3::Zero(), 229.0, 0.0, 0.1, 1.0, 1e-6, sliding);
  EXPECT_NEAR(spring.dot(n), 0.0, 1e-20);
  EXPECT_NEAR(spring.norm(), 1e-6, 1e-20);
}

}  // namespace
}  // namespace wetbed::kernels
