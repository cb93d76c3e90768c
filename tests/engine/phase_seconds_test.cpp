// Simulation::phase_seconds: where advance()'s time goes, by part. The parts are laps of
// one clock, so they add up to the step loop's time; a part that did not run has none.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "test_support.hpp"

namespace wetbed {
namespace {

double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(PhaseSeconds, PartsAddUpToTheStepLoopAndNameWhatRan) {
  Simulation sim(test::agitated_lattice(99), 2);
  EXPECT_EQ(sim.phase_seconds().total(), 0.0);  // construction is not stepping
  const double outside = seconds_of([&] { sim.advance(1000); });
  const PhaseSeconds& ph = sim.phase_seconds();
  // Every step runs kick-drift, the rebuild rule, the pair pass and the gather; no gas
  // and no implicit lubrication in this scene.
  EXPECT_GT(ph.kick_drift, 0.0);
  EXPECT_GT(ph.rebuild, 0.0);
  EXPECT_GT(ph.pair_pass, 0.0);
  EXPECT_GT(ph.gather, 0.0);
  EXPECT_EQ(ph.gas, 0.0);
  EXPECT_EQ(ph.lubrication, 0.0);
  // The laps cover the loop, which is inside the caller's measurement: the sum is at most
  // that, and short of it only by entering the thread arena (microseconds of a run of
  // milliseconds; half allows a preemption of the test at the wrong moment).
  EXPECT_LE(ph.total(), outside);
  EXPECT_GE(ph.total(), 0.5 * outside);
  // The force passes are most of a step (about 90 % of a packed bed's, docs/performance.md;
  // still well over a third here, with a rebuild every few steps): a lap booked to the
  // wrong part shows as a small share.
  EXPECT_GT((ph.pair_pass + ph.gather) / ph.total(), 0.3);
  sim.reset_phase_seconds();
  EXPECT_EQ(sim.phase_seconds().total(), 0.0);
}

TEST(PhaseSeconds, GasStepsAreTheirOwnPart) {
  const Scene s = test::with_gas(test::agitated_lattice(99));
  Simulation sim(s, 2);
  sim.advance(27 * 20);
  ASSERT_EQ(sim.diagnostics().gas_steps, 20);
  EXPECT_GT(sim.phase_seconds().gas, 0.0);
  EXPECT_EQ(sim.phase_seconds().lubrication, 0.0);
}

}  // namespace
}  // namespace wetbed
