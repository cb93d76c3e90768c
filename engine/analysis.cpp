#include "engine/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <unsupported/Eigen/FFT>

namespace wetbed {

LaceyIndex lacey_index(const GasGrid& cells, std::span<const double> x, std::span<const double> y,
                       std::span<const double> z, std::span<const std::int32_t> tag, int n_min) {
  const std::size_t nc = static_cast<std::size_t>(cells.cell_count());
  std::vector<std::int64_t> count(nc, 0), ones(nc, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double q[3] = {x[i], y[i], z[i]};
    int idx[3];
    for (int a = 0; a < 3; ++a)
      idx[a] = std::clamp(static_cast<int>(std::floor(q[a] / cells.h[a])), 0, cells.n[a] - 1);
    const std::size_t c = static_cast<std::size_t>(cells.cell(idx[0], idx[1], idx[2]));
    ++count[c];
    ones[c] += tag[i] == 1;
  }
  LaceyIndex r;
  std::int64_t particles = 0, tagged = 0;
  for (std::size_t c = 0; c < nc; ++c)
    if (count[c] >= n_min) {
      ++r.sampled_cells;
      particles += count[c];
      tagged += ones[c];
    }
  if (r.sampled_cells < 2 || particles == 0) return r;
  const double p = static_cast<double>(tagged) / static_cast<double>(particles);
  for (std::size_t c = 0; c < nc; ++c)
    if (count[c] >= n_min) {
      const double ci = static_cast<double>(ones[c]) / static_cast<double>(count[c]);
      r.sigma2 += (ci - p) * (ci - p);
    }
  r.sigma2 /= static_cast<double>(r.sampled_cells - 1);
  r.mean_per_cell = static_cast<double>(particles) / static_cast<double>(r.sampled_cells);
  r.sigma0_2 = p * (1.0 - p);
  r.sigmar_2 = r.sigma0_2 / r.mean_per_cell;
  const double span = r.sigma0_2 - r.sigmar_2;
  r.index = span > 0.0 ? (r.sigma0_2 - r.sigma2) / span : 0.0;
  return r;
}

Spectrum power_spectrum(std::span<const double> series, double dt) {
  Spectrum s;
  const std::size_t n = series.size();
  if (n < 4 || !(dt > 0.0)) return s;
  double mean = 0.0;
  for (const double v : series) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> x(series.begin(), series.end());
  for (double& v : x) v -= mean;
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, x);
  const std::size_t half = n / 2;
  s.frequency.resize(half + 1);
  s.power.resize(half + 1);
  std::size_t best = 1;
  for (std::size_t k = 0; k <= half; ++k) {
    s.frequency[k] = static_cast<double>(k) / (static_cast<double>(n) * dt);
    // One-sided PSD (units^2/Hz): 2 |X_k|^2 dt/n, the ends counted once.
    const double scale = (k == 0 || (n % 2 == 0 && k == half)) ? 1.0 : 2.0;
    s.power[k] = scale * std::norm(spectrum[k]) * dt / static_cast<double>(n);
    if (k >= 1 && s.power[k] > s.power[best]) best = k;
  }
  s.dominant = s.frequency[best];
  return s;
}

}  // namespace wetbed
