// Gas only (MODEL.md 8): steady plane Poiseuille flow between the no-slip x walls of a
// channel fed by a uniform inflow, against w(x) = 6 U xi (1 - xi); the error must fall at
// second order as the grid is refined (MAC grid, half-cell wall treatment).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/gas/gas_solver.hpp"

namespace wetbed {
namespace {

struct ChannelResult {
  double l2_error;       // relative L2 error of the developed profile
  double mass_residual;  // largest continuity residual over all steps, m/s
  int steps;
};

ChannelResult channel(int nx, GasSolverKind solver) {
  const double lx = 4e-3, ly = 1e-3, lz = 20e-3, u_in = 0.01;
  const int cells[3] = {nx, 2, 40};
  GasGrid grid(Vec3(lx, ly, lz), cells);
  Gas gas;
  gas.enabled = true;
  gas.density = 1.0;
  gas.viscosity = 1e-3;  // Re = rho U Lx / mu = 0.04: convection negligible, entry ~ Lx
  gas.free_slip_y = true;
  gas.solver = solver;
  gas.tolerance = 1e-12;
  GasSolver s(grid, gas, Vec3::Zero());
  s.start(u_in);
  ChannelResult r{0.0, 0.0, 0};
  // The splitting of the pressure correction converges fastest when dt is near the
  // viscous time of a few cells (any dt is stable); the steady state does not depend on it.
  const double dt = 3.2e-3 / nx;
  for (; r.steps < 4000; ++r.steps) {
    const std::vector<double> before = s.u[2];
    const GasStepStats st = s.step(dt, u_in);
    r.mass_residual = std::max(r.mass_residual, st.mass_residual);
    double change = 0.0;
    for (std::size_t f = 0; f < before.size(); ++f)
      change = std::max(change, std::abs(s.u[2][f] - before[f]));
    if (change < 1e-14) break;
  }
  // Profile across x at 3/4 of the height (15 mm from the inlet, far past the entry).
  const int k = 30;
  double err2 = 0.0, ref2 = 0.0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < nx; ++i) {
      const double xi = (i + 0.5) / nx;
      const double w = 0.5 * (s.u[2][static_cast<std::size_t>(grid.face(2, i, j, k))] +
                              s.u[2][static_cast<std::size_t>(grid.face(2, i, j, k + 1))]);
      const double exact = 6.0 * u_in * xi * (1.0 - xi);
      err2 += (w - exact) * (w - exact);
      ref2 += exact * exact;
    }
  r.l2_error = std::sqrt(err2 / ref2);
  return r;
}

TEST(Poiseuille, ProfileConvergesAtSecondOrder) {
  const int grids[] = {8, 16, 32};
  double errors[3];
  for (int g = 0; g < 3; ++g) {
    const ChannelResult r = channel(grids[g], GasSolverKind::Auto);
    errors[g] = r.l2_error;
    std::printf("  nx = %2d: L2 error %.4e after %d steps, max mass residual %.2e m/s\n", grids[g],
                r.l2_error, r.steps, r.mass_residual);
    // Continuity to round-off with the direct solver (U = 0.01 m/s).
    EXPECT_LT(r.mass_residual, 1e-13);
  }
  for (int g = 1; g < 3; ++g) {
    const double order = std::log2(errors[g - 1] / errors[g]);
    std::printf("  observed order %d -> %d: %.3f\n", grids[g - 1], grids[g], order);
    // The scheme is second order; 1.8 allows for the pre-asymptotic coarse grid.
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 2.3);
  }
  // 32 cells across: the half-cell wall closure leaves a few 1e-4.
  EXPECT_LT(errors[2], 2e-3);
}

TEST(Poiseuille, ConjugateGradientAgreesWithCholesky) {
  const ChannelResult direct = channel(16, GasSolverKind::Cholesky);
  const ChannelResult cg = channel(16, GasSolverKind::ConjugateGradient);
  // Both converge the same discrete problem; CG at relative tolerance 1e-12.
  EXPECT_NEAR(cg.l2_error, direct.l2_error, 1e-6);
  EXPECT_LT(cg.mass_residual, 1e-11);
}

}  // namespace
}  // namespace wetbed
