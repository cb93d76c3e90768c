#include "engine/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kernels/bridge.hpp"
#include "kernels/contact.hpp"
#include "kernels/drag.hpp"

namespace wetbed {

ParticleStepBounds particle_step_bounds(const Scene& s) {
  const double m = s.density * std::numbers::pi / 6.0 * std::pow(s.diameter, 3);
  const double t_pp = kernels::collision_time(s.particle_material.normal_stiffness,
                                              kernels::effective_mass(m, m), s.particle_material.restitution);
  const double t_pw =
      kernels::collision_time(s.wall_material.normal_stiffness, m, s.wall_material.restitution);
  ParticleStepBounds b;
  b.contact = {std::min(t_pp, t_pw), t_pp <= t_pw ? "particle-particle" : "particle-wall", false};
  b.explicit_lubrication = b.contact;
  const Liquid& q = s.liquid;
  if (!(q.wet() && q.viscosity > 0.0 && q.h_min > 0.0)) return b;
  StepBound& v = b.explicit_lubrication;
  const double radius = 0.5 * s.diameter;
  const double r_lub =
      kernels::lubrication_radius(radius, radius, q.lubrication_radius == LubricationRadius::Reduced);
  const double c_pp = kernels::viscous_normal_coefficient(q.h_min, r_lub, q.viscosity);
  const double t_v = 10.0 * kernels::effective_mass(m, m) / c_pp;
  if (t_v < v.t_c) v = {t_v, "particle-particle lubrication, 10 m_eff/c_n at H_min", true};
  if (q.wall_bridges) {
    const double c_pw = kernels::viscous_normal_coefficient(q.h_min, radius, q.viscosity);
    if (10.0 * m / c_pw < v.t_c) v = {10.0 * m / c_pw, "particle-wall lubrication, 10 m/c_n at H_min", true};
  }
  return b;
}

DragRelaxation drag_relaxation(const Scene& s) {
  const Gas& g = s.gas;
  DragRelaxation d;
  for (const auto& pt : g.inflow) d.u_max = std::max(d.u_max, std::abs(pt.second));
  d.eps = g.eps_min;
  const double beta = kernels::beta_ergun(g.density, g.viscosity, d.eps, s.diameter, d.u_max / d.eps);
  d.tau = s.density * (1.0 - d.eps) / beta;
  return d;
}

}  // namespace wetbed
