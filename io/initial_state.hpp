#pragma once
// Particles from a snapshot of an earlier run (packing.method = "file"): positions,
// velocities and angular velocities of one frame of <run>.h5, rows in id order. This is
// how every case starts from the same settled bed. Contact spring history and liquid
// bridges are not in a snapshot; they re-form within the first steps.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "engine/scene.hpp"
#include "engine/state/particle_store.hpp"

namespace wetbed::io {

struct SnapshotShape {
  std::int64_t frames = 0, particles = 0;
};

// The number of frames and particles in a run file; throws std::runtime_error with the
// reason when it is not a wetbed run file.
SnapshotShape snapshot_shape(const std::string& path);

// The particles of scene.packing.snapshot of scene.packing.file, with the scene's sizes
// and densities; checks count and radii against the scene.
ParticleStore load_initial_state(const Scene& scene);

}  // namespace wetbed::io
