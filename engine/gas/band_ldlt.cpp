#include "engine/gas/band_ldlt.hpp"

#include <algorithm>
#include <cmath>

namespace wetbed {

void BandLdlt::resize(int rows, int half_band) {
  rows_ = rows;
  half_band_ = half_band;
  a_.assign(static_cast<std::size_t>(rows) * width(), 0.0);
}

void BandLdlt::clear() { std::fill(a_.begin(), a_.end(), 0.0); }

bool BandLdlt::factorise() {
  for (int j = 0; j < rows_; ++j) {
    double* col = column(j);
    const double d = col[0];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double inv = 1.0 / d;
    const int m = reach(j);
    // A(j+i+s, j+i) -= A(j+i+s, j) A(j+i, j) / d for the band's rows below j.
    for (int i = 1; i <= m; ++i) {
      const double f = col[i] * inv;
      double* target = column(j + i);
      const double* source = col + i;
      const int len = m - i + 1;
      for (int s = 0; s < len; ++s) target[s] -= source[s] * f;
    }
    for (int i = 1; i <= m; ++i) col[i] *= inv;
  }
  return true;
}

void BandLdlt::solve(double* x) const {
  // L y = b, then D z = y, then L^T x = z; each update subtracts one column's products.
  for (int j = 0; j < rows_; ++j) {
    const double* col = column(j);
    const double xj = x[j];
    const int m = reach(j);
    double* below = x + j;
    for (int i = 1; i <= m; ++i) below[i] -= col[i] * xj;
  }
  for (int j = 0; j < rows_; ++j) x[j] /= column(j)[0];
  for (int j = rows_ - 1; j >= 0; --j) {
    const double* col = column(j);
    const int m = reach(j);
    const double* below = x + j;
    // Four partial sums (i mod 4), so that the products do not wait on one another.
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 1;
    for (; i + 3 <= m; i += 4)
      for (int k = 0; k < 4; ++k) s[k] += col[i + k] * below[i + k];
    for (int k = 0; i <= m; ++i, ++k) s[k] += col[i] * below[i];
    x[j] -= (s[0] + s[1]) + (s[2] + s[3]);
  }
}

}  // namespace wetbed
