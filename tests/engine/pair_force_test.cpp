// The pair-force records are single precision (engine/dem/pair_list.hpp PairForce): the law
// runs in doubles and each record is rounded once. This checks the rounding's size and
// that both members receive the same rounded value.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace wetbed {
namespace {

// Two spheres at rest overlapping by 1 % of the radius along x, in the middle of the box,
// without gravity or damping (e = 1): the force on each is k_n times the overlap, from
// the positions the step ends with.
TEST(PairForce, ARestingOverlapGetsHookesForceRoundedOnceToSinglePrecision) {
  Scene s = test::paper_particle_scene();
  s.particle_material.restitution = 1.0;  // no damping: the force is the spring's alone
  s.particle_count = 2;
  const double r = 0.5 * s.diameter;
  const double d = 2.0 * r - 0.01 * r;
  Simulation sim(s,
                 particles_at(s, {Vec3(0.01 - 0.5 * d, 0.01, 0.01), Vec3(0.01 + 0.5 * d, 0.01, 0.01)},
                              {Vec3::Zero(), Vec3::Zero()}),
                 1);
  sim.advance(1);
  const ParticleStore& p = sim.particles();
  const auto a = static_cast<std::size_t>(p.index_of(0)), b = static_cast<std::size_t>(p.index_of(1));
  const double overlap = 2.0 * r - (p.position(b) - p.position(a)).norm();
  ASSERT_GT(overlap, 0.009 * r);
  const double expected = s.particle_material.normal_stiffness * overlap;  // on b, along +x
  // Both members get the one record, with opposite signs: momentum is kept exactly.
  EXPECT_EQ(p.fx[a], -p.fx[b]);
  EXPECT_EQ(p.fy[a], 0.0);
  EXPECT_EQ(p.fz[b], 0.0);
  // One rounding to float: at most half an ulp, 2^-24 relative. The double overlap loses
  // about d / overlap = 200 ulps of a double to cancellation (4e-14 relative), far below.
  const double bound = std::ldexp(1.0, -24) * expected * (1.0 + 1e-6);
  EXPECT_NEAR(p.fx[b], expected, bound);
  // And the record is a float: the value is one (an exact double would fail this only
  // by chance, 1 in 2^29).
  EXPECT_EQ(static_cast<double>(static_cast<float>(p.fx[b])), p.fx[b]);
}

}  // namespace
}  // namespace wetbed
