#pragma once
// The particle-particle contact law written for the vector units. Pairs go in chunks of
// 64: a scalar loop gathers both members' state into contiguous lanes, the linear
// spring-dashpot law of kernels/contact.hpp runs over the lanes without a branch (every
// lane evaluates every case and a select keeps what the scalar law's branches would; only
// Coulomb's limit is applied afterwards, lane by lane, to the lanes that slide), and
// a per-pair epilogue, the caller's, stores the results (the dry pass) or adds the liquid
// bridge first (the wet pass, whose transcendental laws stay scalar).
//
// Lane by lane these are the IEEE operations of kernels::normal_contact_force and
// kernels::tangential_contact_force in their order (Eigen's 3-vector sums run left to
// right), so the results are the scalar law's bits (tests
// Determinism.VectorPairPassGivesTheScalarLawsBits and its wet twin). The compiler turns
// the lane loop into SIMD code for whatever the target has, SSE2 to AVX-512, given
// -fno-trapping-math (CMakeLists.txt: without it GCC keeps the selects' arms as branches).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "engine/dem/pair_list.hpp"

namespace wetbed {

struct ContactLaneArgs {
  // Particle state (structure of arrays).
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *mass;
  const std::int32_t* id;
  // The pair list's first and second members; pair k's table slot is k.
  const std::int32_t *first, *second;
  // The pair table's springs (kept from the lower id's side), by slot: read, and written
  // with the new spring (zero where the pair does not touch).
  double *spring_x, *spring_y, *spring_z;
  // Particle-particle constants (engine/dem/contact_model.hpp).
  double k_n, k_t, mu, eta_n_per_sqrt_m, eta_t_per_sqrt_m;
  double spring_dt;
  // The pair list's reach beyond contact that a pair must be within to be evaluated at
  // all (the largest rupture distance; 0 dry).
  double reach_extra;
  // Equal spheres (every radius and every mass the same) or -1: the members' radius and
  // mass are then not loaded (the same values, so the same bits).
  double uniform_radius, uniform_mass;
  // Request each second member's state contact_lanes_fetch_ahead pairs before the screen
  // reads it: for a bed larger than the caches (Simulation::fetch_ahead_active). Only
  // requests: the results are the same bits either way.
  bool fetch_ahead = false;
  // The screen's form for a range where few listed pairs are within reach (a fluidised or
  // vibrated dry bed; the caller's guess, from the last pass): a branch on reach, taken
  // rarely and so predicted, where the default form stores every pair to a lane and an
  // apart slot and moves one count on. The same results either way.
  bool few_within = false;
};

inline constexpr std::size_t contact_lanes_chunk = 64;
// How far ahead in the list (half a chunk). On a bed of 1e6 particles, where second
// members miss every cache (the neighbours a slab away, each in up to ten
// arrays), the requests made the pair pass 1.13-1.15 x faster and the step 1.05 x; 64
// ahead was no better (docs/performance.md).
inline constexpr std::size_t contact_lanes_fetch_ahead = 32;

// The results of one chunk, lane c for pair k[c].
struct ContactLanes {
  static constexpr std::size_t C = contact_lanes_chunk;
  // The lanes' pairs and members.
  std::size_t k[C];
  // Pairs beyond the reach, waiting for the caller's apart().
  static constexpr std::size_t A = 256;
  std::size_t apart[A];
  std::int32_t i[C], j[C];
  // Inputs gathered from the members.
  alignas(64) double dx[C], dy[C], dz[C], r_i[C], r_j[C], sw_x[C], sw_y[C], sw_z[C];
  alignas(64) double dvx[C], dvy[C], dvz[C], m_i[C], m_j[C], side[C];
  // The spring from the first member's side on input; on output the new spring from the
  // lower id's side (zero unless touching).
  alignas(64) double s_x[C], s_y[C], s_z[C];
  // Geometry and relative motion.
  alignas(64) double gap[C], nx[C], ny[C], nz[C], v_rn[C];
  alignas(64) double vt_x[C], vt_y[C], vt_z[C];
  // The contact law (zero unless touching): normal magnitude, tangential force, and
  // whether the pair touches / the normal force was clamped (1 or 0).
  alignas(64) double f_n[C], ft_x[C], ft_y[C], ft_z[C], touch[C], clamped[C];
  // The tangential dashpot coefficient, every lane.
  alignas(64) double eta_t[C];
  // 1 where the pair touches and slides (Coulomb's limit applies), else 0.
  alignas(64) std::int64_t slide[C];
  // The pair force on the first member and n x F_t (engine/dem/pair_list.hpp PairForce),
  // zero unless touching.
  alignas(64) double fx[C], fy[C], fz[C], tx[C], ty[C], tz[C];
};

namespace detail {

// The lanes whose flag is 1, listed in order without a branch (every lane is written to
// the next slot; only a flagged one moves the count on); their number.
template <std::size_t C>
inline __attribute__((always_inline)) std::size_t flagged_lanes(const std::int64_t* flag,
                                                                std::int32_t* lane) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < C; ++c) {
    lane[n] = static_cast<std::int32_t>(c);
    n += static_cast<std::size_t>(flag[c]);
  }
  return n;
}

// A lane's spring rotated into the tangent plane of n, its length kept (zero if it lay
// along n), as kernels::tangential_contact_force does: written without a branch, for
// trial_lanes' loop.
inline __attribute__((always_inline)) void rotate_spring(double& s_x, double& s_y, double& s_z, double nx,
                                                         double ny, double nz) {
  const double len2 = s_x * s_x + s_y * s_y + s_z * s_z;
  const double s_n = s_x * nx + s_y * ny + s_z * nz;
  const double p_x = s_x - s_n * nx, p_y = s_y - s_n * ny, p_z = s_z - s_n * nz;
  const double p2 = p_x * p_x + p_y * p_y + p_z * p_z;
  const double scale = std::sqrt(len2 / p2);
  const bool rotate = len2 > 0.0, keep = p2 > 0.0;
  s_x = rotate ? (keep ? p_x * scale : 0.0) : s_x;
  s_y = rotate ? (keep ? p_y * scale : 0.0) : s_y;
  s_z = rotate ? (keep ? p_z * scale : 0.0) : s_z;
}

// The contact law over all C lanes of L (ContactLanes's fields) up to Coulomb's limit:
// the normal force, the spring and the trial tangential force, lane by lane, without a
// branch; the lanes that slide are marked for coulomb_lanes.
template <bool Bridges, bool Uniform>
inline __attribute__((always_inline)) void trial_lanes(const ContactLaneArgs& a, ContactLanes& L) {
  constexpr std::size_t C = ContactLanes::C;
  const double k_n = a.k_n, k_t = a.k_t, mu = a.mu, reach_extra = a.reach_extra;
  const double eta_n1 = a.eta_n_per_sqrt_m, eta_t1 = a.eta_t_per_sqrt_m, dt = a.spring_dt;
  const double m_u = a.uniform_mass;
  const double sqrt_m_u = Uniform ? std::sqrt(m_u * m_u / (m_u + m_u)) : 0.0;
  for (std::size_t c = 0; c < C; ++c) {
    const double dx = L.dx[c], dy = L.dy[c], dz = L.dz[c];
    const double l2 = dx * dx + dy * dy + dz * dz;
    const double r_sum = L.r_i[c] + L.r_j[c];
    const double reach = r_sum + reach_extra;
    const double l = std::sqrt(l2);
    const double gap = l - r_sum;
    const bool touch = (l2 < reach * reach) & (gap < 0.0);
    const double nx = dx / l, ny = dy / l, nz = dz / l;
    const double vr_x = L.dvx[c] + (L.sw_y[c] * nz - L.sw_z[c] * ny);
    const double vr_y = L.dvy[c] + (L.sw_z[c] * nx - L.sw_x[c] * nz);
    const double vr_z = L.dvz[c] + (L.sw_x[c] * ny - L.sw_y[c] * nx);
    const double v_rn = vr_x * nx + vr_y * ny + vr_z * nz;
    const double vt_x = vr_x - v_rn * nx, vt_y = vr_y - v_rn * ny, vt_z = vr_z - v_rn * nz;
    // Equal spheres: the same operations on the same masses, once.
    const double sqrt_m = Uniform ? sqrt_m_u : std::sqrt(L.m_i[c] * L.m_j[c] / (L.m_i[c] + L.m_j[c]));

    // Normal force, clamped at zero.
    const double f_trial = k_n * -gap + eta_n1 * sqrt_m * v_rn;
    const bool clamped = f_trial < 0.0;
    const double f_n = clamped ? 0.0 : f_trial;

    // The spring rotated into the tangent plane (length kept), then advanced.
    double s_x = L.s_x[c], s_y = L.s_y[c], s_z = L.s_z[c];
    rotate_spring(s_x, s_y, s_z, nx, ny, nz);
    s_x += vt_x * dt;
    s_y += vt_y * dt;
    s_z += vt_z * dt;
    const double eta_t = eta_t1 * sqrt_m;
    double ft_x = -k_t * s_x - eta_t * vt_x;
    double ft_y = -k_t * s_y - eta_t * vt_y;
    double ft_z = -k_t * s_z - eta_t * vt_z;
    // Coulomb's limit (the trial force beyond mu f_n) is applied below, lane by lane, to
    // the sliding lanes only: most lanes of a bed stick, and the sliding correction is
    // six of the law's ten divisions and one of its three roots (equal spheres; eleven
    // and four otherwise, for sqrt(m*)).
    const double limit = mu * f_n;
    const double f2 = ft_x * ft_x + ft_y * ft_y + ft_z * ft_z;
    const bool sliding = f2 > limit * limit;

    const double sd = L.side[c];
    L.s_x[c] = touch ? sd * s_x : 0.0;
    L.s_y[c] = touch ? sd * s_y : 0.0;
    L.s_z[c] = touch ? sd * s_z : 0.0;
    L.gap[c] = gap;
    // What the sliding correction and the bridge laws of the epilogue need.
    L.nx[c] = nx;
    L.ny[c] = ny;
    L.nz[c] = nz;
    if constexpr (Bridges) L.v_rn[c] = v_rn;  // the bridge laws' only extra input
    L.vt_x[c] = vt_x;
    L.vt_y[c] = vt_y;
    L.vt_z[c] = vt_z;
    L.eta_t[c] = eta_t;
    L.f_n[c] = touch ? f_n : 0.0;
    L.ft_x[c] = touch ? ft_x : 0.0;
    L.ft_y[c] = touch ? ft_y : 0.0;
    L.ft_z[c] = touch ? ft_z : 0.0;
    L.touch[c] = touch ? 1.0 : 0.0;
    L.clamped[c] = touch & clamped ? 1.0 : 0.0;
    L.slide[c] = touch & sliding ? 1 : 0;
    L.fx[c] = touch ? -f_n * nx + ft_x : 0.0;
    L.fy[c] = touch ? -f_n * ny + ft_y : 0.0;
    L.fz[c] = touch ? -f_n * nz + ft_z : 0.0;
    L.tx[c] = touch ? ny * ft_z - nz * ft_y : 0.0;
    L.ty[c] = touch ? nz * ft_x - nx * ft_z : 0.0;
    L.tz[c] = touch ? nx * ft_y - ny * ft_x : 0.0;
  }
}

// Coulomb's limit on the lanes trial_lanes marked as sliding.
inline __attribute__((always_inline)) void coulomb_lanes(const ContactLaneArgs& a, ContactLanes& L) {
  constexpr std::size_t C = ContactLanes::C;
  const double k_t = a.k_t, mu = a.mu;
  // The touching lanes that slide, listed without a branch, then corrected one by one:
  // slide opposite to the slip velocity (or along the trial force where there is none),
  // the spring reset to match, and the outputs recomputed from the limited force. These
  // are the scalar law's operations in its order, so the same bits.
  alignas(64) std::int32_t sliding_lane[C];
  const std::size_t n_sliding = flagged_lanes<C>(L.slide, sliding_lane);
  for (std::size_t q = 0; q < n_sliding; ++q) {
    const auto c = static_cast<std::size_t>(sliding_lane[q]);
    const double nx = L.nx[c], ny = L.ny[c], nz = L.nz[c];
    const double vt_x = L.vt_x[c], vt_y = L.vt_y[c], vt_z = L.vt_z[c];
    const double f_n = L.f_n[c], eta_t = L.eta_t[c];
    double ft_x = L.ft_x[c], ft_y = L.ft_y[c], ft_z = L.ft_z[c];
    const double limit = mu * f_n;
    const double f2 = ft_x * ft_x + ft_y * ft_y + ft_z * ft_z;
    const double v2 = vt_x * vt_x + vt_y * vt_y + vt_z * vt_z;
    const bool slip = v2 > 0.0;
    const double norm = std::sqrt(slip ? v2 : f2);
    ft_x = limit * ((slip ? -vt_x : ft_x) / norm);
    ft_y = limit * ((slip ? -vt_y : ft_y) / norm);
    ft_z = limit * ((slip ? -vt_z : ft_z) / norm);
    const double s_x = -(ft_x + eta_t * vt_x) / k_t;
    const double s_y = -(ft_y + eta_t * vt_y) / k_t;
    const double s_z = -(ft_z + eta_t * vt_z) / k_t;
    const double sd = L.side[c];
    L.s_x[c] = sd * s_x;
    L.s_y[c] = sd * s_y;
    L.s_z[c] = sd * s_z;
    L.ft_x[c] = ft_x;
    L.ft_y[c] = ft_y;
    L.ft_z[c] = ft_z;
    L.fx[c] = -f_n * nx + ft_x;
    L.fy[c] = -f_n * ny + ft_y;
    L.fz[c] = -f_n * nz + ft_z;
    L.tx[c] = ny * ft_z - nz * ft_y;
    L.ty[c] = nz * ft_x - nx * ft_z;
    L.tz[c] = nx * ft_y - ny * ft_x;
  }
}

// The contact law over all C lanes of L: what kernels::normal_contact_force and
// kernels::tangential_contact_force give, lane by lane.
template <bool Bridges, bool Uniform>
inline void law_lanes(const ContactLaneArgs& a, ContactLanes& L) {
  trial_lanes<Bridges, Uniform>(a, L);
  coulomb_lanes(a, L);
}

// The members' motion and the spring (from the table's sx, sy, sz: the caller's, which
// it writes back) of the n lanes the screen filled (pairs within reach), and harmless
// values in the lanes of a short chunk past n (results unused).
inline __attribute__((always_inline)) void load_lanes(const ContactLaneArgs& a, const double* sx,
                                                      const double* sy, const double* sz, std::size_t n,
                                                      ContactLanes& L) {
  constexpr std::size_t C = ContactLanes::C;
  const double* __restrict vx = a.vx;
  const double* __restrict vy = a.vy;
  const double* __restrict vz = a.vz;
  const double* __restrict wx = a.wx;
  const double* __restrict wy = a.wy;
  const double* __restrict wz = a.wz;
  const double* __restrict mass = a.mass;
  const std::int32_t* __restrict id = a.id;
  const bool uniform = a.uniform_radius > 0.0 && a.uniform_mass > 0.0;
  const double m_u = a.uniform_mass;
  for (std::size_t c = 0; c < n; ++c) {
    const std::int32_t i = L.i[c], j = L.j[c];
    const double ri = L.r_i[c], rj = L.r_j[c];
    // R_i w_i + R_j w_j and v_i - v_j, for the relative velocity of i's contact point.
    L.sw_x[c] = ri * wx[i] + rj * wx[j];
    L.sw_y[c] = ri * wy[i] + rj * wy[j];
    L.sw_z[c] = ri * wz[i] + rj * wz[j];
    L.dvx[c] = vx[i] - vx[j];
    L.dvy[c] = vy[i] - vy[j];
    L.dvz[c] = vz[i] - vz[j];
    L.m_i[c] = uniform ? m_u : mass[i];
    L.m_j[c] = uniform ? m_u : mass[j];
    const double sd = id[i] < id[j] ? 1.0 : -1.0;
    const std::size_t kc = L.k[c];
    L.side[c] = sd;
    L.s_x[c] = sd * sx[kc];
    L.s_y[c] = sd * sy[kc];
    L.s_z[c] = sd * sz[kc];
  }
  for (std::size_t c = n; c < C; ++c) {
    L.dx[c] = 1.0;
    L.dy[c] = L.dz[c] = L.r_i[c] = L.r_j[c] = L.sw_x[c] = L.sw_y[c] = L.sw_z[c] = 0.0;
    L.dvx[c] = L.dvy[c] = L.dvz[c] = 0.0;
    L.m_i[c] = L.m_j[c] = L.side[c] = 1.0;
    L.s_x[c] = L.s_y[c] = L.s_z[c] = 0.0;
  }
}

}  // namespace detail

// Runs the contact law over pairs [begin, end): apart(k) for a pair beyond the reach
// (its spring is left as it is: zero it there if it was live), epilogue(k, lanes, c) for
// one within it, lane c, after its new spring is stored; each in increasing k. A chunk's
// apart() calls come after its screen (or in batches of ContactLanes::A during it, or one
// by one with few_within) and before its epilogues; apart(k) may touch only pair k's own
// state (not what the screen reads: positions, radii, the list). Without Bridges v_rn is
// not stored. chunk(lanes, n), when given, sees each chunk's n lanes once, after the law
// and before their epilogues. Returns the number of pairs within reach.
//
// Its screen takes the next C pairs from k on that are within reach into lanes [0, n);
// those beyond it (most of a loose bed's list) go to `apart` and take no lane. By default
// without a branch on reach (in a packed bed a third of the listed pairs are apart,
// unpredictably): every pair is written to the next lane and to the next apart slot, and
// only the count of its kind moves on. FewWithin: a branch, apart() at once.
template <bool Bridges, class Apart, class Chunk, class Epilogue>
std::size_t contact_lanes(const ContactLaneArgs& a, std::size_t begin, std::size_t end, ContactLanes& L,
                          Apart&& apart, Chunk&& chunk, Epilogue&& epilogue) {
  constexpr std::size_t C = ContactLanes::C;
  const double* __restrict x = a.x, * __restrict y = a.y, * __restrict z = a.z;
  const double* __restrict vx = a.vx, * __restrict vy = a.vy, * __restrict vz = a.vz;
  const double* __restrict wx = a.wx, * __restrict wy = a.wy, * __restrict wz = a.wz;
  const double* __restrict radius = a.radius;
  const double* __restrict mass = a.mass;
  const std::int32_t* __restrict id = a.id;
  const std::int32_t* __restrict first = a.first;
  const std::int32_t* __restrict second = a.second;
  double* __restrict sx = a.spring_x, * __restrict sy = a.spring_y, * __restrict sz = a.spring_z;
  const double reach_extra = a.reach_extra;
  const bool uniform = a.uniform_radius > 0.0 && a.uniform_mass > 0.0;
  const double r_u = a.uniform_radius;
  const bool fetch_ahead = a.fetch_ahead;

  const auto screen = [&]<bool FewWithin>(std::size_t & k) __attribute__((always_inline)) {
    std::size_t n = 0, m = 0;
    for (; k < end && n < C; ++k) {
      if (!FewWithin && m == ContactLanes::A) [[unlikely]] {
        for (std::size_t q = 0; q < m; ++q) apart(L.apart[q]);
        m = 0;
      }
      if (fetch_ahead && k + contact_lanes_fetch_ahead < end) {
        const std::int32_t f = second[k + contact_lanes_fetch_ahead];
        for (const double* arr : {x, y, z, vx, vy, vz, wx, wy, wz}) __builtin_prefetch(arr + f);
        __builtin_prefetch(id + f);
        if (!uniform) {
          __builtin_prefetch(radius + f);
          __builtin_prefetch(mass + f);
        }
      }
      const std::int32_t i = first[k], j = second[k];
      const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
      const double ri = uniform ? r_u : radius[i], rj = uniform ? r_u : radius[j];
      const double reach = ri + rj + reach_extra;
      const bool within = dx * dx + dy * dy + dz * dz < reach * reach;
      if constexpr (FewWithin) {
        if (!within) [[likely]] {
          apart(k);
          continue;
        }
      }
      L.k[n] = k;
      L.i[n] = i;
      L.j[n] = j;
      L.dx[n] = dx;
      L.dy[n] = dy;
      L.dz[n] = dz;
      L.r_i[n] = ri;
      L.r_j[n] = rj;
      n += within;
      if constexpr (!FewWithin) {
        L.apart[m] = k;
        m += !within;
      }
    }
    for (std::size_t q = 0; q < m; ++q) apart(L.apart[q]);
    return n;
  };
  std::size_t within_total = 0;
  for (std::size_t k = begin; k < end;) {
    const std::size_t n =
        a.few_within ? screen.template operator()<true>(k) : screen.template operator()<false>(k);
    within_total += n;
    detail::load_lanes(a, sx, sy, sz, n, L);
    if (uniform) detail::law_lanes<Bridges, true>(a, L);
    else detail::law_lanes<Bridges, false>(a, L);
    for (std::size_t c = 0; c < n; ++c) {
      sx[L.k[c]] = L.s_x[c];
      sy[L.k[c]] = L.s_y[c];
      sz[L.k[c]] = L.s_z[c];
    }
    chunk(static_cast<const ContactLanes&>(L), n);
    for (std::size_t c = 0; c < n; ++c) epilogue(L.k[c], static_cast<const ContactLanes&>(L), c);
  }
  return within_total;
}

template <bool Bridges, class Apart, class Epilogue>
std::size_t contact_lanes(const ContactLaneArgs& a, std::size_t begin, std::size_t end, ContactLanes& L,
                          Apart&& apart, Epilogue&& epilogue) {
  return contact_lanes<Bridges>(
      a, begin, end, L, apart, [](const ContactLanes&, std::size_t) {}, epilogue);
}

}  // namespace wetbed
