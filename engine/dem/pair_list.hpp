#pragma once
// The half pair list: every pair of particles whose surfaces are closer than `reach`
// (contact, plus any bridge rupture distance, plus the skin), once. The first member is
// the one in the cell of lower rank (engine/dem/cell_grid.hpp), or in one cell the lower
// index; between reorders either member may have the lower index. Pairs of particle i as the first
// member are contiguous and in i's search order: the list stores the second members,
// where each particle's pairs start, and each pair's first member (4 bytes a pair, a
// stream the pair pass reads instead of walking the starts); a reverse index lists, per
// particle, the pairs in which it is second.
// Both orders are fixed by the positions alone, which makes the force gather
// deterministic.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <vector>

#include "engine/aligned.hpp"
#include "engine/dem/cell_grid.hpp"
#include "engine/state/particle_store.hpp"

namespace wetbed {

// The force of one pair on its first member, and n x F_t (the torque on member k is
// R_k n x F_t for both members); one per listed pair, written by the pair pass from the
// law's doubles and summed by the gather into doubles. Stored in single precision (24 B
// instead of 48): on a bed of 1e6 particles these records are the largest array the step
// streams, and the gather's reverse loop reads them out of order. Each member receives the
// same rounded value with opposite signs, so momentum stays exactly conserved; the
// rounding (relative 6e-8 per pair and step) is far below the time step's error
// (docs/performance.md).
struct PairForce {
  float fx, fy, fz, tx, ty, tz;
  PairForce() = default;
  constexpr PairForce(double f_x, double f_y, double f_z, double t_x, double t_y, double t_z)
      : fx(static_cast<float>(f_x)),
        fy(static_cast<float>(f_y)),
        fz(static_cast<float>(f_z)),
        tx(static_cast<float>(t_x)),
        ty(static_cast<float>(t_y)),
        tz(static_cast<float>(t_z)) {}
};

struct PairList {
  AlignedVector<std::int32_t> second;
  std::vector<std::int32_t> offset;      // pairs with first == i: [offset[i], offset[i+1])
  std::vector<std::int32_t> rev_offset;  // pairs with second == i: rev_pair[rev_offset[i]..]
  std::vector<std::int32_t> rev_pair;
  AlignedVector<std::int32_t> first;  // pair k's first member (index_first_members)

  std::size_t size() const { return second.size(); }
  // f(k, i, j) for every pair k = (i, j), in list order.
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t i = 0; i + 1 < offset.size(); ++i)
      for (auto k = static_cast<std::size_t>(offset[i]); k < static_cast<std::size_t>(offset[i + 1]); ++k)
        f(k, static_cast<std::int32_t>(i), second[k]);
  }
};

// Scratch that survives between builds so that rebuilding does not allocate.
struct PairListWorkspace {
  std::vector<std::vector<std::int32_t>> block_partners;
};

// Cell-list build. `grid` must be binned for the current positions and its cells at
// least 2 R_max + reach wide.
void build_pair_list(const ParticleStore& particles, const CellGrid& grid, double reach, PairList& list,
                     PairListWorkspace& work);

// O(N^2) reference build with the same inclusion rule, pairs as (i, j), i < j, ordered by
// i, then j. A test oracle (compared as a set of unordered pairs).
void build_pair_list_brute_force(const ParticleStore& particles, double reach, PairList& list);

// Fill the reverse index from offset/second (used by both builds).
void index_second_members(std::size_t particle_count, PairList& list);
// Fill `first` from offset (the brute-force build, a list restored or made by hand;
// build_pair_list fills it as it places the second members).
void index_first_members(PairList& list);

}  // namespace wetbed
