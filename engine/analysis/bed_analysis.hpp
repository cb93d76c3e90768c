#pragma once
// The measurements of a running bed (MODEL.md 7), as an observer: the runner hands it the
// particles and the diagnostics at every time-series record (a "frame", 1 ms by default)
// and asks for the results at the end. It keeps the per-frame series it needs (time, U,
// pressure drop, bed height, mixing index) and accumulates the time averages (profiles,
// map) over the averaging window; nothing here touches files.
#include <cstdint>
#include <vector>

#include "engine/analysis/analysis.hpp"
#include "engine/diagnostics.hpp"
#include "engine/gas/gas_grid.hpp"
#include "engine/scene.hpp"
#include "engine/state/particle_store.hpp"

namespace wetbed {

struct BedResults {
  double window_start = 0.0, window_end = 0.0;                 // s, the averaging window used
  double spectrum_segment = 0.0, spectrum_segment_long = 0.0;  // s, the Welch segments asked for
  // Over the window, with their uncertainties (7.1-7.4): frames, pressure drop (from the
  // bottom cell layer and from the distributor face), bed height, spectra and dominant
  // frequencies, the final mixing index (its plateau) in both forms.
  WindowFigures figures;
  double mixing_start = 0.0;  // M of the first frame
  double mixing_time = 0.0;   // first reaching mixing_plateau x the final M;
                              // NaN: never, or not mixed (final - start < 0.5)
  // 7.5, scenes whose inflow ends in a falling ramp.
  bool ramp = false;                        // the schedule has one
  bool ramp_complete = false;               // and the run went to its end
  double ramp_start = 0.0, ramp_end = 0.0;  // s
  std::int64_t ramp_frames = 0;             // records on the ramp
  MinimumFluidisation minimum_fluidisation;
  double defluidisation_time = 0.0;  // s, when U(t) = U_mf on the ramp; NaN if none
  // 7.6: per height, per x bin; 7.7: per z bin, per x bin ([z][x]).
  std::vector<double> heights, profile_x;                           // m
  std::vector<double> profile_vz, profile_theta, profile_theta_zz;  // [height][x]
  std::vector<std::int64_t> profile_frames;                         // frames with particles, [height][x]
  std::vector<double> map_x, map_z;                                 // bin centres, m
  std::vector<double> map_vz, map_count;                            // [z][x]: mean vz, particles per frame
};

class BedAnalysis {
 public:
  explicit BedAnalysis(const Scene& scene);

  // One frame; returns the Lacey mixing index of it.
  LaceyIndex observe(const ParticleStore& p, const Diagnostics& d);
  BedResults results() const;
  // Checkpoints: the per-frame series and the window's accumulators.
  void save_state(StateArchive& a) const;
  void restore_state(const StateArchive& a);

  // The per-frame series.
  const std::vector<double>& times() const { return time_; }
  const std::vector<double>& mixing_index() const { return mixing_; }
  const GasGrid& mixing_cells() const { return cells_; }
  double frame_interval() const { return frame_dt_; }

 private:
  void accumulate(const ParticleStore& p);

  Analysis settings_;
  Gas gas_;  // for the inflow schedule (the ramp)
  Vec3 box_;
  double frame_dt_;
  GasGrid cells_;
  std::vector<double> time_, velocity_, pressure_drop_, bed_height_, mixing_;
  std::vector<double> face_pressure_drop_, mixing_paper_;  // NaN for frames a resumed run
                                                           // took from an older checkpoint
  int bins_x_ = 0, bins_z_ = 0;
  std::vector<BinStatistics> profiles_;  // one per height
  BinStatistics map_;
  // Scratch per frame.
  std::vector<double> sx_, sy_, sz_;
  std::vector<std::int64_t> n_;
};

}  // namespace wetbed
