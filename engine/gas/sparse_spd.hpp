#pragma once
// A symmetric positive definite sparse system whose pattern is fixed (a stencil on the gas
// grid) and whose values are refilled every gas step: diagonal entries plus one
// coefficient per edge (r, c), entering as -coef at (r, c) and (c, r). The pattern is
// assembled once; refills write the value array in place. Solved directly by LDL^T (a band
// factorisation when the pattern's band is narrow, as the gas grid's is; Eigen's sparse
// one otherwise) or iteratively by Eigen's Jacobi-preconditioned conjugate gradients.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "engine/gas/band_ldlt.hpp"

namespace wetbed {

struct LinearSolveStats {
  int iterations = 0;     // 0 for a direct solve
  double residual = 0.0;  // |b - A x| / |b| after the solve
};

class SparseSpd {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  using Vector = Eigen::VectorXd;

  // rows unknowns, edges (r, c) with r != c. direct: LDL^T (as a band where every edge is
  // within max_half_band rows, unless band_if_narrow is false), else CG with the diagonal
  // (Jacobi) preconditioner.
  void set_pattern(int rows, std::vector<std::pair<int, int>> edges, bool direct, bool band_if_narrow = true);

  int rows() const { return rows_; }
  std::size_t edge_count() const { return edges_.size(); }
  // Refill: diag[r] and coef[e] for edge e (in the order given to set_pattern).
  std::vector<double>& diag() { return diag_; }
  std::vector<double>& coef() { return coef_; }

  // Writes the refilled values into the matrix and solves A x = b (x holds the initial
  // guess for the iterative solvers). Returns false if the solver failed.
  bool solve(const Vector& b, Vector& x, double tolerance, int max_iterations, LinearSolveStats& stats);
  // The same in two parts, so that the matrix can be prepared while b is still being made:
  // factorise() refills and factorises (LDL^T) or sets up the preconditioner (CG); returns
  // false if the factorisation failed. solve_factorised() then solves with it (nothing may
  // refill the values in between); the two give the bits of solve().
  bool factorise();
  bool solve_factorised(const Vector& b, Vector& x, double tolerance, int max_iterations,
                        LinearSolveStats& stats);

  const Matrix& matrix() const { return a_; }
  // Whether the direct solve is the band factorisation (edges within max_half_band rows).
  bool banded() const { return banded_; }
  // The widest band factorised as a band: up to it, the band LDL^T beats Eigen's sparse
  // one (AMD ordering) on the gas grid's 7-point stencils (BM_PressureFactorisation,
  // medians of 3: 12 x 3 x 24 cells, half band 36, 101 against 215 us; 12 x 12 x 20, half
  // band 144, 3.9 against 7.3 ms).
  static constexpr int max_half_band = 160;

 private:
  void refill();

  int rows_ = 0;
  bool direct_ = true;
  std::vector<std::pair<int, int>> edges_;
  std::vector<double> diag_, coef_;
  std::vector<int> diag_pos_, edge_pos_rc_, edge_pos_cr_;
  Matrix a_;
  bool banded_ = false;
  BandLdlt band_;
  std::vector<std::size_t> band_diag_pos_, band_edge_pos_;  // entries' places in the band
  std::unique_ptr<Eigen::SimplicialLDLT<Matrix>> ldlt_;
  std::unique_ptr<Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper>> cg_;
  bool factorised_ok_ = false;
};

}  // namespace wetbed
