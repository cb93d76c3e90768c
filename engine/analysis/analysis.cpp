#include "engine/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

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
  const double span_paper = r.sigma0_2 * (1.0 - 1.0 / static_cast<double>(r.sampled_cells));
  r.index_paper = span_paper > 0.0 ? (r.sigma0_2 - r.sigma2) / span_paper : 0.0;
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

namespace wetbed {

Spectrum welch_spectrum(std::span<const double> series, double dt, std::size_t segment) {
  Spectrum s;
  const std::size_t n = series.size();
  if (n < 4 || !(dt > 0.0)) return s;
  const std::size_t m = std::clamp<std::size_t>(segment, 4, n);
  double mean = 0.0;
  for (const double v : series) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> window(m), x(m);
  double w2 = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    window[k] =
        0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(m));
    w2 += window[k] * window[k];
  }
  const std::size_t half = m / 2, hop = std::max<std::size_t>(1, m / 2);
  s.frequency.resize(half + 1);
  s.power.assign(half + 1, 0.0);
  for (std::size_t k = 0; k <= half; ++k)
    s.frequency[k] = static_cast<double>(k) / (static_cast<double>(m) * dt);
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  std::size_t segments = 0;
  for (std::size_t start = 0; start + m <= n; start += hop, ++segments) {
    for (std::size_t k = 0; k < m; ++k) x[k] = (series[start + k] - mean) * window[k];
    fft.fwd(spectrum, x);
    for (std::size_t k = 0; k <= half; ++k) {
      const double scale = (k == 0 || (m % 2 == 0 && k == half)) ? 1.0 : 2.0;
      s.power[k] += scale * std::norm(spectrum[k]) * dt / w2;
    }
  }
  std::size_t best = 1;
  for (std::size_t k = 0; k <= half; ++k) {
    s.power[k] /= static_cast<double>(segments);
    if (k >= 1 && s.power[k] > s.power[best]) best = k;
  }
  s.dominant = s.frequency[best];
  return s;
}

BinStatistics::BinStatistics(std::size_t bins) : frames_(bins, 0), particles_(bins, 0) {
  for (int a = 0; a < 3; ++a) {
    s1_[a].assign(bins, 0.0);
    s2_[a].assign(bins, 0.0);
  }
}

void BinStatistics::add_frame(std::span<const double> sum_vx, std::span<const double> sum_vy,
                              std::span<const double> sum_vz, std::span<const std::int64_t> count) {
  const std::span<const double> sums[3] = {sum_vx, sum_vy, sum_vz};
  ++total_frames_;
  for (std::size_t b = 0; b < frames_.size(); ++b) {
    if (count[b] == 0) continue;
    ++frames_[b];
    particles_[b] += count[b];
    for (int a = 0; a < 3; ++a) {
      const double mean = sums[a][b] / static_cast<double>(count[b]);  // eq. 27
      s1_[a][b] += mean;
      s2_[a][b] += mean * mean;
    }
  }
}

void BinStatistics::save_state(StateArchive& a, const std::string& prefix) const {
  a.put_ints(prefix + ".frames", frames_);
  a.put_ints(prefix + ".particles", particles_);
  for (int d = 0; d < 3; ++d) {
    a.put_reals(prefix + ".s1_" + std::to_string(d), s1_[d]);
    a.put_reals(prefix + ".s2_" + std::to_string(d), s2_[d]);
  }
  a.put_int(prefix + ".total_frames", total_frames_);
}

void BinStatistics::restore_state(const StateArchive& a, const std::string& prefix) {
  const std::size_t bins = frames_.size();
  a.get_ints(prefix + ".frames", frames_);
  a.get_ints(prefix + ".particles", particles_);
  for (int d = 0; d < 3; ++d) {
    a.get_reals(prefix + ".s1_" + std::to_string(d), s1_[d]);
    a.get_reals(prefix + ".s2_" + std::to_string(d), s2_[d]);
    if (s1_[d].size() != bins || s2_[d].size() != bins)
      throw StateError("the checkpoint's '" + prefix + "' has other bins than the case");
  }
  if (frames_.size() != bins || particles_.size() != bins)
    throw StateError("the checkpoint's '" + prefix + "' has other bins than the case");
  total_frames_ = a.integer(prefix + ".total_frames");
}

double BinStatistics::mean(std::size_t b, int axis) const {
  if (frames_[b] == 0) return std::numeric_limits<double>::quiet_NaN();
  return s1_[axis][b] / static_cast<double>(frames_[b]);
}

double BinStatistics::variance(std::size_t b, int axis) const {
  if (frames_[b] == 0) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean(b, axis);
  return std::max(0.0, s2_[axis][b] / static_cast<double>(frames_[b]) - m * m);
}

double BinStatistics::theta(std::size_t b) const {
  return (variance(b, 0) + variance(b, 1) + variance(b, 2)) / 3.0;
}

double BinStatistics::mean_count(std::size_t b) const {
  return total_frames_ > 0 ? static_cast<double>(particles_[b]) / static_cast<double>(total_frames_) : 0.0;
}

MinimumFluidisation fit_minimum_fluidisation(std::span<const double> u, std::span<const double> dp) {
  MinimumFluidisation best;
  const std::size_t n = std::min(u.size(), dp.size());
  if (n < 20) return best;
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return u[a] < u[b]; });
  // Prefix sums over the points sorted by U make every candidate break O(1).
  std::vector<double> su(n + 1, 0.0), sd(n + 1, 0.0), suu(n + 1, 0.0), sud(n + 1, 0.0), sdd(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = u[order[k]], y = dp[order[k]];
    su[k + 1] = su[k] + x;
    sd[k + 1] = sd[k] + y;
    suu[k + 1] = suu[k] + x * x;
    sud[k + 1] = sud[k] + x * y;
    sdd[k + 1] = sdd[k] + y * y;
  }
  double best_sse = std::numeric_limits<double>::infinity();
  std::size_t best_split = 0;
  const std::size_t lo = std::max<std::size_t>(5, n / 20), hi = n - std::max<std::size_t>(5, n / 20);
  for (std::size_t split = lo; split <= hi; ++split) {
    // Fixed bed: the first `split` points; plateau: the rest.
    const double m = static_cast<double>(split);
    const double sxx = suu[split] - su[split] * su[split] / m;
    if (!(sxx > 0.0)) continue;
    const double sxy = sud[split] - su[split] * sd[split] / m;
    const double b = sxy / sxx;
    const double a = (sd[split] - b * su[split]) / m;
    const double syy = sdd[split] - sd[split] * sd[split] / m;
    const double sse_line = std::max(0.0, syy - b * sxy);
    const double r = static_cast<double>(n - split);
    const double c = (sd[n] - sd[split]) / r;
    const double sse_plateau = std::max(0.0, (sdd[n] - sdd[split]) - r * c * c);
    if (sse_line + sse_plateau < best_sse && b > 0.0) {
      best_sse = sse_line + sse_plateau;
      best_split = split;
      best.found = true;
      best.intercept = a;
      best.slope = b;
      best.plateau = c;
    }
  }
  if (!best.found) return best;
  best.velocity = (best.plateau - best.intercept) / best.slope;
  // A knee must be there on both sides of the break, each judged by its own points (the
  // plateau of a bubbling bed is noisy, so one line through everything is no yardstick):
  // below it the fixed-bed line must leave less than half the squared residual of the
  // plateau's level (a bed that never defluidised has no slope there), and above it the
  // plateau less than half that of the fixed-bed line carried on (a bed that never
  // fluidised keeps rising).
  const double a = best.intercept, b = best.slope, c = best.plateau;
  double line_below = 0.0, level_below = 0.0, level_above = 0.0, line_above = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = u[order[k]], y = dp[order[k]];
    const double e_line = y - (a + b * x), e_level = y - c;
    if (k < best_split) {
      line_below += e_line * e_line;
      level_below += e_level * e_level;
    } else {
      line_above += e_line * e_line;
      level_above += e_level * e_level;
    }
  }
  if (!(line_below < 0.5 * level_below) || !(level_above < 0.5 * line_above)) best.found = false;
  best.rms_residual = std::sqrt(best_sse / static_cast<double>(n));
  // A packed bed's pressure drop vanishes with the flow (Ergun): the fixed-bed line must
  // run to near zero at U = 0. A "line" through noise on a sliver of the ramp (a run that
  // stopped just after the ramp began) is steep and misses zero by far: no U_mf.
  if (!(std::abs(best.intercept) <= 0.5 * std::abs(best.plateau))) best.found = false;
  // A meeting point outside the ramp is no U_mf (e.g. a bed that never fluidised).
  if (!(best.velocity >= u[order.front()] && best.velocity <= u[order.back()])) best.found = false;
  return best;
}

RampFigures ramp_figures(std::span<const std::pair<double, double>> inflow, std::span<const double> t,
                         std::span<const double> u, std::span<const double> dp) {
  RampFigures r;
  r.defluidisation_time = std::numeric_limits<double>::quiet_NaN();
  std::size_t seg = 0;
  for (std::size_t k = inflow.size(); k-- > 1;)
    if (inflow[k].second < inflow[k - 1].second) {
      seg = k;
      break;
    }
  if (seg == 0) return r;
  r.ramp = true;
  r.start = inflow[seg - 1].first;
  r.end = inflow[seg].first;
  std::vector<double> ur, pr;
  for (std::size_t k = 0; k < std::min({t.size(), u.size(), dp.size()}); ++k)
    if (t[k] >= r.start && t[k] <= r.end) {
      ur.push_back(u[k]);
      pr.push_back(dp[k]);
    }
  r.frames = static_cast<std::int64_t>(ur.size());
  r.fit = fit_minimum_fluidisation(ur, pr);
  if (r.fit.found) {
    // Invert U(t) on the ramp segment.
    const double u0 = inflow[seg - 1].second, u1 = inflow[seg].second;
    r.defluidisation_time = r.start + (u0 - r.fit.velocity) / (u0 - u1) * (r.end - r.start);
  }
  return r;
}

double time_to_reach(std::span<const double> t, std::span<const double> v, double plateau, double fraction) {
  const double target = fraction * plateau;
  for (std::size_t k = 0; k < std::min(t.size(), v.size()); ++k)
    if (v[k] >= target) return t[k];
  return std::numeric_limits<double>::quiet_NaN();
}

double mixing_time(std::span<const double> t, std::span<const double> m, std::int64_t frames, double plateau,
                   double fraction) {
  if (frames <= 0 || m.empty() || !(plateau - m.front() >= 0.5))
    return std::numeric_limits<double>::quiet_NaN();
  return time_to_reach(t, m, plateau, fraction);
}

WindowStats window_stats(std::span<const double> t, std::span<const double> v, double t0, double t1) {
  WindowStats w;
  double sum = 0.0;
  for (std::size_t k = 0; k < std::min(t.size(), v.size()); ++k)
    if (t[k] >= t0 && t[k] <= t1) {
      sum += v[k];
      ++w.samples;
    }
  if (w.samples == 0) return w;
  w.mean = sum / static_cast<double>(w.samples);
  double ss = 0.0;
  for (std::size_t k = 0; k < std::min(t.size(), v.size()); ++k)
    if (t[k] >= t0 && t[k] <= t1) ss += (v[k] - w.mean) * (v[k] - w.mean);
  w.std_dev = w.samples > 1 ? std::sqrt(ss / static_cast<double>(w.samples - 1)) : 0.0;
  return w;
}

MeanError mean_standard_error(std::span<const double> v) {
  MeanError e;
  const std::size_t n = v.size();
  if (n < 8) {
    e.standard_error = e.correlation_samples = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  double mean = 0.0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(n);
  auto autocovariance = [&](std::size_t lag) {
    double s = 0.0;
    for (std::size_t k = 0; k + lag < n; ++k) s += (v[k] - mean) * (v[k + lag] - mean);
    return s / static_cast<double>(n);  // the biased estimator: a positive-definite sequence
  };
  const double c0 = autocovariance(0);
  if (!(c0 > 0.0)) {
    e.correlation_samples = 1.0;
    return e;
  }
  double tau = -1.0;  // tau = -1 + 2 sum_m (rho_2m + rho_2m+1), rho_0 = 1
  double last_pair = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; 2 * m + 1 < n / 2; ++m) {
    double pair = (m == 0 ? 1.0 : autocovariance(2 * m) / c0) + autocovariance(2 * m + 1) / c0;
    if (!(pair > 0.0)) break;
    pair = std::min(pair, last_pair);  // Geyer's monotone sequence
    last_pair = pair;
    tau += 2.0 * pair;
  }
  e.correlation_samples = std::max(tau, 1.0);
  e.standard_error = std::sqrt(c0 * e.correlation_samples / static_cast<double>(n));
  return e;
}

namespace {

// The finite values of v whose time lies in [t0, t1].
std::vector<double> in_window(std::span<const double> t, std::span<const double> v, double t0, double t1) {
  std::vector<double> out;
  if (v.size() != t.size()) return out;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] <= t1 && std::isfinite(v[k])) out.push_back(v[k]);
  return out;
}

double sample_std(std::span<const double> v) {
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

// A figure of the whole window with the spread of its two halves.
template <class F>
Estimate with_halves(const std::vector<double>& v, F figure) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Estimate e{nan, nan};
  if (v.size() < 2) return e;
  e.value = figure(std::span<const double>(v));
  const std::size_t half = v.size() / 2;
  if (half >= 2) {
    const double a = figure(std::span<const double>(v).first(half));
    const double b = figure(std::span<const double>(v).subspan(half));
    e.error = 0.5 * std::abs(a - b);
  }
  return e;
}

// A figure of the whole window with the standard error of its mean over `blocks`
// consecutive blocks (batch means: sd of the block figures / sqrt(blocks)). Five blocks of
// a 10 s window are 2 s each, many correlation times of a bubbling bed (~0.2 s), and give
// the error 4 degrees of freedom where two halves give 1 (and |a - b|/2 comes out near 0
// by chance one time in four).
template <class F>
Estimate with_blocks(const std::vector<double>& v, F figure, std::size_t blocks) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Estimate e{nan, nan};
  if (v.size() < 2) return e;
  e.value = figure(std::span<const double>(v));
  const std::size_t size = v.size() / blocks;
  if (size < 2) return e;
  std::vector<double> b;
  for (std::size_t k = 0; k < blocks; ++k) {
    const std::size_t end = k + 1 == blocks ? v.size() : (k + 1) * size;
    b.push_back(figure(std::span<const double>(v).subspan(k * size, end - k * size)));
  }
  e.error = sample_std(b) / std::sqrt(static_cast<double>(blocks));
  return e;
}

Estimate mean_estimate(const std::vector<double>& v) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return {nan, nan};
  double mean = 0.0;
  for (const double x : v) mean += x;
  return {mean / static_cast<double>(v.size()), mean_standard_error(v).standard_error};
}

}  // namespace

bool pressure_is_still(const WindowFigures& f) {
  const double mean = std::abs(f.pressure_drop_mean.value), std = f.pressure_drop_std.value;
  return std::isfinite(std) && (std == 0.0 || (mean > 0.0 && std <= still_pressure_fraction * mean));
}

WindowFigures window_figures(const WindowSeries& s, const WindowSettings& w) {
  constexpr std::size_t std_blocks = 5;
  WindowFigures f;
  const std::vector<double> dp = in_window(s.time, s.pressure_drop, w.t0, w.t1);
  const std::vector<double> face = in_window(s.time, s.face_pressure_drop, w.t0, w.t1);
  const std::vector<double> h = in_window(s.time, s.bed_height, w.t0, w.t1);
  for (const double t : s.time) f.frames += t >= w.t0 && t <= w.t1;
  f.pressure_drop_mean = mean_estimate(dp);
  f.pressure_drop_std = with_blocks(dp, sample_std, std_blocks);
  f.face_pressure_drop_mean = mean_estimate(face);
  f.face_pressure_drop_std = with_blocks(face, sample_std, std_blocks);
  f.bed_height_mean = mean_estimate(h);
  f.bed_height_std = with_blocks(h, sample_std, std_blocks);
  f.mixing_final = mean_estimate(in_window(s.time, s.mixing, w.t0, w.t1));
  f.mixing_final_paper = mean_estimate(in_window(s.time, s.mixing_paper, w.t0, w.t1));
  // The dominant frequency: Welch over the window, and over each half with segments no
  // longer than the half; its error is at least half a bin of the whole window's spectrum.
  auto frequency = [&](double seconds, Spectrum& whole) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Estimate e{nan, nan};
    if (dp.size() < 4 || !(w.frame_dt > 0.0)) return e;
    const auto samples = [&](std::size_t limit) {
      return std::clamp<std::size_t>(
          static_cast<std::size_t>(std::max(4.0, std::round(seconds / w.frame_dt))), 4, limit);
    };
    whole = welch_spectrum(dp, w.frame_dt, samples(dp.size()));
    e = with_halves(dp, [&](std::span<const double> v) {
      return welch_spectrum(v, w.frame_dt, samples(v.size())).dominant;
    });
    e.value = whole.dominant;
    const double bin = whole.frequency.size() > 1 ? whole.frequency[1] : nan;
    if (std::isfinite(e.error)) e.error = std::max(e.error, 0.5 * bin);
    return e;
  };
  f.dominant_frequency = frequency(w.segment, f.spectrum);
  f.dominant_frequency_long = frequency(w.long_segment, f.spectrum_long);
  if (pressure_is_still(f)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    f.dominant_frequency = f.dominant_frequency_long = {nan, nan};
  }
  return f;
}

ProfileFigures profile_figures(std::span<const double> x, std::span<const double> vz,
                               std::span<const double> theta_zz, double width) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ProfileFigures p{nan, nan, nan};
  const std::size_t nx = x.size();
  if (nx == 0 || vz.size() % nx != 0 || !(width > 0.0)) return p;
  const std::size_t nh = vz.size() / nx;
  // Each bin's mirror: the bin whose centre is nearest W - x, if within half a bin.
  const double half_bin = nx > 1 ? 0.5 * (x[nx - 1] - x[0]) / static_cast<double>(nx - 1) : 0.5 * width;
  std::vector<std::ptrdiff_t> mirror(nx, -1);
  for (std::size_t i = 0; i < nx; ++i) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < nx; ++j)
      if (std::abs(x[j] - (width - x[i])) < std::abs(x[best] - (width - x[i]))) best = j;
    if (std::abs(x[best] - (width - x[i])) <= half_bin * (1.0 + 1e-9))
      mirror[i] = static_cast<std::ptrdiff_t>(best);
  }
  double cross = 0.0, square = 0.0, difference = 0.0;
  std::size_t heights = 0;
  for (std::size_t h = 0; h < nh; ++h) {
    const double* v = vz.data() + h * nx;
    double centre = 0.0, wall = 0.0;
    std::size_t n_centre = 0, n_wall = 0;
    for (std::size_t i = 0; i < nx; ++i) {
      if (!std::isfinite(v[i])) continue;
      if (mirror[i] >= 0 && std::isfinite(v[mirror[i]])) {
        cross += v[i] * v[mirror[i]];
        square += v[i] * v[i];
      }
      const double from_wall = std::min(x[i], width - x[i]);
      if (std::abs(x[i] - 0.5 * width) < 3.0 * width / 22.0) {
        centre += v[i];
        ++n_centre;
      } else if (from_wall < width / 11.0) {
        wall += v[i];
        ++n_wall;
      }
    }
    if (n_centre > 0 && n_wall > 0) {
      difference += centre / static_cast<double>(n_centre) - wall / static_cast<double>(n_wall);
      ++heights;
    }
  }
  if (square > 0.0) p.symmetry = cross / square;
  if (heights > 0) p.centre_minus_wall = difference / static_cast<double>(heights);
  double theta = 0.0;
  std::size_t bins = 0;
  for (const double t : theta_zz)
    if (std::isfinite(t)) {
      theta += t;
      ++bins;
    }
  if (bins > 0) p.theta_zz_mean = theta / static_cast<double>(bins);
  return p;
}

void tag_by_median_height(std::span<const double> z, std::span<std::int32_t> tag) {
  if (z.empty()) return;
  std::vector<double> sorted(z.begin(), z.end());
  const std::size_t mid = (sorted.size() - 1) / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  const double median = sorted[mid];
  for (std::size_t i = 0; i < z.size(); ++i) tag[i] = z[i] > median ? 1 : 0;
}

}  // namespace wetbed
