#include "engine/dem/packing.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/random.hpp"

namespace wetbed {

namespace {

void set_constants(const Scene& scene, ParticleStore& p) {
  const double r = 0.5 * scene.diameter;
  const double m = scene.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.id[i] = static_cast<std::int32_t>(i);
    p.radius[i] = r;
    p.mass[i] = m;
  }
}

int sites_along(double lo, double hi, double spacing) {
  if (hi < lo) return 0;
  return static_cast<int>(std::floor((hi - lo) / spacing * (1.0 + 1e-12))) + 1;
}

void place_lattice(const Scene& scene, ParticleStore& p) {
  const Packing& pk = scene.packing;
  const int nx = sites_along(pk.region_min.x(), pk.region_max.x(), pk.lattice_spacing);
  const int ny = sites_along(pk.region_min.y(), pk.region_max.y(), pk.lattice_spacing);
  std::size_t i = 0;
  for (int iz = 0; i < p.size(); ++iz)
    for (int iy = 0; iy < ny && i < p.size(); ++iy)
      for (int ix = 0; ix < nx && i < p.size(); ++ix, ++i)
        p.set_position(i, pk.region_min + pk.lattice_spacing * Vec3(ix, iy, iz));
}

// Random sequential insertion with a cell grid of the particle diameter for overlap
// checks: candidates uniform in the region, kept when they touch nobody.
void place_random(const Scene& scene, ParticleStore& p, Random& rng) {
  const Packing& pk = scene.packing;
  const double d = scene.diameter;
  const Vec3 extent = pk.region_max - pk.region_min;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::floor(extent[a] / d)));
  const Vec3 cell(extent.x() / n[0], extent.y() / n[1], extent.z() / n[2]);
  std::vector<std::vector<std::int32_t>> cells(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  auto cell_index = [&](const Vec3& q, int c[3]) {
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>((q[a] - pk.region_min[a]) / cell[a]), 0, n[a] - 1);
  };
  const std::size_t max_attempts = 2000 * p.size() + 100000;
  std::size_t attempts = 0;
  for (std::size_t i = 0; i < p.size();) {
    if (++attempts > max_attempts)
      throw PackingError("particles.count", "random insertion placed only " + std::to_string(i) + " of " +
                                                std::to_string(p.size()) +
                                                " particles; enlarge packing.region or use fewer particles");
    const Vec3 q(rng.uniform(pk.region_min.x(), pk.region_max.x()),
                 rng.uniform(pk.region_min.y(), pk.region_max.y()),
                 rng.uniform(pk.region_min.z(), pk.region_max.z()));
    int c[3];
    cell_index(q, c);
    bool free = true;
    for (int dz = -1; dz <= 1 && free; ++dz)
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dx = -1; dx <= 1 && free; ++dx) {
          const int cx = c[0] + dx, cy = c[1] + dy, cz = c[2] + dz;
          if (cx < 0 || cy < 0 || cz < 0 || cx >= n[0] || cy >= n[1] || cz >= n[2]) continue;
          for (const std::int32_t j : cells[(static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx])
            if ((p.position(j) - q).squaredNorm() < d * d) {
              free = false;
              break;
            }
        }
    if (!free) continue;
    p.set_position(i, q);
    cells[(static_cast<std::size_t>(c[2]) * n[1] + c[1]) * n[0] + c[0]].push_back(
        static_cast<std::int32_t>(i));
    ++i;
  }
}

}  // namespace

std::size_t lattice_site_count(const Scene& scene) {
  const Packing& pk = scene.packing;
  std::size_t total = 1;
  for (int a = 0; a < 3; ++a)
    total *= static_cast<std::size_t>(sites_along(pk.region_min[a], pk.region_max[a], pk.lattice_spacing));
  return total;
}

void place_particles(const Scene& scene, ParticleStore& p) {
  p.resize(static_cast<std::size_t>(scene.particle_count));
  set_constants(scene, p);
  Random rng(scene.packing.seed);
  if (scene.packing.method == PackingMethod::File)
    throw PackingError("packing.method",
                       "a snapshot file is loaded by the case runner "
                       "(io/initial_state), not by the engine");
  if (scene.packing.method == PackingMethod::Lattice) {
    if (lattice_site_count(scene) < p.size())
      throw PackingError("particles.count", "the lattice in packing.region holds only " +
                                                std::to_string(lattice_site_count(scene)) + " sites");
    place_lattice(scene, p);
  } else {
    place_random(scene, p, rng);
  }
  const double s = scene.packing.initial_speed;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.set_velocity(i, Vec3(rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)));
  p.rebuild_id_index();
}

ParticleStore particles_at(const Scene& scene, const std::vector<Vec3>& positions,
                           const std::vector<Vec3>& velocities) {
  ParticleStore p;
  p.resize(positions.size());
  set_constants(scene, p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.set_position(i, positions[i]);
    p.set_velocity(i, i < velocities.size() ? velocities[i] : Vec3::Zero());
  }
  p.rebuild_id_index();
  return p;
}

}  // namespace wetbed
