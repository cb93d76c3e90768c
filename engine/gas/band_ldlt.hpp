#pragma once
// LDL^T of a symmetric positive definite band matrix, in place and without pivoting: the
// direct solver of the gas grid's systems, whose cells (x fastest, z slowest) put every
// neighbour within n_x n_y rows. Storage is the lower band by columns, entry (c + r, c)
// for r = 0..half_band at column(c)[r]; the factorisation overwrites it with D on r = 0
// and the unit lower factor L below. The band fills in completely, so a refill starts from
// clear(). Right-looking: each column's update of the columns after it is a run of
// contiguous subtractions, which GCC vectorises; one fixed order of operations, so the
// same matrix gives the same bits.
#include <cstddef>
#include <vector>

namespace wetbed {

class BandLdlt {
 public:
  void resize(int rows, int half_band);
  int rows() const { return rows_; }
  int half_band() const { return half_band_; }

  void clear();
  double* values() { return a_.data(); }  // column(0): every column after it in turn
  double* column(int c) { return a_.data() + static_cast<std::size_t>(c) * width(); }
  const double* column(int c) const { return a_.data() + static_cast<std::size_t>(c) * width(); }

  // Factorises in place; false (the factor unusable) at the first pivot that is not
  // positive and finite.
  bool factorise();
  // x = A^-1 x with the factorised matrix.
  void solve(double* x) const;

 private:
  std::size_t width() const { return static_cast<std::size_t>(half_band_) + 1; }
  // Rows below the diagonal of column c that lie in the band.
  int reach(int c) const { return half_band_ < rows_ - 1 - c ? half_band_ : rows_ - 1 - c; }

  int rows_ = 0, half_band_ = 0;
  std::vector<double> a_;
};

}  // namespace wetbed
