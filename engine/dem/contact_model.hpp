#pragma once
// Contact constants of one kind of contact (particle-particle or particle-wall), in the
// form the passes use: the dashpots scale with sqrt(m_eff), so store eta / sqrt(m_eff).
#include <cmath>

#include "engine/scene.hpp"
#include "kernels/contact.hpp"

namespace wetbed {

struct ContactConstants {
  double k_n = 0.0, k_t = 0.0, mu = 0.0;
  double eta_n_per_sqrt_m = 0.0, eta_t_per_sqrt_m = 0.0;

  static ContactConstants from(const Material& m) {
    ContactConstants c;
    c.k_n = m.normal_stiffness;
    c.k_t = m.tangential_stiffness;
    c.mu = m.friction;
    c.eta_n_per_sqrt_m = kernels::damping_coefficient(c.k_n, 1.0, m.restitution);
    c.eta_t_per_sqrt_m = kernels::damping_coefficient(c.k_t, 1.0, m.restitution);
    return c;
  }
};

}  // namespace wetbed
