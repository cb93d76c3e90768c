#pragma once
// The drift of one particle, x += dt v, and the two checks that follow it: the largest
// squared displacement since the last neighbour build and whether a particle left the box.
// Kick-drift and the gather that runs the next step's kick-drift ahead (Simulation::advance)
// share it, so that both do the same operations and give the same bits.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace wetbed {

// Per lane (a particle's place in a chunk of `width`), the running maximum and flag; the
// maximum is exact in any order of particles, so lanes and chunks may be cut any way.
struct DriftLanes {
  static constexpr std::size_t width = 64;
  alignas(64) double d2[width] = {};
  alignas(64) std::int64_t out[width] = {};  // as wide as a double: one vector shape

  double max_d2() const { return *std::max_element(d2, d2 + width); }
  bool outside() const {
    std::int64_t o = 0;
    for (const std::int64_t v : out) o |= v;
    return o != 0;
  }
};

// Drifts one particle (x, y, z: its coordinates) and adds it to lane c; box lx * ly * lz.
// Written so that NaN counts as outside and never as the largest displacement.
__attribute__((always_inline)) inline void drift_particle(double& x, double& y, double& z, double vx,
                                                          double vy, double vz, double x_ref, double y_ref,
                                                          double z_ref, double dt, double lx, double ly,
                                                          double lz, DriftLanes& lanes, std::size_t c) {
  const double xi = x + dt * vx, yi = y + dt * vy, zi = z + dt * vz;
  x = xi;
  y = yi;
  z = zi;
  const double dx = xi - x_ref, dy = yi - y_ref, dz = zi - z_ref;
  const double d2 = dx * dx + dy * dy + dz * dz;
  lanes.d2[c] = d2 > lanes.d2[c] ? d2 : lanes.d2[c];
  const bool inside = (xi >= 0.0) & (xi <= lx) & (yi >= 0.0) & (yi <= ly) & (zi >= 0.0) & (zi <= lz);
  lanes.out[c] |= static_cast<std::int64_t>(!inside);
}

}  // namespace wetbed
