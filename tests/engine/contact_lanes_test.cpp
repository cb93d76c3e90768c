// engine/dem/contact_lanes.hpp driven directly, on pairs placed by hand: the paths a bed
// reaches rarely or cannot be shown to reach (Determinism.VectorPairPassGivesTheScalar-
// LawsBits covers the common ones on whole beds). Each touching pair's results must be
// the bits of kernels/contact.hpp's scalar law, written as the scalar pair pass writes it.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "engine/dem/contact_lanes.hpp"
#include "kernels/contact.hpp"

namespace wetbed {
namespace {

// The paper's spheres and contact constants (MODEL.md 1.1; e = 0.97, dt = 5e-6 s).
constexpr double R = 0.6e-3, M = 9.05e-7, k_n = 800.0, k_t = 229.0, mu = 0.1, dt = 5e-6;
const double eta_n1 = kernels::damping_coefficient(k_n, 1.0, 0.97);
const double eta_t1 = kernels::damping_coefficient(k_t, 1.0, 0.97);

// Particle 0 and its partners 1..n, every pair (0, j) in the list.
struct Star {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, radius, mass;
  std::vector<std::int32_t> id;
  std::vector<double> sx, sy, sz;  // springs by pair, from the lower id's side
  PairList list;

  Star() { add({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 5); }
  // A partner at p with velocity v and angular velocity w; its pair's stored spring s.
  void add(Vec3 p, Vec3 v, Vec3 w, std::int32_t identity, Vec3 s = Vec3::Zero()) {
    x.push_back(p.x()), y.push_back(p.y()), z.push_back(p.z());
    vx.push_back(v.x()), vy.push_back(v.y()), vz.push_back(v.z());
    wx.push_back(w.x()), wy.push_back(w.y()), wz.push_back(w.z());
    radius.push_back(R), mass.push_back(M), id.push_back(identity);
    if (x.size() > 1) {
      sx.push_back(s.x()), sy.push_back(s.y()), sz.push_back(s.z());
      list.second.push_back(static_cast<std::int32_t>(x.size() - 1));
    }
  }
  ContactLaneArgs args() {
    list.offset.assign(x.size() + 1, static_cast<std::int32_t>(list.second.size()));
    list.offset[0] = 0;
    index_first_members(list);
    // The arguments in ContactLaneArgs' groups:
    // clang-format off
    return ContactLaneArgs{
        x.data(), y.data(), z.data(), vx.data(), vy.data(), vz.data(), wx.data(), wy.data(), wz.data(),
        radius.data(), mass.data(), id.data(), list.first.data(), list.second.data(), sx.data(), sy.data(), sz.data(),
        k_n, k_t, mu, eta_n1, eta_t1, dt, 0.0, R, M};
    // clang-format on
  }
};

struct Result {
  double s[3], f[6];
};

// Pair k = (0, j) by the scalar law, as Simulation's scalar pair pass does it (the
// spring from the first member's side; negation is exact).
Result scalar_law(const Star& st, std::size_t k) {
  const std::size_t i = 0, j = static_cast<std::size_t>(st.list.second[k]);
  const Vec3 d(st.x[j] - st.x[i], st.y[j] - st.y[i], st.z[j] - st.z[i]);
  const double l = std::sqrt(d.squaredNorm());
  const double gap = l - (st.radius[i] + st.radius[j]);
  const Vec3 n = d / l;
  const Vec3 w_sum =
      st.radius[i] * Vec3(st.wx[i], st.wy[i], st.wz[i]) + st.radius[j] * Vec3(st.wx[j], st.wy[j], st.wz[j]);
  const Vec3 v_r = Vec3(st.vx[i] - st.vx[j], st.vy[i] - st.vy[j], st.vz[i] - st.vz[j]) + w_sum.cross(n);
  const double v_rn = v_r.dot(n);
  const Vec3 v_rt = v_r - v_rn * n;
  const double sqrt_m = std::sqrt(kernels::effective_mass(st.mass[i], st.mass[j]));
  bool clamped = false, sliding = false;
  const double f_n = kernels::normal_contact_force(k_n, eta_n1 * sqrt_m, -gap, v_rn, clamped);
  const double side = st.id[i] < st.id[j] ? 1.0 : -1.0;
  Vec3 spring = side * Vec3(st.sx[k], st.sy[k], st.sz[k]);
  const Vec3 f_t =
      kernels::tangential_contact_force(spring, n, v_rt, k_t, eta_t1 * sqrt_m, mu, f_n, dt, sliding);
  const Vec3 f = -f_n * n + f_t;
  const Vec3 t = n.cross(f_t);
  return Result{{side * spring.x(), side * spring.y(), side * spring.z()},
                {f.x(), f.y(), f.z(), t.x(), t.y(), t.z()}};
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// Runs contact_lanes over the whole list: the pairs sent to apart() and to the
// epilogue (in call order), each epilogue pair checked against the scalar law.
// Whether each epilogue pair slid and had its normal force clamped, in call order.
struct Paths {
  std::vector<std::size_t> apart, within;
  std::vector<bool> slid, clamped;
};
std::vector<Result> run(Star& st, Paths& paths, bool fetch_ahead = false, bool few_within = false) {
  std::vector<std::size_t>& apart = paths.apart;
  std::vector<std::size_t>& within = paths.within;
  std::vector<Result> expected;
  for (std::size_t k = 0; k < st.list.size(); ++k) expected.push_back(scalar_law(st, k));
  ContactLaneArgs a = st.args();
  a.fetch_ahead = fetch_ahead;
  a.few_within = few_within;
  ContactLanes lanes;  // as the pass has it: uninitialised until the screen writes it
  contact_lanes<false>(
      a, 0, st.list.size(), lanes, [&](std::size_t k) { apart.push_back(k); },
      [&](std::size_t k, const ContactLanes& L, std::size_t c) {
        within.push_back(k);
        paths.slid.push_back(L.slide[c] != 0);
        paths.clamped.push_back(L.clamped[c] != 0.0);
        if (L.touch[c] == 0.0) return;
        const Result& e = expected[k];
        const double got_s[3] = {st.sx[k], st.sy[k], st.sz[k]};
        const double got_f[6] = {L.fx[c], L.fy[c], L.fz[c], L.tx[c], L.ty[c], L.tz[c]};
        for (int q = 0; q < 3; ++q)
          EXPECT_TRUE(same_bits(got_s[q], e.s[q]))
              << "pair " << k << " spring " << q << ": " << got_s[q] << " vs " << e.s[q];
        for (int q = 0; q < 6; ++q)
          EXPECT_TRUE(same_bits(got_f[q], e.f[q]))
              << "pair " << k << " force " << q << ": " << got_f[q] << " vs " << e.f[q];
      });
  return expected;
}

// A touching partner along direction u, overlapping by a fraction of the diameter.
Vec3 touching(Vec3 u, double overlap = 0.01) { return 2.0 * R * (1.0 - overlap) * u.normalized(); }

// Each case of EdgeCasesOfTheLawGiveTheScalarBits took the path it was placed for.
void check_edge_cases(const Paths& paths, const std::vector<Result>& r);

TEST(ContactLanes, EdgeCasesOfTheLawGiveTheScalarBits) {
  Star st;
  const Vec3 ex(1, 0, 0), ey(0, 1, 0);
  // Sliding without slip: a purely normal approach, the stored spring far beyond
  // Coulomb's limit (k_t |s| = 0.23 N against mu f_n ~ 1e-3 N): the force keeps the
  // trial force's direction (v_rt is exactly zero).
  st.add(touching(ex), {-0.01, 0, 0}, {0, 0, 0}, 7, {0, 1e-3, 0});
  // The same from the other side (the partner's id below particle 0's).
  st.add(touching(-ex), {0.01, 0, 0}, {0, 0, 0}, 2, {0, 0, -1e-3});
  // A spring along the normal: its tangential part is zero, so it is dropped, then
  // advanced by the slip.
  st.add(touching(ey), {0.02, 0, 0}, {0, 0, 0}, 8, {0, 1e-6, 0});
  // No spring yet, slipping and spinning: sticks.
  st.add(touching(Vec3(1, 1, 0)), {0, 0, 1e-3}, {3, -2, 1}, 9);
  // Separating fast from a slight overlap: the dashpot (-2.8 m/s) outweighs the spring,
  // the normal force is clamped at zero.
  st.add(touching(Vec3(0, 1, 1), 1e-4), {0, 2.0, 2.0}, {0, 0, 0}, 10, {1e-7, 0, 0});
  // Sliding with slip, a spring rotated into the tangent plane.
  st.add(touching(Vec3(1, 0, 1)), {0.5, 0.1, -0.2}, {10, 0, -5}, 1, {2e-5, 3e-5, -1e-5});
  for (const bool few_within : {false, true}) {  // both forms of the screen
    SCOPED_TRACE(few_within ? "few within" : "default screen");
    Star copy = st;  // run() advances the springs
    Paths paths;
    const std::vector<Result> r = run(copy, paths, false, few_within);
    check_edge_cases(paths, r);
  }
}

void check_edge_cases(const Paths& paths, const std::vector<Result>& r) {
  EXPECT_TRUE(paths.apart.empty());
  EXPECT_EQ(paths.within.size(), 6u);
  // Each case took the path it was placed for (the clamped pair slides too: its limit is
  // zero).
  EXPECT_EQ(paths.slid, (std::vector<bool>{true, true, false, false, true, true}));
  EXPECT_EQ(paths.clamped, (std::vector<bool>{false, false, false, false, true, false}));
  // The first pair did slide without slip and kept the trial force's direction, the
  // spring's (0, 1, 0) reversed: f_t = -mu f_n e_y (f_n = -f_x, n = e_x; exactly, the
  // trial force's length being sqrt(f_y^2) = |f_y|).
  EXPECT_GT(-r[0].f[0], 0.0);
  EXPECT_EQ(r[0].f[1], -(mu * -r[0].f[0]));
  EXPECT_EQ(r[0].f[2], 0.0);
}

TEST(ContactLanes, EveryApartPairIsReportedOnceInOrderAcrossFullApartLists) {
  // 600 pairs apart (over two full apart lists of 256 before a lane fills), 5 touching,
  // 300 apart, 70 touching (a full chunk of 5 + 59 lanes, then 11), 3 apart.
  Star st;
  std::vector<std::size_t> want_apart, want_within;
  auto far = [&](int n) {
    for (int q = 0; q < n; ++q) {
      want_apart.push_back(st.list.size());
      st.add({0.01 + 1e-4 * q, 0, 0}, {0, 0, 0}, {0, 0, 0}, 100 + q);
    }
  };
  auto near = [&](int n) {
    for (int q = 0; q < n; ++q) {
      want_within.push_back(st.list.size());
      const double a = 0.37 * q;
      st.add(touching(Vec3(std::cos(a), std::sin(a), 0.3)), {0.01 * q, 0, -0.02}, {0, 1, 0}, 1000 + q,
             {1e-7 * q, 0, 0});
    }
  };
  far(600);
  near(5);
  far(300);
  near(70);
  far(3);
  for (const bool few_within : {false, true}) {  // both forms of the screen
    SCOPED_TRACE(few_within ? "few within" : "default screen");
    Star copy = st;
    Paths paths;
    run(copy, paths, false, few_within);
    EXPECT_EQ(paths.apart, want_apart);
    EXPECT_EQ(paths.within, want_within);
  }
}

// For a large bed the screen requests the second member's state of the pair
// contact_lanes_fetch_ahead places ahead. Every pair must still give the scalar law's bits
// (checked in run()), and the look-ahead must stop at the end of the range: the sanitizer
// build checks that no request reads the list past it (the list here is exactly the range).
TEST(ContactLanes, FetchingAheadKeepsTheScalarBitsAndStaysInTheList) {
  Star st;
  for (int q = 0; q < 400; ++q) {  // pairs (0, 1..400), all touching: several full chunks
    const double a = 0.37 * q;
    st.add(touching(Vec3(std::cos(a), std::sin(a), 0.3 - 0.001 * q)), {0.01 * (q % 7), 0, -0.02}, {0, 1, 0},
           1000 + q, {1e-7 * (q % 5), 0, 0});
  }
  for (const bool few_within : {false, true}) {  // both forms of the screen
    SCOPED_TRACE(few_within ? "few within" : "default screen");
    Star copy = st;
    Paths paths;
    run(copy, paths, true, few_within);
    EXPECT_TRUE(paths.apart.empty());
    ASSERT_EQ(paths.within.size(), 400u);
    for (std::size_t k = 0; k < paths.within.size(); ++k) EXPECT_EQ(paths.within[k], k);
  }
}

}  // namespace
}  // namespace wetbed
