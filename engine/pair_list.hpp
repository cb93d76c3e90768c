#pragma once
// The half pair list: every pair of particles whose surfaces are closer than `reach`
// (contact, plus any bridge rupture distance, plus the skin), once. The first member is
// the one in the cell of lower Morton rank, or in one cell the lower index; between
// reorders either member may have the lower index. Pairs of particle i as the first
// member are contiguous and in i's search order; a reverse index lists, per particle, the
// pairs in which it is second.
// Both orders are fixed by the positions alone, which makes the force gather
// deterministic.
#include <cstdint>
#include <vector>

#include "engine/aligned.hpp"
#include "engine/cell_grid.hpp"
#include "engine/particle_store.hpp"

namespace wetbed {

// The force of one pair on its first member, and n x F_t (the torque on member k is
// R_k n x F_t for both members); one per listed pair, written by the pair pass.
struct PairForce {
  double fx, fy, fz, tx, ty, tz;
};

struct PairList {
  AlignedVector<std::int32_t> first, second;
  std::vector<std::int32_t> offset;      // pairs with first == i: [offset[i], offset[i+1])
  std::vector<std::int32_t> rev_offset;  // pairs with second == i: rev_pair[rev_offset[i]..]
  std::vector<std::int32_t> rev_pair;

  std::size_t size() const { return first.size(); }
};

// Scratch that survives between builds so that rebuilding does not allocate.
struct PairListWorkspace {
  std::vector<std::vector<std::int32_t>> block_partners;
  std::vector<std::int32_t> counts;
};

// Cell-list build. `grid` must be binned for the current positions and its cells at
// least 2 R_max + reach wide.
void build_pair_list(const ParticleStore& particles, const CellGrid& grid, double reach,
                     PairList& list, PairListWorkspace& work);

// O(N^2) reference build with the same inclusion rule, pairs as (i, j), i < j, ordered by
// i, then j. A test oracle (compared as a set of unordered pairs).
void build_pair_list_brute_force(const ParticleStore& particles, double reach,
                                 PairList& list);

// Fill the reverse index from first/second (used by both builds).
void index_second_members(std::size_t particle_count, PairList& list);

}  // namespace wetbed
