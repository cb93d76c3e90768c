// Drag law (paper eq. 22-24) and the cloud-in-cell weights shared by deposition and
// interpolation.
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/cic.hpp"
#include "kernels/drag.hpp"

namespace wetbed::kernels {
namespace {

constexpr double rho = 1.205, mu = 1.8e-5, d = 1.2e-3;

TEST(Drag, ErgunByHand) {
  // eps 0.4, slip 1.5 m/s: 150 0.36 mu/(0.4 d^2) + 1.75 rho 0.6 1.5/d, worked by hand.
  const double expected = 150.0 * 0.36 * 1.8e-5 / (0.4 * 1.44e-6) + 1.75 * 1.205 * 0.6 * 1.5 / 1.2e-3;
  EXPECT_NEAR(beta_ergun(rho, mu, 0.4, d, 1.5), expected, 1e-12 * expected);
  EXPECT_NEAR(expected, 1687.5 + 1581.5625, 1e-9);  // the same numbers, independently summed
}

TEST(Drag, WenYuMatchesTheDragCoefficientForm) {
  // C_D = 24/Re (1 + 0.15 Re^0.687) below Re = 1000, 0.44 above (eq. 23).
  for (double slip : {0.01, 0.5, 3.0, 20.0}) {
    const double eps = 0.9;
    const double re = particle_reynolds(rho, mu, eps, d, slip);
    const double cd = re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
    const double expected = 0.75 * cd * rho * (1.0 - eps) * std::pow(eps, -1.65) * slip / d;
    EXPECT_NEAR(beta_wen_yu(rho, mu, eps, d, slip), expected, 1e-12 * expected) << slip;
  }
  // At zero slip the Stokes limit stays finite: 18 mu (1 - eps) eps^-2.65 / d^2.
  const double stokes = 18.0 * mu * 0.1 * std::pow(0.9, -2.65) / (d * d);
  EXPECT_NEAR(beta_wen_yu(rho, mu, 0.9, d, 0.0), stokes, 1e-12 * stokes);
}

TEST(Drag, PaperSwitchesAtPointEightAndTheBlendIsSmooth) {
  EXPECT_EQ(beta_paper(rho, mu, 0.79, d, 1.0), beta_ergun(rho, mu, 0.79, d, 1.0));
  EXPECT_EQ(beta_paper(rho, mu, 0.80, d, 1.0), beta_wen_yu(rho, mu, 0.80, d, 1.0));
  // The blend is within 0.1 % of Ergun at eps = 0.6 and of Wen-Yu at eps = 0.95
  // (phi = 0.5 + atan(262.5 (eps_s - 0.2))/pi is 0.9984 / 0.0024 there).
  EXPECT_NEAR(beta_blend(rho, mu, 0.6, d, 1.0) / beta_ergun(rho, mu, 0.6, d, 1.0), 1.0, 1e-3);
  EXPECT_NEAR(beta_blend(rho, mu, 0.95, d, 1.0) / beta_wen_yu(rho, mu, 0.95, d, 1.0), 1.0, 1e-2);
  // Between the neighbouring values 0.799/0.801 the blend moves by far less than the jump.
  const double jump = std::abs(beta_paper(rho, mu, 0.8, d, 1.0) - beta_paper(rho, mu, 0.7999, d, 1.0));
  const double step = std::abs(beta_blend(rho, mu, 0.8, d, 1.0) - beta_blend(rho, mu, 0.7999, d, 1.0));
  EXPECT_LT(step, 0.05 * jump);
}

TEST(Drag, ErgunPressureGradientIsBetaTimesInterstitialSlipOverEps) {
  // Fixed bed: 0 = -eps grad p - beta u with u = U/eps, so -grad p = beta U / eps^2.
  for (double u : {0.1, 0.5, 1.0}) {
    const double eps = 0.42;
    const double expected = beta_ergun(rho, mu, eps, d, u / eps) * u / (eps * eps);
    EXPECT_NEAR(ergun_pressure_gradient(rho, mu, eps, d, u), expected, 1e-12 * expected);
  }
}

TEST(CloudInCell, WeightsSumToOneAndFoldAtTheEnds) {
  // Cell centres (offset 1/2) of 4 cells of 1: a point at 1.25 lies 3/4 of the way from
  // centre 0.5 (cell 0) to 1.5 (cell 1).
  AxisWeights w = axis_weights(1.25, 0.5, 0, 3);
  EXPECT_EQ(w.m0, 0);
  EXPECT_EQ(w.m1, 1);
  EXPECT_DOUBLE_EQ(w.w0, 0.25);
  EXPECT_DOUBLE_EQ(w.w1, 0.75);
  // Within half a cell of a wall everything goes to the wall cell.
  w = axis_weights(0.2, 0.5, 0, 3);
  EXPECT_EQ(w.m0, 0);
  EXPECT_EQ(w.m1, 0);
  EXPECT_DOUBLE_EQ(w.w0 + w.w1, 1.0);
  w = axis_weights(3.9, 0.5, 0, 3);
  EXPECT_EQ(w.m0, 3);
  EXPECT_EQ(w.m1, 3);
  // Faces (offset 0) with only 1..3 free: a point between face 0 and 1 folds onto 1.
  w = axis_weights(0.4, 0.0, 1, 3);
  EXPECT_EQ(w.m0, 1);
  EXPECT_EQ(w.m1, 1);
  EXPECT_DOUBLE_EQ(w.w0 + w.w1, 1.0);
  // A uniform density of points over [0, 4] gives every cell the same expected weight
  // (the fold-back is exact): midpoint sum over 4000 points.
  double cell[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4000; ++k) {
    const AxisWeights q = axis_weights((k + 0.5) / 1000.0, 0.5, 0, 3);
    cell[q.m0] += q.w0;
    cell[q.m1] += q.w1;
  }
  for (double c : cell) EXPECT_NEAR(c, 1000.0, 1e-9);
}

}  // namespace
}  // namespace wetbed::kernels
