#pragma once
// Scenes and helpers shared by the tests.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "engine/dem/packing.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "kernels/contact.hpp"

namespace wetbed::test {

// The paper's particle (Table 1) in a box with no gravity, for few-body tests.
inline Scene paper_particle_scene(Vec3 box = Vec3(0.02, 0.02, 0.02)) {
  Scene s;
  s.box = box;
  s.gravity = Vec3::Zero();
  s.diameter = 1.2e-3;
  s.density = 1000.0;
  s.particle_material = Material{800.0, 229.0, 0.97, 0.10};
  s.wall_material = s.particle_material;
  s.skin = 0.1 * s.diameter;
  s.duration = 1.0;
  s.dt = 1e-6;
  return s;
}

// A lattice of 12 x 7 x 12 paper particles given random velocities of 0.5 m/s per
// component, under gravity: collisions start at once, so a short run covers contacts,
// sliding, walls, rebuilds and (every second rebuild) Morton reorderings.
inline Scene agitated_lattice(std::uint64_t seed) {
  Scene s = paper_particle_scene(Vec3(0.016, 0.010, 0.030));
  s.gravity = Vec3(0, 0, -9.81);
  s.particle_count = 12 * 7 * 12;
  s.packing.method = PackingMethod::Lattice;
  s.packing.lattice_spacing = 1.25e-3;
  s.packing.region_min = Vec3::Constant(0.0006);
  s.packing.region_max = Vec3(0.0154, 0.0094, 0.0294);
  s.packing.initial_speed = 0.5;
  s.packing.seed = seed;
  s.dt = 3.7e-6;
  s.reorder_every = 2;
  return s;
}

// The tests' gas: U = 0.9 m/s through 4 x 3 x 8 cells, a gas step of 1e-4 s every 27
// particle steps.
inline Scene with_gas(Scene s) {
  s.gas.enabled = true;
  s.gas.cells[0] = 4;
  s.gas.cells[1] = 3;
  s.gas.cells[2] = 8;
  s.gas.inflow = {{0.0, 0.9}};
  s.gas.dt = 1e-4;
  s.dt = 1e-4 / 27;
  s.gas.substeps = 27;
  return s;
}

inline double particle_mass(const Scene& s) {
  const double r = 0.5 * s.diameter;
  return s.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Exact motion of a linear spring-dashpot contact whose force is clamped at zero
// (MODEL.md 1.1): x'' + 2 gamma x' + w0^2 x = 0 from x = 0, x' = v0, until the force
// k x + eta x' reaches zero at t*; from then on the pair separates at constant speed.
struct ClampedContact {
  double restitution;   // -x'(t*) / v0
  double contact_time;  // time with x > 0
};
inline ClampedContact clamped_linear_contact(double k, double m_eff, double e) {
  const double eta = kernels::damping_coefficient(k, m_eff, e);
  const double g = eta / (2.0 * m_eff);
  const double w0 = std::sqrt(k / m_eff);
  const double wd = std::sqrt(w0 * w0 - g * g);
  // Force zero: tan(wd t) = -2 g wd / (w0^2 - 2 g^2), on the branch near pi/wd.
  const double t_star = (std::numbers::pi - std::atan2(2.0 * g * wd, w0 * w0 - 2.0 * g * g)) / wd;
  const double x = std::exp(-g * t_star) * std::sin(wd * t_star) / wd;  // per unit v0
  const double v = std::exp(-g * t_star) * (std::cos(wd * t_star) - g / wd * std::sin(wd * t_star));
  return {-v, t_star + x / -v};
}

}  // namespace wetbed::test
