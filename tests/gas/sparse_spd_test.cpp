// The direct solvers of the gas systems against Eigen's dense LDL^T of the same matrix:
// the band factorisation (the gas grid's stencils) and, for a pattern too wide for it,
// Eigen's sparse one. The matrices are diagonally dominant (condition number below ~10),
// so double precision leaves ~1e-15 relative error per row; 1e-12 allows n = 400 rows.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "engine/gas/band_ldlt.hpp"
#include "engine/gas/gas_grid.hpp"
#include "engine/gas/sparse_spd.hpp"

namespace wetbed {
namespace {

// A symmetric matrix with the given off-diagonal pattern, coefficients in [0.5, 2] and a
// diagonal that dominates each row by `margin`.
Eigen::MatrixXd dominant(int n, const std::vector<std::pair<int, int>>& edges, double margin, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coef(0.5, 2.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (const auto& [r, c] : edges) {
    const double k = coef(rng);
    a(r, c) = a(c, r) = -k;
    a(r, r) += k;
    a(c, c) += k;
  }
  for (int r = 0; r < n; ++r) a(r, r) += margin;
  return a;
}

double relative_difference(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

TEST(BandLdlt, SolvesBandMatricesOfEveryWidth) {
  const int n = 60;
  for (int half_band : {0, 1, 7, 36, n - 1}) {
    std::vector<std::pair<int, int>> edges;
    for (int r = 0; r < n; ++r)
      for (int c = r + 1; c <= std::min(n - 1, r + half_band); ++c)
        if ((r * 7 + c) % 3 != 0 || c == r + half_band) edges.emplace_back(r, c);  // holes in the band
    const Eigen::MatrixXd a = dominant(n, edges, 0.3, 11u + static_cast<unsigned>(half_band));
    BandLdlt band;
    band.resize(n, half_band);
    for (int c = 0; c < n; ++c)
      for (int r = c; r <= std::min(n - 1, c + half_band); ++r) band.column(c)[r - c] = a(r, c);
    ASSERT_TRUE(band.factorise()) << "half band " << half_band;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd x = b;
    band.solve(x.data());
    EXPECT_LT(relative_difference(x, a.ldlt().solve(b)), 1e-12) << "half band " << half_band;
  }
}

TEST(BandLdlt, RefusesAMatrixThatIsNotPositiveDefinite) {
  BandLdlt band;
  band.resize(2, 1);
  band.column(0)[0] = 1.0;  // [[1, 2], [2, 1]]: eigenvalues 3 and -1, second pivot -3
  band.column(0)[1] = 2.0;
  band.column(1)[0] = 1.0;
  EXPECT_FALSE(band.factorise());
}

// SparseSpd with diag/coef filled from the same dense matrix, solved, against dense LDL^T.
void check_sparse(int n, const std::vector<std::pair<int, int>>& edges, bool expect_banded) {
  const Eigen::MatrixXd a = dominant(n, edges, 0.2, 5u);
  SparseSpd s;
  s.set_pattern(n, edges, true);
  EXPECT_EQ(s.banded(), expect_banded);
  for (int r = 0; r < n; ++r) s.diag()[static_cast<std::size_t>(r)] = a(r, r);
  for (std::size_t e = 0; e < edges.size(); ++e) s.coef()[e] = -a(edges[e].first, edges[e].second);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, -3.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  LinearSolveStats stats;
  ASSERT_TRUE(s.solve(b, x, 1e-12, 100, stats));
  EXPECT_LT(stats.residual, 1e-13);
  EXPECT_LT(relative_difference(x, a.ldlt().solve(b)), 1e-12);
}

TEST(SparseSpd, GridStencilIsFactorisedAsABand) {
  // A 10 x 4 x 10 grid, x fastest: neighbours within 40 rows.
  const int cells[3] = {10, 4, 10};
  const GasGrid grid(Vec3::Ones(), cells);
  const std::vector<std::pair<int, int>> edges = grid.cell_edges();
  ASSERT_EQ(edges.size(), 9u * 4 * 10 + 10 * 3 * 10 + 10 * 4 * 9);
  check_sparse(grid.cell_count(), edges, true);
}

TEST(SparseSpd, PatternWiderThanTheBandLimitUsesTheSparseFactorisation) {
  // A chain whose links jump across the numbering: half band 200 > max_half_band.
  const int n = 400;
  std::vector<std::pair<int, int>> edges;
  for (int r = 0; r + 1 < n; ++r) edges.emplace_back(r, r + 1);
  for (int r = 0; r + 200 < n; r += 37) edges.emplace_back(r, r + 200);
  ASSERT_GT(200, SparseSpd::max_half_band);
  check_sparse(n, edges, false);
}

}  // namespace
}  // namespace wetbed
