// The time scales that bound the steps (engine/time_step.hpp, MODEL.md 6), against the
// formulas written out here: the collision time of the linear spring-dashpot, the
// lubrication time scale 10 m/c_n at H_min, the drag relaxation time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/time_step.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

constexpr double pi = std::numbers::pi;

// The paper's particle: m = rho pi d^3/6.
double paper_mass() { return 1000.0 * pi / 6.0 * std::pow(1.2e-3, 3); }

// The damped spring's half period pi / omega_d differs from the undamped pi sqrt(m/k) by a
// factor sqrt(1 + (ln e / pi)^2), 1.00005 at e = 0.97.
double undamped_half_period(double k, double m) { return pi * std::sqrt(m / k); }

TEST(TimeStep, DrySceneIsBoundByTheParticlePairContact) {
  const Scene s = test::paper_particle_scene();
  const ParticleStepBounds b = particle_step_bounds(s);
  // Equal stiffness at the walls, but m_eff = m/2 between particles: the pairs are faster.
  EXPECT_EQ(b.contact.which, "particle-particle");
  EXPECT_FALSE(b.contact.viscous);
  EXPECT_NEAR(b.contact.t_c, undamped_half_period(800.0, 0.5 * paper_mass()), 5e-4 * b.contact.t_c);
  EXPECT_EQ(b.explicit_lubrication.t_c, b.contact.t_c);  // dry: nothing else
}

TEST(TimeStep, ViscousLiquidBoundsTheStepByItsLubricationTimeScale) {
  Scene s = test::paper_particle_scene();
  s.liquid.relative_volume = 1e-3;
  s.liquid.h_min = 1e-5;
  const double r = 0.6e-3, m_eff = 0.5 * paper_mass();
  // Water: c_n = 6 pi mu R^2/H_min = 6.8e-4 N s/m, t_v = 10 m_eff/c_n = 6.7 ms, far
  // slower than the contact (75 us): the contact bounds the step.
  s.liquid.viscosity = 1e-3;
  ParticleStepBounds b = particle_step_bounds(s);
  EXPECT_FALSE(b.explicit_lubrication.viscous);
  EXPECT_EQ(b.explicit_lubrication.t_c, b.contact.t_c);
  // mu = 1 Pa s: t_v = 6.7 us, ten times below the contact; the pairs (m_eff) before
  // the walls (m, the same c_n with R_i).
  s.liquid.viscosity = 1.0;
  b = particle_step_bounds(s);
  const double t_v = 10.0 * m_eff / (6.0 * pi * 1.0 * r * r / 1e-5);
  EXPECT_TRUE(b.explicit_lubrication.viscous);
  EXPECT_EQ(b.explicit_lubrication.which, "particle-particle lubrication, 10 m_eff/c_n at H_min");
  EXPECT_NEAR(b.explicit_lubrication.t_c, t_v, 1e-12 * t_v);
  EXPECT_FALSE(b.contact.viscous);  // the contact's bound is kept apart (implicit lubrication)
  // The reduced radius R/2 makes the pairs' c_n four times smaller, their t_v four times
  // longer; the wall bridges (R, m: 10 m/c_n = 2 t_v) are then the faster.
  s.liquid.lubrication_radius = LubricationRadius::Reduced;
  b = particle_step_bounds(s);
  EXPECT_EQ(b.explicit_lubrication.which, "particle-wall lubrication, 10 m/c_n at H_min");
  EXPECT_NEAR(b.explicit_lubrication.t_c, 2.0 * t_v, 1e-12 * t_v);
  s.liquid.wall_bridges = false;
  b = particle_step_bounds(s);
  EXPECT_EQ(b.explicit_lubrication.which, "particle-particle lubrication, 10 m_eff/c_n at H_min");
  EXPECT_NEAR(b.explicit_lubrication.t_c, 4.0 * t_v, 1e-12 * t_v);
}

TEST(TimeStep, DragRelaxationAtTheDensestBedAndTheFastestInflow) {
  Scene s = test::with_gas(test::paper_particle_scene());
  s.gas.inflow = {{0.0, 0.3}, {1.0, -0.9}, {2.0, 0.6}};  // |U| largest on the second point
  const DragRelaxation d = drag_relaxation(s);
  EXPECT_EQ(d.u_max, 0.9);
  EXPECT_EQ(d.eps, s.gas.eps_min);
  // Ergun at eps = 0.3, slip U/eps = 3 m/s: beta = 150 (0.7)^2 mu/(0.3 d^2) + 1.75 rho_g 0.7 3/d.
  const double mu = s.gas.viscosity, rho = s.gas.density, d_p = 1.2e-3;
  const double beta = 150.0 * 0.49 * mu / (0.3 * d_p * d_p) + 1.75 * rho * 0.7 * 3.0 / d_p;
  EXPECT_NEAR(d.tau, 1000.0 * 0.7 / beta, 1e-12 * d.tau);
}

}  // namespace
}  // namespace wetbed
