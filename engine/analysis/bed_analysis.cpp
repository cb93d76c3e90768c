#include "engine/analysis/bed_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wetbed {

namespace {

int bin_count(double extent, double bin) { return std::max(1, static_cast<int>(std::lround(extent / bin))); }

std::vector<double> centres(int n, double extent) {
  std::vector<double> c(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) c[static_cast<std::size_t>(k)] = (k + 0.5) * extent / n;
  return c;
}

}  // namespace

BedAnalysis::BedAnalysis(const Scene& scene)
    : settings_(scene.analysis),
      gas_(scene.gas),
      box_(scene.box),
      frame_dt_(scene.timeseries_interval),
      cells_(scene.box, scene.analysis.mixing_cells) {
  bins_x_ = bin_count(box_.x(), settings_.bin);
  bins_z_ = bin_count(box_.z(), settings_.bin);
  profiles_.assign(settings_.profile_heights.size(), BinStatistics(static_cast<std::size_t>(bins_x_)));
  map_ = BinStatistics(static_cast<std::size_t>(bins_x_) * static_cast<std::size_t>(bins_z_));
}

void BedAnalysis::save_state(StateArchive& a) const {
  a.put_reals("analysis.time", time_);
  a.put_reals("analysis.velocity", velocity_);
  a.put_reals("analysis.pressure_drop", pressure_drop_);
  a.put_reals("analysis.bed_height", bed_height_);
  a.put_reals("analysis.mixing", mixing_);
  a.put_reals("analysis.face_pressure_drop", face_pressure_drop_);
  a.put_reals("analysis.mixing_paper", mixing_paper_);
  for (std::size_t h = 0; h < profiles_.size(); ++h)
    profiles_[h].save_state(a, "analysis.profile" + std::to_string(h));
  map_.save_state(a, "analysis.map");
}

void BedAnalysis::restore_state(const StateArchive& a) {
  a.get_reals("analysis.time", time_);
  a.get_reals("analysis.velocity", velocity_);
  a.get_reals("analysis.pressure_drop", pressure_drop_);
  a.get_reals("analysis.bed_height", bed_height_);
  a.get_reals("analysis.mixing", mixing_);
  const std::size_t n = time_.size();
  // Checkpoints from before these series: the frames so far have none.
  for (auto [name, series] : {std::pair{"analysis.face_pressure_drop", &face_pressure_drop_},
                              std::pair{"analysis.mixing_paper", &mixing_paper_}}) {
    if (a.has(name)) a.get_reals(name, *series);
    else series->assign(n, std::numeric_limits<double>::quiet_NaN());
  }
  if (velocity_.size() != n || pressure_drop_.size() != n || bed_height_.size() != n || mixing_.size() != n ||
      face_pressure_drop_.size() != n || mixing_paper_.size() != n)
    throw StateError("the checkpoint's analysis series differ in length");
  for (std::size_t h = 0; h < profiles_.size(); ++h)
    profiles_[h].restore_state(a, "analysis.profile" + std::to_string(h));
  map_.restore_state(a, "analysis.map");
}

LaceyIndex BedAnalysis::observe(const ParticleStore& p, const Diagnostics& d) {
  const LaceyIndex m = lacey_index(cells_, p.x, p.y, p.z, p.tag, settings_.mixing_min_particles);
  time_.push_back(d.time);
  velocity_.push_back(d.superficial_velocity);
  pressure_drop_.push_back(d.pressure_drop);
  bed_height_.push_back(d.bed_height);
  mixing_.push_back(m.index);
  face_pressure_drop_.push_back(d.face_pressure_drop);
  mixing_paper_.push_back(m.index_paper);
  // Half a frame of slack so that records at the window's ends count.
  const double slack = 0.5 * frame_dt_;
  if (d.time >= settings_.average_start - slack && d.time <= settings_.average_end + slack) accumulate(p);
  return m;
}

void BedAnalysis::accumulate(const ParticleStore& p) {
  const std::size_t n = p.size();
  const double wx = box_.x() / bins_x_, wz = box_.z() / bins_z_;
  auto x_bin = [&](double x) { return std::clamp(static_cast<int>(std::floor(x / wx)), 0, bins_x_ - 1); };
  auto reset = [&](std::size_t bins) {
    sx_.assign(bins, 0.0);
    sy_.assign(bins, 0.0);
    sz_.assign(bins, 0.0);
    n_.assign(bins, 0);
  };
  auto add = [&](std::size_t b, std::size_t i) {
    sx_[b] += p.vx[i];
    sy_[b] += p.vy[i];
    sz_[b] += p.vz[i];
    ++n_[b];
  };
  for (std::size_t h = 0; h < profiles_.size(); ++h) {
    const double z0 = settings_.profile_heights[h] - 0.5 * settings_.slab;
    const double z1 = settings_.profile_heights[h] + 0.5 * settings_.slab;
    reset(static_cast<std::size_t>(bins_x_));
    for (std::size_t i = 0; i < n; ++i)
      if (p.z[i] >= z0 && p.z[i] < z1) add(static_cast<std::size_t>(x_bin(p.x[i])), i);
    profiles_[h].add_frame(sx_, sy_, sz_, n_);
  }
  reset(static_cast<std::size_t>(bins_x_) * static_cast<std::size_t>(bins_z_));
  for (std::size_t i = 0; i < n; ++i) {
    const int k = std::clamp(static_cast<int>(std::floor(p.z[i] / wz)), 0, bins_z_ - 1);
    add(static_cast<std::size_t>(k) * static_cast<std::size_t>(bins_x_) +
            static_cast<std::size_t>(x_bin(p.x[i])),
        i);
  }
  map_.add_frame(sx_, sy_, sz_, n_);
}

BedResults BedAnalysis::results() const {
  BedResults r;
  const double end = time_.empty() ? 0.0 : time_.back();
  r.window_start = settings_.average_start;
  r.window_end = std::min(settings_.average_end, end);
  r.spectrum_segment = settings_.spectrum_segment;
  r.spectrum_segment_long = settings_.spectrum_segment_long;
  const double slack = 0.5 * frame_dt_;
  const double t0 = r.window_start - slack, t1 = r.window_end + slack;
  const WindowSeries series{time_, pressure_drop_, face_pressure_drop_, bed_height_, mixing_, mixing_paper_};
  r.figures = window_figures(
      series, {t0, t1, frame_dt_, settings_.spectrum_segment, settings_.spectrum_segment_long});
  r.mixing_start = mixing_.empty() ? 0.0 : mixing_.front();
  r.mixing_time =
      mixing_time(time_, mixing_, r.figures.frames, r.figures.mixing_final.value, settings_.mixing_plateau);

  // The ramp: the last segment of the inflow schedule along which U falls.
  if (gas_.enabled) {
    const RampFigures ramp = ramp_figures(gas_.inflow, time_, velocity_, pressure_drop_);
    r.ramp = ramp.ramp;
    r.ramp_start = ramp.start;
    r.ramp_end = ramp.end;
    r.ramp_frames = ramp.frames;
    r.ramp_complete = ramp.ramp && end >= ramp.end - slack;
    r.minimum_fluidisation = ramp.fit;
    r.defluidisation_time = ramp.defluidisation_time;
  } else {
    r.defluidisation_time = std::numeric_limits<double>::quiet_NaN();
  }

  r.heights = settings_.profile_heights;
  r.profile_x = centres(bins_x_, box_.x());
  for (const BinStatistics& s : profiles_)
    for (std::size_t b = 0; b < s.bins(); ++b) {
      r.profile_vz.push_back(s.mean(b, 2));
      r.profile_theta.push_back(s.theta(b));
      r.profile_theta_zz.push_back(s.variance(b, 2));
      r.profile_frames.push_back(s.frames(b));
    }
  r.map_x = r.profile_x;
  r.map_z = centres(bins_z_, box_.z());
  for (std::size_t b = 0; b < map_.bins(); ++b) {
    r.map_vz.push_back(map_.mean(b, 2));
    r.map_count.push_back(map_.mean_count(b));
  }
  return r;
}

}  // namespace wetbed
