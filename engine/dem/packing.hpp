#pragma once
// Initial placement of the particles of a scene (positions, velocities, ids).
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "engine/state/particle_store.hpp"

namespace wetbed {

// Raised when the particles cannot be placed as asked (names the case key at fault).
class PackingError : public std::runtime_error {
 public:
  PackingError(std::string key, const std::string& reason)
      : std::runtime_error(reason), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// The densest random (sequential, non-overlapping) insertion we attempt: a random
// sequential packing jams near a solid fraction of 0.38; past about 0.30 insertion slows
// sharply. Used to refuse impossible cases up front.
inline constexpr double max_random_insertion_fraction = 0.30;

// Number of sites of the simple cubic lattice that fits the packing region.
std::size_t lattice_site_count(const Scene& scene);

// Fill `particles` (resized to scene.particle_count) with ids 0..n-1, radius, mass,
// inertia, positions and initial velocities per scene.packing.
void place_particles(const Scene& scene, ParticleStore& particles);

// Particles of the scene's size and density at given positions and velocities (ids in
// the given order); for tests, benchmarks and restarts.
ParticleStore particles_at(const Scene& scene, const std::vector<Vec3>& positions,
                           const std::vector<Vec3>& velocities);

}  // namespace wetbed
