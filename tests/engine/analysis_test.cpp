// The bed measurements on synthetic input with known answers (MODEL.md 7.1-7.7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "engine/analysis/analysis.hpp"

namespace wetbed {
namespace {

struct Cloud {
  std::vector<double> x, y, z;
  std::vector<std::int32_t> tag;
};

// 20 000 points uniform in a 44 x 10 x 40 mm box sampled on the Müller grid's 12 x 3 x 8
// lower cells; tag by height (segregated) or at random (mixed).
Cloud cloud(bool segregated, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (int i = 0; i < 20000; ++i) {
    c.x.push_back(0.044 * u(rng));
    c.y.push_back(0.010 * u(rng));
    c.z.push_back(0.040 * u(rng));
    c.tag.push_back(segregated ? (c.z.back() >= 0.020 ? 1 : 0) : (u(rng) < 0.5 ? 1 : 0));
  }
  return c;
}

GasGrid lower_cells() {
  const int n[3] = {12, 3, 8};
  return GasGrid(Vec3(0.044, 0.010, 0.040), n);
}

TEST(Lacey, SegregatedIsZero) {
  // The tag boundary z = 20 mm is a cell boundary (5 mm cells): every cell is pure, 144
  // all tag 0 and 144 all tag 1. With P the tag-1 fraction of the particles,
  // sigma^2 = (144 P^2 + 144 (1 - P)^2)/287, worked out here independently.
  const Cloud c = cloud(true, 1);
  const LaceyIndex m = lacey_index(lower_cells(), c.x, c.y, c.z, c.tag);
  ASSERT_EQ(m.sampled_cells, 288);
  double p = 0.0;
  for (auto t : c.tag) p += t;
  p /= static_cast<double>(c.tag.size());
  const double sigma2 = (144.0 * p * p + 144.0 * (1.0 - p) * (1.0 - p)) / 287.0;
  const double s0 = p * (1.0 - p), sr = s0 / (20000.0 / 288.0);
  EXPECT_NEAR(m.sigma2, sigma2, 1e-14);
  EXPECT_NEAR(m.index, (s0 - sigma2) / (s0 - sr), 1e-12);
  // Zero up to the N/(N-1) of the sample variance (-0.0035).
  EXPECT_NEAR(m.index, 0.0, 0.005);
}

TEST(Lacey, RandomlyMixedIsNearOne) {
  // For a random mixture sigma^2 estimates sigma_r^2 (binomial per cell, 69 particles on
  // average), so M = 1 within its sampling error: the variance of sigma^2 over 288 cells
  // is about 2 sigma_r^4/288, i.e. a relative spread of 8 % of sigma_r^2, which moves M
  // by 8 % x sigma_r^2/(sigma_0^2 - sigma_r^2) = 0.12 %. Four seeds, each within 1 %.
  for (std::uint64_t seed : {2, 3, 4, 5}) {
    const Cloud c = cloud(false, seed);
    const LaceyIndex m = lacey_index(lower_cells(), c.x, c.y, c.z, c.tag);
    EXPECT_NEAR(m.index, 1.0, 0.01) << seed;
    EXPECT_NEAR(m.mean_per_cell, 20000.0 / 288.0, 1e-9);
  }
}

// The paper's printed sigma_r^2 = P(1 - P)/N takes N, the number of sample cells, where
// Lacey's takes the particles per cell: on a segregated field both give ~0 (sigma^2 is
// near sigma_0^2 either way), on a random one the paper's form stays below 1 by about
// 1/n_bar (sigma^2 ~ sigma_0^2/n_bar while its sigma_r^2 ~ 0).
TEST(Lacey, PaperFormOnSegregatedAndRandomFields) {
  const Cloud seg = cloud(true, 1);
  const LaceyIndex s = lacey_index(lower_cells(), seg.x, seg.y, seg.z, seg.tag);
  EXPECT_NEAR(s.index_paper, (s.sigma0_2 - s.sigma2) / (s.sigma0_2 * (1.0 - 1.0 / 288.0)), 1e-12);
  EXPECT_NEAR(s.index_paper, 0.0, 0.005);  // the same N/(N-1) as Lacey's form
  const double n_bar = 20000.0 / 288.0;
  for (std::uint64_t seed : {2, 3, 4, 5}) {
    const Cloud c = cloud(false, seed);
    const LaceyIndex m = lacey_index(lower_cells(), c.x, c.y, c.z, c.tag);
    EXPECT_NEAR(m.index_paper, (m.sigma0_2 - m.sigma2) / (m.sigma0_2 * (1.0 - 1.0 / 288.0)), 1e-12);
    // 1 - 1/n_bar over 1 - 1/N: 0.989, within the 0.12 % spread of sigma^2 (above) x 1/n_bar.
    EXPECT_NEAR(m.index_paper, (1.0 - 1.0 / n_bar) / (1.0 - 1.0 / 288.0), 0.002) << seed;
    EXPECT_LT(m.index_paper, m.index);
  }
}

TEST(Lacey, SkipsCellsWithFewParticles) {
  Cloud c = cloud(false, 6);
  // Everything in the lower half: the upper 144 cells are empty and not sampled.
  for (double& z : c.z) z *= 0.5;
  const LaceyIndex m = lacey_index(lower_cells(), c.x, c.y, c.z, c.tag);
  EXPECT_EQ(m.sampled_cells, 144);
}

TEST(Spectrum, SineGivesItsFrequency) {
  // 3.25 Hz (the Müller bed's bubbling range) sampled every 1 ms for 8 s: the bins are
  // 0.125 Hz apart and 3.25 Hz is one of them, so the peak is exact.
  std::vector<double> s;
  for (int k = 0; k < 8000; ++k)
    s.push_back(180.0 + 25.0 * std::sin(2.0 * std::numbers::pi * 3.25 * k * 1e-3));
  const Spectrum p = power_spectrum(s, 1e-3);
  EXPECT_DOUBLE_EQ(p.dominant, 3.25);
  // Parseval: the one-sided PSD integrates to the variance 25^2/2.
  double integral = 0.0;
  for (double v : p.power) integral += v * (p.frequency[1] - p.frequency[0]);
  EXPECT_NEAR(integral, 25.0 * 25.0 / 2.0, 1e-6);
  // Mean removed: nothing at zero frequency.
  EXPECT_LT(p.power[0], 1e-12);
}

TEST(Spectrum, WelchFindsTheFrequencyUnderNoise) {
  // 3 Hz of amplitude 20 Pa buried in white noise of std 30 Pa, 10 s at 1 ms; segments of
  // 2 s put a bin at 3 Hz (0.5 Hz apart). The periodogram of one noisy run may peak
  // anywhere; averaging 9 half-overlapping segments brings the sine out.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 30.0);
  std::vector<double> s;
  for (int k = 0; k < 10000; ++k)
    s.push_back(150.0 + 20.0 * std::sin(2.0 * std::numbers::pi * 3.0 * k * 1e-3) + noise(rng));
  const Spectrum w = welch_spectrum(s, 1e-3, 2000);
  EXPECT_DOUBLE_EQ(w.frequency[1], 0.5);
  EXPECT_DOUBLE_EQ(w.dominant, 3.0);
  // The PSD integrates to the variance of the signal, 20^2/2 + 30^2 = 1100 Pa^2, within
  // the scatter of a variance estimate from 10 000 noisy samples (a few %).
  double integral = 0.0;
  for (double v : w.power) integral += v * 0.5;
  EXPECT_NEAR(integral, 1100.0, 0.05 * 1100.0);
}

// Two tones 1.5 Hz apart, 3.24 Hz (amplitude 20 Pa) and 4.74 Hz (16 Pa), with white noise
// of 15 Pa, 10 s at 1 ms. The fine spectrum (5 s segments, 0.2 Hz bins; a Hann main lobe
// of +-0.4 Hz) separates them with a deep valley between and peaks within a bin of each
// tone; the dominant is the stronger. window_figures reports both estimates.
TEST(Spectrum, LongSegmentsResolveTwoTonesOneAndAHalfHertzApart) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 15.0);
  std::vector<double> t, s;
  for (int k = 0; k < 10000; ++k) {
    t.push_back(k * 1e-3);
    s.push_back(180.0 + 20.0 * std::sin(2.0 * std::numbers::pi * 3.24 * t.back()) +
                16.0 * std::sin(2.0 * std::numbers::pi * 4.74 * t.back() + 1.0) + noise(rng));
  }
  const Spectrum fine = welch_spectrum(s, 1e-3, 5000);
  EXPECT_DOUBLE_EQ(fine.frequency[1], 0.2);
  auto power_at = [&](double f) { return fine.power[static_cast<std::size_t>(std::lround(f / 0.2))]; };
  EXPECT_NEAR(fine.dominant, 3.24, 0.2);
  double second = 0.0, second_f = 0.0;  // the largest peak above 4 Hz
  for (std::size_t k = 0; k < fine.power.size(); ++k)
    if (fine.frequency[k] > 4.0 && fine.power[k] > second)
      second = fine.power[k], second_f = fine.frequency[k];
  EXPECT_NEAR(second_f, 4.74, 0.2);
  EXPECT_LT(power_at(4.0), 0.1 * second);  // the valley between the tones
  const WindowSeries series{t, s, {}, {}, {}, {}};
  const WindowFigures f = window_figures(series, {0.0, 10.0, 1e-3, 2.0, 5.0});
  EXPECT_EQ(f.dominant_frequency_long.value, fine.dominant);
  EXPECT_EQ(f.dominant_frequency.value, welch_spectrum(s, 1e-3, 2000).dominant);
  // Both halves see the same tone: the error is half a bin of the 5 s spectrum.
  EXPECT_DOUBLE_EQ(f.dominant_frequency_long.error, 0.1);
  EXPECT_TRUE(std::isnan(f.face_pressure_drop_mean.value));  // an absent series
}

// A pressure drop at rest (a plug held by the gas: 606 Pa with round-off of 1e-11 of it)
// has no dominant frequency, where the same signal with a 0.1 Pa tone keeps its 3.24 Hz:
// the rule is the std against still_pressure_fraction of the mean, not the spectrum's
// shape (the round-off's peak reads some 260 Hz).
TEST(Spectrum, APressureDropAtRestHasNoDominantFrequency) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> roundoff(0.0, 606.0 * 1e-11);
  std::vector<double> t, still, tone;
  for (int k = 0; k < 5000; ++k) {
    t.push_back(k * 1e-3);
    still.push_back(606.0 + roundoff(rng));
    tone.push_back(still.back() + 0.1 * std::sin(2.0 * std::numbers::pi * 3.24 * t.back()));
  }
  const WindowFigures f = window_figures({t, still, {}, {}, {}, {}}, {0.0, 5.0, 1e-3, 2.0, 5.0});
  EXPECT_TRUE(pressure_is_still(f));
  EXPECT_TRUE(std::isnan(f.dominant_frequency.value));
  EXPECT_TRUE(std::isnan(f.dominant_frequency_long.value));
  EXPECT_GT(welch_spectrum(still, 1e-3, 2000).dominant, 20.0);  // what the spectrum alone says
  const WindowFigures g = window_figures({t, tone, {}, {}, {}, {}}, {0.0, 5.0, 1e-3, 2.0, 5.0});
  EXPECT_FALSE(pressure_is_still(g));
  EXPECT_NEAR(g.dominant_frequency_long.value, 3.24, 0.2);
  // No flow at all: a pressure drop of exactly zero is still too.
  const std::vector<double> zero(t.size(), 0.0);
  const WindowFigures z = window_figures({t, zero, {}, {}, {}, {}}, {0.0, 5.0, 1e-3, 2.0, 5.0});
  EXPECT_TRUE(pressure_is_still(z));
  EXPECT_TRUE(std::isnan(z.dominant_frequency.value));
}

// window_figures' uncertainties on series with known answers: the mean of an AR(1) series
// carries mean_standard_error's error; a standard deviation's error is the batch-means
// standard error over five blocks: for white noise its mean over 100 replicates lies within
// 10 % (three times the 3.4 % scatter of a mean of 100 such estimates) of its expectation
// (below), and with 4 degrees of freedom it falls below 0.3 of the truth in 1.4 % of
// replicates (two halves, 1 degree: 24 %).
TEST(WindowFigures, ErrorsOfMeansAndStandardDeviations) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> w(0.0, 1.0);
  const int n = 4000;
  const double sigma = 30.0, a = 0.9;
  const double truth = sigma / std::sqrt(2.0 * n);  // the sd of a std of n white values
  double sum_err = 0.0;
  int low = 0;
  for (int r = 0; r < 100; ++r) {
    std::vector<double> t, x, h;
    double v = w(rng);
    for (int k = 0; k < n; ++k) {
      t.push_back(k * 1e-3);
      v = a * v + std::sqrt(1.0 - a * a) * w(rng);
      x.push_back(150.0 + sigma * w(rng));
      h.push_back(0.05 + 0.01 * v);
    }
    const WindowFigures f = window_figures({t, x, x, h, {}, {}}, {0.0, 4.0, 1e-3, 2.0, 5.0});
    ASSERT_EQ(f.frames, n);
    EXPECT_EQ(f.bed_height_mean.error, mean_standard_error(h).standard_error);
    EXPECT_EQ(f.face_pressure_drop_std.value, f.pressure_drop_std.value);
    sum_err += f.pressure_drop_std.error;
    low += f.pressure_drop_std.error < 0.3 * truth;
  }
  // Each block's std has the standard error sigma/sqrt(2 n_block), so the blocks' sd over
  // sqrt(5) estimates sigma/sqrt(2 n), the whole window's, low by c4(5) = 0.9400 (the mean
  // of a sample sd of 5 normal values).
  EXPECT_NEAR(sum_err / 100.0 / (0.9400 * truth), 1.0, 0.10);
  EXPECT_LE(low, 5);  // 1.4 expected; P(5 or more) = 1.5 %
  // NaN samples (frames a resumed run has no value for) are left out of the figures; the
  // window still counts every frame.
  std::vector<double> t{0.0, 1.0, 2.0, 3.0}, x{std::nan(""), 1.0, 2.0, 3.0};
  const WindowFigures f = window_figures({t, x, {}, {}, {}, {}}, {0.0, 3.0, 1.0, 2.0, 5.0});
  EXPECT_EQ(f.frames, 4);
  EXPECT_DOUBLE_EQ(f.pressure_drop_mean.value, 2.0);
}

TEST(BinStatistics, GranularTemperatureOfAPrescribedField) {
  // Two bins over 100 frames. Bin 0: 10 particles whose vz = a s_m + offsets that sum to
  // zero, s_m = +1, -1 alternating, vx = 0.3 always: the cell mean is (0.3, 0, a s_m), its
  // time mean (0.3, 0, 0), its variance (0, 0, a^2) (eq. 25-27), theta = a^2/3 (eq. 28).
  // The particles' own spread around the cell mean is no granular temperature of Jung's.
  // Bin 1 holds one particle in every fourth frame only, vz = 1.
  const double a = 0.07;
  BinStatistics st(2);
  for (int m = 0; m < 100; ++m) {
    const double sm = m % 2 == 0 ? 1.0 : -1.0;
    std::vector<double> sx{0.0, 0.0}, sy{0.0, 0.0}, sz{0.0, 0.0};
    std::vector<std::int64_t> n{10, m % 4 == 0 ? 1 : 0};
    for (int k = 0; k < 10; ++k) {
      sx[0] += 0.3;
      sz[0] += a * sm + (k - 4.5) * 0.01;
    }
    if (n[1]) sz[1] = 1.0;
    st.add_frame(sx, sy, sz, n);
  }
  EXPECT_EQ(st.frames(0), 100);
  EXPECT_NEAR(st.mean(0, 0), 0.3, 1e-14);
  EXPECT_NEAR(st.mean(0, 2), 0.0, 1e-14);
  EXPECT_NEAR(st.variance(0, 2), a * a, 1e-14);
  EXPECT_NEAR(st.variance(0, 0), 0.0, 1e-14);
  EXPECT_NEAR(st.theta(0), a * a / 3.0, 1e-14);
  EXPECT_EQ(st.frames(1), 25);
  EXPECT_DOUBLE_EQ(st.mean(1, 2), 1.0);
  EXPECT_DOUBLE_EQ(st.variance(1, 2), 0.0);
  EXPECT_DOUBLE_EQ(st.mean_count(1), 0.25);
  EXPECT_TRUE(std::isnan(BinStatistics(1).mean(0, 2)));  // never occupied
}

TEST(MinimumFluidisation, FixedBedLineMeetsThePlateau) {
  // A ramp of U from 0.9 to 0 m/s in 10 000 records: dp = min(k U, W) with W = 186 Pa (the
  // Müller bed's weight per area) and U_mf = 0.35 m/s, plus noise of std 10 Pa. The fit
  // recovers U_mf to within the noise's effect on the two fitted lines (~1 %).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 10.0);
  const double w = 186.0, umf = 0.35;
  std::vector<double> u, dp;
  for (int k = 0; k < 10000; ++k) {
    u.push_back(0.9 * (1.0 - k / 9999.0));
    dp.push_back(std::min(w / umf * u.back(), w) + noise(rng));
  }
  const MinimumFluidisation m = fit_minimum_fluidisation(u, dp);
  ASSERT_TRUE(m.found);
  EXPECT_NEAR(m.velocity, umf, 0.01 * umf);
  EXPECT_NEAR(m.plateau, w, 1.0);
  EXPECT_NEAR(m.slope, w / umf, 0.02 * w / umf);
  EXPECT_NEAR(m.rms_residual, 10.0, 0.5);
  // A bed that never fluidises (dp proportional to U throughout) has no U_mf.
  std::vector<double> line;
  for (double v : u) line.push_back(400.0 * v + noise(rng));
  EXPECT_FALSE(fit_minimum_fluidisation(u, line).found);
}

TEST(MinimumFluidisation, KneeUnderABubblingPlateau) {
  // A bubbling bed's plateau is noisy (std 50 Pa, the wet bed's) where its fixed bed is
  // quiet (5 Pa): dp = min(W U / U_mf, W) with U_mf = 0.5 m/s over a ramp of 10 000
  // records. One straight line through all of it leaves only ~1.5x the two pieces' squared
  // residual (the plateau's noise dominates both), yet the knee is plain: each side of the
  // break is told apart from the other piece. U_mf within 2 % (the plateau's mean is known
  // to 50 / sqrt(4400) Pa, the break's position to the fixed-bed noise).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> quiet(0.0, 5.0), bubbling(0.0, 50.0);
  const double w = 186.0, umf = 0.5;
  std::vector<double> u, dp;
  for (int k = 0; k < 10000; ++k) {
    u.push_back(0.9 * (1.0 - k / 9999.0));
    dp.push_back(u.back() < umf ? w / umf * u.back() + quiet(rng) : w + bubbling(rng));
  }
  const MinimumFluidisation m = fit_minimum_fluidisation(u, dp);
  ASSERT_TRUE(m.found);
  EXPECT_NEAR(m.velocity, umf, 0.02 * umf);
  EXPECT_NEAR(m.plateau, w, 3.0);
  // A bed that never defluidised (the bubbling plateau down to U = 0) has no U_mf, though
  // a "line" through the noise of its lowest points always has some slope.
  for (int draw = 0; draw < 10; ++draw) {
    std::vector<double> flat;
    for (std::size_t k = 0; k < u.size(); ++k) flat.push_back(w + bubbling(rng));
    EXPECT_FALSE(fit_minimum_fluidisation(u, flat).found) << "draw " << draw;
  }
}

TEST(MinimumFluidisation, NoneFromASliverOfTheRamp) {
  // A run stopped 35 ms into the ramp (U from 0.9 to 0.897 m/s) sees only the fluidised
  // bed's fluctuations (dp = 181 +- 50 Pa, the wet bed's): any "knee" there is noise, and
  // its fixed-bed line is steep and far from dp = 0 at U = 0 (Ergun). Over 20 noise draws
  // no U_mf may be reported.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 50.0);
  for (int draw = 0; draw < 20; ++draw) {
    std::vector<double> u, dp;
    for (int k = 0; k < 35; ++k) {
      u.push_back(0.9 - 0.003 * k / 34.0);
      dp.push_back(181.0 + noise(rng));
    }
    EXPECT_FALSE(fit_minimum_fluidisation(u, dp).found) << "draw " << draw;
  }
}

TEST(MixingTime, FirstReachingTheFractionOfThePlateau) {
  // M(t) = 0.9 (1 - exp(-t/tau)) sampled every 1 ms: 95 % of 0.9 at t = tau ln 20.
  const double tau = 0.8;
  std::vector<double> t, m;
  for (int k = 0; k <= 15000; ++k) {
    t.push_back(k * 1e-3);
    m.push_back(0.9 * (1.0 - std::exp(-t.back() / tau)));
  }
  EXPECT_NEAR(time_to_reach(t, m, 0.9, 0.95), tau * std::log(20.0), 1e-3);
  EXPECT_TRUE(std::isnan(time_to_reach(t, m, 1.0, 0.95)));  // 0.95 is never reached
  const WindowStats w = window_stats(t, m, 10.0, 15.0);
  EXPECT_EQ(w.samples, 5001);
  EXPECT_NEAR(w.mean, 0.9, 1e-5);
}

// The standard error of a correlated mean, on AR(1) series x_k = a x_k-1 + sqrt(1 - a^2) w_k
// (unit variance, integrated autocorrelation time (1 + a)/(1 - a) samples): the estimate
// against the spread of the means of 200 independent series. 200 replicates pin a standard
// deviation to ~5 %, so 15 % is three of those; the estimator's own bias at N/tau ~ 200 is
// a few per cent.
TEST(MeanError, MatchesTheSpreadOfCorrelatedMeans) {
  for (const double a : {0.0, 0.9}) {
    const double tau = (1.0 + a) / (1.0 - a);
    const int n = 4000, replicates = 200;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> w(0.0, 1.0);
    double sum_mean = 0.0, sum_mean2 = 0.0, sum_se = 0.0, sum_tau = 0.0;
    std::vector<double> x(n);
    for (int r = 0; r < replicates; ++r) {
      double v = w(rng);
      for (int k = 0; k < n; ++k) {
        v = a * v + std::sqrt(1.0 - a * a) * w(rng);
        x[static_cast<std::size_t>(k)] = v;
      }
      double m = 0.0;
      for (const double q : x) m += q;
      m /= n;
      sum_mean += m;
      sum_mean2 += m * m;
      const MeanError e = mean_standard_error(x);
      sum_se += e.standard_error;
      sum_tau += e.correlation_samples;
    }
    const double spread = std::sqrt(sum_mean2 / replicates - std::pow(sum_mean / replicates, 2));
    const double se = sum_se / replicates, tau_est = sum_tau / replicates;
    std::printf(
        "  a = %.1f: tau %.2f (exact %.2f); standard error %.4f, spread of the means %.4f "
        "(exact %.4f)\n",
        a, tau_est, tau, se, spread, std::sqrt(tau / n));
    EXPECT_NEAR(tau_est / tau, 1.0, 0.15);
    EXPECT_NEAR(se / spread, 1.0, 0.15);
  }
  EXPECT_TRUE(std::isnan(mean_standard_error(std::vector<double>{1.0, 2.0}).standard_error));
}

// Profiles across the 44 mm box in 2 mm bins at three heights: a central up-core (a cosine,
// symmetric), a wall-to-wall tilt (a sine, antisymmetric) and their sum, where the mirror
// correlation is (S - A) / (S + A) for the two parts' squared norms S and A.
TEST(ProfileFigures, SymmetryAndCoreOfPrescribedProfiles) {
  const double w = 0.044;
  std::vector<double> x;
  for (int i = 0; i < 22; ++i) x.push_back(0.001 + 0.002 * i);
  const auto profiles = [&](double a_sym, double a_anti) {
    std::vector<double> v;
    for (int h = 0; h < 3; ++h)
      for (const double xi : x)
        v.push_back(a_sym * std::cos(2.0 * std::numbers::pi * (xi - 0.5 * w) / w) +
                    a_anti * std::sin(std::numbers::pi * (xi - 0.5 * w) / w));
    return v;
  };
  const std::vector<double> theta(66, 0.02);
  const ProfileFigures core = profile_figures(x, profiles(0.05, 0.0), theta, w);
  EXPECT_NEAR(core.symmetry, 1.0, 1e-12);
  // Centre: the 6 bins at 17..27 mm; walls: the 2 bins at 1, 3 and at 41, 43 mm.
  double centre = 0.0, wall = 0.0;
  for (const double xi : x) {
    const double c = 0.05 * std::cos(2.0 * std::numbers::pi * (xi - 0.5 * w) / w);
    if (std::abs(xi - 0.5 * w) < 0.006) centre += c / 6.0;
    else if (std::min(xi, w - xi) < 0.004) wall += c / 4.0;
  }
  EXPECT_NEAR(core.centre_minus_wall, centre - wall, 1e-15);
  EXPECT_GT(core.centre_minus_wall, 0.08);  // an up-core of 0.05 m/s over walls going down
  EXPECT_NEAR(core.theta_zz_mean, 0.02, 1e-15);

  const ProfileFigures tilt = profile_figures(x, profiles(0.0, 0.03), theta, w);
  EXPECT_NEAR(tilt.symmetry, -1.0, 1e-12);
  EXPECT_NEAR(tilt.centre_minus_wall, 0.0, 1e-15);  // up one wall, down the other

  const std::vector<double> sum = profiles(0.05, 0.03);
  const std::vector<double> s = profiles(0.05, 0.0), a = profiles(0.0, 0.03);
  double ss = 0.0, aa = 0.0;
  for (std::size_t i = 0; i < sum.size(); ++i) {
    ss += s[i] * s[i];
    aa += a[i] * a[i];
  }
  EXPECT_NEAR(profile_figures(x, sum, theta, w).symmetry, (ss - aa) / (ss + aa), 1e-12);

  // An empty bin is left out with its mirror; nothing left gives NaN.
  std::vector<double> holed = profiles(0.05, 0.0);
  holed[3] = std::nan("");
  EXPECT_NEAR(profile_figures(x, holed, theta, w).symmetry, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(profile_figures(x, std::vector<double>(66, std::nan("")), theta, w).symmetry));
}

TEST(Tags, MedianHeightSplitsTheBedInHalves) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 0.03);
  std::vector<double> z(9240);
  for (double& v : z) v = u(rng);
  std::vector<std::int32_t> tag(z.size(), 7);
  tag_by_median_height(z, tag);
  std::int64_t ones = 0;
  double lowest_one = 1.0, highest_zero = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    ASSERT_TRUE(tag[i] == 0 || tag[i] == 1);
    ones += tag[i];
    if (tag[i]) lowest_one = std::min(lowest_one, z[i]);
    else highest_zero = std::max(highest_zero, z[i]);
  }
  EXPECT_EQ(ones, 4620);  // above the median, element 4619 (0-based) of the 9240 sorted
  EXPECT_GT(lowest_one, highest_zero);
}

}  // namespace
}  // namespace wetbed
