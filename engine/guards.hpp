#pragma once
// The guards of a step: each throws SimulationError (engine/errors.hpp) naming the step,
// the particle, pair or cell, and what to change, instead of letting a run go on with
// nonsense.
#include <cstdint>
#include <vector>

#include "engine/dem/pair_list.hpp"
#include "engine/dem/wall_contact.hpp"
#include "engine/gas/gas_solver.hpp"
#include "engine/state/particle_store.hpp"

namespace wetbed {

// Every particle inside the box [0, box] with a finite position and velocity.
void check_inside_box(const ParticleStore& p, const Vec3& box, std::int64_t step);

// No overlap beyond `limit` (a fraction of the smaller radius; <= 0: no guard), given the
// worst of each pair block and particle block of the last force passes.
void check_overlap_limit(const std::vector<WorstOverlap>& pair_blocks,
                         const std::vector<WorstOverlap>& wall_blocks, double limit, const ParticleStore& p,
                         const PairList& pairs, std::int64_t step);

// Every gas pressure, void fraction and face velocity finite.
void check_gas_fields(const GasSolver& g, std::int64_t step);

}  // namespace wetbed
