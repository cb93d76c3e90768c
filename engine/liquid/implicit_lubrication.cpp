#include "engine/liquid/implicit_lubrication.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/bridge.hpp"

namespace wetbed {

void ImplicitLubrication::relax(double h, ParticleStore& p, const PairList& pairs, const BridgeConstants& bc,
                                const Vec3& box, bool rotation) {
  // Serial, in list order and then particle order: each bridge sees the velocities its
  // predecessors left, so the result is the same for any thread count, and a particle
  // held by many bridges is relaxed by each in turn (every update only takes energy out:
  // stable at any step). The cost is a few flops per bridge.
  double work = 0.0;
  auto relax_one = [&](std::size_t i, std::size_t j, bool wall, const Vec3& n, double c_n, double c_t) {
    const double r_i = p.radius[i];
    const double im_i = p.inverse_mass(i), im_j = wall ? 0.0 : p.inverse_mass(j);
    const double ii_i = rotation ? p.inverse_inertia(i) : 0.0;
    const double r_j = wall ? 0.0 : p.radius[j];
    const double ii_j = wall || !rotation ? 0.0 : p.inverse_inertia(j);
    auto relative = [&] {
      Vec3 v = p.velocity(i) + r_i * p.angular_velocity(i).cross(n);
      if (!wall) v += -p.velocity(j) + r_j * p.angular_velocity(j).cross(n);
      return v;
    };
    // Normal: v_rn' = v_rn / (1 + c_n h / m_eff), an impulse along n on both.
    const double m_eff = 1.0 / (im_i + im_j);
    const double v_rn = relative().dot(n);
    const double v_rn_new = v_rn / (1.0 + c_n * h / m_eff);
    const Vec3 jn = m_eff * (v_rn_new - v_rn) * n;  // on i
    p.set_velocity(i, p.velocity(i) + im_i * jn);
    if (!wall) p.set_velocity(j, p.velocity(j) - im_j * jn);
    work += 0.5 * m_eff * (v_rn * v_rn - v_rn_new * v_rn_new);
    // Tangential, at the contact point: the effective mass includes both spins.
    const Vec3 v_r = relative();
    const Vec3 v_rt = v_r - v_r.dot(n) * n;
    const double m_t = 1.0 / (im_i + im_j + r_i * r_i * ii_i + r_j * r_j * ii_j);
    const Vec3 v_rt_new = v_rt / (1.0 + c_t * h / m_t);
    const Vec3 jt = m_t * (v_rt_new - v_rt);  // on i, tangential
    p.set_velocity(i, p.velocity(i) + im_i * jt);
    p.set_angular_velocity(i, p.angular_velocity(i) + r_i * ii_i * n.cross(jt));
    if (!wall) {
      p.set_velocity(j, p.velocity(j) - im_j * jt);
      p.set_angular_velocity(j, p.angular_velocity(j) + r_j * ii_j * n.cross(jt));
    }
    work += 0.5 * m_t * (v_rt.squaredNorm() - v_rt_new.squaredNorm());
  };
  pairs.for_each([&](std::size_t k, std::int32_t pi, std::int32_t pj) {
    if (!(c_n_[k] > 0.0 || c_t_[k] > 0.0)) return;
    const auto i = static_cast<std::size_t>(pi), j = static_cast<std::size_t>(pj);
    const Vec3 d = p.position(j) - p.position(i);
    relax_one(i, j, false, d / d.norm(), c_n_[k], c_t_[k]);
  });
  if (!p.wall_bridge.empty()) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.wall_bridge[i]) continue;
      const double r = p.radius[i];
      for (int a = 0; a < 3; ++a) {
        if (!(p.wall_bridge[i] & (1 << a))) continue;
        const double pos = a == 0 ? p.x[i] : a == 1 ? p.y[i] : p.z[i];
        const bool low = pos < 0.5 * box[a];
        const double gap = (low ? pos : box[a] - pos) - r;
        const double h_eff = std::max(gap, bc.h_min);
        Vec3 n = Vec3::Zero();
        n[a] = low ? -1.0 : 1.0;
        relax_one(i, i, true, n, kernels::viscous_normal_coefficient(h_eff, r, bc.mu),
                  kernels::viscous_tangential_coefficient(h_eff, r, bc.mu));
      }
    }
  }
  work_ += work;
}

}  // namespace wetbed
