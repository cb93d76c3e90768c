// A wet particle resting against the ceiling: it stays when the particle-wall
// capillary force (eq. 16, at H_min since it touches) exceeds its weight and falls when
// it does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kernels/bridge.hpp"
#include "test_support.hpp"

namespace wetbed::test {
namespace {

constexpr double R = 0.6e-3;

Scene ceiling_scene(double gamma) {
  Scene s = paper_particle_scene(Vec3(0.005, 0.005, 0.005));
  s.gravity = Vec3(0.0, 0.0, -9.81);
  s.liquid.relative_volume = 1e-3;
  s.liquid.surface_tension = gamma;
  s.dt = 3e-6;
  return s;
}

// The surface tension at which eq. 16 at H_min exactly carries the weight (the force is
// proportional to gamma).
double threshold_gamma(const Scene& s) {
  const double v_liq = s.liquid.relative_volume * particle_mass(s) / s.density;
  const double f_unit =
      -kernels::capillary_force_pw(s.liquid.h_min, R, v_liq / 12.0, 1.0, s.liquid.contact_angle);
  return particle_mass(s) * 9.81 / f_unit;
}

// Gap below the ceiling after `seconds`, starting at rest just touching it.
double gap_after(const Scene& s, double seconds) {
  const double top = s.box.z();
  ParticleStore p = particles_at(s, {Vec3(0.0025, 0.0025, top - R)}, {Vec3::Zero()});
  Simulation sim(s, std::move(p), 1);
  sim.advance(static_cast<std::int64_t>(seconds / s.dt));
  return top - R - sim.particles().z[0];
}

TEST(WetCeiling, HangsWhenTheCapillaryForceExceedsTheWeight) {
  const double g_c = threshold_gamma(ceiling_scene(0.0728));
  const double h_cr =
      kernels::rupture_distance(0.0, 1e-3 * particle_mass(ceiling_scene(0.0)) / 1000.0 / 12.0);
  std::printf("threshold surface tension %.5g N/m (water: %.4g x the weight)\n", g_c, 0.0728 / g_c);
  // 2 % either side of the threshold: the net force is 2 % of the weight, which moves
  // the particle past the rupture distance well within 0.3 s against the lubrication
  // force (terminal speed 0.02 m g / c_n(H_min) ~ 2.6e-4 m/s, and c_n falls as 1/H).
  const double stays = gap_after(ceiling_scene(1.02 * g_c), 0.3);
  const double falls = gap_after(ceiling_scene(0.98 * g_c), 0.3);
  // Hanging: pressed into the ceiling by (F_cap - m g)/k_n, a tiny overlap.
  EXPECT_LT(stays, 0.0);
  EXPECT_GT(stays, -1e-8);
  // Falling: beyond the rupture distance, the bridge gone.
  EXPECT_GT(falls, h_cr);
  // Water (12 x the threshold) holds it easily.
  EXPECT_LT(gap_after(ceiling_scene(0.0728), 0.05), 0.0);
}

}  // namespace
}  // namespace wetbed::test
