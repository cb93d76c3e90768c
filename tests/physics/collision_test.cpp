// Binary collisions against their analytic answers (MODEL.md 8): head-on restitution and
// contact time, oblique sticking and sliding with the linear tangential spring.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace wetbed::test {
namespace {

struct Collision {
  std::vector<Vec3> v_before, v_after, w_after;
  double contact_time = 0.0;
};

// Step until the pair (or particle and wall) has touched and separated again; the
// contact time comes from linearly interpolating the overlap through zero at both ends.
Collision collide(const Scene& scene, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                  const std::vector<Vec3>& w, bool wall) {
  ParticleStore p = particles_at(scene, x, v);
  for (std::size_t i = 0; i < w.size(); ++i) p.set_angular_velocity(i, w[i]);
  Simulation sim(scene, std::move(p), 1);
  auto overlap = [&] {
    const ParticleStore& q = sim.particles();
    const std::size_t a = static_cast<std::size_t>(q.index_of(0));
    if (wall) return q.radius[a] - q.z[a];
    const std::size_t b = static_cast<std::size_t>(q.index_of(1));
    return q.radius[a] + q.radius[b] - (q.position(b) - q.position(a)).norm();
  };
  Collision c;
  c.v_before = v;
  double prev = overlap(), t_in = -1.0;
  for (int s = 0; s < 1000000; ++s) {
    sim.advance(1);
    const double o = overlap();
    const double t = sim.time();
    if (t_in < 0.0 && o > 0.0) t_in = t - scene.dt * o / (o - prev);
    if (t_in >= 0.0 && o <= 0.0) {
      c.contact_time = t - scene.dt * (-o) / (prev - o) - t_in;
      break;
    }
    prev = o;
  }
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(x.size()); ++id) {
    const std::size_t i = static_cast<std::size_t>(sim.particles().index_of(id));
    c.v_after.push_back(sim.particles().velocity(i));
    c.w_after.push_back(sim.particles().angular_velocity(i));
  }
  return c;
}

// The time step: t_c/200 resolves the contact well enough that the clamped exact
// solution is met to about 0.1 % (first-order damping error of the half-step velocity).
double fine_dt(const Scene& s, double m_eff) {
  return kernels::collision_time(s.particle_material.normal_stiffness, m_eff,
                                 s.particle_material.restitution) /
         200.0;
}

TEST(HeadOnCollision, ParticleParticleRestitutionAndContactTime) {
  Scene s = paper_particle_scene();
  const double m_eff = 0.5 * particle_mass(s);
  s.dt = fine_dt(s, m_eff);
  const double v0 = 0.5;
  const Collision c = collide(s, {Vec3(0.008, 0.01, 0.01), Vec3(0.00925, 0.01, 0.01)},
                              {Vec3(v0, 0, 0), Vec3(-v0, 0, 0)}, {}, false);
  const double e_measured = (c.v_after[1].x() - c.v_after[0].x()) / (2.0 * v0);
  const ClampedContact exact = clamped_linear_contact(800.0, m_eff, 0.97);
  // Against the case's e (the 0.5 %) and the exact clamped solution (0.1 %).
  EXPECT_NEAR(e_measured, 0.97, 0.005 * 0.97);
  EXPECT_NEAR(e_measured, exact.restitution, 1e-3 * exact.restitution);
  // Contact time against pi/omega_d (2 %) and the clamped solution (0.5 %).
  const double t_c = kernels::collision_time(800.0, m_eff, 0.97);
  EXPECT_NEAR(c.contact_time, t_c, 0.02 * t_c);
  EXPECT_NEAR(c.contact_time, exact.contact_time, 0.005 * exact.contact_time);
  // Head-on and spin-free: no tangential motion, no spin.
  EXPECT_NEAR(c.v_after[0].y(), 0.0, 1e-15);
  EXPECT_NEAR(c.w_after[0].norm(), 0.0, 1e-12);
}

TEST(HeadOnCollision, ParticleWallRestitutionAndContactTime) {
  Scene s = paper_particle_scene();
  const double m = particle_mass(s);
  s.dt = fine_dt(s, m);
  const double v0 = 0.5;
  const Collision c = collide(s, {Vec3(0.01, 0.01, 0.0007)}, {Vec3(0, 0, -v0)}, {}, true);
  const double e_measured = c.v_after[0].z() / v0;
  const ClampedContact exact = clamped_linear_contact(800.0, m, 0.97);
  EXPECT_NEAR(e_measured, 0.97, 0.005 * 0.97);
  EXPECT_NEAR(e_measured, exact.restitution, 1e-3 * exact.restitution);
  const double t_c = kernels::collision_time(800.0, m, 0.97);
  EXPECT_NEAR(c.contact_time, t_c, 0.02 * t_c);
  EXPECT_NEAR(c.contact_time, exact.contact_time, 0.005 * exact.contact_time);
}

TEST(HeadOnCollision, RestitutionHoldsOverTheRangeOfE) {
  for (const double e : {0.5, 0.8, 0.97, 1.0}) {
    Scene s = paper_particle_scene();
    s.particle_material.restitution = e;
    s.wall_material.restitution = e;
    const double m = particle_mass(s);
    s.dt = fine_dt(s, m);
    const Collision c = collide(s, {Vec3(0.01, 0.01, 0.0007)}, {Vec3(0, 0, -0.3)}, {}, true);
    const ClampedContact exact = clamped_linear_contact(800.0, m, e);
    EXPECT_NEAR(c.v_after[0].z() / 0.3, exact.restitution, 2e-3 * exact.restitution) << "e = " << e;
  }
}

// Oblique impacts with e = 1 and k_t = 2/7 k_n: the tangential contact-point motion
// then oscillates with the normal period (the tangential effective mass is 2/7 of the
// normal one, for a wall and for equal spheres alike), which gives exact answers:
//   v_c <= 3.5 mu v_n : the contact sticks throughout and the contact-point tangential
//                       velocity reverses exactly, v_c' = -v_c;
//   v_c >= 7 mu v_n   : it slides throughout and the tangential impulse is mu times the
//                       normal impulse (Coulomb).
// With e < 1 the sliding answer stays exact with the measured normal impulse.
Scene oblique_scene(double e) {
  Scene s = paper_particle_scene();
  s.particle_material = Material{800.0, 800.0 * 2.0 / 7.0, e, 0.10};
  s.wall_material = s.particle_material;
  return s;
}

TEST(ObliqueCollision, WallStickingReversesContactPointVelocity) {
  Scene s = oblique_scene(1.0);
  const double m = particle_mass(s), r = 0.6e-3, mu = 0.1, v_n = 0.4;
  s.dt = fine_dt(s, m);
  const double v_c = 0.5 * 3.5 * mu * v_n;
  const Collision c = collide(s, {Vec3(0.01, 0.01, 0.0007)}, {Vec3(v_c, 0, -v_n)}, {}, true);
  const Vec3 v = c.v_after[0], w = c.w_after[0];
  const double v_c_after = v.x() - r * w.y();  // contact point at -R z
  EXPECT_NEAR(v_c_after, -v_c, 0.01 * v_c);
  // Tangential impulse -4/7 m v_c: v_x' = v_c (1 - 4/7), w_y' = 10/7 v_c / R.
  EXPECT_NEAR(v.x(), 3.0 / 7.0 * v_c, 0.01 * v_c);
  EXPECT_NEAR(w.y(), 10.0 / 7.0 * v_c / r, 0.01 * v_c / r);
  EXPECT_NEAR(v.z(), v_n, 1e-3 * v_n);
}

TEST(ObliqueCollision, WallSlidingFollowsCoulombImpulse) {
  for (const double e : {1.0, 0.97}) {
    Scene s = oblique_scene(e);
    const double m = particle_mass(s), r = 0.6e-3, mu = 0.1, v_n = 0.4;
    s.dt = fine_dt(s, m);
    const double v_t = 3.0 * 7.0 * mu * v_n;
    const Collision c = collide(s, {Vec3(0.01, 0.01, 0.0007)}, {Vec3(v_t, 0, -v_n)}, {}, true);
    const Vec3 v = c.v_after[0], w = c.w_after[0];
    const double normal_dv = v.z() + v_n;  // (1 + e_measured) v_n
    EXPECT_NEAR(v.x(), v_t - mu * normal_dv, 1e-3 * mu * normal_dv) << "e = " << e;
    EXPECT_NEAR(w.y(), 2.5 * mu * normal_dv / r, 1e-3 * 2.5 * mu * normal_dv / r) << "e = " << e;
  }
}

TEST(ObliqueCollision, PairStickingAndSliding) {
  // Unlike a wall, the line of centres of a pair turns during an oblique contact (by
  // about v_c t_c / 2R, a few degrees here), and the normal force then gains a tangential
  // part that the fixed-normal answer leaves out. Lining the centres up at mid-contact
  // makes the turn symmetric, so that part cancels to first order (measured: < 1 %).
  const double mu = 0.1, v_n = 0.4, r = 0.6e-3;
  for (const double ratio : {0.5 * 3.5, 3.0 * 7.0}) {  // v_c / (mu v_n)
    Scene s = oblique_scene(1.0);
    const double m = particle_mass(s);
    s.dt = fine_dt(s, 0.5 * m);
    const double v_c = ratio * mu * v_n;
    // Offset along y so that the centres line up along x at mid-contact: the gap of
    // 0.05 mm closes in gap / v_n, during which the pair also slides by v_c per second.
    const double gap = 0.05e-3;
    const double t_mid = gap / v_n + 0.5 * kernels::collision_time(800.0, 0.5 * m, 1.0);
    const double dy = v_c * t_mid;
    const Collision c = collide(s, {Vec3(0.008, 0.01, 0.01), Vec3(0.00925, 0.01 + dy, 0.01)},
                                {Vec3(0.5 * v_n, 0.5 * v_c, 0), Vec3(-0.5 * v_n, -0.5 * v_c, 0)}, {}, false);
    // Tangential impulse J on particle 0 along y; its expected value per regime.
    const double j_expected = ratio < 3.5 ? -2.0 * (m / 7.0) * v_c        // sticking: v_c' = -v_c
                                          : -mu * (m / 2.0) * 2.0 * v_n;  // sliding, e = 1
    const double j = m * (c.v_after[0].y() - 0.5 * v_c);
    EXPECT_NEAR(j, j_expected, 0.01 * std::abs(j_expected)) << "ratio " << ratio;
    // Both spins change by R n x J / I (n = +x): w_z = 2.5 J / (m R), equal for both.
    EXPECT_NEAR(c.w_after[0].z(), 2.5 * j_expected / (m * r), 0.01 * std::abs(2.5 * j_expected / (m * r)));
    EXPECT_NEAR(c.w_after[1].z(), c.w_after[0].z(), 1e-9 * std::abs(c.w_after[0].z()));
    // Momentum is conserved exactly by the pair force.
    EXPECT_NEAR((c.v_after[0] + c.v_after[1]).norm(), 0.0, 1e-15);
  }
}

}  // namespace
}  // namespace wetbed::test
