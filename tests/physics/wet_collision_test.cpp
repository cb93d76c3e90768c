// Two wet spheres head-on (MODEL.md 8): the engine against an independent high-accuracy
// integration of the same two-body equations, and the capture threshold.
//
// The two-body problem along the line of centres: gap H, approach speed w = -dH/dt,
// reduced mass mu = m/2:
//   dH/dt = -w,   dw/dt = -F(H, w)/mu,
//   F = [H < 0] max(0, k_n (-H) + eta_n w)                          (contact, eq. 5)
//     + [bridge] (F_cap(max(H, H_min)) + c_n(max(H, H_min)) w)       (eq. 13, 17)
// with the bridge alive while H < H_cr (the paper's rule). The reference integrates it
// with an adaptive Dormand-Prince 5(4) method that stops exactly on the discontinuities
// (H = 0, H = H_min, H = H_cr), written here and sharing no code with the engine's
// integrator; only the force formulas come from the kernels.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "engine/errors.hpp"
#include "kernels/bridge.hpp"
#include "test_support.hpp"

namespace wetbed::test {
namespace {

constexpr double R = 0.6e-3;

struct Pair {
  double mu, k_n, eta_n, h_min, h_cr, gamma, theta, visc, volume;
};

Pair make_pair(const Scene& s) {
  const double m = particle_mass(s);
  Pair p;
  p.mu = 0.5 * m;
  p.k_n = s.particle_material.normal_stiffness;
  p.eta_n = kernels::damping_coefficient(p.k_n, p.mu, s.particle_material.restitution);
  p.h_min = s.liquid.h_min;
  p.gamma = s.liquid.surface_tension;
  p.theta = s.liquid.contact_angle;
  p.visc = s.liquid.viscosity;
  const double v_liq = s.liquid.relative_volume * m / s.density;
  p.volume = 2.0 * v_liq / 12.0;
  p.h_cr = kernels::rupture_distance(p.theta, p.volume);
  return p;
}

using State = std::array<double, 2>;  // H, w

// The force in a fixed region (the region is decided at the start of each step, so the
// right-hand side is smooth within a step).
struct Region {
  bool contact, bridge, clamped_h;  // H < 0, H < H_cr, H < H_min
};
Region region_of(const Pair& p, const State& y) { return {y[0] < 0.0, y[0] < p.h_cr, y[0] < p.h_min}; }
State rhs(const Pair& p, const Region& r, const State& y) {
  double f = 0.0;
  if (r.contact) f += std::max(0.0, p.k_n * -y[0] + p.eta_n * y[1]);
  if (r.bridge) {
    const double h = r.clamped_h ? p.h_min : y[0];
    f += kernels::capillary_force_pp(h, R, p.volume, p.gamma, p.theta) +
         kernels::viscous_normal_coefficient(h, R, p.visc) * y[1];
  }
  return {-y[1], -f / p.mu};
}

// One Dormand-Prince 5(4) step: the 5th-order solution and an error estimate.
std::pair<State, double> dp_step(const Pair& p, const Region& r, const State& y, double h) {
  static constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45, a42 = -56.0 / 15,
                          a43 = 32.0 / 9, a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729, a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384, b3 = 500.0 / 1113,
                          b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84, e1 = 71.0 / 57600,
                          e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                          e7 = -1.0 / 40;
  auto add = [&](std::initializer_list<std::pair<double, const State*>> terms) {
    State out = y;
    for (const auto& [c, k] : terms)
      for (int i = 0; i < 2; ++i) out[i] += h * c * (*k)[i];
    return out;
  };
  const State k1 = rhs(p, r, y);
  const State k2 = rhs(p, r, add({{a21, &k1}}));
  const State k3 = rhs(p, r, add({{a31, &k1}, {a32, &k2}}));
  const State k4 = rhs(p, r, add({{a41, &k1}, {a42, &k2}, {a43, &k3}}));
  const State k5 = rhs(p, r, add({{a51, &k1}, {a52, &k2}, {a53, &k3}, {a54, &k4}}));
  const State k6 = rhs(p, r, add({{a61, &k1}, {a62, &k2}, {a63, &k3}, {a64, &k4}, {a65, &k5}}));
  const State y5 = add({{b1, &k1}, {b3, &k3}, {b4, &k4}, {b5, &k5}, {b6, &k6}});
  const State k7 = rhs(p, r, y5);
  double err = 0.0;
  const double scale[2] = {1e-12 * p.h_cr + 1e-10 * std::abs(y[0]), 1e-12 + 1e-10 * std::abs(y[1])};
  for (int i = 0; i < 2; ++i) {
    const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    err = std::max(err, std::abs(e) / scale[i]);
  }
  return {y5, err};
}

// H at each of the sample times (multiples of `every`) up to t_end.
struct Trajectory {
  std::vector<double> h, w;
};
Trajectory reference(const Pair& p, State y, double every, int samples) {
  Trajectory out;
  out.h.push_back(y[0]);
  out.w.push_back(y[1]);
  double t = 0.0, h = 1e-8;
  for (int s = 1; s <= samples; ++s) {
    const double t_next = s * every;
    while (t < t_next * (1.0 - 1e-15)) {
      h = std::min(h, t_next - t);
      const Region r = region_of(p, y);
      auto [y_new, err] = dp_step(p, r, y, h);
      if (err > 1.0) {
        h *= std::max(0.2, 0.9 * std::pow(err, -0.2));
        continue;
      }
      const Region r_new = region_of(p, y_new);
      if (r_new.contact != r.contact || r_new.bridge != r.bridge || r_new.clamped_h != r.clamped_h) {
        // A discontinuity inside the step: bisect to it and step just past it.
        double lo = 0.0, hi = h;
        while (hi - lo > 1e-16) {
          const double mid = 0.5 * (lo + hi);
          const Region rm = region_of(p, dp_step(p, r, y, mid).first);
          if (rm.contact != r.contact || rm.bridge != r.bridge || rm.clamped_h != r.clamped_h) hi = mid;
          else lo = mid;
        }
        y = dp_step(p, r, y, hi).first;
        t += hi;
        h = std::max(hi, 1e-12);
        continue;
      }
      y = y_new;
      t += h;
      h *= std::min(5.0, 0.9 * std::pow(std::max(err, 1e-10), -0.2));
    }
    out.h.push_back(y[0]);
    out.w.push_back(y[1]);
  }
  return out;
}

Scene wet_scene(double dt) {
  Scene s = paper_particle_scene();
  s.liquid.relative_volume = 1e-3;
  s.dt = dt;
  return s;
}

// The engine: two spheres in the middle of a large box, approaching along x.
Trajectory engine(const Scene& s, double h0, double w0, double every, int samples) {
  const double cx = 0.5 * s.box.x(), c = 0.5 * s.box.y();
  const double half = 0.5 * (2.0 * R + h0);
  ParticleStore ps = particles_at(s, {Vec3(cx - half, c, c), Vec3(cx + half, c, c)},
                                  {Vec3(0.5 * w0, 0, 0), Vec3(-0.5 * w0, 0, 0)});
  Simulation sim(s, std::move(ps), 1);
  const auto per_sample = static_cast<std::int64_t>(std::llround(every / s.dt));
  Trajectory out;
  auto record = [&] {
    const ParticleStore& p = sim.particles();
    const auto a = static_cast<std::size_t>(p.index_of(0)), b = static_cast<std::size_t>(p.index_of(1));
    out.h.push_back(p.x[b] - p.x[a] - 2.0 * R);
    out.w.push_back(p.vx[a] - p.vx[b]);
  };
  record();
  for (int k = 0; k < samples; ++k) {
    sim.advance(per_sample);
    record();
  }
  return out;
}

double t_c(const Scene& s) {
  return kernels::collision_time(s.particle_material.normal_stiffness, 0.5 * particle_mass(s),
                                 s.particle_material.restitution);
}

// Captured: at the end the pair is still within the rupture distance.
bool captured(const Trajectory& tr, const Pair& p) { return tr.h.back() < p.h_cr; }

// Time to approach from 1.2 H_cr, collide, and (when it rebounds) pass 2 H_cr again.
constexpr double every = 2e-5;
int samples_for(double w0, double h_cr) {
  return static_cast<int>(std::ceil((4.0 * h_cr / w0 + 4e-4) / every));
}

double capture_threshold(const std::function<bool(double)>& captures, double lo, double hi) {
  for (int k = 0; k < 40 && hi - lo > 1e-4 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (captures(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(WetHeadOn, TrajectoryMatchesTheReferenceAndConvergesWithDt) {
  const Scene base = wet_scene(1e-6);
  const Pair p = make_pair(base);
  const double w0 = 0.5;  // m/s, well above capture: approach, contact, rebound, rupture
  const int samples = samples_for(w0, p.h_cr);
  const Trajectory ref = reference(p, {1.2 * p.h_cr, w0}, every, samples);
  ASSERT_FALSE(captured(ref, p));
  ASSERT_LT(ref.w.back(), 0.0);  // separating after the rebound
  std::vector<double> errors;
  const double dt0 = every / std::round(every / (t_c(base) / 20.0));  // about t_c/20
  for (const double dt : {dt0, dt0 / 4, dt0 / 16}) {
    const Trajectory eng = engine(wet_scene(dt), 1.2 * p.h_cr, w0, every, samples);
    double max_h_err = 0.0;
    for (std::size_t k = 0; k < ref.h.size(); ++k)
      max_h_err = std::max(max_h_err, std::abs(eng.h[k] - ref.h[k]));
    const double w_err = std::abs(eng.w.back() - ref.w.back()) / std::abs(ref.w.back());
    std::printf("dt = t_c/%.0f: max |H - H_ref| = %.3g H_cr, final speed error %.3g (ref %.6g m/s)\n",
                t_c(base) / dt, max_h_err / p.h_cr, w_err, -ref.w.back());
    EXPECT_FALSE(captured(eng, p));
    errors.push_back(w_err + max_h_err / p.h_cr);
  }
  // First order or better in dt: the jump of the capillary force at H_cr and the
  // half-step velocity in the dashpots are first-order effects of the explicit scheme.
  // Where a jump falls inside a step varies with dt, so the error is bounded by C dt
  // rather than exactly proportional to it: over each factor 4 in dt it must fall by at
  // least 2 (first order would give 4).
  EXPECT_LT(errors[1], 0.5 * errors[0]);
  EXPECT_LT(errors[2], 0.5 * errors[1]);
  // At about t_c/20 (the default) the engine is within 2 % of the reference.
  EXPECT_LT(errors[0], 0.02);
}

TEST(WetHeadOn, CaptureThresholdAgreesWithTheReference) {
  const Scene base = wet_scene(1e-6);
  const Pair p = make_pair(base);
  auto ref_captures = [&](double w0) {
    return captured(reference(p, {1.2 * p.h_cr, w0}, every, samples_for(w0, p.h_cr)), p);
  };
  const double v_ref = capture_threshold(ref_captures, 1e-3, 1.0);
  ASSERT_TRUE(ref_captures(0.9 * v_ref));
  ASSERT_FALSE(ref_captures(1.1 * v_ref));
  const double dt = every / std::round(every / (t_c(base) / 20.0));
  const Scene s = wet_scene(dt);
  auto engine_captures = [&](double w0) {
    return captured(engine(s, 1.2 * p.h_cr, w0, every, samples_for(w0, p.h_cr)), p);
  };
  const double v_engine = capture_threshold(engine_captures, 1e-3, 1.0);
  std::printf("capture below %.5g m/s (reference), %.5g m/s (engine at t_c/20)\n", v_ref, v_engine);
  EXPECT_TRUE(engine_captures(0.9 * v_ref));
  EXPECT_FALSE(engine_captures(1.1 * v_ref));
  // The threshold is the velocity whose rebound just fails to climb out of the capillary
  // well; the engine's first-order error at t_c/20 (see the trajectory test) moves it by
  // about as much: 2 %.
  EXPECT_NEAR(v_engine, v_ref, 0.02 * v_ref);
}

TEST(WetHeadOn, TheBridgeTableFollowsTheFormulas) {
  // liquid.bridge_table gives the capillary force and the tangential coefficient within
  // 1e-10 relative of the formulas (tests/engine/bridge_table_test.cpp), far below the
  // single precision the pair forces are stored in, so most forces round to the same
  // float. A two-body collision does not amplify a difference (no chaos, and no threshold
  // lies within 1e-10 of a crossing): above capture, through contact and rupture, and just
  // above the capture threshold, where the rebound barely climbs out of the well, the
  // trajectories agree to 1e-8 of H_cr and the final speeds to 1e-8 relative.
  const Scene base = wet_scene(1e-6);
  const Pair p = make_pair(base);
  const double dt = every / std::round(every / (t_c(base) / 20.0));
  for (const double w0 : {0.5, 0.1}) {
    Scene s = wet_scene(dt), t = wet_scene(dt);
    t.liquid.bridge_table = true;
    const int samples = samples_for(w0, p.h_cr);
    const Trajectory a = engine(s, 1.2 * p.h_cr, w0, every, samples);
    const Trajectory b = engine(t, 1.2 * p.h_cr, w0, every, samples);
    double max_h = 0.0;
    for (std::size_t k = 0; k < a.h.size(); ++k) max_h = std::max(max_h, std::abs(a.h[k] - b.h[k]));
    EXPECT_LE(max_h, 1e-8 * p.h_cr) << w0;
    EXPECT_LE(std::abs(a.w.back() - b.w.back()), 1e-8 * std::abs(a.w.back())) << w0;
  }
}

// A viscous liquid (mu_lb = 1 Pa s, 1000 x water): the lubrication time m_eff/c_n falls to
// ~1e-6 s near contact, below the contact's step t_c/20 = 3.7e-6 s. The pair approaches at
// 5 cm/s, the bridge forms at H_cr, the viscous force stops the approach within
// microseconds and the capillary force then draws the spheres together over tens of
// milliseconds (creep at F_cap/c_n). Explicit lubrication at t_c/20 is unstable once
// c_n dt/m_eff > 2 (H below ~28 um); the implicit relaxation (backward Euler per pair,
// after each half kick) is stable and follows the reference.
TEST(ViscousBridge, ImplicitIsStableWhereExplicitBlowsUpAndFollowsTheReference) {
  Scene base = wet_scene(1e-6);
  base.liquid.viscosity = 1.0;
  const Pair p = make_pair(base);
  const double w0 = 0.05, h0 = 1.2 * p.h_cr;
  const double every_v = 1e-4;
  const int samples = 5000;  // 500 ms
  const Trajectory ref = reference(p, {h0, w0}, every_v, samples);
  // Drawn in well below 0.53 H_cr, where c_n dt/m_eff > 2 at t_c/20.
  ASSERT_LT(ref.h.back(), 0.3 * p.h_cr);
  const double dt0 = every_v / std::round(every_v / (t_c(base) / 20.0));
  auto run = [&](double dt, bool implicit) {
    Scene s = base;
    s.dt = dt;
    s.liquid.implicit_lubrication = implicit;
    return engine(s, h0, w0, every_v, samples);
  };
  // Explicit at t_c/20: past H ~ 0.53 H_cr (c_n dt/m_eff > 2) the creep's fixed point of
  // the explicit update is unstable; the pair stalls there in a step-to-step oscillation
  // (observed: H stays near 0.51 H_cr while the reference goes on into contact), or, in
  // a harder case, blows up or trips a guard. Either way it does not follow the physics.
  double explicit_error = 0.0;
  try {
    const Trajectory ex = run(dt0, false);
    for (std::size_t k = 0; k < ref.h.size(); ++k)
      explicit_error =
          std::max(explicit_error, std::isfinite(ex.h[k]) ? std::abs(ex.h[k] - ref.h[k]) / p.h_cr : 1e300);
    std::printf(
        "explicit lubrication, dt = t_c/20: max |H - H_ref| = %.3g H_cr, final H %.3g H_cr "
        "(reference %.3g)\n",
        explicit_error, ex.h.back() / p.h_cr, ref.h.back() / p.h_cr);
  } catch (const SimulationError& e) {
    explicit_error = 1e300;
    std::printf("explicit lubrication, dt = t_c/20: stopped: %s\n", e.what());
  }
  EXPECT_GT(explicit_error, 0.3);
  std::vector<double> errors;
  for (const double dt : {dt0, dt0 / 4}) {
    const Trajectory im = run(dt, true);
    double max_h_err = 0.0, max_w = 0.0;
    for (std::size_t k = 0; k < ref.h.size(); ++k) {
      max_h_err = std::max(max_h_err, std::abs(im.h[k] - ref.h[k]));
      max_w = std::max(max_w, std::abs(im.w[k]));
    }
    std::printf(
        "implicit lubrication, dt = t_c/%.0f: max |H - H_ref| = %.3g H_cr (H_ref from %.3g to "
        "%.3g H_cr), max speed %.3g m/s\n",
        t_c(base) / dt, max_h_err / p.h_cr, ref.h.front() / p.h_cr, ref.h.back() / p.h_cr, max_w);
    EXPECT_LE(max_w, w0 * (1.0 + 1e-9));  // stable: never faster than the approach
    errors.push_back(max_h_err / p.h_cr);
  }
  // The splitting (kick, relax, drift, kick, relax) is first order in dt: 0.0029 H_cr at
  // t_c/20 and 0.0004 H_cr at t_c/81 when written. Bounds: 1 % of H_cr at the contact's
  // step, and at least a factor 2 smaller for a step 4 x shorter.
  EXPECT_LT(errors[0], 0.01);
  EXPECT_LT(errors[1], 0.5 * errors[0]);
}

}  // namespace
}  // namespace wetbed::test
