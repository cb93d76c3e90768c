#pragma once
// The staggered (MAC) grid of the gas (MODEL.md 3): pressure and void fraction at cell
// centres, velocity component a on the faces normal to axis a. Cells are uniform along
// each axis and span the box. Index helpers only; the fields live in GasSolver.
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "kernels/vec.hpp"

namespace wetbed {

struct GasGrid {
  std::array<int, 3> n{0, 0, 0};     // cells per axis
  std::array<double, 3> h{0, 0, 0};  // cell size per axis, m

  GasGrid() = default;
  GasGrid(const Vec3& box, const int cells[3]) {
    for (int a = 0; a < 3; ++a) {
      n[a] = cells[a];
      h[a] = box[a] / cells[a];
    }
  }

  int cell_count() const { return n[0] * n[1] * n[2]; }
  double cell_volume() const { return h[0] * h[1] * h[2]; }
  int cell(int i, int j, int k) const { return i + n[0] * (j + n[1] * k); }

  // Faces of component a: n + 1 along a, n along the others.
  std::array<int, 3> face_dims(int a) const {
    std::array<int, 3> d = n;
    ++d[a];
    return d;
  }
  int face_count(int a) const {
    const auto d = face_dims(a);
    return d[0] * d[1] * d[2];
  }
  // Flat-index steps of one along each axis: of component a's faces, of the cells.
  std::array<int, 3> face_strides(int a) const {
    const auto d = face_dims(a);
    return {1, d[0], d[0] * d[1]};
  }
  std::array<int, 3> cell_strides() const { return {1, n[0], n[0] * n[1]}; }
  int face(int a, int i, int j, int k) const {
    const auto d = face_dims(a);
    return i + d[0] * (j + d[1] * k);
  }

  // Faces of component a whose velocity is an unknown, by index along a: the side walls
  // (x, y) and the inlet (z = 0) are fixed; the outlet face (z = top) is free.
  int first_free(int) const { return 1; }
  int last_free(int a) const { return a == 2 ? n[2] : n[a] - 1; }
  bool free_face(int a, int m) const { return m >= first_free(a) && m <= last_free(a); }
  // f(idx, flat) over every cell, or every face of component a, in storage order (x fastest).
  template <class F>
  void for_each_cell(F&& f) const {
    for_each_index(n, f);
  }
  template <class F>
  void for_each_face(int a, F&& f) const {
    for_each_index(face_dims(a), f);
  }

  // The cell pairs of the 7-point stencil: (c, its neighbour up x, y, z), by cell in
  // storage order (the pattern of the pressure matrix).
  std::vector<std::pair<int, int>> cell_edges() const {
    std::vector<std::pair<int, int>> edges;
    for_each_cell([&](const std::array<int, 3>& idx, int c) {
      for (int a = 0; a < 3; ++a) {
        std::array<int, 3> nb = idx;
        if (++nb[a] < n[a]) edges.emplace_back(c, cell(nb[0], nb[1], nb[2]));
      }
    });
    return edges;
  }

  // Control volume of a face (the half cell of the outlet face), m^3.
  double face_volume(int a, int m) const {
    return (a == 2 && m == n[2]) ? 0.5 * cell_volume() : cell_volume();
  }

 private:
  template <class F>
  static void for_each_index(const std::array<int, 3>& d, F& f) {
    int flat = 0;
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) f(std::array<int, 3>{i, j, k}, flat++);
  }
};

}  // namespace wetbed
