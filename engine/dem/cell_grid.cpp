#include "engine/dem/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "kernels/morton.hpp"

namespace wetbed {

void CellGrid::configure(const Vec3& box, double min_width) {
  for (int a = 0; a < 3; ++a) {
    n_[a] = std::max(1, static_cast<int>(std::floor(box[a] / min_width)));
    size_[a] = box[a] / n_[a];
    inv_size_[a] = 1.0 / size_[a];
  }
  const int total = n_[0] * n_[1] * n_[2];
  std::vector<std::uint64_t> code(total);
  std::vector<std::int32_t> by_code(total);
  // Slabs one cell thick across the axis with the most cells, in order along it; within
  // a slab, the Morton order of the other two coordinates (21 bits each).
  const int slab = static_cast<int>(std::max_element(n_, n_ + 3) - n_);
  const int u = (slab + 1) % 3, v = (slab + 2) % 3;
  for (int iz = 0; iz < n_[2]; ++iz)
    for (int iy = 0; iy < n_[1]; ++iy)
      for (int ix = 0; ix < n_[0]; ++ix) {
        const int lin = (iz * n_[1] + iy) * n_[0] + ix;
        const int c[3] = {ix, iy, iz};
        code[lin] =
            (static_cast<std::uint64_t>(c[slab]) << 42) |
            kernels::morton_code(static_cast<std::uint32_t>(c[u]), static_cast<std::uint32_t>(c[v]), 0);
      }
  std::iota(by_code.begin(), by_code.end(), 0);
  std::sort(by_code.begin(), by_code.end(),
            [&](std::int32_t a, std::int32_t b) { return code[a] < code[b]; });
  rank_of_padded_.assign(static_cast<std::size_t>(n_[0] + 2) * (n_[1] + 2) * (n_[2] + 2), -1);
  for (int r = 0; r < total; ++r) {
    const int lin = by_code[r];
    rank_of_padded_[padded(lin % n_[0], lin / n_[0] % n_[1], lin / (n_[0] * n_[1]))] = r;
  }
  upper_neighbours_.clear();
  const auto centre = static_cast<std::int32_t>(padded(0, 0, 0));
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int d[3] = {dx, dy, dz};
        if ((dx == 0 && dy == 0 && dz == 0) || d[slab] < 0) continue;
        upper_neighbours_.push_back(static_cast<std::int32_t>(padded(dx, dy, dz)) - centre);
      }
  cell_start_.assign(total + 1, 0);
  sorted_ = false;
}

std::array<int, 3> CellGrid::coords_of_point(double px, double py, double pz) const {
  const double p[3] = {px, py, pz};
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a)
    c[a] = std::clamp(static_cast<int>(std::floor(p[a] * inv_size_[a])), 0, n_[a] - 1);
  return c;
}

void CellGrid::bin(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  // cell_start_[c] counts cell c, then (scanned) holds its end; placing the particles
  // from the last, each at --cell_start_[c], leaves the starts, in index order within a
  // cell, with neither a cursor nor a cell-per-particle array (the cell is recomputed).
  auto cell = [&](std::size_t i) { return cell_of_point(particles.x[i], particles.y[i], particles.z[i]); };
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell(i)];
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  cell_particles_.resize(n);
  sorted_ = true;
  for (std::size_t i = n; i-- > 0;) {
    const std::int32_t pos = --cell_start_[cell(i)];
    cell_particles_[pos] = static_cast<std::int32_t>(i);
    sorted_ = sorted_ && pos == static_cast<std::int32_t>(i);
  }
}

}  // namespace wetbed
