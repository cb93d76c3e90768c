#pragma once
// The bridge law of equal spheres as a table in the gap H (case key liquid.bridge_table):
// the capillary force and the tangential lubrication coefficient, the two terms of
// kernels/bridge.hpp that cost roots, a sine and a logarithm, as piecewise polynomials
// over (H_min, H_cr]. One table per scene and kind (pair, wall), built from the formulas
// and checked against them at construction: every piece is refined until its relative
// error, sampled between its nodes, is below `tolerance` (the test sweeps it densely).
// The normal lubrication coefficient, one division, stays the formula.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace wetbed {

class BridgeTable {
 public:
  static constexpr int degree = 5;
  static constexpr double tolerance = 1e-10;  // relative, of both terms, at construction

  BridgeTable() = default;
  // f_cap(H) and c_t(H) over [h0, h1]; empty() when no table within `max_pieces` meets
  // the tolerance (the callers then use the formulas).
  BridgeTable(double h0, double h1, const std::function<double(double)>& capillary,
              const std::function<double(double)>& tangential, std::size_t max_pieces = 4096);

  bool empty() const { return pieces_.empty(); }
  std::size_t pieces() const { return pieces_.size(); }
  double lower() const { return h0_; }
  double upper() const { return h1_; }
  // Whether h lies in the table's range.
  bool covers(double h) const { return h >= h0_ && h <= h1_ && !pieces_.empty(); }

  // The two terms at h (covers(h) holds).
  void eval(double h, double& capillary, double& tangential) const {
    const double s = (h - h0_) * inv_width_;
    std::size_t k = static_cast<std::size_t>(s);
    if (k >= pieces_.size()) k = pieces_.size() - 1;
    const double x = 2.0 * (s - static_cast<double>(k)) - 1.0;  // [-1, 1] across the piece
    const Piece& p = pieces_[k];
    double f = p.capillary[degree], t = p.tangential[degree];
    for (int j = degree - 1; j >= 0; --j) {
      f = f * x + p.capillary[j];
      t = t * x + p.tangential[j];
    }
    capillary = f;
    tangential = t;
  }

  // The largest relative error of either term found by the construction's check.
  double checked_error() const { return checked_error_; }

 private:
  struct Piece {
    std::array<double, degree + 1> capillary{}, tangential{};  // monomials in x
  };
  bool build(std::size_t n, const std::function<double(double)>& capillary,
             const std::function<double(double)>& tangential);

  double h0_ = 0.0, h1_ = -1.0, inv_width_ = 0.0, checked_error_ = 0.0;
  std::vector<Piece> pieces_;
};

}  // namespace wetbed
