#pragma once
// Cloud-in-cell (trilinear) weights along one axis, shared by deposition (particles ->
// grid) and interpolation (grid -> particles) so that the pair conserves what it moves
// (MODEL.md 4). Grid values sit at x_m = (m + offset) h; only m in [lo, hi] hold values
// (cell centres: offset 1/2, [0, n-1]; faces of the axis: offset 0, the faces that are
// unknowns). The weight of a point beyond the range is folded back onto the last valid
// point, so the weights always sum to 1.
#include <algorithm>
#include <cmath>

namespace wetbed::kernels {

struct AxisWeights {
  int m0, m1;
  double w0, w1;
};

// x in units of the spacing: x_over_h = x / h.
inline AxisWeights axis_weights(double x_over_h, double offset, int lo, int hi) {
  // Clamped first so that the integer conversion is safe for any input (NaN goes low).
  double s = x_over_h - offset;
  if (!(s >= lo - 1.0)) s = lo - 1.0;
  if (s > hi + 1.0) s = hi + 1.0;
  const double m = std::floor(s);
  const double f = s - m;
  const int mi = static_cast<int>(m);
  return {std::clamp(mi, lo, hi), std::clamp(mi + 1, lo, hi), 1.0 - f, f};
}

// All the weight on the point nearest x (the centroid method for cells).
inline AxisWeights nearest_weights(double x_over_h, double offset, int lo, int hi) {
  double s = x_over_h - offset + 0.5;
  if (!(s >= lo - 1.0)) s = lo - 1.0;
  if (s > hi + 1.0) s = hi + 1.0;
  const int c = std::clamp(static_cast<int>(std::floor(s)), lo, hi);
  return {c, c, 1.0, 0.0};
}

}  // namespace wetbed::kernels
