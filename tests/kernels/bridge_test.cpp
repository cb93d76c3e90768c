// Liquid-bridge kernels against the paper's equations written out the straightforward way
// (MODEL.md 2 and 8: "liquid-bridge force against eq. 13-16 over H in [0, 1.2 H_cr];
// rupture at H_cr; particle-wall half volume").
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/liquid/bridge_model.hpp"
#include "kernels/bridge.hpp"

namespace wetbed {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double R = 0.6e-3;  // the paper's particle radius, m

// The equations as printed (eq. 14, 15, 13, 16, 19), no algebra applied.
double naive_d(double h, double v) { return -h + std::sqrt(h * h + v / (pi * R)); }
double naive_phi(double h, double v) {
  return std::sqrt(2.0 * h / R * (-1.0 + std::sqrt(1.0 + v / (pi * R * h * h))));
}
double naive_pp(double h, double v, double g, double th) {
  return -2.0 * pi * g * R * std::cos(th) / (1.0 + h / (2.0 * naive_d(h, v))) -
         2.0 * pi * g * R * std::sin(naive_phi(h, v)) * std::sin(naive_phi(h, v) + th);
}
double naive_pw(double h, double v, double g, double th) {
  return -4.0 * pi * g * R * std::cos(th) / (1.0 + h / naive_d(h, v)) -
         2.0 * pi * g * R * std::sin(naive_phi(h, v)) * std::sin(naive_phi(h, v) + th);
}
double naive_h_cr(double v, double th) { return R * (1.0 + 0.5 * th) * std::pow(v / (R * R * R), 1.0 / 3.0); }

BridgeConstants liquid(double v_star, double gamma, double theta, BridgeFormation rule) {
  Liquid q;
  q.relative_volume = v_star;
  q.surface_tension = gamma;
  q.contact_angle = theta;
  q.formation = rule;
  return BridgeConstants::from(q);
}

// The engine's normal bridge force at gap h for a resting pair (the pair pass's path:
// existence rule, H_min clamp, eq. 13 or 16), 0 when no bridge acts.
template <bool Wall>
double engine_force(const BridgeConstants& c, double h) {
  const double v = Wall ? c.wall_volume(R) : c.pair_volume(R, R);
  const double h_cr = kernels::rupture_distance(c.theta, v);
  if (!c.exists(h, h_cr, false)) return 0.0;
  return bridge_force<Wall>(c, h, R, R, v, 0.0, Vec3::Zero()).f_n;
}

// Over H in [0, 1.2 H_cr] the engine's force is eq. 13 (eq. 16 at a wall) at
// max(H, H_min) below H_cr and zero from H_cr on. Away from the cancellation the
// straightforward formula is good to a few ulps, so 1e-12 relative is a loose bound.
TEST(BridgeKernels, ForceDistanceCurvesMatchEquations13To16) {
  for (const double v_star : {1e-5, 1e-4, 1e-3}) {
    for (const double theta : {0.0, 0.4, pi / 2.0}) {
      const BridgeConstants c = liquid(v_star, 0.0728, theta, BridgeFormation::Paper);
      for (const bool wall : {false, true}) {
        const double v = wall ? c.wall_volume(R) : c.pair_volume(R, R);
        // Eq. 19 as printed agrees with the kernel to rounding; the existence cut uses the
        // kernel's value (the grid point k = 200 lies on H_cr, where one ulp decides).
        const double h_cr = kernels::rupture_distance(theta, v);
        EXPECT_NEAR(naive_h_cr(v, theta), h_cr, 1e-14 * h_cr);
        for (int k = 0; k <= 240; ++k) {
          const double h = 1.2 * h_cr * k / 240.0;
          const double h_eff = std::max(h, c.h_min);
          const double expected =
              h >= h_cr ? 0.0
                        : (wall ? naive_pw(h_eff, v, 0.0728, theta) : naive_pp(h_eff, v, 0.0728, theta));
          const double got = wall ? engine_force<true>(c, h) : engine_force<false>(c, h);
          EXPECT_NEAR(got, expected, 1e-12 * std::abs(expected))
              << "V* " << v_star << " theta " << theta << (wall ? " wall" : " pair") << " H " << h;
          if (h < h_cr) {
            EXPECT_LT(got, 0.0);  // attractive while the bridge lives
          }
        }
      }
    }
  }
}

// MODEL.md 2, figures at the paper's setting (gamma = 0.072 N/m, theta = 0, H = H_min),
// given to the printed digits: tolerances are half a unit of the last printed digit.
TEST(BridgeKernels, ReproducesTheReferenceFigures) {
  const double m = 1000.0 * 4.0 / 3.0 * pi * R * R * R;
  struct Row {
    double v_star, h_cr, h_cr_tol, force, force_tol, per_weight, per_weight_tol;
  };
  for (const Row& row : {Row{1e-5, 1.15e-5, 0.005e-5, 2.2e-6, 0.05e-6, 0.25, 0.005},
                         Row{1e-4, 2.47e-5, 0.005e-5, 2.0e-5, 0.05e-5, 2.3, 0.05},
                         Row{1e-3, 5.32e-5, 0.005e-5, 1.13e-4, 0.005e-4, 12.8, 0.05}}) {
    const BridgeConstants c = liquid(row.v_star, 0.072, 0.0, BridgeFormation::Paper);
    const double v = c.pair_volume(R, R);
    EXPECT_NEAR(kernels::rupture_distance(0.0, v), row.h_cr, row.h_cr_tol) << row.v_star;
    const double f = -kernels::capillary_force_pp(c.h_min, R, v, 0.072, 0.0);
    EXPECT_NEAR(f, row.force, row.force_tol) << row.v_star;
    EXPECT_NEAR(f / (m * 9.81), row.per_weight, row.per_weight_tol) << row.v_star;
  }
}

// Rupture exactly at H_cr (paper rule: no bridge from H_cr on), and the contact rule's
// hysteresis: no bridge before touching, then alive up to and including H_cr.
TEST(BridgeKernels, RuptureExactlyAtTheCriticalDistance) {
  const BridgeConstants paper = liquid(1e-4, 0.0728, 0.0, BridgeFormation::Paper);
  const double h_cr = kernels::rupture_distance(0.0, paper.pair_volume(R, R));
  const double below = std::nextafter(h_cr, 0.0);
  EXPECT_TRUE(paper.exists(below, h_cr, false));
  EXPECT_FALSE(paper.exists(h_cr, h_cr, true));
  EXPECT_LT(engine_force<false>(paper, below), 0.0);
  EXPECT_EQ(engine_force<false>(paper, h_cr), 0.0);

  const BridgeConstants contact = liquid(1e-4, 0.0728, 0.0, BridgeFormation::Contact);
  EXPECT_FALSE(contact.exists(0.5 * h_cr, h_cr, false));  // approaching, not yet touched
  EXPECT_TRUE(contact.exists(0.0, h_cr, false));          // forms on touch
  EXPECT_TRUE(contact.exists(h_cr, h_cr, true));          // lives up to H_cr
  EXPECT_FALSE(contact.exists(std::nextafter(h_cr, 1.0), h_cr, true));
}

// Particle-wall bridges hold half the liquid of a particle-particle bridge between equal
// spheres (the wall is dry): V_pw = V_liq/12, V_pp = V_liq/6; H_cr scales as V^(1/3).
TEST(BridgeKernels, WallBridgeHasHalfTheVolume) {
  const BridgeConstants c = liquid(1e-3, 0.0728, 0.0, BridgeFormation::Paper);
  const double v_liq = 1e-3 * 4.0 / 3.0 * pi * R * R * R;
  EXPECT_NEAR(c.pair_volume(R, R), v_liq / 6.0, 1e-15 * v_liq);
  EXPECT_NEAR(c.wall_volume(R), v_liq / 12.0, 1e-15 * v_liq);
  EXPECT_NEAR(
      kernels::rupture_distance(0.0, c.wall_volume(R)) / kernels::rupture_distance(0.0, c.pair_volume(R, R)),
      std::cbrt(0.5), 1e-14);
  // Unequal radii: the harmonic mean, which is R for equal spheres.
  EXPECT_DOUBLE_EQ(kernels::bridge_radius(R, R), R);
  EXPECT_NEAR(kernels::bridge_radius(R, 2 * R), 4.0 / 3.0 * R, 1e-18);
}

// Eq. 15 keeps its precision at both extremes, where the printed form fails: for
// V/(pi R H^2) tiny the printed bracket -1 + sqrt(1 + x) cancels, for H -> 0 it is 0 x inf.
// References from the series: phi^2 = 2d/R with d = q/(H + sqrt(H^2 + q)), q = V/(pi R);
// for H^2 >> q, d = q/(2H) (1 - q/(4H^2) + ...); for H = 0, d = sqrt(q).
TEST(BridgeKernels, HalfFillingAngleKeepsPrecisionAtBothExtremes) {
  const double v = 1e-14;
  const double q = v / (pi * R);
  for (const double h : {1e-2, 1e-1, 1.0}) {  // q/H^2 from 5e-9 down to 5e-15
    const double x = q / (h * h);
    const double d_series = q / (2.0 * h) * (1.0 - x / 4.0 + x * x / 8.0);
    const double phi_ref = std::sqrt(2.0 * d_series / R);
    EXPECT_NEAR(kernels::half_filling_angle(h, R, v), phi_ref, 1e-14 * phi_ref) << h;
    EXPECT_NEAR(kernels::immersion_height(h, R, v), d_series, 1e-14 * d_series) << h;
  }
  // The printed form is off by far more than that at H = 1 m: it would fail the test.
  EXPECT_GT(std::abs(naive_phi(1.0, v) - std::sqrt(2.0 * q / (2.0 * R))) / std::sqrt(2.0 * q / (2.0 * R)),
            1e-6);
  EXPECT_DOUBLE_EQ(kernels::immersion_height(0.0, R, v), std::sqrt(q));
  EXPECT_DOUBLE_EQ(kernels::half_filling_angle(0.0, R, v), std::sqrt(2.0 * std::sqrt(q) / R));
  const double tiny = 1e-30;
  EXPECT_NEAR(kernels::immersion_height(tiny, R, v), std::sqrt(q) - tiny, 1e-15 * std::sqrt(q));
  EXPECT_TRUE(std::isnan(naive_phi(0.0, v)));  // 0 x inf in the printed form
}

// Eq. 17 and 18 as printed, with the paper's radius; the reduced radius makes eq. 17
// four times weaker for equal spheres (MODEL.md 2).
TEST(BridgeKernels, ViscousCoefficientsMatchEquations17And18) {
  const double mu = 1e-3, h = 2e-5;
  EXPECT_NEAR(kernels::viscous_normal_coefficient(h, R, mu), 6 * pi * mu * R * R / h, 1e-15);
  EXPECT_NEAR(kernels::viscous_tangential_coefficient(h, R, mu),
              6 * pi * mu * R * (8.0 / 15.0 * std::log(R / h) + 0.9588), 1e-15);
  EXPECT_NEAR(
      kernels::viscous_normal_coefficient(h, R / 2, mu) / kernels::viscous_normal_coefficient(h, R, mu), 0.25,
      1e-15);
  // The engine's bridge force opposes the relative motion, normal and tangential, and the
  // power it dissipates is c_n v_n^2 + c_t |v_t|^2.
  const BridgeConstants c = liquid(1e-4, 0.0, 0.0, BridgeFormation::Paper);  // no capillarity
  const Vec3 v_t(0.0, 0.02, 0.0);
  const BridgeForce b = bridge_force<false>(c, h, R, R, c.pair_volume(R, R), 0.01, v_t);
  const double c_n = kernels::viscous_normal_coefficient(h, R, c.mu);
  const double c_t = kernels::viscous_tangential_coefficient(h, R, c.mu);
  EXPECT_NEAR(b.f_n, c_n * 0.01, 1e-15);  // approaching: pushes apart
  EXPECT_NEAR(b.f_t.y(), -c_t * 0.02, 1e-15);
  EXPECT_NEAR(b.viscous_power, c_n * 1e-4 + c_t * 4e-4, 1e-15);
  EXPECT_EQ(b.capillary_power, 0.0);
}

TEST(Bridge, SmallAngleSinCosMatchesTheLibrary) {
  // The Taylor form of sin_cos against libm over the half-filling angles a bridge can
  // have (and past the 0.5 rad switch): equal to within 2e-16 relative, i.e. about 1 ulp.
  for (int k = -1200; k <= 1200; ++k) {
    const double x = k * 5e-4;
    double s, c;
    kernels::sin_cos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 2.3e-16 * std::max(std::abs(std::sin(x)), 1e-300)) << x;
    EXPECT_NEAR(c, std::cos(x), 2.3e-16) << x;
  }
}

}  // namespace
}  // namespace wetbed
