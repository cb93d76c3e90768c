#include "io/app/convergence.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "io/analysis_output.hpp"
#include "io/app/interrupt.hpp"
#include "io/app/runner.hpp"
#include "io/app/sweep_plan.hpp"
#include "io/case_file.hpp"
#include "io/hdf5.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"

namespace wetbed::io {

namespace {

namespace fs = std::filesystem;

// One figure of a run: its value and, for a windowed figure of a bed, its sampling
// standard error (the report's <name>_err: autocorrelation-corrected for a mean, batch
// means for a std, window halves for a frequency), else NaN.
struct Observable {
  std::string name;
  double value = std::nan("");
  double standard_error = std::nan("");
};

// A bed's figures a setting is judged on (MODEL.md 7): those with an error first.
constexpr const char* bed_figures[] = {"pressure_drop_mean", "pressure_drop_std",   "bed_height_mean",
                                       "dominant_frequency", "mixing_final",        "mixing_time",
                                       "profile_symmetry",   "vz_centre_minus_wall"};

struct Setting {
  std::string text;        // as given, e.g. 1e-6 or 12x3x24
  std::string toml_value;  // for --set
  double fineness = 0.0;   // larger is finer
  std::string out_dir, h5;
  double wall = 0.0;
  bool ok = false;
  bool earlier = false;  // completed by an earlier study with the same resolved case
  std::vector<Observable> observables;
  std::vector<double> profile;  // v_z at ~20 mm
};

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, c);)
    if (!part.empty()) out.push_back(part);
  return out;
}

void observe(Setting& s, int particles) {
  const RunReport r = read_run_report(s.h5);
  if (particles <= 2) {
    const Array v = read_array(s.h5, "/snapshots/velocity");
    double vz = std::nan("");
    if (v.shape.size() == 3 && v.shape[0] > 0) vz = v.data[(v.shape[0] - 1) * v.shape[1] * 3 + 2];
    s.observables.push_back({"final_vz_particle_0", vz});
  }
  if (r.has_analysis) {
    auto fig = [&](const std::string& k) {
      const auto it = r.figures.find(k);
      return it == r.figures.end() ? std::nan("") : it->second;
    };
    for (const char* name : bed_figures)
      s.observables.push_back({name, fig(name), fig(std::string(name) + "_err")});
    const Array h = read_array(s.h5, "/analysis/profiles/heights");
    const Array vz = read_array(s.h5, "/analysis/profiles/vz");
    if (!h.data.empty() && vz.shape.size() == 2) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < h.data.size(); ++k)
        if (std::abs(h.data[k] - 0.02) < std::abs(h.data[best] - 0.02)) best = k;
      s.profile.assign(vz.data.begin() + static_cast<std::ptrdiff_t>(best * vz.shape[1]),
                       vz.data.begin() + static_cast<std::ptrdiff_t>((best + 1) * vz.shape[1]));
    }
  }
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "-"; }

// The study's key and its settings, finest first, from --vary KEY=V1,V2,...; an empty key
// when the option is malformed (said on stderr).
struct Study {
  std::string key;
  bool grid = false;  // --vary grid=AxBxC,...: the settings are gas.cells
  std::vector<Setting> settings;
};

std::optional<Study> parse_vary(const ConvergenceOptions& options) {
  if (options.vary.size() != 1) {
    fmt::print(stderr, "wetbed convergence: give exactly one --vary KEY=V1,V2,... (got {})\n",
               options.vary.size());
    return std::nullopt;
  }
  const std::string& spec = options.vary[0];
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    fmt::print(stderr, "wetbed convergence: --vary {}: expected KEY=V1,V2,...\n", spec);
    return std::nullopt;
  }
  Study st;
  st.key = spec.substr(0, eq);
  st.grid = st.key == "grid";
  if (st.key == "dt") st.key = "run.dt";
  if (st.grid) st.key = "gas.cells";
  for (const std::string& v : split(spec.substr(eq + 1), ',')) {
    Setting s;
    s.text = v;
    if (st.grid) {
      const auto n = split(v, 'x');
      if (n.size() != 3) {
        fmt::print(stderr, "wetbed convergence: --vary grid: {} is not AxBxC\n", v);
        return std::nullopt;
      }
      s.toml_value = fmt::format("[{}, {}, {}]", n[0], n[1], n[2]);
      s.fineness = std::atof(n[0].c_str()) * std::atof(n[1].c_str()) * std::atof(n[2].c_str());
    } else {
      s.toml_value = v;
      const double x = std::atof(v.c_str());
      s.fineness = x > 0 ? 1.0 / x : 0.0;
    }
    st.settings.push_back(s);
  }
  if (st.settings.size() < 3) {
    fmt::print(stderr,
               "wetbed convergence: --vary needs at least three values (a reference and two to compare)\n");
    return std::nullopt;
  }
  std::sort(st.settings.begin(), st.settings.end(),
            [](const Setting& a, const Setting& b) { return a.fineness > b.fineness; });
  return st;
}

// One run per setting, every one checked before any runs; an empty list when a setting is
// refused (said on stderr).
std::vector<Entry> plan_runs(const std::string& case_path, const ConvergenceOptions& options, Study& st,
                             const std::string& out) {
  std::vector<Entry> entries;
  const std::string stem = fs::path(case_path).stem().string();
  std::vector<std::string> problems;
  for (std::size_t k = 0; k < st.settings.size(); ++k) {
    std::vector<std::string> o = options.overrides;
    o.push_back(st.key + "=" + st.settings[k].toml_value);
    try {
      Entry e;
      e.rc = load_case(case_path, o);
      e.name = e.rc.name = fmt::format("{}-{}", stem, k);
      e.case_path = case_path;
      e.overrides = o;
      e.out_dir = st.settings[k].out_dir = (fs::path(out) / e.name).string();
      st.settings[k].h5 = (fs::path(e.out_dir) / (e.name + ".h5")).string();
      e.done = completed_before(e, false);
      if (!e.note.empty()) fmt::print(stderr, "[convergence] {}: {}\n", e.name, e.note);
      entries.push_back(std::move(e));
    } catch (const CaseError& e) {
      for (const auto& p : e.problems())
        problems.push_back(fmt::format("{} (with {} = {})", p, st.key, st.settings[k].text));
    }
  }
  if (problems.empty()) return entries;
  fmt::print(stderr, "wetbed: the convergence study was refused:\n");
  for (const auto& p : problems) fmt::print(stderr, "  {}\n", p);
  return {};
}

// Runs (or reuses) every setting's run and takes its observables; the exit code of a study
// stopped by a signal, else exit_ok.
int run_settings(const ConvergenceOptions& options, Study& st, std::vector<Entry>& entries) {
  const int particles = entries.front().rc.scene.particle_count;
  SweepOptions so;
  so.command_line = options.command_line;
  for (std::size_t k = 0; k < st.settings.size(); ++k) {
    Setting& s = st.settings[k];
    Entry& e = entries[k];
    // A study run again reuses the runs it completed and continues an interrupted one from
    // its checkpoint: each setting is a run of its own.
    if (e.done) {
      s.ok = s.earlier = true;
      s.wall = read_run_report(s.h5).wall_seconds;
      if (!options.quiet)
        fmt::print(stderr, "[convergence] {} = {} ({} of {}): done earlier ({:.1f} s)\n", st.key, s.text,
                   k + 1, st.settings.size(), s.wall);
    } else {
      if (!options.quiet)
        fmt::print(stderr, "[convergence] {} = {} ({} of {})\n", st.key, s.text, k + 1, st.settings.size());
      s.ok = run_entry(e, options.threads, so, nullptr) == exit_ok;
      s.wall = e.resumed_from > 0.0 ? read_run_report(s.h5).wall_seconds : e.wall;
    }
    if (s.ok) observe(s, particles);
    if (interrupt_signal() != 0) {  // Ctrl-C stops the study, not just the current run
      fmt::print(stderr, "wetbed convergence: stopped by {} during {} = {}\n",
                 signal_name(interrupt_signal()), st.key, s.text);
      return 128 + interrupt_signal();
    }
  }
  return exit_ok;
}

// Each setting's errors against the reference (the finest): |x - x_ref| for scalars,
// relative L2 for the profile; the noise of each difference that has one; the orders.
struct Errors {
  const Study& st;
  std::vector<std::string> names;
  std::vector<std::vector<double>> err;    // [setting][observable]
  std::vector<std::vector<double>> noise;  // [setting][observable], NaN without standard errors

  explicit Errors(const Study& study) : st(study) {
    const auto& settings = st.settings;
    const Setting& ref = settings.front();
    for (const Observable& o : ref.observables) names.push_back(o.name);
    const bool profile = !ref.profile.empty();
    if (profile) names.emplace_back("profile_vz_20mm_rel_l2");
    err.assign(settings.size(), std::vector<double>(names.size(), std::nan("")));
    noise = err;
    for (std::size_t k = 1; k < settings.size(); ++k) {
      const Setting& s = settings[k];
      if (!s.ok) continue;
      for (std::size_t q = 0; q < ref.observables.size() && q < s.observables.size(); ++q) {
        err[k][q] = std::abs(s.observables[q].value - ref.observables[q].value);
        // What a difference of two windowed figures can resolve: twice the standard error
        // of the difference (the two runs' bubbles are independent draws).
        noise[k][q] = 2.0 * std::hypot(ref.observables[q].standard_error, s.observables[q].standard_error);
      }
      if (profile && s.profile.size() == ref.profile.size()) {
        double num = 0.0, den = 0.0;
        for (std::size_t b = 0; b < ref.profile.size(); ++b)
          if (std::isfinite(ref.profile[b]) && std::isfinite(s.profile[b])) {
            num += (s.profile[b] - ref.profile[b]) * (s.profile[b] - ref.profile[b]);
            den += ref.profile[b] * ref.profile[b];
          }
        err[k][names.size() - 1] = den > 0 ? std::sqrt(num / den) : std::nan("");
      }
    }
  }
  bool has_noise(std::size_t q) const {
    return std::any_of(noise.begin(), noise.end(), [&](const auto& n) { return std::isfinite(n[q]); });
  }
  bool any_noise() const {
    for (std::size_t q = 0; q < names.size(); ++q)
      if (has_noise(q)) return true;
    return false;
  }
  bool below_noise(std::size_t k, std::size_t q) const {
    return std::isfinite(noise[k][q]) && err[k][q] <= noise[k][q];
  }
  // The figures of setting k whose difference from the reference exceeds its noise.
  std::vector<std::size_t> beyond_noise(std::size_t k) const {
    std::vector<std::size_t> out;
    for (std::size_t q = 0; q < names.size(); ++q)
      if (std::isfinite(noise[k][q]) && !(err[k][q] <= noise[k][q])) out.push_back(q);
    return out;
  }
  double spacing(double ratio) const { return st.grid ? std::cbrt(ratio) : ratio; }  // h ratio
  // Observed order between successive settings: log(e_coarse/e_fine)/log(h_coarse/h_fine).
  double order(std::size_t k, std::size_t q) const {
    if (k + 1 >= st.settings.size() || k < 1) return std::nan("");
    const double a = err[k][q], b = err[k + 1][q];
    if (!(a > 0) || !(b > 0)) return std::nan("");
    return std::log(b / a) / std::log(spacing(st.settings[k].fineness / st.settings[k + 1].fineness));
  }
  // The fitted order: least squares of log(error) on log(h) over every setting but the
  // reference with an error above zero (h relative to the reference's).
  double fitted_order(std::size_t q, int& used) const {
    std::vector<std::pair<double, double>> pts;
    for (std::size_t k = 1; k < st.settings.size(); ++k)
      if (err[k][q] > 0.0)
        pts.emplace_back(std::log(spacing(st.settings[0].fineness / st.settings[k].fineness)),
                         std::log(err[k][q]));
    used = static_cast<int>(pts.size());
    if (pts.size() < 2) return std::nan("");
    double mx = 0.0, my = 0.0;
    for (const auto& [x, y] : pts) mx += x, my += y;
    mx /= static_cast<double>(pts.size());
    my /= static_cast<double>(pts.size());
    double sxy = 0.0, sxx = 0.0;
    for (const auto& [x, y] : pts) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
    return sxx > 0.0 ? sxy / sxx : std::nan("");
  }
};

// One setting's row: printed, and added to the CSV text and the JSON.
Json table_row(const Errors& e, std::size_t k, std::string& csv) {
  const Setting& s = e.st.settings[k];
  fmt::print("  {:>14} {:>10.2f}", s.text + (s.earlier ? "*" : ""), s.wall);
  csv += fmt::format("{},{:.6g}", s.text, s.wall);
  Json run;
  run["setting"] = s.text;
  run["fineness"] = json_number(s.fineness);
  run["status"] = s.ok ? "completed" : "failed";
  run["wall_seconds"] = json_number(s.wall);
  for (std::size_t q = 0; q < e.names.size(); ++q) {
    const bool observed = q < s.observables.size();
    const double value = observed ? s.observables[q].value : std::nan("");
    const double se = observed ? s.observables[q].standard_error : std::nan("");
    const double o = e.order(k, q);
    fmt::print(" {:>26}", k == 0 ? fmt::format("ref {}", number(value))
                                 : fmt::format("{}{} ({})", e.below_noise(k, q) ? "~" : "",
                                               number(e.err[k][q]), number(o)));
    csv += fmt::format(",{},{},{},{},{}", number(value), number(e.err[k][q]), number(o), number(se),
                       number(e.noise[k][q]));
    run[e.names[q]] = json_number(value);
    run[e.names[q] + "_error"] = json_number(e.err[k][q]);
    run[e.names[q] + "_order"] = json_number(o);
    if (e.has_noise(q)) {
      run[e.names[q] + "_standard_error"] = json_number(se);
      run[e.names[q] + "_noise"] = json_number(e.noise[k][q]);
    }
  }
  fmt::print("\n");
  csv += "\n";
  if (k > 0 && e.any_noise()) {
    Json beyond = Json::array();
    for (const std::size_t q : e.beyond_noise(k)) beyond.push_back(e.names[q]);
    run["within_noise"] = s.ok && beyond.empty();
    run["beyond_noise"] = std::move(beyond);
  }
  run["done_earlier"] = s.earlier;
  return run;
}

// The noise of each difference (twice its standard error) and, per setting, the figures
// whose difference from the reference exceeds it: the verdict a default needs.
void print_noise(const Errors& e) {
  const Study& st = e.st;
  fmt::print("  noise of each difference, twice its standard error (reference: the standard error):\n");
  fmt::print("  {:>14}", st.key);
  for (std::size_t q = 0; q < e.names.size(); ++q)
    if (e.has_noise(q)) fmt::print(" {:>22}", e.names[q]);
  fmt::print("\n");
  for (std::size_t k = 0; k < st.settings.size(); ++k) {
    fmt::print("  {:>14}", st.settings[k].text);
    for (std::size_t q = 0; q < e.names.size(); ++q) {
      if (!e.has_noise(q)) continue;
      const auto& obs = st.settings[k].observables;
      fmt::print(" {:>22}", k == 0 ? (q < obs.size() ? "se " + number(obs[q].standard_error) : "-")
                                   : number(e.noise[k][q]));
    }
    fmt::print("\n");
  }
  for (std::size_t k = 1; k < st.settings.size(); ++k) {
    const Setting& s = st.settings[k];
    if (!s.ok) {
      fmt::print("  {} = {}: failed\n", st.key, s.text);
      continue;
    }
    const std::vector<std::size_t> beyond = e.beyond_noise(k);
    if (beyond.empty()) {
      fmt::print("  {} = {}: within the noise on every figure that has one\n", st.key, s.text);
      continue;
    }
    std::string list;
    for (const std::size_t q : beyond)
      list += fmt::format("{}{} ({} > {})", list.empty() ? "" : ", ", e.names[q], number(e.err[k][q]),
                          number(e.noise[k][q]));
    fmt::print("  {} = {}: beyond the noise: {}\n", st.key, s.text, list);
  }
}

// The table on stdout, convergence.csv and convergence.json in `out`; the JSON's path.
std::string write_table(const std::string& case_path, const Errors& e, const std::string& out) {
  const Study& st = e.st;
  fs::create_directories(out);
  std::string csv = "setting,wall_seconds";
  for (const auto& n : e.names)
    csv += "," + n + "," + n + "_error," + n + "_order," + n + "_standard_error," + n + "_noise";
  csv += "\n";
  Json json;
  json["case"] = case_path;
  json["key"] = st.key;
  json["reference"] = st.settings.front().text;
  json["runs"] = Json::array();
  fmt::print("wetbed convergence {}: {} over {} (reference {} = {})\n", case_path, st.key, st.settings.size(),
             st.key, st.settings.front().text);
  fmt::print("  {:>14} {:>10}", st.key, "wall (s)");
  for (const auto& n : e.names) fmt::print(" {:>26}", n + " err (order)");
  fmt::print("\n");
  for (std::size_t k = 0; k < st.settings.size(); ++k) json["runs"].push_back(table_row(e, k, csv));
  json["fitted_order"] = Json::object();
  fmt::print("  fitted order (least squares of log error on log h, all settings but the reference):");
  for (std::size_t q = 0; q < e.names.size(); ++q) {
    int used = 0;
    const double p = e.fitted_order(q, used);
    fmt::print("{} {} {} ({} points)", q ? ";" : "", e.names[q], number(p), used);
    json["fitted_order"][e.names[q]] = json_number(p);
  }
  fmt::print("\n");
  if (e.any_noise()) print_noise(e);
  std::string json_path = (fs::path(out) / "convergence.json").string();
  write_text_file((fs::path(out) / "convergence.csv").string(), csv);
  write_text_file(json_path, json_text(json));
  fmt::print(
      "  order on a row: from its error and the next coarser row's, "
      "log(e_coarse/e_fine)/log(h_coarse/h_fine)\n");
  if (e.any_noise())
    fmt::print(
        "  ~: below the noise: no systematic effect of the setting is resolved, and the order means "
        "nothing; an error far below it says the runs have not yet decorrelated from their common "
        "start, not that they converged. Figures without a standard error (the mixing time, the "
        "profiles) have no noise here: judge them against the spread of their errors\n");
  if (std::any_of(st.settings.begin(), st.settings.end(), [](const Setting& s) { return s.earlier; }))
    fmt::print(
        "  *: completed by an earlier study with the same resolved case, reused (its wall time as "
        "recorded)\n");
  fmt::print("  table   {}/convergence.csv, {}\n", out, json_path);
  return json_path;
}

// The work-precision diagram, when python3 with matplotlib is there.
void draw_diagram(const std::string& json_path, const std::string& out) {
  const std::string script = std::string(WETBED_SOURCE_DIR) + "/scripts/plot_convergence.py";
  const std::string png = (fs::path(out) / "convergence.png").string();
  if (!fs::exists(script) || !fs::exists("/usr/bin/python3")) return;
  const std::string cmd =
      fmt::format("/usr/bin/python3 '{}' '{}' -o '{}' > /dev/null 2>&1", script, json_path, png);
  if (std::system(cmd.c_str()) == 0) fmt::print("  diagram {}\n", png);
  else fmt::print("  diagram not drawn ({} failed; needs python3-matplotlib)\n", script);
}

}  // namespace

int run_convergence(const std::string& case_path, const ConvergenceOptions& options) {
  std::optional<Study> study = parse_vary(options);
  if (!study) return exit_bad_input;
  Study& st = *study;
  const std::string stem = fs::path(case_path).stem().string();
  const std::string out = options.out_dir.empty() ? "runs/" + stem + "-convergence" : options.out_dir;
  std::vector<Entry> entries = plan_runs(case_path, options, st, out);
  if (entries.empty()) return exit_bad_input;
  if (const int rc = run_settings(options, st, entries); rc != exit_ok) return rc;
  if (!st.settings.front().ok) {
    fmt::print(stderr, "wetbed convergence: the reference run ({} = {}) failed\n", st.key,
               st.settings.front().text);
    return exit_run_failed;
  }
  const Errors errors(st);
  draw_diagram(write_table(case_path, errors, out), out);
  bool all = true;
  for (const Setting& s : st.settings) all = all && s.ok;
  return all ? exit_ok : exit_run_failed;
}

}  // namespace wetbed::io
