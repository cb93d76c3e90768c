#pragma once
// Uniform cells over the box, numbered slab by slab: slabs one cell thick across the axis
// with the most cells, in order along it, and within a slab the Morton order of the other
// two coordinates. Particles are binned by a counting sort (count -> scan -> place).
// Stored in this order (at each reorder), the particles of any index range fill a stack
// of slabs: the passes' threads, which own consecutive blocks of particles, then meet
// only across one plane, where the particles on either side are consecutive in memory
// (few cache lines cross between the cores, docs/performance.md), and each particle's
// partners lie within about a slab of it in memory. Per cell the grid keeps only its rank
// by place in a layout padded with one layer of ghost cells (rank -1) and its
// first particle (8 bytes; a bed's box has more cells than particles). Cells are at least
// as wide as the largest interaction distance, so every partner of a particle lies in the
// 27 cells around it.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/state/particle_store.hpp"

namespace wetbed {

class CellGrid {
 public:
  // Lay cells over [0, box] no narrower than min_width.
  void configure(const Vec3& box, double min_width);

  // Bin every particle (stable: within a cell, particles keep their index order).
  void bin(const ParticleStore& particles);

  // The cell (rank) of a point, clamped into the box, and its coordinates (the
  // cell's place along each axis).
  std::int32_t cell_of_point(double px, double py, double pz) const {
    const std::array<int, 3> c = coords_of_point(px, py, pz);
    return rank_of_padded_[padded(c[0], c[1], c[2])];
  }
  std::array<int, 3> coords_of_point(double px, double py, double pz) const;

  std::int32_t cell_count() const { return static_cast<std::int32_t>(cell_start_.size()) - 1; }
  std::array<int, 3> dims() const { return {n_[0], n_[1], n_[2]}; }
  Vec3 cell_size() const { return size_; }
  // Rank of cell (ix, iy, iz), or -1 outside the grid.
  std::int32_t rank(int ix, int iy, int iz) const {
    if (ix < 0 || iy < 0 || iz < 0 || ix >= n_[0] || iy >= n_[1] || iz >= n_[2]) return -1;
    return rank_of_padded_[padded(ix, iy, iz)];
  }
  // The neighbours of a cell that may rank above it: the offsets, in the padded layout, of
  // the 26 cells around it in the order dz, dy, dx = -1, 0, 1 (x fastest), but for those one
  // slab lower (which rank below every cell of its slab). With rank_near, no bounds tests.
  const std::vector<std::int32_t>& upper_neighbours() const { return upper_neighbours_; }
  // Cell (ix, iy, iz)'s place in the padded layout, and the rank at a place (-1 outside).
  std::int32_t padded_place(int ix, int iy, int iz) const {
    return static_cast<std::int32_t>(padded(ix, iy, iz));
  }
  std::int32_t rank_near(std::int32_t place) const {
    return rank_of_padded_[static_cast<std::size_t>(place)];
  }

  // Particles of cell `rank` are cell_particles()[cell_start(rank) .. cell_start(rank+1)).
  std::int32_t cell_start(std::int32_t rank) const { return cell_start_[rank]; }
  const std::vector<std::int32_t>& cell_particles() const { return cell_particles_; }
  // Bytes held by the grid's arrays (capacity).
  std::size_t memory_bytes() const {
    return (rank_of_padded_.capacity() + upper_neighbours_.capacity() + cell_start_.capacity() +
            cell_particles_.capacity()) *
           sizeof(std::int32_t);
  }

  // True when particle indices already run in cell order (cell_particles is 0, 1, 2...),
  // as after a reordering of the store by cell. Explicit state, never assumed.
  bool particles_sorted() const { return sorted_; }

 private:
  std::size_t padded(int ix, int iy, int iz) const {
    const std::size_t nx = static_cast<std::size_t>(n_[0]) + 2, ny = static_cast<std::size_t>(n_[1]) + 2;
    return (static_cast<std::size_t>(iz + 1) * ny + static_cast<std::size_t>(iy + 1)) * nx +
           static_cast<std::size_t>(ix + 1);
  }

  int n_[3] = {1, 1, 1};
  Vec3 size_ = Vec3::Ones();
  Vec3 inv_size_ = Vec3::Ones();
  std::vector<std::int32_t> rank_of_padded_;
  std::vector<std::int32_t> upper_neighbours_;
  std::vector<std::int32_t> cell_start_;
  std::vector<std::int32_t> cell_particles_;
  bool sorted_ = false;
};

}  // namespace wetbed
