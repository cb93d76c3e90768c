#include "engine/liquid/bridge_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wetbed {

namespace {

constexpr int nodes = BridgeTable::degree + 1;

// The interpolating polynomial of f at the Chebyshev nodes of [a, b], as monomial
// coefficients in x = (2 (h - a) / (b - a)) - 1.
std::array<double, nodes> interpolate(double a, double b, const std::function<double(double)>& f) {
  std::array<double, nodes> value{};
  std::array<double, nodes> x{};
  for (int j = 0; j < nodes; ++j) {
    x[j] = std::cos(std::numbers::pi * (j + 0.5) / nodes);
    value[j] = f(a + 0.5 * (x[j] + 1.0) * (b - a));
  }
  // Chebyshev coefficients c_k = (2/n) sum_j f_j T_k(x_j), c_0 halved.
  std::array<double, nodes> cheb{};
  for (int k = 0; k < nodes; ++k) {
    double s = 0.0;
    for (int j = 0; j < nodes; ++j) s += value[j] * std::cos(k * std::numbers::pi * (j + 0.5) / nodes);
    cheb[k] = 2.0 * s / nodes;
  }
  cheb[0] *= 0.5;
  // sum_k c_k T_k(x) in monomials: T_0 = 1, T_1 = x, T_{k+1} = 2 x T_k - T_{k-1}.
  std::array<double, nodes> mono{}, t_prev{}, t_cur{}, t_next{};
  t_prev[0] = 1.0;
  t_cur[1] = 1.0;
  for (int i = 0; i < nodes; ++i) mono[i] += cheb[0] * t_prev[i] + (nodes > 1 ? cheb[1] * t_cur[i] : 0.0);
  for (int k = 2; k < nodes; ++k) {
    for (int i = 0; i < nodes; ++i) t_next[i] = (i > 0 ? 2.0 * t_cur[i - 1] : 0.0) - t_prev[i];
    for (int i = 0; i < nodes; ++i) mono[i] += cheb[k] * t_next[i];
    t_prev = t_cur;
    t_cur = t_next;
  }
  return mono;
}

double relative_error(double approx, double exact) {
  if (exact == 0.0) return approx == 0.0 ? 0.0 : std::abs(approx);
  return std::abs(approx - exact) / std::abs(exact);
}

}  // namespace

BridgeTable::BridgeTable(double h0, double h1, const std::function<double(double)>& capillary,
                         const std::function<double(double)>& tangential, std::size_t max_pieces)
    : h0_(h0), h1_(h1) {
  if (!(h1 > h0 && h0 > 0.0)) return;
  for (std::size_t n = 4; n <= max_pieces; n *= 2)
    if (build(n, capillary, tangential)) return;
  pieces_.clear();
}

bool BridgeTable::build(std::size_t n, const std::function<double(double)>& capillary,
                        const std::function<double(double)>& tangential) {
  const double width = (h1_ - h0_) / static_cast<double>(n);
  inv_width_ = 1.0 / width;
  pieces_.assign(n, Piece{});
  for (std::size_t k = 0; k < n; ++k) {
    const double a = h0_ + static_cast<double>(k) * width, b = k + 1 == n ? h1_ : a + width;
    pieces_[k].capillary = interpolate(a, b, capillary);
    pieces_[k].tangential = interpolate(a, b, tangential);
  }
  // The check: 4 points between each pair of neighbouring nodes and the piece's ends,
  // evaluated as eval() does.
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    for (int m = 0; m <= 4 * nodes; ++m) {
      const double h = std::min(h1_, h0_ + (static_cast<double>(k) + m / (4.0 * nodes)) * width);
      double f = 0.0, t = 0.0;
      eval(h, f, t);
      worst = std::max({worst, relative_error(f, capillary(h)), relative_error(t, tangential(h))});
    }
  checked_error_ = worst;
  return worst <= tolerance;
}

}  // namespace wetbed
