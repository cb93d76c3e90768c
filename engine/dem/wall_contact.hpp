#pragma once
// The box walls of one particle, as the gather meets it (MODEL.md 1.2, 2): the contact
// spring-dashpot with its tangential spring per axis, the vibrating floor, and, in a wet
// scene with wall bridges, the particle-wall bridge. Each axis of the box is visited only
// when the gather finds the particle near it; on an axis the particle can touch only the
// nearer of its two walls.
#include <cmath>
#include <cstdint>

#include "engine/dem/contact_model.hpp"
#include "engine/liquid/bridge_law.hpp"
#include "engine/state/particle_store.hpp"
#include "kernels/contact.hpp"

namespace wetbed {

// The largest overlap / radius (the smaller one for a pair) of a block of contacts, for the
// overlap guard, and where it is: a pair index, or particle index * 3 + axis for a wall.
struct WorstOverlap {
  double fraction = 0.0;
  std::int64_t where = -1;
};

// What every wall visit of one gather shares.
struct WallPass {
  Vec3 box;
  ContactConstants c;
  LiquidBridges bridge;  // a wet scene's, for the wall bridges
  double spring_dt;      // 0: forces only, the springs stay
  double floor_z, floor_vz;
  // A particle off a wall has its spring zeroed within this band of it (x, y and z axes).
  double zero_band_xy, zero_band_z;
};

// What the walls did to one block of particles.
struct WallTally {
  double floor_force = 0.0;   // normal force of the floor on the block, N
  Vec3 force = Vec3::Zero();  // all wall forces on the block, N
  std::int32_t contacts = 0;
  std::int64_t clamps = 0;  // normal forces clamped at 0
  BridgeTally bridges;
  WorstOverlap worst;
};

// Particle i against the nearer wall of axis A, adding to its force f and torque t.
template <int A, bool WallBridges>
inline __attribute__((always_inline)) void wall_axis(ParticleStore& p, std::size_t i, const WallPass& w,
                                                     double r, const Vec3& pos, const Vec3& v,
                                                     const Vec3& omega, double wall_volume, double wall_h_cr,
                                                     WallTally& tally, Vec3& f, Vec3& t) {
  const bool low = pos[A] < 0.5 * w.box[A];
  const bool floor = A == 2 && low;
  const double gap = (low ? pos[A] - (floor ? w.floor_z : 0.0) : w.box[A] - pos[A]) - r;
  // The spring's in-plane components, axes (A+1)%3 and (A+2)%3.
  constexpr int a1 = (A + 1) % 3, a2 = (A + 2) % 3;
  double& spring_1 = p.wall_spring[A][0][i];
  double& spring_2 = p.wall_spring[A][1][i];
  bool bridged = false;
  if constexpr (WallBridges) {
    const std::int32_t bit = 1 << A;
    const bool before = p.wall_bridge[i] & bit;
    bridged = w.bridge.wall_exists(gap, wall_h_cr, before, tally.bridges);
    p.wall_bridge[i] = bridged ? (p.wall_bridge[i] | bit) : (p.wall_bridge[i] & ~bit);
  }
  if (gap >= 0.0) {
    if (gap < (A == 2 ? w.zero_band_z : w.zero_band_xy)) spring_1 = spring_2 = 0.0;
    if (!bridged) return;
  }
  Vec3 n = Vec3::Zero();
  n[A] = low ? -1.0 : 1.0;
  Vec3 v_r = v + r * omega.cross(n);
  if (floor) v_r.z() -= w.floor_vz;
  const double v_rn = v_r.dot(n);
  const Vec3 v_rt = v_r - v_rn * n;
  double f_n = 0.0;
  Vec3 f_t = Vec3::Zero();
  if (gap < 0.0) {
    if (-gap > tally.worst.fraction * r) tally.worst = {-gap / r, static_cast<std::int64_t>(3 * i) + A};
    bool clamped = false;
    const double sqrt_m = std::sqrt(p.mass[i]);  // here only: most particles touch no wall
    const ContactConstants& c = w.c;
    f_n = kernels::normal_contact_force(c.k_n, c.eta_n_per_sqrt_m * sqrt_m, -gap, v_rn, clamped);
    tally.clamps += clamped;
    Vec3 s = Vec3::Zero();
    s[a1] = spring_1;
    s[a2] = spring_2;
    bool sliding = false;
    f_t = kernels::tangential_contact_force(s, n, v_rt, c.k_t, c.eta_t_per_sqrt_m * sqrt_m, c.mu, f_n,
                                            w.spring_dt, sliding);
    spring_1 = s[a1];
    spring_2 = s[a2];
    ++tally.contacts;
  }
  if constexpr (WallBridges) {
    if (bridged) {
      const BridgeForce bf = w.bridge.wall_force(r, gap, wall_volume, v_rn, v_rt, w.spring_dt, tally.bridges);
      f_n += bf.f_n;
      f_t += bf.f_t;
    }
  }
  if (floor) tally.floor_force += f_n;
  const Vec3 f_wall = -f_n * n + f_t;
  f += f_wall;
  tally.force += f_wall;
  t += r * n.cross(f_t);
}

// Particle i against the walls of the axes whose bit is set in `axes` (bit a: axis a), in
// the order x, y, z.
template <bool WallBridges>
inline __attribute__((always_inline)) void wall_contacts(ParticleStore& p, std::size_t i, std::int64_t axes,
                                                         const WallPass& w, WallTally& tally, Vec3& f,
                                                         Vec3& t) {
  const double r = p.radius[i];
  const Vec3 pos = p.position(i);
  const Vec3 v = p.velocity(i);
  const Vec3 omega = p.angular_velocity(i);
  double wall_volume = 0.0, wall_h_cr = 0.0;
  if constexpr (WallBridges) w.bridge.c.wall_geometry(r, wall_volume, wall_h_cr);
  if (axes & 1) wall_axis<0, WallBridges>(p, i, w, r, pos, v, omega, wall_volume, wall_h_cr, tally, f, t);
  if (axes & 2) wall_axis<1, WallBridges>(p, i, w, r, pos, v, omega, wall_volume, wall_h_cr, tally, f, t);
  if (axes & 4) wall_axis<2, WallBridges>(p, i, w, r, pos, v, omega, wall_volume, wall_h_cr, tally, f, t);
}

}  // namespace wetbed
