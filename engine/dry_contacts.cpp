#include "engine/dry_contacts.hpp"

#include <cmath>

#include "engine/pair_list.hpp"
#include "engine/pair_table.hpp"

namespace wetbed {

namespace {
// a ? b : c on doubles, as the vectoriser's blend.
inline double pick(bool a, double b, double c) { return a ? b : c; }
}  // namespace

std::int64_t dry_contacts(const DryContactArgs& a, std::size_t begin, std::size_t end,
                          double& worst_fraction, std::int64_t& worst_pair) {
  const double* __restrict x = a.x;
  const double* __restrict y = a.y;
  const double* __restrict z = a.z;
  const double* __restrict vx = a.vx;
  const double* __restrict vy = a.vy;
  const double* __restrict vz = a.vz;
  const double* __restrict wx = a.wx;
  const double* __restrict wy = a.wy;
  const double* __restrict wz = a.wz;
  const double* __restrict radius = a.radius;
  const double* __restrict mass = a.mass;
  const std::int32_t* __restrict id = a.id;
  const std::int32_t* __restrict first = a.first;
  const std::int32_t* __restrict second = a.second;
  double* __restrict sx = a.spring_x;
  double* __restrict sy = a.spring_y;
  double* __restrict sz = a.spring_z;
  std::uint8_t* __restrict flags = a.flags;
  PairForce* __restrict force = a.force;
  const double k_n = a.k_n, k_t = a.k_t, mu = a.mu;
  const double eta_n1 = a.eta_n_per_sqrt_m, eta_t1 = a.eta_t_per_sqrt_m, dt = a.spring_dt;

  // Pairs go in chunks: a scalar loop gathers the members' state into contiguous lanes,
  // the contact law runs over the lanes as vector code (no index, no branch), and a
  // scalar loop scatters the results.
  constexpr std::size_t C = 64;
  alignas(64) double dx[C], dy[C], dz[C], r_i[C], r_j[C], sw_x[C], sw_y[C], sw_z[C];
  alignas(64) double dvx[C], dvy[C], dvz[C], m_i[C], m_j[C], side[C], s0x[C], s0y[C], s0z[C];
  alignas(64) double o_touch[C], o_clamp[C], o_overlap[C], o_fx[C], o_fy[C], o_fz[C];
  alignas(64) double o_tx[C], o_ty[C], o_tz[C];
  std::int64_t clamps = 0;

  for (std::size_t c0 = begin; c0 < end; c0 += C) {
    const std::size_t n = end - c0 < C ? end - c0 : C;
    for (std::size_t c = 0; c < n; ++c) {
      const std::int32_t i = first[c0 + c], j = second[c0 + c];
      dx[c] = x[j] - x[i];
      dy[c] = y[j] - y[i];
      dz[c] = z[j] - z[i];
      const double ri = radius[i], rj = radius[j];
      r_i[c] = ri;
      r_j[c] = rj;
      // R_i w_i + R_j w_j and v_i - v_j, for the relative velocity of i's contact point.
      sw_x[c] = ri * wx[i] + rj * wx[j];
      sw_y[c] = ri * wy[i] + rj * wy[j];
      sw_z[c] = ri * wz[i] + rj * wz[j];
      dvx[c] = vx[i] - vx[j];
      dvy[c] = vy[i] - vy[j];
      dvz[c] = vz[i] - vz[j];
      m_i[c] = mass[i];
      m_j[c] = mass[j];
      const double sd = id[i] < id[j] ? 1.0 : -1.0;
      side[c] = sd;
      s0x[c] = sd * sx[c0 + c];
      s0y[c] = sd * sy[c0 + c];
      s0z[c] = sd * sz[c0 + c];
    }
    // Padding lanes of a short chunk repeat nothing real: fill them harmlessly.
    for (std::size_t c = n; c < C; ++c) {
      dx[c] = 1.0;
      dy[c] = dz[c] = r_i[c] = r_j[c] = sw_x[c] = sw_y[c] = sw_z[c] = 0.0;
      dvx[c] = dvy[c] = dvz[c] = 0.0;
      m_i[c] = m_j[c] = side[c] = 1.0;
      s0x[c] = s0y[c] = s0z[c] = 0.0;
    }
    for (std::size_t c = 0; c < C; ++c) {
      const double l2 = dx[c] * dx[c] + dy[c] * dy[c] + dz[c] * dz[c];
      const double r_sum = r_i[c] + r_j[c];
      const double l = std::sqrt(l2);
      const double gap = l - r_sum;
      const bool touch = (l2 < r_sum * r_sum) & (gap < 0.0);
      const double nx = dx[c] / l, ny = dy[c] / l, nz = dz[c] / l;
      const double vr_x = dvx[c] + (sw_y[c] * nz - sw_z[c] * ny);
      const double vr_y = dvy[c] + (sw_z[c] * nx - sw_x[c] * nz);
      const double vr_z = dvz[c] + (sw_x[c] * ny - sw_y[c] * nx);
      const double v_rn = vr_x * nx + vr_y * ny + vr_z * nz;
      const double vt_x = vr_x - v_rn * nx, vt_y = vr_y - v_rn * ny, vt_z = vr_z - v_rn * nz;
      const double sqrt_m = std::sqrt(m_i[c] * m_j[c] / (m_i[c] + m_j[c]));

      // Normal force, clamped at zero.
      const double f_trial = k_n * -gap + eta_n1 * sqrt_m * v_rn;
      const bool clamped = f_trial < 0.0;
      const double f_n = clamped ? 0.0 : f_trial;

      // The spring from the first member's side, rotated into the tangent plane.
      const double sd = side[c];
      double s_x = s0x[c], s_y = s0y[c], s_z = s0z[c];
      const double len2 = s_x * s_x + s_y * s_y + s_z * s_z;
      const double s_n = s_x * nx + s_y * ny + s_z * nz;
      const double p_x = s_x - s_n * nx, p_y = s_y - s_n * ny, p_z = s_z - s_n * nz;
      const double p2 = p_x * p_x + p_y * p_y + p_z * p_z;
      const double scale = std::sqrt(len2 / p2);
      const bool rotate = len2 > 0.0, keep = p2 > 0.0;
      s_x = rotate ? (keep ? p_x * scale : 0.0) : s_x;
      s_y = rotate ? (keep ? p_y * scale : 0.0) : s_y;
      s_z = rotate ? (keep ? p_z * scale : 0.0) : s_z;
      s_x += vt_x * dt;
      s_y += vt_y * dt;
      s_z += vt_z * dt;
      const double eta_t = eta_t1 * sqrt_m;
      double ft_x = -k_t * s_x - eta_t * vt_x;
      double ft_y = -k_t * s_y - eta_t * vt_y;
      double ft_z = -k_t * s_z - eta_t * vt_z;
      // Coulomb's limit: slide opposite to the slip velocity (or along the trial force
      // where there is none), the spring reset to match.
      const double limit = mu * f_n;
      const double f2 = ft_x * ft_x + ft_y * ft_y + ft_z * ft_z;
      const bool sliding = f2 > limit * limit;
      const double v2 = vt_x * vt_x + vt_y * vt_y + vt_z * vt_z;
      const double norm_v = std::sqrt(v2), norm_f = std::sqrt(f2);
      const bool slip = v2 > 0.0;
      const double d_x = slip ? -vt_x / norm_v : ft_x / norm_f;
      const double d_y = slip ? -vt_y / norm_v : ft_y / norm_f;
      const double d_z = slip ? -vt_z / norm_v : ft_z / norm_f;
      ft_x = sliding ? limit * d_x : ft_x;
      ft_y = sliding ? limit * d_y : ft_y;
      ft_z = sliding ? limit * d_z : ft_z;
      s_x = sliding ? -(ft_x + eta_t * vt_x) / k_t : s_x;
      s_y = sliding ? -(ft_y + eta_t * vt_y) / k_t : s_y;
      s_z = sliding ? -(ft_z + eta_t * vt_z) / k_t : s_z;

      s0x[c] = touch ? sd * s_x : 0.0;
      s0y[c] = touch ? sd * s_y : 0.0;
      s0z[c] = touch ? sd * s_z : 0.0;
      o_touch[c] = touch ? 1.0 : 0.0;
      o_clamp[c] = touch & clamped ? 1.0 : 0.0;
      o_overlap[c] = touch ? -gap : 0.0;
      o_fx[c] = touch ? -f_n * nx + ft_x : 0.0;
      o_fy[c] = touch ? -f_n * ny + ft_y : 0.0;
      o_fz[c] = touch ? -f_n * nz + ft_z : 0.0;
      o_tx[c] = touch ? ny * ft_z - nz * ft_y : 0.0;
      o_ty[c] = touch ? nz * ft_x - nx * ft_z : 0.0;
      o_tz[c] = touch ? nx * ft_y - ny * ft_x : 0.0;
    }
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t k = c0 + c;
      force[k] = PairForce{o_fx[c], o_fy[c], o_fz[c], o_tx[c], o_ty[c], o_tz[c]};
      sx[k] = s0x[c];
      sy[k] = s0y[c];
      sz[k] = s0z[c];
      flags[k] = o_touch[c] != 0.0 ? pair_flag::contact : 0;
      clamps += o_clamp[c] != 0.0;
      // The overlap guard keeps the first pair of the largest overlap / smaller radius.
      const double r_small = r_i[c] < r_j[c] ? r_i[c] : r_j[c];
      if (o_overlap[c] > worst_fraction * r_small) {
        worst_fraction = o_overlap[c] / r_small;
        worst_pair = static_cast<std::int64_t>(k);
      }
    }
  }
  return clamps;
}

}  // namespace wetbed
