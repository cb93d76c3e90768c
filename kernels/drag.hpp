#pragma once
// Gas-particle drag (paper eq. 22-24, MODEL.md 4). beta is the interphase momentum
// exchange coefficient per unit volume (kg/m^3/s); a particle of volume V_p feels
// V_p beta/(1 - eps) (u_g - v_p).
#include <algorithm>
#include <cmath>
#include <numbers>

namespace wetbed::kernels {

// eq. 24: particle Reynolds number from the void fraction and the slip speed.
inline double particle_reynolds(double rho_g, double mu_g, double eps, double d, double slip) {
  return rho_g * eps * d * slip / mu_g;
}

// eq. 22, dense branch (Ergun).
inline double beta_ergun(double rho_g, double mu_g, double eps, double d, double slip) {
  const double solid = 1.0 - eps;
  return 150.0 * solid * solid * mu_g / (eps * d * d) + 1.75 * rho_g * solid * slip / d;
}

// eq. 22, dilute branch (Wen-Yu) with C_D of eq. 23. C_D |u - v| is written out as
// 24 mu/(rho eps d) (1 + 0.15 Re^0.687) so that zero slip needs no 0/0.
inline double beta_wen_yu(double rho_g, double mu_g, double eps, double d, double slip) {
  const double solid = 1.0 - eps;
  const double re = particle_reynolds(rho_g, mu_g, eps, d, slip);
  const double cd_slip =
      re < 1000.0 ? 24.0 * mu_g / (rho_g * eps * d) * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44 * slip;
  return 0.75 * cd_slip * rho_g * solid * std::pow(eps, -1.65) / d;
}

// The paper's switch: Ergun below eps = 0.8, Wen-Yu from 0.8 on (discontinuous).
inline double beta_paper(double rho_g, double mu_g, double eps, double d, double slip) {
  return eps < 0.8 ? beta_ergun(rho_g, mu_g, eps, d, slip) : beta_wen_yu(rho_g, mu_g, eps, d, slip);
}

// Huilin-Gidaspow smooth blend of the two branches around eps = 0.8 (a case option).
inline double beta_blend(double rho_g, double mu_g, double eps, double d, double slip) {
  const double phi = 0.5 + std::atan(262.5 * ((1.0 - eps) - 0.2)) / std::numbers::pi;
  return (1.0 - phi) * beta_wen_yu(rho_g, mu_g, eps, d, slip) + phi * beta_ergun(rho_g, mu_g, eps, d, slip);
}

// Ergun's pressure drop per bed length for superficial velocity U (the fixed-bed check):
// what -grad p = beta U/eps^2 gives with the dense branch at slip U/eps.
inline double ergun_pressure_gradient(double rho_g, double mu_g, double eps, double d, double u) {
  const double solid = 1.0 - eps;
  const double e3 = eps * eps * eps;
  return 150.0 * solid * solid * mu_g * u / (e3 * d * d) + 1.75 * rho_g * solid * u * u / (e3 * d);
}

}  // namespace wetbed::kernels
