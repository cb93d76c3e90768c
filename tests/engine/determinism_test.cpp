// The same scene gives the same bytes for 1, 2 and 8 threads (ARCHITECTURE.md: fixed
// blocks, fixed-order gather, no atomics on forces).
#include <gtest/gtest.h>

#include <cstring>

#include <tbb/global_control.h>

#include "test_support.hpp"

namespace wetbed {
namespace {

// The arrays a step writes: positions, velocities, angular velocities, forces, torques.
constexpr ParticleStore::Reals ParticleStore::*motion_and_forces[] = {
    &ParticleStore::x,  &ParticleStore::y,  &ParticleStore::z,  &ParticleStore::vx, &ParticleStore::vy,
    &ParticleStore::vz, &ParticleStore::wx, &ParticleStore::wy, &ParticleStore::wz, &ParticleStore::fx,
    &ParticleStore::fy, &ParticleStore::fz, &ParticleStore::tx, &ParticleStore::ty, &ParticleStore::tz};

bool same_bytes(const ParticleStore::Reals& a, const ParticleStore::Reals& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Determinism, IdenticalBytesForOneTwoAndEightThreads) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  const Scene s = test::agitated_lattice(99);
  std::vector<std::unique_ptr<Simulation>> runs;
  for (const int threads : {1, 2, 8}) {
    runs.push_back(std::make_unique<Simulation>(s, threads));
    runs.back()->advance(6000);  // 22 ms
  }
  const Diagnostics d = runs[0]->diagnostics();
  // The comparison covers real contact work: thousands of collisions ended (each ends
  // with the normal force clamped) and the store was rebuilt and reordered.
  ASSERT_GT(d.normal_force_clamps, 1000);
  ASSERT_GT(d.rebuilds, 5);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ParticleStore& a = runs[0]->mutable_particles();
    ParticleStore& b = runs[r]->mutable_particles();
    EXPECT_EQ(a.id, b.id) << "run " << r;
    for (auto field : {&ParticleStore::x, &ParticleStore::y, &ParticleStore::z, &ParticleStore::vx,
                       &ParticleStore::vy, &ParticleStore::vz, &ParticleStore::wx, &ParticleStore::wy,
                       &ParticleStore::wz, &ParticleStore::fx, &ParticleStore::fy, &ParticleStore::fz})
      EXPECT_TRUE(same_bytes(a.*field, b.*field)) << "run " << r;
  }
}

// A sweep hands a run more threads once the runs beside it are done (io/app/sweep.cpp):
// changing the count between steps keeps the bytes of a run that kept one count, wet and
// through the rebuilds and reorders the OwnedBlocks cuts follow.
TEST(Determinism, ThreadCountChangedMidRunKeepsTheBytes) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  Scene s = test::agitated_lattice(99);
  s.liquid.relative_volume = 1e-4;
  Simulation fixed(s, 2), changed(s, 1);
  fixed.advance(6000);
  for (const int threads : {1, 2, 8, 1, 2}) {
    changed.set_threads(threads);
    ASSERT_EQ(changed.threads(), threads);
    changed.advance(1200);
  }
  ASSERT_GT(fixed.diagnostics().rebuilds, 5);
  ASSERT_GT(fixed.diagnostics().bridges, 0);
  ParticleStore& a = fixed.mutable_particles();
  ParticleStore& b = changed.mutable_particles();
  EXPECT_EQ(a.id, b.id);
  for (auto field : motion_and_forces) EXPECT_TRUE(same_bytes(a.*field, b.*field));
}

// The pair pass runs the contact law as vector code: every pair evaluates the whole law
// and selects. It must give the bits of the scalar law (same IEEE operations per lane),
// over collisions, sliding, the spring's rotation, clamps, walls, rebuilds and reorders;
// wet, with bridges forming and rupturing, explicit and implicit lubrication.
// The screen of listed pairs for reach in its automatic mode, or in one form throughout.
void expect_vector_pass_bits(const Scene& s,
                             Simulation::ScreenMode screen = Simulation::ScreenMode::automatic) {
  Simulation vector(s, 2), scalar(s, 2);
  scalar.set_vector_pair_pass(false);
  vector.set_screen_mode(screen);
  const std::int64_t screens_before = vector.block_screens();  // the constructor's pass
  const std::int64_t branch_before = vector.branch_screens();
  for (int round = 0; round < 3; ++round) {
    vector.advance(2000);
    scalar.advance(2000);
    ASSERT_EQ(vector.pairs().offset, scalar.pairs().offset) << "round " << round;
    ASSERT_EQ(vector.pairs().second, scalar.pairs().second) << "round " << round;
    const PairTable& a = vector.pair_table();
    const PairTable& b = scalar.pair_table();
    ASSERT_EQ(a.size(), b.size());
    std::int64_t springs = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      springs += a.spring_x[k] != 0.0;
      ASSERT_EQ(a.flags[k], b.flags[k]) << "pair " << k;
      ASSERT_EQ(std::memcmp(&a.spring_x[k], &b.spring_x[k], sizeof(double)), 0) << "pair " << k;
      ASSERT_EQ(std::memcmp(&a.spring_y[k], &b.spring_y[k], sizeof(double)), 0) << "pair " << k;
      ASSERT_EQ(std::memcmp(&a.spring_z[k], &b.spring_z[k], sizeof(double)), 0) << "pair " << k;
    }
    // Tens of contacts are live at each comparison (the lattice is a granular gas at
    // first); every step's springs feed the positions compared below.
    EXPECT_GT(springs, 20) << "round " << round;
    ParticleStore& pa = vector.mutable_particles();
    ParticleStore& pb = scalar.mutable_particles();
    for (auto field : motion_and_forces) EXPECT_TRUE(same_bytes(pa.*field, pb.*field)) << "round " << round;
  }
  // The screen's forms: in automatic mode on the dry lattice both, the branch on reach
  // while the gas was loose and the other once it got denser (a wet one keeps more pairs
  // within reach, its bridges' reach, and may never take the branch).
  const std::int64_t screens = vector.block_screens() - screens_before;
  const std::int64_t branch = vector.branch_screens() - branch_before;
  EXPECT_GT(screens, 6000);
  if (screen == Simulation::ScreenMode::branch) {
    EXPECT_EQ(branch, screens);
  }
  if (screen == Simulation::ScreenMode::no_branch) {
    EXPECT_EQ(branch, 0);
  }
  if (screen == Simulation::ScreenMode::automatic && !s.liquid.wet()) {
    EXPECT_GT(branch, 0);
    EXPECT_LT(branch, screens);
  }
  const Diagnostics dv = vector.diagnostics(), ds = scalar.diagnostics();
  EXPECT_GT(ds.normal_force_clamps, 1000);
  EXPECT_EQ(dv.normal_force_clamps, ds.normal_force_clamps);
  EXPECT_EQ(dv.rebuilds, ds.rebuilds);
  EXPECT_EQ(dv.pair_contacts, ds.pair_contacts);
  EXPECT_GT(ds.rebuilds, 5);
  EXPECT_EQ(dv.bridges, ds.bridges);
  EXPECT_EQ(dv.bridges_formed, ds.bridges_formed);
  EXPECT_EQ(dv.bridges_ruptured, ds.bridges_ruptured);
  EXPECT_EQ(dv.capillary_work, ds.capillary_work);
  EXPECT_EQ(dv.viscous_work, ds.viscous_work);
  EXPECT_EQ(dv.h_min_clamps, ds.h_min_clamps);
  EXPECT_EQ(dv.bridge_evaluations, ds.bridge_evaluations);
  if (s.liquid.wet()) {
    EXPECT_GT(ds.bridges_formed, 500);
    EXPECT_GT(ds.bridges_ruptured, 100);
  }
}

TEST(Determinism, VectorPairPassGivesTheScalarLawsBits) {
  expect_vector_pass_bits(test::agitated_lattice(99));
  expect_vector_pass_bits(test::agitated_lattice(99), Simulation::ScreenMode::branch);
  expect_vector_pass_bits(test::agitated_lattice(99), Simulation::ScreenMode::no_branch);
}

TEST(Determinism, VectorPairPassGivesTheScalarLawsBitsWet) {
  Scene s = test::agitated_lattice(99);
  s.liquid.relative_volume = 1e-3;
  expect_vector_pass_bits(s);
  s.liquid.implicit_lubrication = true;
  expect_vector_pass_bits(s);
  s.liquid.implicit_lubrication = false;
  expect_vector_pass_bits(s, Simulation::ScreenMode::branch);
}

// The equal spheres' bridges run as vector code (engine/liquid/bridge_lanes.hpp) with the
// scalar laws for those beyond H_min: under the contact formation rule too, and with those
// laws from the bridge table.
TEST(Determinism, VectorPairPassGivesTheScalarLawsBitsWetContactFormationAndTable) {
  Scene s = test::agitated_lattice(7);
  s.liquid.relative_volume = 1e-3;
  s.liquid.formation = BridgeFormation::Contact;
  expect_vector_pass_bits(s);
  s.liquid.formation = BridgeFormation::Paper;
  s.liquid.bridge_table = true;
  expect_vector_pass_bits(s, Simulation::ScreenMode::branch);
}

// Two simulations of one scene run in turns, rounds of 2000 steps: every round ends with
// the same bytes of motion and forces.
void expect_same_motion(Simulation& a, Simulation& b, int rounds) {
  for (int round = 0; round < rounds; ++round) {
    a.advance(2000);
    b.advance(2000);
    ParticleStore& pa = a.mutable_particles();
    ParticleStore& pb = b.mutable_particles();
    for (auto field : motion_and_forces) EXPECT_TRUE(same_bytes(pa.*field, pb.*field)) << "round " << round;
  }
}

// The equal spheres' bridges as vector code or pair by pair in the epilogue (the path of
// unequal spheres): the same bits.
TEST(Determinism, BridgeLanesKeepTheBits) {
  Scene s = test::agitated_lattice(5);
  s.liquid.relative_volume = 1e-3;
  Simulation lanes(s, 2), per_pair(s, 2);
  per_pair.set_bridge_lanes(false);
  expect_same_motion(lanes, per_pair, 2);
  const Diagnostics a = lanes.diagnostics(), b = per_pair.diagnostics();
  EXPECT_GT(b.bridges_formed, 500);
  EXPECT_EQ(a.bridges_formed, b.bridges_formed);
  EXPECT_EQ(a.capillary_work, b.capillary_work);
  EXPECT_EQ(a.viscous_work, b.viscous_work);
  EXPECT_EQ(a.h_min_clamps, b.h_min_clamps);
}

// advance() runs a step's kick-drift inside the last step's gather where nothing comes
// between them: the same operations as the separate pass, so the same bits, dry, wet (its
// bridges' torques spin the spheres), with gas (no gather drifts ahead of a gas step) and
// for unequal spheres (1/m and 1/I per particle, not the equal spheres' once).
void expect_drift_ahead_bits(Simulation& ahead, Simulation& separate, std::int64_t expected_ahead) {
  separate.set_drift_ahead(false);
  expect_same_motion(ahead, separate, 2);
  EXPECT_EQ(separate.drift_ahead_steps(), 0);
  EXPECT_EQ(ahead.drift_ahead_steps(), expected_ahead);
  const Diagnostics a = ahead.diagnostics(), b = separate.diagnostics();
  EXPECT_GT(b.rebuilds, 5);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.normal_force_clamps, b.normal_force_clamps);
  EXPECT_EQ(a.bridges_formed, b.bridges_formed);
}

TEST(Determinism, DriftAheadKeepsTheBits) {
  // Two calls of 2000 steps: every step but each call's first drifts ahead.
  Scene s = test::agitated_lattice(99);
  {
    Simulation ahead(s, 2), separate(s, 2);
    expect_drift_ahead_bits(ahead, separate, 2 * 1999);
  }
  s.liquid.relative_volume = 1e-3;
  {
    Simulation ahead(s, 2), separate(s, 2);
    expect_drift_ahead_bits(ahead, separate, 2 * 1999);
    EXPECT_GT(separate.diagnostics().bridges_formed, 500);
  }
  {
    // Radii 0.9-1.0 of the paper's, masses to match.
    Simulation lattice(s, 1);
    ParticleStore p = lattice.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double f = 1.0 - 0.05 * static_cast<double>(i % 3);
      p.radius[i] *= f;
      p.mass[i] *= f * f * f;
    }
    Simulation ahead(s, p, 2), separate(s, p, 2);
    expect_drift_ahead_bits(ahead, separate, 2 * 1999);
  }
  {
    // A gas step every 27 steps: the step before each does not drift ahead (2000 steps
    // from step 0 hold gas steps at 0, 27, ..., 1998; from 2000, at 2025, ..., 3996).
    Simulation ahead(test::with_gas(test::agitated_lattice(99)), 2),
        separate(test::with_gas(test::agitated_lattice(99)), 2);
    expect_drift_ahead_bits(ahead, separate, 2 * 1999 - 74 - 74);
  }
}

// The pair pass may request second members' state ahead of its screen (for beds larger
// than the caches; automatic leaves it off for this small lattice). Requests change no
// value: forced on, the run must give the bits of the run with it off, dry and wet.
void expect_fetch_ahead_bits(const Scene& s) {
  Simulation on(s, 2), off(s, 2);
  ASSERT_FALSE(off.fetch_ahead_active());
  on.set_fetch_ahead(Simulation::FetchAhead::on);
  off.set_fetch_ahead(Simulation::FetchAhead::off);
  ASSERT_TRUE(on.fetch_ahead_active());
  expect_same_motion(on, off, 3);
  const Diagnostics d = off.diagnostics();
  EXPECT_GT(d.normal_force_clamps, 1000);
  EXPECT_GT(d.rebuilds, 5);
  EXPECT_EQ(on.diagnostics().pair_contacts, d.pair_contacts);
}

TEST(Determinism, FetchingAheadKeepsTheBits) {
  Scene s = test::agitated_lattice(99);
  ASSERT_LT(static_cast<std::size_t>(s.particle_count), Simulation::fetch_ahead_min_particles);
  expect_fetch_ahead_bits(s);
  s.liquid.relative_volume = 1e-3;
  expect_fetch_ahead_bits(s);
}

// The gather skips the pair loops of the particles the pair pass found without a live
// pair, and of the others reads only the live pairs where few are live (sparse) or every
// pair (dense). Each must give the reference's bits (every pair of every particle read):
// a skipped force is +0 and no sum starts at -0, even with a gravity component written
// -0. The agitated lattice is a granular gas at first (sparse) that collapses under
// gravity into contacts.
int expect_gather_modes_bits(const Scene& s) {  // the automatic run's sparse steps
  Simulation automatic(s, 2), sparse(s, 2), dense(s, 2), reference(s, 2);
  sparse.set_gather_mode(Simulation::GatherMode::sparse);
  dense.set_gather_mode(Simulation::GatherMode::dense);
  reference.set_gather_mode(Simulation::GatherMode::reference);
  int sparse_steps = 0;
  for (int round = 0; round < 6; ++round) {
    for (int step = 0; step < 1000; ++step) {
      automatic.advance(1);
      sparse_steps += automatic.last_gather_sparse();
    }
    sparse.advance(1000);
    EXPECT_TRUE(sparse.last_gather_sparse());  // the pass lists the live pairs for it
    dense.advance(1000);
    reference.advance(1000);
    const ParticleStore& pr = reference.particles();
    for (const Simulation* sim : {&automatic, &sparse, &dense}) {
      const ParticleStore& p = sim->particles();
      for (auto field : motion_and_forces) EXPECT_TRUE(same_bytes(p.*field, pr.*field)) << "round " << round;
    }
  }
  const Diagnostics d = reference.diagnostics();
  EXPECT_GT(d.normal_force_clamps, 1000);
  EXPECT_GT(d.rebuilds, 5);
  EXPECT_GT(d.wall_contacts + d.pair_contacts, 0);
  return sparse_steps;
}

TEST(Determinism, GatherModesGiveTheReferenceBits) {
  Scene s = test::agitated_lattice(99);
  s.gravity = Vec3(-0.0, 0.0, -9.81);
  // Dry, the lattice is a granular gas: under a quarter of its listed pairs touch at any
  // step, and the automatic mode is sparse throughout.
  EXPECT_EQ(expect_gather_modes_bits(s), 6000);
  // Wet, every lattice neighbour (50 um apart) is bridged: dense throughout.
  s.liquid.relative_volume = 1e-3;
  EXPECT_EQ(expect_gather_modes_bits(s), 0);
}

// The same with gas (U = 0.9 m/s through the agitated lattice, 4 x 3 x 8 cells): the
// deposits summed in particle order layer by layer, the single-threaded Eigen solves and
// per-particle forces keep the bytes of particles and gas fields equal for any thread count.
TEST(Determinism, IdenticalBytesWithGas) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  const Scene s = test::with_gas(test::agitated_lattice(99));
  std::vector<std::unique_ptr<Simulation>> runs;
  for (const int threads : {1, 2, 8}) {
    runs.push_back(std::make_unique<Simulation>(s, threads));
    runs.back()->advance(27 * 100);  // 10 ms, 100 gas steps
  }
  ASSERT_EQ(runs[0]->diagnostics().gas_steps, 100);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ParticleStore& a = runs[0]->mutable_particles();
    ParticleStore& b = runs[r]->mutable_particles();
    for (auto field : {&ParticleStore::x, &ParticleStore::vz, &ParticleStore::gas_fx, &ParticleStore::gas_fz,
                       &ParticleStore::fz})
      EXPECT_TRUE(same_bytes(a.*field, b.*field)) << "run " << r;
    const GasSolver& ga = runs[0]->gas()->solver();
    const GasSolver& gb = runs[r]->gas()->solver();
    EXPECT_EQ(std::memcmp(ga.p.data(), gb.p.data(), ga.p.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(ga.u[2].data(), gb.u[2].data(), ga.u[2].size() * sizeof(double)), 0);
  }
}

}  // namespace
}  // namespace wetbed
