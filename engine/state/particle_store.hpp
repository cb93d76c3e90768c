#pragma once
// Particle state as a structure of arrays. Index i is a particle's current place in
// memory, which changes when the store is reordered; id[i] is its stable name.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/aligned.hpp"
#include "kernels/vec.hpp"

namespace wetbed {

class ParticleStore {
 public:
  using Reals = AlignedVector<double>;
  using Ints = AlignedVector<std::int32_t>;

  // Position, velocity, angular velocity, force and torque accumulators.
  Reals x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz;
  // Constant per particle (1/m and 1/I are computed where needed: memory is the cost
  // that matters, a division per particle is not).
  Reals radius, mass;
  Ints id, tag;
  // Positions at the last neighbour-list build (for the displacement rebuild rule).
  Reals x_ref, y_ref, z_ref;
  // Tangential spring of the wall contact on each axis (a particle touches at most one
  // of the two walls of an axis; the box validation guarantees it): its two components in
  // the wall's plane, axes (a+1)%3 and (a+2)%3 (the normal one is zero by construction).
  Reals wall_spring[3][2];
  // Wet scenes only (empty otherwise): bit a set when a liquid bridge joins the particle
  // to the nearer wall of axis a.
  Ints wall_bridge;
  // Scenes with gas only (empty otherwise): the gas force (drag and pressure gradient),
  // fixed between gas steps, N.
  Reals gas_fx, gas_fy, gas_fz;

  void resize(std::size_t n);
  std::size_t size() const { return id.size(); }

  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 angular_velocity(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  // 1/m and 1/I of a solid sphere, I = 0.4 m R^2.
  double inverse_mass(std::size_t i) const { return 1.0 / mass[i]; }
  double inverse_inertia(std::size_t i) const { return inverse_inertia_of(mass[i], radius[i]); }
  // 1/I of a solid sphere: the one expression every pass uses, so that all give the same bits.
  static double inverse_inertia_of(double m, double r) { return 1.0 / (0.4 * m * r * r); }
  void set_position(std::size_t i, const Vec3& p) {
    x[i] = p.x();
    y[i] = p.y();
    z[i] = p.z();
  }
  void set_velocity(std::size_t i, const Vec3& v) {
    vx[i] = v.x();
    vy[i] = v.y();
    vz[i] = v.z();
  }
  void set_angular_velocity(std::size_t i, const Vec3& w) {
    wx[i] = w.x();
    wy[i] = w.y();
    wz[i] = w.z();
  }

  // Permute every array together: afterwards, new index k holds what old index
  // order[k] held. Keeps index_of_id consistent.
  void reorder(std::span<const std::int32_t> order);
  // Counts reorders and resizes (what invalidates lists of particles by place).
  std::uint64_t generation() const { return generation_; }

  // Index of the particle with stable id `pid` (ids are 0..n-1).
  std::int32_t index_of(std::int32_t pid) const { return index_of_id_[pid]; }
  std::span<const std::int32_t> index_of_ids() const { return index_of_id_; }
  void rebuild_id_index();

  // Every per-particle array, so that reordering (and checkpointing) can never forget
  // one, with its name. Optional arrays (wall_bridge, gas forces) take part only when
  // allocated, so a dry scene carries none.
  template <class F>
  void for_each_named_array(F&& f) {
    static const char* const names[] = {"x",  "y",      "z",    "vx",    "vy",    "vz",   "wx",
                                        "wy", "wz",     "fx",   "fy",    "fz",    "tx",   "ty",
                                        "tz", "radius", "mass", "x_ref", "y_ref", "z_ref"};
    int k = 0;
    for (Reals* a : {&x,  &y,  &z,  &vx, &vy, &vz,     &wx,   &wy,    &wz,    &fx,
                     &fy, &fz, &tx, &ty, &tz, &radius, &mass, &x_ref, &y_ref, &z_ref})
      f(names[k++], *a);
    static const char* const springs[3][2] = {{"wall_spring_xy", "wall_spring_xz"},
                                              {"wall_spring_yz", "wall_spring_yx"},
                                              {"wall_spring_zx", "wall_spring_zy"}};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 2; ++b) f(springs[a][b], wall_spring[a][b]);
    f("id", id);
    f("tag", tag);
    if (!wall_bridge.empty()) f("wall_bridge", wall_bridge);
    if (!gas_fx.empty()) {
      f("gas_fx", gas_fx);
      f("gas_fy", gas_fy);
      f("gas_fz", gas_fz);
    }
  }
  template <class F>
  void for_each_array(F&& f) {
    for_each_named_array([&](const char*, auto& a) { f(a); });
  }

 private:
  std::vector<std::int32_t> index_of_id_;
  std::uint64_t generation_ = 0;
  Reals scratch_real_;
  Ints scratch_int_;
};

// Whether every particle has the same radius and mass, which the passes use to compute
// a pair's constants once (the same values, so the same bits): -1 where they differ.
struct EqualSpheres {
  double radius = -1.0, mass = -1.0;
  static EqualSpheres of(const ParticleStore& p) {
    EqualSpheres e;
    e.radius = p.radius.empty() ? -1.0 : p.radius[0];
    e.mass = p.mass.empty() ? -1.0 : p.mass[0];
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.radius[i] != e.radius) e.radius = -1.0;
      if (p.mass[i] != e.mass) e.mass = -1.0;
    }
    return e;
  }
  bool both() const { return radius > 0.0 && mass > 0.0; }
};

}  // namespace wetbed
