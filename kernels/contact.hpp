#pragma once
// Linear spring-dashpot contact (paper eq. 5, MODEL.md 1.1).
//
// Sign conventions (tested in tests/kernels/contact_test.cpp):
//   n      unit vector from particle i towards its partner j (or towards the wall);
//   v_r    velocity of i's contact point relative to j's:
//          v_r = v_i - v_j + (R_i w_i + R_j w_j) x n  (wall: v_r = v_i + R_i w_i x n);
//   forces returned are those acting on i; j receives the opposite force.
#include <cmath>
#include <numbers>

#include "kernels/vec.hpp"

namespace wetbed::kernels {

// Effective mass of a pair; a wall is a partner of infinite mass (pass m_j = +inf).
inline double effective_mass(double m_i, double m_j) {
  if (std::isinf(m_j)) return m_i;
  return m_i * m_j / (m_i + m_j);
}

// Dashpot coefficient that gives restitution e for a linear spring k and mass m_eff
// (MODEL.md 1.1): eta = 2 sqrt(m_eff k) |ln e| / sqrt(pi^2 + ln^2 e). e = 1 gives 0.
inline double damping_coefficient(double k, double m_eff, double e) {
  const double ln_e = std::log(e);
  return 2.0 * std::sqrt(m_eff * k) * std::abs(ln_e) /
         std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
}

// Duration of a damped linear-spring contact, pi / omega_d with
// omega_d = sqrt(k/m_eff - (eta/2m_eff)^2) (the dashpot-free value is pi sqrt(m_eff/k)).
inline double collision_time(double k, double m_eff, double e) {
  const double eta = damping_coefficient(k, m_eff, e);
  const double gamma = eta / (2.0 * m_eff);
  return std::numbers::pi / std::sqrt(k / m_eff - gamma * gamma);
}

// Normal contact force magnitude on i, along -n (eq. 5 normal part):
//   f = k_n delta_n + eta_n (v_r . n),
// clamped at zero so that the contact never pulls (MODEL.md 1.1). `clamped` reports
// whether the clamp acted so the caller can count it.
inline double normal_contact_force(double k_n, double eta_n, double overlap, double v_rn, bool& clamped) {
  const double f = k_n * overlap + eta_n * v_rn;
  clamped = f < 0.0;
  return clamped ? 0.0 : f;
}

// Tangential spring-dashpot with Coulomb sliding (eq. 5 tangential part).
//   delta_t  the spring's history, updated in place: rotated into the current tangent
//            plane (keeping its length), advanced by v_rt dt, and, when the contact
//            slides, reset to be consistent with the sliding force;
//   v_rt     the tangential part of v_r;
//   f_n      the (clamped, non-negative) normal force magnitude.
// Returns the tangential force on i. `sliding` reports whether Coulomb's limit acted.
inline Vec3 tangential_contact_force(Vec3& delta_t, const Vec3& n, const Vec3& v_rt, double k_t, double eta_t,
                                     double mu, double f_n, double dt, bool& sliding) {
  // Rotate the stored spring into the tangent plane of the current normal.
  const double len2 = delta_t.squaredNorm();
  if (len2 > 0.0) {
    Vec3 projected = delta_t - delta_t.dot(n) * n;
    const double p2 = projected.squaredNorm();
    delta_t = p2 > 0.0 ? Vec3(projected * std::sqrt(len2 / p2)) : Vec3(Vec3::Zero());
  }
  delta_t += v_rt * dt;
  Vec3 f_t = -k_t * delta_t - eta_t * v_rt;
  const double limit = mu * f_n;
  const double f2 = f_t.squaredNorm();
  sliding = f2 > limit * limit;
  if (sliding) {
    // Slide opposite to the slip velocity (the paper's wording); where the slip velocity
    // vanishes, keep the direction of the trial force.
    const double v2 = v_rt.squaredNorm();
    const Vec3 dir = v2 > 0.0 ? Vec3(-v_rt / std::sqrt(v2)) : Vec3(f_t / std::sqrt(f2));
    f_t = limit * dir;
    delta_t = -(f_t + eta_t * v_rt) / k_t;
  }
  return f_t;
}

}  // namespace wetbed::kernels
