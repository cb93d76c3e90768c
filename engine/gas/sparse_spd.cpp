#include "engine/gas/sparse_spd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace wetbed {

namespace {
// Position of entry (r, c) in the compressed value array.
int entry_position(const SparseSpd::Matrix& a, int r, int c) {
  const int* inner = a.innerIndexPtr();
  const int begin = a.outerIndexPtr()[c], end = a.outerIndexPtr()[c + 1];
  for (int q = begin; q < end; ++q)
    if (inner[q] == r) return q;
  return -1;
}
}  // namespace

void SparseSpd::set_pattern(int rows, std::vector<std::pair<int, int>> edges, bool direct,
                            bool band_if_narrow) {
  rows_ = rows;
  direct_ = direct;
  edges_ = std::move(edges);
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(static_cast<std::size_t>(rows) + 2 * edges_.size());
  for (int r = 0; r < rows; ++r) t.emplace_back(r, r, 1.0);
  for (const auto& [r, c] : edges_) {
    t.emplace_back(r, c, 0.0);
    t.emplace_back(c, r, 0.0);
  }
  a_.resize(rows, rows);
  a_.setFromTriplets(t.begin(), t.end());
  a_.makeCompressed();
  diag_.assign(static_cast<std::size_t>(rows), 1.0);
  coef_.assign(edges_.size(), 0.0);
  diag_pos_.resize(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) diag_pos_[static_cast<std::size_t>(r)] = entry_position(a_, r, r);
  edge_pos_rc_.resize(edges_.size());
  edge_pos_cr_.resize(edges_.size());
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    edge_pos_rc_[e] = entry_position(a_, edges_[e].first, edges_[e].second);
    edge_pos_cr_[e] = entry_position(a_, edges_[e].second, edges_[e].first);
  }
  ldlt_.reset();
  cg_.reset();
  int half_band = 0;
  for (const auto& [r, c] : edges_) half_band = std::max(half_band, std::abs(r - c));
  banded_ = direct_ && band_if_narrow && half_band <= max_half_band;
  band_diag_pos_.clear();
  band_edge_pos_.clear();
  if (banded_) {
    band_.resize(rows, half_band);
    const std::size_t width = static_cast<std::size_t>(half_band) + 1;
    for (int r = 0; r < rows; ++r) band_diag_pos_.push_back(static_cast<std::size_t>(r) * width);
    for (const auto& [r, c] : edges_)
      band_edge_pos_.push_back(static_cast<std::size_t>(std::min(r, c)) * width +
                               static_cast<std::size_t>(std::abs(r - c)));
  } else if (direct_) {
    ldlt_ = std::make_unique<Eigen::SimplicialLDLT<Matrix>>();
    ldlt_->analyzePattern(a_);
  } else {
    cg_ = std::make_unique<std::remove_reference_t<decltype(*cg_)>>();
  }
}

void SparseSpd::refill() {
  double* v = a_.valuePtr();
  for (std::size_t r = 0; r < diag_pos_.size(); ++r) v[diag_pos_[r]] = diag_[r];
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    v[edge_pos_rc_[e]] = -coef_[e];
    v[edge_pos_cr_[e]] = -coef_[e];
  }
}

bool SparseSpd::factorise() {
  refill();
  if (banded_) {
    band_.clear();
    double* v = band_.values();
    for (std::size_t r = 0; r < band_diag_pos_.size(); ++r) v[band_diag_pos_[r]] = diag_[r];
    for (std::size_t e = 0; e < band_edge_pos_.size(); ++e) v[band_edge_pos_[e]] = -coef_[e];
    factorised_ok_ = band_.factorise();
  } else if (direct_) {
    ldlt_->factorize(a_);
    factorised_ok_ = ldlt_->info() == Eigen::Success;
  } else {
    cg_->compute(a_);
    factorised_ok_ = true;
  }
  return factorised_ok_;
}

bool SparseSpd::solve_factorised(const Vector& b, Vector& x, double tolerance, int max_iterations,
                                 LinearSolveStats& stats) {
  stats = LinearSolveStats{};
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    x.setZero();
    return true;
  }
  if (!factorised_ok_) return false;
  if (banded_) {
    x = b;
    band_.solve(x.data());
  } else if (direct_) {
    x = ldlt_->solve(b);
  } else {
    cg_->setTolerance(tolerance);
    cg_->setMaxIterations(max_iterations);
    x = cg_->solveWithGuess(b, x);
    stats.iterations = static_cast<int>(cg_->iterations());
  }
  stats.residual = (b - a_ * x).norm() / b_norm;
  return std::isfinite(stats.residual) && (direct_ || stats.residual <= 10.0 * tolerance);
}

bool SparseSpd::solve(const Vector& b, Vector& x, double tolerance, int max_iterations,
                      LinearSolveStats& stats) {
  factorise();
  return solve_factorised(b, x, tolerance, max_iterations, stats);
}

}  // namespace wetbed
