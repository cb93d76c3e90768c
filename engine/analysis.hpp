#pragma once
// Measurements of a bed (MODEL.md 7): the building blocks of the analysis observers.
// Plain functions of particle data and series; they allocate their own scratch.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/gas_grid.hpp"

namespace wetbed {

// Lacey mixing index (MODEL.md 7.4; paper eq. 29, 30 with the square eq. 29 drops):
// over the sample cells holding at least n_min particles, c_i the fraction of tag-1
// particles, sigma^2 = sum (c_i - P)^2/(N - 1) with P the overall tag-1 fraction of the
// sampled particles, sigma_0^2 = P(1 - P), sigma_r^2 = P(1 - P)/n_bar (n_bar the mean
// particles per sampled cell); M = (sigma_0^2 - sigma^2)/(sigma_0^2 - sigma_r^2):
// 0 segregated, 1 fully mixed.
struct LaceyIndex {
  double index = 0.0;          // M
  double sigma2 = 0.0, sigma0_2 = 0.0, sigmar_2 = 0.0;
  std::int64_t sampled_cells = 0;
  double mean_per_cell = 0.0;  // n_bar
};
LaceyIndex lacey_index(const GasGrid& cells, std::span<const double> x, std::span<const double> y,
                       std::span<const double> z, std::span<const std::int32_t> tag,
                       int n_min = 5);

// One-sided periodogram of the mean-removed series sampled every dt (MODEL.md 7.3):
// frequencies k/(n dt) for k = 0..n/2 and the power at each.
struct Spectrum {
  std::vector<double> frequency, power;
  double dominant = 0.0;  // frequency of the largest power above zero, Hz
};
Spectrum power_spectrum(std::span<const double> series, double dt);

}  // namespace wetbed
