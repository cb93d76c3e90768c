// Gas-particle coupling (MODEL.md 4, 8): void fraction, continuity with moving particles,
// momentum exchange, a fixed bed against Ergun, one sphere's terminal velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <tbb/task_arena.h>

#include "engine/dem/packing.hpp"
#include "engine/gas/gas_coupling.hpp"
#include "engine/simulation.hpp"
#include "kernels/cic.hpp"
#include "kernels/drag.hpp"
#include "test_support.hpp"

namespace wetbed {
namespace {

Scene gas_scene(Vec3 box, std::array<int, 3> cells, double u_in) {
  Scene s = test::paper_particle_scene(box);
  s.gravity = Vec3(0.0, 0.0, -9.81);
  s.gas.enabled = true;
  for (int a = 0; a < 3; ++a) s.gas.cells[a] = cells[a];
  s.gas.inflow = {{0.0, u_in}};
  s.gas.dt = 1e-4;
  s.dt = 4e-6;  // t_c/19 of the paper's contact
  s.gas.substeps = 25;
  return s;
}

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

TEST(GasCoupling, SceneWithoutGasBuildsNoGrid) {
  Scene s = test::paper_particle_scene();
  s.particle_count = 50;
  s.packing.region_min = Vec3::Constant(0.001);
  s.packing.region_max = Vec3::Constant(0.019);
  Simulation sim(s, 1);
  sim.advance(10);
  EXPECT_EQ(sim.gas(), nullptr);
  EXPECT_TRUE(sim.particles().gas_fx.empty());
  EXPECT_FALSE(sim.diagnostics().gas);
  EXPECT_EQ(sim.diagnostics().gas_steps, 0);
}

// Deposited solid volume equals the particles' volume exactly, walls included (fold-back),
// for both weightings.
TEST(GasCoupling, VoidFractionHoldsTheSolidVolume) {
  for (VoidFraction method : {VoidFraction::Trilinear, VoidFraction::Centroid}) {
    Scene s = gas_scene(Vec3(0.012, 0.010, 0.030), {4, 4, 10}, 0.0);
    s.gas.void_fraction = method;
    s.particle_count = 300;
    s.packing.region_min = Vec3::Constant(0.0006);  // touching the walls
    s.packing.region_max = Vec3(0.0114, 0.0094, 0.0294);
    Simulation sim(s, 1);
    sim.advance(1);
    const GasSolver& g = sim.gas()->solver();
    double solid = 0.0;
    for (double e : g.eps) solid += (1.0 - e) * g.grid().cell_volume();
    const double expected = 300 * sphere_volume(0.6e-3);
    EXPECT_NEAR(solid, expected, 1e-12 * expected);
    EXPECT_EQ(sim.diagnostics().void_fraction_clamps, 0);
  }
}

// The deposit runs in parallel, one z layer of cells per task, and must still add every
// cell's volumes in particle order: its eps is the serial trilinear fold's to the bit, on
// 4 threads, for a box packed from wall to wall whose particles reach every layer (the
// drag deposit's twin is checked against the serial build by scripts/same_bits.py).
TEST(GasCoupling, ParallelDepositIsTheSerialSumToTheBit) {
  Scene s = gas_scene(Vec3(0.012, 0.010, 0.030), {4, 3, 10}, 0.3);
  s.particle_count = 600;
  s.packing.region_min = Vec3::Constant(0.0006);
  s.packing.region_max = Vec3(0.0114, 0.0094, 0.0294);
  Simulation sim(s, 1);
  ParticleStore p = sim.particles();
  GasCoupling gc(s, p.size());
  tbb::task_arena(4).execute([&] { gc.step(p, 0.0, s.gas.dt); });
  const GasGrid& grid = gc.grid();
  std::vector<double> solid(static_cast<std::size_t>(grid.cell_count()), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double q[3] = {p.x[i], p.y[i], p.z[i]};
    kernels::AxisWeights w[3];
    for (int b = 0; b < 3; ++b) w[b] = kernels::axis_weights(q[b] * (1.0 / grid.h[b]), 0.5, 0, grid.n[b] - 1);
    const double v = sphere_volume(p.radius[i]);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) {
          const double wk = k ? w[2].w1 : w[2].w0;
          const double wj = wk * (j ? w[1].w1 : w[1].w0);
          const int c = grid.cell(l ? w[0].m1 : w[0].m0, j ? w[1].m1 : w[1].m0, k ? w[2].m1 : w[2].m0);
          solid[static_cast<std::size_t>(c)] += wj * (l ? w[0].w1 : w[0].w0) * v;
        }
  }
  const std::vector<double>& eps = gc.solver().eps;
  int layers_with_solid = 0;
  for (int k = 0; k < grid.n[2]; ++k) {
    bool any = false;
    for (int c = grid.cell(0, 0, k); c < grid.cell(0, 0, k + 1); ++c) {
      const auto cs = static_cast<std::size_t>(c);
      EXPECT_EQ(eps[cs], std::max(1.0 - solid[cs] / grid.cell_volume(), s.gas.eps_min)) << "cell " << c;
      any = any || solid[cs] > 0.0;
    }
    layers_with_solid += any;
  }
  EXPECT_EQ(layers_with_solid, grid.n[2]);
}

// Moving particles change eps every step; the corrected gas satisfies
// d(eps)/dt + div(eps u) = 0 in every cell (direct solver: round-off; CG: its tolerance),
// and the drag the particles take equals the drag the gas gives up.
void check_continuity_and_momentum(GasSolverKind solver, double mass_tolerance) {
  Scene s = gas_scene(Vec3(0.012, 0.010, 0.030), {4, 4, 10}, 0.5);
  s.gas.solver = solver;
  s.gas.tolerance = 1e-10;
  s.particle_count = 400;
  s.packing.region_min = Vec3::Constant(0.0006);
  s.packing.region_max = Vec3(0.0114, 0.0094, 0.0200);
  s.packing.initial_speed = 0.3;
  Simulation sim(s, 2);
  double worst_mass = 0.0, worst_momentum = 0.0;
  for (int gas_step = 0; gas_step < 20; ++gas_step) {
    // Positions by id at the gas step (the start of the advance), for the check after.
    const ParticleStore& p = sim.particles();
    std::vector<Vec3> at_step(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) at_step[static_cast<std::size_t>(p.id[i])] = p.position(i);
    sim.advance(s.gas.substeps);
    const GasCoupling& gc = *sim.gas();
    const GasSolver& g = gc.solver();
    const std::vector<double> res = g.continuity_residual(s.gas.dt, 0.5);
    for (double r : res) worst_mass = std::max(worst_mass, std::abs(r) * g.grid().h[2]);
    // Particle side: F_gas + V_p grad p is the drag, with the field of the step.
    Vec3 on_particles = Vec3::Zero();
    double scale = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 x = at_step[static_cast<std::size_t>(p.id[i])];
      const Vec3 drag = Vec3(p.gas_fx[i], p.gas_fy[i], p.gas_fz[i]) +
                        sphere_volume(p.radius[i]) * gc.pressure_gradient_at(x);
      on_particles += drag;
      scale += drag.norm();
    }
    // Gas side: sum over the free faces of V_f (A u - B).
    Vec3 on_gas = Vec3::Zero();
    const GasGrid& grid = g.grid();
    for (int a = 0; a < 3; ++a)
      grid.for_each_face(a, [&](const std::array<int, 3>& idx, int face) {
        if (!grid.free_face(a, idx[a])) return;
        const std::size_t f = static_cast<std::size_t>(face);
        on_gas[a] += grid.face_volume(a, idx[a]) * (g.drag_a[a][f] * g.u[a][f] - g.drag_b[a][f]);
      });
    worst_momentum = std::max(worst_momentum, (on_particles - on_gas).norm() / scale);
  }
  std::printf(
      "  continuity: max |d(eps)/dt + div(eps u)| h_z = %.2e m/s (U = 0.5 m/s); "
      "momentum imbalance %.2e of sum |drag|\n",
      worst_mass, worst_momentum);
  EXPECT_LT(worst_mass, mass_tolerance);
  // Both sums hold the same products in a different order: round-off, a few ulp per term.
  EXPECT_LT(worst_momentum, 1e-12);
  EXPECT_LT(sim.diagnostics().drag_imbalance, 1e-12);
}

TEST(GasCoupling, ContinuityAndMomentumEveryStepDirect) {
  check_continuity_and_momentum(GasSolverKind::Cholesky, 1e-13);
}

TEST(GasCoupling, ContinuityAndMomentumEveryStepConjugateGradient) {
  // Relative tolerance 1e-10 on the pressure system: the residual of a cell is bounded
  // by the tolerance times the norm of the divergence of the prediction (~U/h, 160 cells).
  check_continuity_and_momentum(GasSolverKind::ConjugateGradient, 1e-8);
}

// Frozen spheres at void fraction about 0.4: the steady pressure gradient through the bed
// against Ergun's at the bed's measured void fraction (MODEL.md 8). The spheres are
// placed one per cell of a 17 x 9 x 17 lattice, uniformly at random inside it
// (stratified sampling): a random arrangement with a void fraction that is the same in
// every gas cell. They may overlap; the gas sees only eps and the centres.
TEST(GasCoupling, FixedBedPressureDropFollowsErgun) {
  const Vec3 box(0.020, 0.010, 0.040);
  const double bed = 0.020;
  const int strata[3] = {17, 9, 17};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> x, v;
  for (int k = 0; k < strata[2]; ++k)
    for (int j = 0; j < strata[1]; ++j)
      for (int i = 0; i < strata[0]; ++i) {
        const double q[3] = {(i + unit(rng)) / strata[0] * box.x(), (j + unit(rng)) / strata[1] * box.y(),
                             (k + unit(rng)) / strata[2] * bed};
        x.emplace_back(q[0], q[1], q[2]);
        v.emplace_back(Vec3::Zero());
      }
  for (double u_in : {0.1, 0.3, 0.6}) {
    Scene s = gas_scene(box, {5, 2, 10}, u_in);
    s.gravity = Vec3::Zero();  // the gas's own weight is no part of Ergun's law
    s.particle_count = static_cast<int>(x.size());
    Simulation sim(s, ParticleStore(particles_at(s, x, v)), 2);
    const GasSolver& g = sim.gas()->solver();
    const GasGrid& grid = g.grid();
    // Layers 1..3 lie inside the bed (cells 0..4), clear of the inlet and the surface.
    auto layer_mean = [&](const std::vector<double>& f, int k) {
      double sum = 0.0;
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) sum += f[static_cast<std::size_t>(grid.cell(i, j, k))];
      return sum / (grid.n[0] * grid.n[1]);
    };
    // Steady in the bed (the freeboard's wall boundary layers keep growing for seconds,
    // but they do not change the bed's gradient).
    double gradient = 0.0, last = 0.0;
    int steps = 0;
    for (; steps < 500; ++steps) {
      sim.gas_step();
      gradient = (layer_mean(g.p, 1) - layer_mean(g.p, 3)) / (2.0 * grid.h[2]);
      if (steps > 10 && std::abs(gradient - last) < 1e-9 * gradient) break;
      last = gradient;
    }
    EXPECT_LT(steps, 500) << "the fixed bed did not reach a steady state";
    // The void fraction the gas crosses between the two layer centres.
    const double eps = 0.25 * layer_mean(g.eps, 1) + 0.5 * layer_mean(g.eps, 2) + 0.25 * layer_mean(g.eps, 3);
    const double ergun =
        kernels::ergun_pressure_gradient(s.gas.density, s.gas.viscosity, eps, s.diameter, u_in);
    std::printf(
        "  U = %.1f m/s: eps %.4f, -dp/dz %.1f Pa/m vs Ergun %.1f Pa/m (ratio %.4f) after "
        "%d gas steps\n",
        u_in, eps, gradient, ergun, gradient / ergun, steps);
    EXPECT_NEAR(eps, 0.41, 0.02);
    EXPECT_NEAR(gradient / ergun, 1.0, 0.05);
    // The manometer's reading (distributor face to outlet) spans the whole bed, to 3 %:
    // the bed's surface lies a particle radius (0.6 mm of 20) above the top centres. The
    // bottom cell layer's centre misses at least its lowest half cell (2 mm of 20: 10 %).
    const double whole = gradient * bed, face = g.face_pressure_drop(), centre = g.pressure_drop();
    std::printf(
        "    across the bed %.2f Pa: distributor face %.2f Pa (%.4f), bottom cell centre %.2f Pa "
        "(%.4f)\n",
        whole, face, face / whole, centre, centre / whole);
    EXPECT_NEAR(face / whole, 1.0, 0.03);
    EXPECT_LT(centre / whole, 1.0 - 0.5 * grid.h[2] / bed + 0.01);
  }
}

// The CFL limit (MODEL.md 6). A column 10 x 10 x 40 mm, 4 x 4 x 8 cells, at U = 0.5 m/s
// with one speck of a particle (0.1 um): the gas starts uniform and develops wall boundary
// layers.
// One gas step of 0.02 s would carry gas over ~4 cells; with gas.max_cfl = 0.25 it is
// solved in n sub-steps, which must be the n short steps they stand for (the speck's drag,
// held over the sub-steps but refreshed every short step, is the only difference), while
// the long step solved whole lands elsewhere (backward Euler's first-order lag).
TEST(GasCoupling, CflLimitSubStepsTheGasStep) {
  const double long_dt = 0.02;
  struct Outcome {
    std::vector<double> uz;
    GasReport report;
  };
  auto run = [&](double gas_dt, int steps, double max_cfl) {
    Scene s = gas_scene(Vec3(0.010, 0.010, 0.040), {4, 4, 8}, 0.5);
    s.gravity = Vec3::Zero();
    s.diameter = 1e-7;  // the held-drag difference scales as d^1.7: 2.4e-5 m/s at 10 um
    s.skin = 2e-3;
    s.particle_count = 1;
    s.gas.dt = gas_dt;
    s.gas.substeps = 1000;
    s.dt = gas_dt / s.gas.substeps;
    s.gas.max_cfl = max_cfl;
    Simulation sim(s, particles_at(s, {Vec3(0.001, 0.001, 0.039)}, {Vec3::Zero()}), 1);
    for (int k = 0; k < steps; ++k) sim.gas_step();
    return Outcome{sim.gas()->solver().u[2], sim.gas()->report()};
  };
  const Outcome split = run(long_dt, 1, 0.25);
  const int n = split.report.last_substeps;
  const Outcome short_steps = run(long_dt / n, n, 0.0);
  const Outcome whole = run(long_dt, 1, 0.0);
  auto max_diff = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t f = 0; f < a.size(); ++f) d = std::max(d, std::abs(a[f] - b[f]));
    return d;
  };
  const double d_split = max_diff(split.uz, short_steps.uz), d_whole = max_diff(whole.uz, short_steps.uz);
  std::printf(
      "  one step of %.3g s: CFL %.2f whole -> %d sub-steps (each CFL %.3f); max |u_z| "
      "difference from %d short steps: split %.2e m/s, whole %.2e m/s\n",
      long_dt, whole.report.solve.cfl, n, split.report.solve.cfl, n, d_split, d_whole);
  EXPECT_EQ(split.report.cfl_substepped, 1);
  EXPECT_EQ(split.report.solves, n);
  // The start velocities (uniform U/eps ~ 0.5 m/s on 2.5 mm faces) predict the count.
  EXPECT_GE(n, 4);
  // The count comes from the start velocities; the core speeds up by ~9 % as the boundary
  // layers grow, and the reported CFL is from the velocities a sub-step ends with.
  EXPECT_LE(split.report.solve.cfl, 0.25 * 1.15);
  EXPECT_EQ(whole.report.cfl_substepped, 0);
  EXPECT_GT(d_whole, 1e-3) << "the long step should lag the boundary layers measurably";
  EXPECT_LT(d_split, 1e-5 * d_whole);  // 2.3e-7 of it at this speck size
}

// Sub-stepped gas steps with moving particles: every sub-step satisfies continuity with
// the interpolated void fraction, and the particles feel the sub-steps' mean field, so the
// drag they take is still exactly what the gas gives up over the step.
TEST(GasCoupling, CflSubStepsKeepContinuityAndMomentum) {
  Scene s = gas_scene(Vec3(0.012, 0.010, 0.030), {4, 4, 10}, 0.5);
  s.gas.solver = GasSolverKind::Cholesky;
  s.particle_count = 400;
  s.packing.region_min = Vec3::Constant(0.0006);
  s.packing.region_max = Vec3(0.0114, 0.0094, 0.0200);
  s.packing.initial_speed = 0.3;
  s.gas.dt = 2e-3;  // CFL ~0.5 at the inlet's U / eps on 2.5 mm faces
  s.gas.substeps = 500;
  s.gas.max_cfl = 0.1;
  Simulation sim(s, 2);
  double worst_mass = 0.0, worst_balance = 0.0;
  for (int step = 0; step < 4; ++step) {
    sim.advance(s.gas.substeps);
    const Diagnostics d = sim.diagnostics();
    worst_mass = std::max(worst_mass, d.mass_residual);
    worst_balance = std::max(worst_balance, d.drag_imbalance);
  }
  const Diagnostics d = sim.diagnostics();
  std::printf(
      "  %lld gas steps, %lld sub-stepped, %lld solves; mass residual %.2e m/s, drag "
      "imbalance %.2e, last CFL %.3f\n",
      static_cast<long long>(d.gas_steps), static_cast<long long>(d.gas_cfl_substepped),
      static_cast<long long>(d.gas_solves), worst_mass, worst_balance, d.gas_cfl);
  EXPECT_EQ(d.gas_cfl_substepped, d.gas_steps);
  EXPECT_GT(d.gas_solves, 4 * d.gas_steps);
  EXPECT_LT(worst_mass, 1e-13);  // direct solver: round-off, as unsplit
  EXPECT_LT(worst_balance, 1e-12);
}

// One sphere of 0.1 mm falling from rest in still air reaches the slip at which the drag
// law balances its weight less buoyancy (about 0.25 m/s, Re about 2; relaxation time
// 0.025 s, so 0.25 s leaves e^-10 of the transient).
TEST(GasCoupling, SingleSphereReachesTerminalVelocity) {
  Scene s = gas_scene(Vec3(0.010, 0.010, 0.100), {5, 5, 10}, 0.0);
  s.diameter = 1e-4;
  s.skin = 2e-3;  // one particle: a wide skin keeps the cell grid small and rebuilds rare
  s.dt = 1e-5;    // nothing to collide with: the step only has to resolve the drag
  s.gas.substeps = 10;
  s.particle_count = 1;
  Simulation sim(s, particles_at(s, {Vec3(0.005, 0.005, 0.095)}, {Vec3::Zero()}), 1);
  sim.advance(25000);
  const ParticleStore& p = sim.particles();
  const GasCoupling& gc = *sim.gas();
  const Vec3 x = p.position(0);
  const Vec3 slip = gc.gas_velocity_at(x) - p.velocity(0);
  const double eps = gc.void_fraction_at(x);
  // The balance m g (1 - rho_g/rho_p) = V_p beta(eps, w)/(1 - eps) w, solved for w.
  const double r = 0.5 * s.diameter, vp = sphere_volume(r);
  const double weight = s.density * vp * 9.81 * (1.0 - s.gas.density / s.density);
  double lo = 0.0, hi = 10.0;
  for (int it = 0; it < 200; ++it) {
    const double w = 0.5 * (lo + hi);
    const double drag =
        vp * kernels::beta_paper(s.gas.density, s.gas.viscosity, eps, s.diameter, w) / (1.0 - eps) * w;
    (drag > weight ? hi : lo) = w;
  }
  const double expected = 0.5 * (lo + hi);
  std::printf(
      "  terminal slip %.5f m/s (particle %.5f m/s), drag law %.5f m/s, eps %.7f, "
      "fell %.1f mm\n",
      slip.z(), -p.velocity(0).z(), expected, eps, 1e3 * (0.095 - x.z()));
  EXPECT_NEAR(slip.z() / expected, 1.0, 0.02);
  EXPECT_LT(std::abs(slip.x()) + std::abs(slip.y()), 1e-3 * expected);
  // Still gas: the sphere itself moves at nearly the slip.
  EXPECT_NEAR(-p.velocity(0).z() / expected, 1.0, 0.02);
}

}  // namespace
}  // namespace wetbed
