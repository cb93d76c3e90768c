// The bed measurements on synthetic input with known answers (MODEL.md 7.3, 7.4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "engine/analysis.hpp"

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
  for (int k = 0; k < 8000; ++k) s.push_back(180.0 + 25.0 * std::sin(2.0 * std::numbers::pi * 3.25 * k * 1e-3));
  const Spectrum p = power_spectrum(s, 1e-3);
  EXPECT_DOUBLE_EQ(p.dominant, 3.25);
  // Parseval: the one-sided PSD integrates to the variance 25^2/2.
  double integral = 0.0;
  for (double v : p.power) integral += v * (p.frequency[1] - p.frequency[0]);
  EXPECT_NEAR(integral, 25.0 * 25.0 / 2.0, 1e-6);
  // Mean removed: nothing at zero frequency.
  EXPECT_LT(p.power[0], 1e-12);
}

}  // namespace
}  // namespace wetbed
