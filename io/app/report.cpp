#include "io/app/report.hpp"

#include <cmath>
#include <cstdio>
#include <functional>

#include <fmt/format.h>

#include "io/analysis_output.hpp"
#include "io/app/runner.hpp"
#include "io/hdf5.hpp"
#include "io/json.hpp"

namespace wetbed::io {

namespace {

struct Row {
  const char* label;  // the table
  const char* key;    // the JSON
  std::function<double(const RunReport&)> value;
  const char* format;  // for a finite value
  // The figure's uncertainty (/analysis <key>_err, scaled as the value), or none.
  std::function<double(const RunReport&)> error = nullptr;
};

double figure(const RunReport& r, const std::string& name) {
  const auto it = r.figures.find(name);
  return it == r.figures.end() ? std::nan("") : it->second;
}

// A row of an /analysis figure with its uncertainty, both times `scale`.
Row estimate(const char* label, const char* key, const char* format, double scale = 1.0) {
  const std::string name = key;
  return {label, key, [=](const RunReport& r) { return scale * figure(r, name); }, format,
          [=](const RunReport& r) { return scale * figure(r, name + "_err"); }};
}

const std::vector<Row>& rows() {
  static const std::vector<Row> list = {
      {"liquid V*", "relative_volume", [](const RunReport& r) { return r.relative_volume; }, "{:.3g}"},
      {"U at start (m/s)", "superficial_velocity", [](const RunReport& r) { return r.superficial_velocity; },
       "{:.3g}"},
      {"simulated (s)", "duration", [](const RunReport& r) { return r.duration; }, "{:.4g}"},
      {"window from (s)", "window_start", [](const RunReport& r) { return figure(r, "window_start"); },
       "{:.4g}"},
      {"window to (s)", "window_end", [](const RunReport& r) { return figure(r, "window_end"); }, "{:.4g}"},
      estimate("pressure drop (Pa)", "pressure_drop_mean", "{:.1f}"),
      estimate("  std (Pa)", "pressure_drop_std", "{:.1f}"),
      {"  / bed weight per area", "pressure_drop_over_weight",
       [](const RunReport& r) {
         return r.weight_per_area > 0 ? figure(r, "pressure_drop_mean") / r.weight_per_area : std::nan("");
       },
       "{:.3f}"},
      estimate("distributor dp (Pa)", "face_pressure_drop_mean", "{:.1f}"),
      estimate("  std (Pa)", "face_pressure_drop_std", "{:.1f}"),
      {"  / bed weight per area", "face_pressure_drop_over_weight",
       [](const RunReport& r) {
         return r.weight_per_area > 0 ? figure(r, "face_pressure_drop_mean") / r.weight_per_area
                                      : std::nan("");
       },
       "{:.3f}"},
      estimate("bed height (mm)", "bed_height_mean", "{:.2f}", 1e3),
      estimate("  std (mm)", "bed_height_std", "{:.2f}", 1e3),
      estimate("dominant frequency (Hz)", "dominant_frequency", "{:.3g}"),
      estimate("  long segments (Hz)", "dominant_frequency_long", "{:.3g}"),
      estimate("final mixing index", "mixing_final", "{:.3f}"),
      estimate("  paper's sigma_r", "mixing_final_paper", "{:.3f}"),
      {"mixing time (s)", "mixing_time", [](const RunReport& r) { return figure(r, "mixing_time"); },
       "{:.3f}"},
      {"U_mf (m/s)", "u_mf", [](const RunReport& r) { return figure(r, "u_mf"); }, "{:.4f}"},
      {"defluidised at (s)", "defluidisation_time",
       [](const RunReport& r) { return figure(r, "defluidisation_time"); }, "{:.3f}"},
      {"v_z profiles: mirror symmetry", "profile_symmetry",
       [](const RunReport& r) { return figure(r, "profile_symmetry"); }, "{:.2f}"},
      {"  centre - walls (m/s)", "vz_centre_minus_wall",
       [](const RunReport& r) { return figure(r, "vz_centre_minus_wall"); }, "{:.4f}"},
      {"theta_zz mean (m2/s2)", "theta_zz_mean",
       [](const RunReport& r) { return figure(r, "theta_zz_mean"); }, "{:.3g}"},
      {"wall time (s)", "wall_seconds", [](const RunReport& r) { return r.wall_seconds; }, "{:.1f}"},
      {"particle-steps/s", "particle_steps_per_second",
       [](const RunReport& r) { return r.particle_steps_per_second; }, "{:.3g}"},
  };
  return list;
}

std::string cell(const Row& row, const RunReport& r) {
  const double v = row.value(r);
  if (!std::isfinite(v)) return "-";
  std::string text = fmt::format(fmt::runtime(row.format), v);
  if (row.error)
    if (const double e = row.error(r); std::isfinite(e)) text += " +- " + fmt::format("{:.2g}", e);
  return text;
}

}  // namespace

int run_report(const std::vector<std::string>& files, bool json) {
  std::vector<RunReport> runs;
  for (const auto& f : files) {
    try {
      runs.push_back(read_run_report(f));
    } catch (const h5::Error& e) {
      fmt::print(stderr, "wetbed report: {}\n", e.what());
      return exit_bad_input;
    }
  }
  if (json) {
    Json out = Json::array();
    for (const RunReport& r : runs) {
      Json j;
      j["file"] = r.path;
      j["name"] = r.name;
      j["status"] = r.status;
      j["analysis"] = r.has_analysis;
      j["from_series"] = r.from_series;
      for (const Row& row : rows()) {
        j[row.key] = json_number(row.value(r));
        if (row.error) j[std::string(row.key) + "_err"] = json_number(row.error(r));
      }
      out.push_back(std::move(j));
    }
    fmt::print("{}", json_text(out));
    return exit_ok;
  }
  // Each column as wide as its widest cell and two spaces, so that cells never touch.
  std::size_t width = 16;
  for (const RunReport& r : runs) {
    width = std::max(width, r.name.size() + 2);
    for (const Row& row : rows()) width = std::max(width, cell(row, r).size() + 2);
  }
  fmt::print("{:<26}", "run");
  for (const RunReport& r : runs) fmt::print("{:>{}}", r.name, width);
  fmt::print("\n{:<26}", "status");
  for (const RunReport& r : runs) fmt::print("{:>{}}", r.status, width);
  fmt::print("\n");
  for (const Row& row : rows()) {
    fmt::print("{:<26}", row.label);
    for (const RunReport& r : runs) fmt::print("{:>{}}", cell(row, r), width);
    fmt::print("\n");
  }
  for (const RunReport& r : runs)
    if (r.from_series)
      fmt::print(
          "note: {} has no /analysis yet ({}): its figures come from the time series so far "
          "(no U_mf, profiles or maps)\n",
          r.path, r.status);
    else if (!r.has_analysis) fmt::print("note: {} has no /analysis (a run without analyses)\n", r.path);
  return exit_ok;
}

}  // namespace wetbed::io
