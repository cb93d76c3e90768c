#pragma once
// Pendular liquid bridges (paper eq. 13-20, MODEL.md 2): capillary and viscous forces and
// the rupture distance. Every formula once, with its equation number.
//
// Notation: H the gap (surface-to-surface, particle-wall: to the plane), V the bridge's
// liquid volume, R the bridge radius (particle-particle: the harmonic mean
// 2 R_i R_j/(R_i + R_j), which is R for equal spheres; particle-wall: R_i), theta the
// contact angle in radians, gamma the surface tension, mu the liquid viscosity.
//
// Forces are normal scalars in the contact convention of kernels/contact.hpp: positive
// pushes i away from its partner (a repulsion, along -n on i), negative pulls. A capillary
// force is therefore negative. Callers pass H_eff = max(H, H_min) (MODEL.md 2).
#include <cmath>
#include <numbers>

#include "kernels/vec.hpp"

namespace wetbed::kernels {

// Harmonic-mean bridge radius of two spheres (MODEL.md 2; equal radii give R).
inline double bridge_radius(double r_i, double r_j) { return 2.0 * r_i * r_j / (r_i + r_j); }

// Rupture distance (eq. 19, 20): H_cr = R (1 + theta/2) (V/R^3)^(1/3). The radius
// cancels: H_cr = (1 + theta/2) V^(1/3), for particle-particle and particle-wall alike.
inline double rupture_distance(double theta, double volume) {
  return (1.0 + 0.5 * theta) * std::cbrt(volume);
}

// Immersion height (eq. 14): d = -H + sqrt(H^2 + V/(pi R)), written as
// q / (H + sqrt(H^2 + q)) with q = V/(pi R) so that it keeps full precision when
// H^2 >> q (the difference form cancels); H = 0 gives sqrt(q).
inline double immersion_height(double h, double r, double volume) {
  const double q = volume / (std::numbers::pi * r);
  return q / (h + std::sqrt(h * h + q));
}

// Half-filling angle (eq. 15): phi^2 = (2H/R) (-1 + sqrt(1 + V/(pi R H^2))).
// With q = V/(pi R): (2H/R)(sqrt(H^2 + q) - H)/H = 2 d / R, d the immersion height of
// eq. 14. This form has no cancellation at either extreme (V/(pi R H^2) tiny or huge)
// and is finite at H = 0.
inline double half_filling_angle(double h, double r, double volume) {
  return std::sqrt(2.0 * immersion_height(h, r, volume) / r);
}

// sin and cos of x by their Taylor series, for |x| <= 0.5 (the half-filling angle of a
// pendular bridge stays below 0.3 rad even at V* = 1e-2): the first omitted terms are
// below 3e-17 relative, so the result matches the library's to about one ulp at a
// fraction of its cost. Larger |x| go to the library.
inline void sin_cos(double x, double& s, double& c) {
  if (std::abs(x) > 0.5) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double x2 = x * x;
  s = x * (1.0 + x2 * (-1.0 / 6.0 +
                       x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 +
                                                 x2 * (1.0 / 362880.0 + x2 * (-1.0 / 39916800.0 +
                                                                              x2 * (1.0 / 6227020800.0)))))));
  c = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 +
                               x2 * (-1.0 / 720.0 +
                                     x2 * (1.0 / 40320.0 +
                                           x2 * (-1.0 / 3628800.0 +
                                                 x2 * (1.0 / 479001600.0 + x2 * (-1.0 / 87178291200.0)))))));
}

// The contact angle's cosine and sine, computed once per scene.
struct ContactAngle {
  double cos = 1.0, sin = 0.0;
  ContactAngle() = default;
  explicit ContactAngle(double theta) : cos(std::cos(theta)), sin(std::sin(theta)) {}
};

// sin(phi) sin(phi + theta), the second term of eq. 13 and 16, from one sin/cos pair:
// sin(phi + theta) = sin(phi) cos(theta) + cos(phi) sin(theta).
inline double meniscus_factor(double phi, const ContactAngle& theta) {
  double s, c;
  sin_cos(phi, s, c);
  return s * (s * theta.cos + c * theta.sin);
}

// Capillary force between two spheres (eq. 13), negative (attractive):
//   F = -2 pi gamma R cos(theta) / (1 + H/(2d)) - 2 pi gamma R sin(phi) sin(phi + theta).
inline double capillary_force_pp(double h, double r, double volume, double gamma, const ContactAngle& theta) {
  const double d = immersion_height(h, r, volume);
  const double phi = std::sqrt(2.0 * d / r);
  const double c = 2.0 * std::numbers::pi * gamma * r;
  return -c * theta.cos / (1.0 + h / (2.0 * d)) - c * meniscus_factor(phi, theta);
}
inline double capillary_force_pp(double h, double r, double volume, double gamma, double theta) {
  return capillary_force_pp(h, r, volume, gamma, ContactAngle(theta));
}

// Capillary force between a sphere and a plane (eq. 16), negative (attractive):
//   F = -4 pi gamma R cos(theta) / (1 + H/d) - 2 pi gamma R sin(phi) sin(phi + theta).
inline double capillary_force_pw(double h, double r, double volume, double gamma, const ContactAngle& theta) {
  const double d = immersion_height(h, r, volume);
  const double phi = std::sqrt(2.0 * d / r);
  const double c = 2.0 * std::numbers::pi * gamma * r;
  return -2.0 * c * theta.cos / (1.0 + h / d) - c * meniscus_factor(phi, theta);
}
inline double capillary_force_pw(double h, double r, double volume, double gamma, double theta) {
  return capillary_force_pw(h, r, volume, gamma, ContactAngle(theta));
}

// The radius R of the lubrication laws (eq. 17, 18) between spheres of radii r_i, r_j: the
// paper's, the bridge radius (R for equal spheres); or, `reduced`, r_i r_j/(r_i + r_j) as
// in LIGGGHTS and MercuryDPM (R/2 for equal spheres). A particle-wall bridge uses R_i.
inline double lubrication_radius(double r_i, double r_j, bool reduced) {
  return reduced ? r_i * r_j / (r_i + r_j) : bridge_radius(r_i, r_j);
}

// Normal viscous (lubrication) coefficient (eq. 17): F_v,n = -c v_rn with
// c = 6 pi mu R (R/H). `r_lub` is the radius the case chose (MODEL.md 2: the paper's R, or
// the reduced radius). Force on i along -n is c v_rn (resists approach and separation).
inline double viscous_normal_coefficient(double h, double r_lub, double mu) {
  return 6.0 * std::numbers::pi * mu * r_lub * (r_lub / h);
}

// Tangential viscous coefficient (eq. 18): F_v,t = -c v_rt with
// c = 6 pi mu R (8/15 ln(R/H) + 0.9588).
inline double viscous_tangential_coefficient(double h, double r_lub, double mu) {
  return 6.0 * std::numbers::pi * mu * r_lub * (8.0 / 15.0 * std::log(r_lub / h) + 0.9588);
}

}  // namespace wetbed::kernels
