#include "io/analysis_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include <toml++/toml.h>

#include "engine/analysis/analysis.hpp"
#include "io/hdf5.hpp"

namespace wetbed::io {

namespace {

hsize_t size(const std::vector<double>& v) { return static_cast<hsize_t>(v.size()); }

hid_t make_group(hid_t parent, const char* name) {
  return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

// The windowed figures by their /analysis names (each also written as <name>_err).
std::vector<std::pair<std::string, Estimate>> figure_list(const WindowFigures& f) {
  return {{"pressure_drop_mean", f.pressure_drop_mean},
          {"pressure_drop_std", f.pressure_drop_std},
          {"face_pressure_drop_mean", f.face_pressure_drop_mean},
          {"face_pressure_drop_std", f.face_pressure_drop_std},
          {"bed_height_mean", f.bed_height_mean},
          {"bed_height_std", f.bed_height_std},
          {"dominant_frequency", f.dominant_frequency},
          {"dominant_frequency_long", f.dominant_frequency_long},
          {"mixing_final", f.mixing_final},
          {"mixing_final_paper", f.mixing_final_paper}};
}

}  // namespace

void write_analysis(hid_t file, const BedResults& r) {
  h5::Handle g(make_group(file, "/analysis"), H5Gclose, "creating /analysis");
  const hid_t a = g.get();
  h5::write_attribute(a, "window_start", r.window_start);
  h5::write_attribute(a, "window_end", r.window_end);
  const WindowFigures& f = r.figures;
  h5::write_attribute(a, "window_frames", f.frames);
  for (const auto& [name, e] : figure_list(f)) {
    h5::write_attribute(a, name, e.value);
    h5::write_attribute(a, name + "_err", e.error);
  }
  h5::write_attribute(a, "mixing_start", r.mixing_start);
  h5::write_attribute(a, "mixing_time", r.mixing_time);
  h5::write_attribute(a, "ramp", static_cast<std::int64_t>(r.ramp));
  h5::write_attribute(a, "ramp_start", r.ramp_start);
  h5::write_attribute(a, "ramp_end", r.ramp_end);
  h5::write_attribute(a, "ramp_complete", static_cast<std::int64_t>(r.ramp_complete));
  h5::write_attribute(a, "ramp_frames", r.ramp_frames);
  const MinimumFluidisation& m = r.minimum_fluidisation;
  const double nan = std::nan("");
  h5::write_attribute(a, "u_mf", m.found ? m.velocity : nan);
  h5::write_attribute(a, "fixed_bed_intercept", m.intercept);
  h5::write_attribute(a, "fixed_bed_slope", m.slope);
  h5::write_attribute(a, "fluidised_plateau", m.plateau);
  h5::write_attribute(a, "u_mf_fit_rms", m.rms_residual);
  h5::write_attribute(a, "defluidisation_time", r.defluidisation_time);

  {
    h5::Handle s(make_group(a, "spectrum"), H5Gclose, "creating /analysis/spectrum");
    h5::write_array(s.get(), "frequency", f.spectrum.frequency, {size(f.spectrum.frequency)});
    h5::write_array(s.get(), "power", f.spectrum.power, {size(f.spectrum.power)});
  }
  {
    h5::Handle s(make_group(a, "spectrum_long"), H5Gclose, "creating /analysis/spectrum_long");
    h5::write_array(s.get(), "frequency", f.spectrum_long.frequency, {size(f.spectrum_long.frequency)});
    h5::write_array(s.get(), "power", f.spectrum_long.power, {size(f.spectrum_long.power)});
  }
  {
    h5::Handle p(make_group(a, "profiles"), H5Gclose, "creating /analysis/profiles");
    const hsize_t nh = size(r.heights), nx = size(r.profile_x);
    h5::write_array(p.get(), "heights", r.heights, {nh});
    h5::write_array(p.get(), "x", r.profile_x, {nx});
    h5::write_array(p.get(), "vz", r.profile_vz, {nh, nx});
    h5::write_array(p.get(), "theta", r.profile_theta, {nh, nx});
    h5::write_array(p.get(), "theta_zz", r.profile_theta_zz, {nh, nx});
    h5::write_array(p.get(), "frames", r.profile_frames, {nh, nx});
  }
  {
    h5::Handle p(make_group(a, "map"), H5Gclose, "creating /analysis/map");
    const hsize_t nx = size(r.map_x), nz = size(r.map_z);
    h5::write_array(p.get(), "x", r.map_x, {nx});
    h5::write_array(p.get(), "z", r.map_z, {nz});
    h5::write_array(p.get(), "vz", r.map_vz, {nz, nx});
    h5::write_array(p.get(), "count", r.map_count, {nz, nx});
  }
}

namespace {

// A whole 1-D dataset of doubles (a time series), empty when absent.
std::vector<double> read_series(hid_t file, const char* path) {
  std::vector<double> out;
  if (H5Lexists(file, "/timeseries", H5P_DEFAULT) <= 0 || H5Lexists(file, path, H5P_DEFAULT) <= 0) return out;
  h5::Handle ds(H5Dopen2(file, path, H5P_DEFAULT), H5Dclose, std::string("opening ") + path);
  h5::Handle space(H5Dget_space(ds.get()), H5Sclose, "space");
  hsize_t n = 0;
  if (H5Sget_simple_extent_ndims(space.get()) != 1) return out;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  out.resize(n);
  if (n > 0 && H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw h5::Error(std::string("reading ") + path);
  return out;
}

// The headline figures of a run's time series (for a run that stopped before writing
// /analysis, killed or still running, those so far: the window clipped to the last record).
void figures_from_series(hid_t file, double t0, double t1, double segment, double long_segment,
                         double plateau_fraction, std::map<std::string, double>& fig) {
  const std::vector<double> t = read_series(file, "/timeseries/time");
  const std::vector<double> m = read_series(file, "/timeseries/mixing_index");
  if (t.size() < 2 || m.size() != t.size()) return;
  const std::vector<double> dp = read_series(file, "/timeseries/pressure_drop");
  const std::vector<double> face = read_series(file, "/timeseries/face_pressure_drop");
  const std::vector<double> h = read_series(file, "/timeseries/bed_height");
  const std::vector<double> mp = read_series(file, "/timeseries/mixing_index_paper");
  const double dt = t[1] - t[0];
  if (t0 >= t.back()) t0 = 0.5 * t.back();
  t1 = std::min(t1, t.back());
  fig["window_start"] = t0;
  fig["window_end"] = t1;
  const WindowSeries series{t, dp, face, h, m, mp};
  const WindowFigures f = window_figures(series, {t0 - 0.5 * dt, t1 + 0.5 * dt, dt, segment, long_segment});
  fig["window_frames"] = static_cast<double>(f.frames);
  for (const auto& [name, e] : figure_list(f)) {
    fig[name] = e.value;
    fig[name + "_err"] = e.error;
  }
  fig["mixing_start"] = m.front();
  fig["mixing_time"] = mixing_time(t, m, f.frames, f.mixing_final.value, plateau_fraction);
}

// U_mf and the defluidisation time of a finished run's ramp, from its records.
void ramp_from_series(hid_t file, const std::vector<std::pair<double, double>>& inflow,
                      std::map<std::string, double>& fig) {
  const std::vector<double> t = read_series(file, "/timeseries/time");
  const std::vector<double> u = read_series(file, "/timeseries/superficial_velocity");
  const std::vector<double> dp = read_series(file, "/timeseries/pressure_drop");
  if (t.empty() || u.size() != t.size() || dp.size() != t.size()) return;
  const RampFigures r = ramp_figures(inflow, t, u, dp);
  if (!r.ramp) return;
  const MinimumFluidisation& m = r.fit;
  fig["u_mf"] = m.found ? m.velocity : std::numeric_limits<double>::quiet_NaN();
  fig["fixed_bed_intercept"] = m.intercept;
  fig["fixed_bed_slope"] = m.slope;
  fig["fluidised_plateau"] = m.plateau;
  fig["u_mf_fit_rms"] = m.rms_residual;
  fig["defluidisation_time"] = r.defluidisation_time;
}

// Every numeric attribute of an object, by name.
herr_t collect_attribute(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto* out = static_cast<std::map<std::string, double>*>(data);
  h5::Handle at(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, "attribute");
  h5::Handle type(H5Aget_type(at.get()), H5Tclose, "type");
  const H5T_class_t c = H5Tget_class(type.get());
  if (c != H5T_FLOAT && c != H5T_INTEGER) return 0;
  double v = 0.0;
  if (H5Aread(at.get(), H5T_NATIVE_DOUBLE, &v) >= 0) (*out)[name] = v;
  return 0;
}

}  // namespace

RunReport read_run_report(const std::string& path) {
  RunReport r;
  r.path = path;
  r.name = std::filesystem::path(path).stem().string();
  if (!std::filesystem::exists(path)) throw h5::Error(path + ": no such file");
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose,
                  path + ": not an HDF5 file");
  if (H5Lexists(file.get(), "/case", H5P_DEFAULT) <= 0)
    throw h5::Error(path + ": not a wetbed run file (no /case group)");
  double area = 0.0, box_width = 0.0;
  double t0 = 5.0, t1 = 15.0, segment = 2.0, long_segment = 5.0, plateau = 0.95;
  std::vector<std::pair<double, double>> inflow;
  bool gas = false;
  {
    h5::Handle c(H5Gopen2(file.get(), "/case", H5P_DEFAULT), H5Gclose, path + ": /case");
    const std::string text = h5::read_string_attribute(c.get(), "toml");
    try {
      const toml::table t = toml::parse(text);
      r.duration = t["run"]["duration"].value_or(0.0);
      r.relative_volume = t["liquid"]["relative_volume"].value_or(0.0);
      if (const toml::array* in = t["gas"]["inflow"].as_array(); in && !in->empty()) {
        if (const toml::array* first = in->get(0)->as_array(); first && first->size() == 2)
          r.superficial_velocity = first->get(1)->value_or(0.0);
        for (const toml::node& point : *in)
          if (const toml::array* p = point.as_array(); p && p->size() == 2)
            inflow.emplace_back(p->get(0)->value_or(0.0), p->get(1)->value_or(0.0));
      }
      gas = t["gas"].is_table();
      if (auto u = t["gas"]["superficial_velocity"].value<double>()) r.superficial_velocity = *u;
      box_width = t["box"]["size"][0].value_or(0.0);
      area = box_width * t["box"]["size"][1].value_or(0.0);
      t0 = t["analysis"]["average"][0].value_or(t0);
      t1 = t["analysis"]["average"][1].value_or(t1);
      segment = t["analysis"]["spectrum_segment"].value_or(segment);
      long_segment = t["analysis"]["spectrum_segment_long"].value_or(long_segment);
      plateau = t["analysis"]["mixing_plateau"].value_or(plateau);
    } catch (const toml::parse_error&) {
      throw h5::Error(path + ": /case toml attribute does not parse");
    }
  }
  if (H5Lexists(file.get(), "/summary", H5P_DEFAULT) > 0) {
    h5::Handle s(H5Gopen2(file.get(), "/summary", H5P_DEFAULT), H5Gclose, path + ": /summary");
    if (H5Aexists(s.get(), "status") > 0) r.status = h5::read_string_attribute(s.get(), "status");
    if (H5Aexists(s.get(), "wall_seconds") > 0)
      r.wall_seconds = h5::read_double_attribute(s.get(), "wall_seconds");
    if (H5Aexists(s.get(), "particle_steps_per_second") > 0)
      r.particle_steps_per_second = h5::read_double_attribute(s.get(), "particle_steps_per_second");
    if (H5Aexists(s.get(), "weight") > 0 && area > 0.0)
      r.weight_per_area = h5::read_double_attribute(s.get(), "weight") / area;
    // The time the run reached (a failed or interrupted run stops short of the case's).
    if (H5Aexists(s.get(), "time") > 0) r.duration = h5::read_double_attribute(s.get(), "time");
  } else {
    r.status = "unfinished";
  }
  if (H5Lexists(file.get(), "/analysis", H5P_DEFAULT) > 0) {
    h5::Handle a(H5Gopen2(file.get(), "/analysis", H5P_DEFAULT), H5Gclose, path + ": /analysis");
    hsize_t idx = 0;
    H5Aiterate2(a.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attribute, &r.figures);
    r.has_analysis = true;
  }
  // The time-series figures as this build computes them, from the records (for a run of
  // this build the same as its /analysis; for an older build's, with today's estimators).
  // An unfinished run's window is clipped to its last record.
  figures_from_series(file.get(), t0, t1, segment, long_segment, plateau, r.figures);
  if (r.has_analysis && gas) ramp_from_series(file.get(), inflow, r.figures);
  if (r.has_analysis) {
    const Array x = read_array(path, "/analysis/profiles/x");
    const Array vz = read_array(path, "/analysis/profiles/vz");
    const Array theta_zz = read_array(path, "/analysis/profiles/theta_zz");
    const ProfileFigures p = profile_figures(x.data, vz.data, theta_zz.data, box_width);
    r.figures["profile_symmetry"] = p.symmetry;
    r.figures["vz_centre_minus_wall"] = p.centre_minus_wall;
    r.figures["theta_zz_mean"] = p.theta_zz_mean;
  } else {
    r.from_series = !r.figures.empty();
  }
  return r;
}

Array read_array(const std::string& path, const std::string& dataset) {
  Array a;
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose,
                  path + ": not an HDF5 file");
  // Every link on the way must exist (H5Lexists fails on a missing parent).
  for (std::size_t k = dataset.find('/', 1);; k = dataset.find('/', k + 1)) {
    const std::string prefix = dataset.substr(0, k);
    if (H5Lexists(file.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return a;
    if (k == std::string::npos) break;
  }
  h5::Handle ds(H5Dopen2(file.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose, path + ": " + dataset);
  h5::Handle space(H5Dget_space(ds.get()), H5Sclose, "space");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  std::size_t n = 1;
  for (const hsize_t v : d) {
    a.shape.push_back(static_cast<std::size_t>(v));
    n *= static_cast<std::size_t>(v);
  }
  a.data.resize(n);
  if (n > 0 && H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()) < 0)
    throw h5::Error(path + ": cannot read " + dataset);
  return a;
}

}  // namespace wetbed::io
