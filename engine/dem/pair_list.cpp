#include "engine/dem/pair_list.hpp"

#include <algorithm>
#include <numeric>

#include "engine/parallel.hpp"

namespace wetbed {

namespace {
constexpr std::size_t particles_per_block = 256;

bool within_reach(const ParticleStore& p, std::size_t i, std::size_t j, double reach) {
  const double dx = p.x[j] - p.x[i];
  const double dy = p.y[j] - p.y[i];
  const double dz = p.z[j] - p.z[i];
  const double cut = p.radius[i] + p.radius[j] + reach;
  return dx * dx + dy * dy + dz * dz < cut * cut;
}

// The cells a particle of cell c searches, in order, as ranges of the grid's particles: its
// own, then the neighbour cells of higher rank that hold particles (each pair of
// neighbouring cells is visited from one side only). Their count, and in `candidates` how
// many particles they hold.
struct SearchCell {
  std::int32_t begin, end;
};
int search_cells(const CellGrid& grid, const std::array<int, 3>& c, SearchCell (&cells)[27],
                 std::size_t& candidates) {
  int cell_n = 0;
  const std::int32_t place = grid.padded_place(c[0], c[1], c[2]);
  const std::int32_t own = grid.rank_near(place);
  cells[cell_n++] = {grid.cell_start(own), grid.cell_start(own + 1)};
  candidates = static_cast<std::size_t>(cells[0].end - cells[0].begin);
  // In the order of the 27 cells around (dz, dy, dx = -1, 0, 1), without those one slab
  // lower, which rank below the own cell.
  for (const std::int32_t offset : grid.upper_neighbours()) {
    const std::int32_t cell = grid.rank_near(place + offset);
    if (cell <= own) continue;  // outside (-1), or visited from there
    const std::int32_t begin = grid.cell_start(cell), end = grid.cell_start(cell + 1);
    if (begin == end) continue;
    cells[cell_n++] = {begin, end};
    candidates += static_cast<std::size_t>(end - begin);
  }
  return cell_n;
}
// The blocks' partners (pass 1 of build_pair_list, their counts in offset[i + 1]) placed
// in the list: the counts scanned to starts, then each block copied into place in
// parallel, with the first members (index_first_members' loop, in this pass over the
// pairs rather than one more).
void place_partners(std::size_t n, const PairListWorkspace& work, PairList& list) {
  std::partial_sum(list.offset.begin(), list.offset.end(), list.offset.begin());
  const auto total = static_cast<std::size_t>(list.offset[n]);
  list.second.resize(total);
  list.first.resize(total);
  for_each_block(n, particles_per_block, [&](std::size_t begin, std::size_t end, std::size_t b) {
    const std::vector<std::int32_t>& partners = work.block_partners[b];
    std::size_t src = 0;
    for (std::size_t i = begin; i < end; ++i)
      for (std::int32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
        list.second[k] = partners[src++];
        list.first[k] = static_cast<std::int32_t>(i);
      }
  });
}
}  // namespace

void index_first_members(PairList& list) {
  list.first.resize(list.size());
  const std::size_t n = list.offset.empty() ? 0 : list.offset.size() - 1;
  for_each_block(n, particles_per_block, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i)
      for (std::int32_t k = list.offset[i]; k < list.offset[i + 1]; ++k)
        list.first[k] = static_cast<std::int32_t>(i);
  });
}

void index_second_members(std::size_t n, PairList& list) {
  // Counts, scanned to ends, then each pair placed from the last at --end: the starts
  // remain, pairs ascending within a particle, and no cursor array is allocated.
  list.rev_offset.assign(n + 1, 0);
  for (const std::int32_t j : list.second) ++list.rev_offset[j];
  std::partial_sum(list.rev_offset.begin(), list.rev_offset.end(), list.rev_offset.begin());
  list.rev_pair.resize(list.size());
  for (std::size_t k = list.size(); k-- > 0;)
    list.rev_pair[--list.rev_offset[list.second[k]]] = static_cast<std::int32_t>(k);
}

void build_pair_list(const ParticleStore& particles, const CellGrid& grid, double reach, PairList& list,
                     PairListWorkspace& work) {
  const std::size_t n = particles.size();
  const std::size_t nb = block_count(n, particles_per_block);
  work.block_partners.resize(nb);
  list.offset.assign(n + 1, 0);  // pass 1 counts particle i's partners in offset[i + 1]
  const auto& members = grid.cell_particles();

  // Pass 1 (parallel): each block collects its particles' partners, in a fixed order:
  // the later particles of its own cell, then every particle of the neighbour cells of
  // higher rank (each pair of neighbouring cells is visited from one side only).
  // Particles are stored in cell order at each reorder, so the first member is mostly the
  // one earlier in memory, as the force passes like it.
  for_each_block(n, particles_per_block, [&](std::size_t begin, std::size_t end, std::size_t b) {
    std::vector<std::int32_t>& out = work.block_partners[b];
    out.clear();
    // Raw pointers: the writes to `out` would otherwise make the compiler reload every
    // array's address at each candidate.
    const double* __restrict x = particles.x.data();
    const double* __restrict y = particles.y.data();
    const double* __restrict z = particles.z.data();
    const double* __restrict radius = particles.radius.data();
    const std::int32_t* __restrict member = members.data();
    // The search cells of the last particle's cell: consecutive particles mostly share one
    // (the store is in cell order after a reorder).
    SearchCell cells[27] = {};
    int cell_n = 0;
    std::size_t candidates = 0;
    std::array<int, 3> cell_of_last = {-1, -1, -1};
    for (std::size_t i = begin; i < end; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i], ri = radius[i];
      const std::array<int, 3> c = grid.coords_of_point(xi, yi, zi);
      if (c != cell_of_last) {
        cell_n = search_cells(grid, c, cells, candidates);
        cell_of_last = c;
      }
      // The partners are found into a buffer with room for every candidate: on the stack
      // (the usual case; then appended, so that `out` grows by what is found, as the
      // memory budget counts it) or, for a crowd of small spheres, at the end of `out`.
      constexpr std::size_t stack_room = 512;
      std::int32_t on_stack[stack_room];
      const bool crowded = candidates > stack_room;
      const std::size_t base = out.size();
      if (crowded) out.resize(base + candidates);
      std::int32_t* const found_at = crowded ? out.data() + base : on_stack;
      std::int32_t found = 0;
      // Each candidate is written at the next place and kept only when within reach (no
      // branch on the test; the same test, in the same operations, as within_reach).
      auto scan = [&](const SearchCell& s, bool own_cell) __attribute__((always_inline)) {
        const std::int32_t m_end = s.end;
        for (std::int32_t m = s.begin; m < m_end; ++m) {
          const std::int32_t j = member[m];
          const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
          const double cut = ri + radius[j] + reach;
          const bool keep =
              (dx * dx + dy * dy + dz * dz < cut * cut) & (!own_cell | (static_cast<std::size_t>(j) > i));
          found_at[found] = j;
          found += keep;
        }
      };
      scan(cells[0], true);
      for (int q = 1; q < cell_n; ++q) scan(cells[q], false);
      if (crowded) out.resize(base + static_cast<std::size_t>(found));
      else out.insert(out.end(), on_stack, on_stack + found);
      list.offset[i + 1] = found;
    }
  });

  place_partners(n, work, list);
  index_second_members(n, list);
}

void build_pair_list_brute_force(const ParticleStore& particles, double reach, PairList& list) {
  const std::size_t n = particles.size();
  list.second.clear();
  list.offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!within_reach(particles, i, j, reach)) continue;
      list.second.push_back(static_cast<std::int32_t>(j));
    }
    list.offset[i + 1] = static_cast<std::int32_t>(list.second.size());
  }
  index_second_members(n, list);
  index_first_members(list);
}

}  // namespace wetbed
