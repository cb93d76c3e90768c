// liquid.bridge_table: the capillary force and the tangential lubrication coefficient of
// equal spheres from a table in H must stay within 1e-9 relative of kernels/bridge.hpp
// over the whole bridged range (H_min, H_cr], for pairs and walls, at every liquid content
// the pendular model takes (tests/physics/wet_collision_test.cpp follows a collision with it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/liquid/bridge_model.hpp"

namespace wetbed::test {
namespace {

constexpr double radius = 0.6e-3;

BridgeConstants constants(double v_star, double theta, double mu, bool table) {
  Liquid q;
  q.relative_volume = v_star;
  q.contact_angle = theta;
  q.viscosity = mu;
  q.bridge_table = table;
  return BridgeConstants::from(q, radius);
}

double relative(double a, double b) { return b == 0.0 ? std::abs(a) : std::abs(a - b) / std::abs(b); }

TEST(BridgeTable, WithinOnePartInABillionOfTheFormulasOverTheBridgedRange) {
  // 100 001 gaps from H_min to H_cr, for V* over the pendular range, a wetting and a
  // non-wetting-ish contact angle, water's and the study's viscosity. The table's own
  // check samples 33 points a piece; this sweep falls between them.
  for (const double v_star : {1e-5, 1e-4, 1e-3, 1e-2})
    for (const double theta : {0.0, 0.4})
      for (const double mu : {1e-3, 1e-4}) {
        const BridgeConstants c = constants(v_star, theta, mu, true);
        for (const bool wall : {false, true}) {
          const BridgeConstants::AtHmin& at = wall ? c.wall_at_h_min : c.pair_at_h_min;
          const double h_cr = wall ? c.uniform_wall_h_cr : c.uniform_h_cr;
          if (!(h_cr > c.h_min)) {
            // V* = 1e-5 at a wall: H_cr = 9.1 um < H_min, every wall bridge sits at H_min.
            EXPECT_FALSE(at.table) << "V* " << v_star;
            continue;
          }
          ASSERT_TRUE(at.table) << "V* " << v_star << (wall ? " wall" : " pair");
          EXPECT_LE(at.table->pieces(), 1024u);
          double worst = 0.0;
          for (int k = 0; k <= 100000; ++k) {
            const double h = c.h_min + (h_cr - c.h_min) * k / 100000.0;
            double f = 0.0, t = 0.0;
            at.table->eval(h, f, t);
            const double f_exact = wall ? kernels::capillary_force_pw(h, at.r_b, at.volume, c.gamma, c.angle)
                                        : kernels::capillary_force_pp(h, at.r_b, at.volume, c.gamma, c.angle);
            const double t_exact = kernels::viscous_tangential_coefficient(h, at.r_lub, mu);
            worst = std::max({worst, relative(f, f_exact), relative(t, t_exact)});
          }
          EXPECT_LE(worst, 1e-9) << "V* " << v_star << " theta " << theta << " mu " << mu
                                 << (wall ? " wall" : " pair");
        }
      }
}

TEST(BridgeTable, OnlyWhenAskedAndOnlyAboveHmin) {
  // Off by default; a table holds (H_min, H_cr] only, so a pair in contact keeps the
  // precomputed laws at H_min (the same bits as without a table) and a gap past the
  // rupture distance is no bridge.
  EXPECT_FALSE(constants(1e-4, 0.0, 1e-4, false).pair_at_h_min.table);
  const BridgeConstants with = constants(1e-4, 0.0, 1e-4, true);
  const BridgeConstants without = constants(1e-4, 0.0, 1e-4, false);
  const double r_b = with.pair_at_h_min.r_b, r_lub = with.pair_at_h_min.r_lub, v = with.uniform_volume;
  const Vec3 v_rt(0.01, -0.02, 0.0);
  for (const double h : {-1e-5, 0.0, 0.5e-5, 1e-5}) {
    const BridgeForce a = bridge_force<false>(with, h, r_b, r_lub, v, 0.03, v_rt);
    const BridgeForce b = bridge_force<false>(without, h, r_b, r_lub, v, 0.03, v_rt);
    EXPECT_EQ(a.f_n, b.f_n) << h;
    EXPECT_EQ(a.f_t, b.f_t) << h;
  }
  // Above H_min: the forces within the table's bound (the normal lubrication is the formula).
  for (const double h : {1.2e-5, 1.7e-5, with.uniform_h_cr}) {
    const BridgeForce a = bridge_force<false>(with, h, r_b, r_lub, v, 0.03, v_rt);
    const BridgeForce b = bridge_force<false>(without, h, r_b, r_lub, v, 0.03, v_rt);
    EXPECT_LE(relative(a.f_n, b.f_n), 1e-9) << h;
    EXPECT_LE((a.f_t - b.f_t).norm(), 1e-9 * b.f_t.norm()) << h;
    EXPECT_EQ(a.c_n, b.c_n) << h;
  }
  EXPECT_FALSE(with.pair_at_h_min.table->covers(1.0001 * with.uniform_h_cr));
}

}  // namespace
}  // namespace wetbed::test
