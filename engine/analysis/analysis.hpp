#pragma once
// Measurements of a bed (MODEL.md 7): the building blocks of the analysis observers.
// Plain functions of particle data and series; they allocate their own scratch.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/state/state_archive.hpp"

#include "engine/gas/gas_grid.hpp"

namespace wetbed {

// Lacey mixing index (MODEL.md 7.4; paper eq. 29, 30 with the square eq. 29 drops):
// over the sample cells holding at least n_min particles, c_i the fraction of tag-1
// particles, sigma^2 = sum (c_i - P)^2/(N - 1) with P the overall tag-1 fraction of the
// sampled particles, sigma_0^2 = P(1 - P), sigma_r^2 = P(1 - P)/n_bar (n_bar the mean
// particles per sampled cell); M = (sigma_0^2 - sigma^2)/(sigma_0^2 - sigma_r^2):
// 0 segregated, 1 fully mixed. index_paper is the same M in the paper's printed form,
// sigma_r^2 = P(1 - P)/N with N the number of sampled cells (MODEL.md 9).
struct LaceyIndex {
  double index = 0.0;        // M
  double index_paper = 0.0;  // M with the paper's sigma_r^2
  double sigma2 = 0.0, sigma0_2 = 0.0, sigmar_2 = 0.0;
  std::int64_t sampled_cells = 0;
  double mean_per_cell = 0.0;  // n_bar
};
LaceyIndex lacey_index(const GasGrid& cells, std::span<const double> x, std::span<const double> y,
                       std::span<const double> z, std::span<const std::int32_t> tag, int n_min = 5);

// One-sided periodogram of the mean-removed series sampled every dt (MODEL.md 7.3):
// frequencies k/(n dt) for k = 0..n/2 and the power at each.
struct Spectrum {
  std::vector<double> frequency, power;
  double dominant = 0.0;  // frequency of the largest power above zero, Hz
};
Spectrum power_spectrum(std::span<const double> series, double dt);
// Welch's estimate: Hann-windowed segments of `segment` samples overlapping by half, their
// periodograms averaged (one-sided PSD, units^2/Hz). A series shorter than a segment is
// one segment of its own length.
Spectrum welch_spectrum(std::span<const double> series, double dt, std::size_t segment);

// Time-averaged cell statistics of particle velocities (paper eq. 25-28, MODEL.md 7.6):
// every frame, the mean velocity of the particles in each bin (eq. 27); over the frames
// in which a bin holds particles, the mean of those means (eq. 26) and their variance
// per component (eq. 25); theta = the mean of the three variances (eq. 28).
class BinStatistics {
 public:
  explicit BinStatistics(std::size_t bins = 0);
  // One frame: per bin, the sum of the velocities and the particle count.
  void add_frame(std::span<const double> sum_vx, std::span<const double> sum_vy,
                 std::span<const double> sum_vz, std::span<const std::int64_t> count);
  std::size_t bins() const { return frames_.size(); }
  std::int64_t frames(std::size_t b) const { return frames_[b]; }
  double mean(std::size_t b, int axis) const;      // eq. 26; NaN for a bin never occupied
  double variance(std::size_t b, int axis) const;  // eq. 25 (diagonal), m^2/s^2
  double theta(std::size_t b) const;               // eq. 28
  double mean_count(std::size_t b) const;          // particles per frame (all frames)
  // Checkpoints: the sums under names that begin with `prefix`.
  void save_state(StateArchive& a, const std::string& prefix) const;
  void restore_state(const StateArchive& a, const std::string& prefix);

 private:
  std::vector<std::int64_t> frames_, particles_;
  std::vector<double> s1_[3], s2_[3];
  std::int64_t total_frames_ = 0;
};

// U_mf from a ramp (MODEL.md 7.5): the records (U, pressure drop) split at a break U_b
// into a fixed-bed line dp = a + b U below it and a plateau dp = c above it, the break
// chosen by least squares; U_mf is where the line meets the plateau, (c - a)/b. Found
// only when each side of the break is told apart from the other piece: below it the line
// leaves less than half the squared residual of the level c, above it the level less than
// half that of the line carried on; the line runs near zero at U = 0 and U_mf lies within
// the ramp.
struct MinimumFluidisation {
  bool found = false;
  double velocity = 0.0;                // U_mf, m/s
  double intercept = 0.0, slope = 0.0;  // fixed-bed line: a (Pa), b (Pa s/m)
  double plateau = 0.0;                 // c, Pa
  double rms_residual = 0.0;            // of the two-piece fit, Pa
};
MinimumFluidisation fit_minimum_fluidisation(std::span<const double> u, std::span<const double> dp);

// The ramp of an inflow schedule (piecewise linear (t, U) points: its last segment along
// which U falls) and what the records (t, U, pressure drop) on it give: U_mf, and the
// time the schedule passes it (the defluidisation time, NaN without a U_mf).
struct RampFigures {
  bool ramp = false;
  double start = 0.0, end = 0.0;  // s
  std::int64_t frames = 0;        // records on the ramp
  MinimumFluidisation fit;
  double defluidisation_time = 0.0;  // s
};
RampFigures ramp_figures(std::span<const std::pair<double, double>> inflow, std::span<const double> t,
                         std::span<const double> u, std::span<const double> dp);

// The first time at which the series reaches `fraction` of `plateau` (MODEL.md 7.4);
// NaN when it never does.
double time_to_reach(std::span<const double> t, std::span<const double> v, double plateau, double fraction);

// The mixing time of a series whose window mean (its plateau) is `plateau` over `frames`
// frames: the first reaching `fraction` of it. NaN for an empty window and for a bed that
// has not mixed (the plateau less than 0.5 above the first frame's M): a fraction of a
// low plateau is reached by the first fluctuation.
double mixing_time(std::span<const double> t, std::span<const double> m, std::int64_t frames, double plateau,
                   double fraction);

// Mean and sample standard deviation of the values whose time lies in [t0, t1].
struct WindowStats {
  double mean = 0.0, std_dev = 0.0;
  std::int64_t samples = 0;
};
WindowStats window_stats(std::span<const double> t, std::span<const double> v, double t0, double t1);

// The standard error of the mean of a correlated series (equally spaced samples):
// sqrt(var tau / N) with the integrated autocorrelation time tau = 1 + 2 sum_k rho_k in
// samples, summed by Geyer's initial positive sequence (pairs rho_2m + rho_2m+1 while
// positive), so an oscillating series' negative lobes end the sum. NaN below 8 samples.
struct MeanError {
  double standard_error = 0.0;
  double correlation_samples = 0.0;  // tau, samples
};
MeanError mean_standard_error(std::span<const double> v);

// A windowed figure and its uncertainty (NaN where it cannot be told).
struct Estimate {
  double value = 0.0;
  double error = 0.0;
};

// The headline figures of the per-frame series over [t0, t1] (MODEL.md 7.1-7.4), each
// with its uncertainty: a mean with its autocorrelation-corrected standard error
// (mean_standard_error), a standard deviation with the standard error of the mean of its
// values over five consecutive blocks of the window (batch means), a dominant frequency
// with that of its two halves, |a - b|/2, at least half a bin of its spectrum (a block
// shorter than the spectrum's segment would coarsen its bins; none for a pressure drop that
// does not fluctuate, pressure_is_still). Series may be empty (figures NaN); NaN samples
// (a series that a resumed run began late) are left out.
struct WindowSeries {
  std::span<const double> time, pressure_drop, face_pressure_drop, bed_height, mixing, mixing_paper;
};
struct WindowSettings {
  double t0 = 0.0, t1 = 0.0;  // s
  double frame_dt = 1e-3;     // s
  double segment = 2.0;       // s, Welch segment of the spectrum
  double long_segment = 5.0;  // s, Welch segment of the fine spectrum (clamped to the window)
};
struct WindowFigures {
  std::int64_t frames = 0;
  Estimate pressure_drop_mean, pressure_drop_std;            // Pa (7.1)
  Estimate face_pressure_drop_mean, face_pressure_drop_std;  // Pa, distributor face to outlet
  Estimate bed_height_mean, bed_height_std;                  // m (7.2)
  Estimate dominant_frequency, dominant_frequency_long;      // Hz (7.3)
  Estimate mixing_final, mixing_final_paper;                 // window mean of M (7.4)
  Spectrum spectrum, spectrum_long;                          // of the pressure drop
};
WindowFigures window_figures(const WindowSeries& s, const WindowSettings& w);

// A pressure drop whose std over the window is zero or at most this fraction of its mean
// does not fluctuate: its spectrum is round-off, and window_figures gives it no dominant frequency
// (NaN). A bed at rest reads about 1e-11 (the study's 0.1 % bed, a plug held at the lid:
// 5e-9 Pa of 606 Pa), a bubbling bed 0.1-0.3.
inline constexpr double still_pressure_fraction = 1e-9;
bool pressure_is_still(const WindowFigures& f);

// What the time-averaged profiles across x (MODEL.md 7.5, 7.6: [height][x] bins of a box
// of width W, centres `x`) say in three numbers, for the paper's statements about them
// (Fig. 7, 8, 17, 18): the mirror correlation of v_z, sum v(x) v(W - x) / sum v^2 pooled over
// the heights (+1 symmetric about the centre, -1 antisymmetric, 0 neither); v_z within
// 3W/22 of the centre minus v_z within W/11 of either wall (6 and 4 mm in the 44 mm bed,
// as scripts/sensitivity.py), averaged over the heights (> 0: a central up-core); and the
// mean theta_zz over the bins. Bins without frames (NaN) are left out, with their mirror
// bins. NaN where nothing is left.
struct ProfileFigures {
  double symmetry = 0.0;           // -1 .. 1
  double centre_minus_wall = 0.0;  // m/s
  double theta_zz_mean = 0.0;      // m^2/s^2
};
ProfileFigures profile_figures(std::span<const double> x, std::span<const double> vz,
                               std::span<const double> theta_zz, double width);

// Median-height tags (MODEL.md 5): 1 above the median of z, 0 at or below.
void tag_by_median_height(std::span<const double> z, std::span<std::int32_t> tag);

}  // namespace wetbed
