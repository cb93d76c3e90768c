#include "io/app/sweep.hpp"
#include "io/app/sweep_plan.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "engine/errors.hpp"
#include "io/app/folder_lock.hpp"
#include "io/app/interrupt.hpp"
#include "io/app/progress.hpp"
#include "io/app/runner.hpp"
#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/engine_identity.hpp"
#include "io/hdf5.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "io/toml_text.hpp"

namespace wetbed::io {

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string safe_word(const std::string& s) {
  std::string out;
  for (const char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_')
               ? c
               : '_';
  return out;
}

}  // namespace

bool completed_before(Entry& e, bool other_builds) {
  const fs::path dir(e.out_dir);
  const fs::path json = dir / (e.name + ".summary.json"), toml_file = dir / (e.name + ".resolved.toml");
  if (!fs::exists(json) || !fs::exists(toml_file)) return false;
  const Json summary = Json::parse(read_text(json), nullptr, false);  // discarded: not JSON
  auto text = [&](const char* key, const std::string& otherwise) {
    const auto it = summary.is_object() ? summary.find(key) : summary.end();
    return it != summary.end() && it->is_string() ? it->get<std::string>() : otherwise;
  };
  if (text("status", "") != "completed") return false;
  if (!same_resolved_case(read_text(toml_file), e.rc)) return false;
  if (other_builds) return true;
  // The build that finished it (older summaries do not say).
  const std::string earlier = text("engine", "an unrecorded build");
  if (earlier == engine_identity()) return true;
  e.note = fmt::format("completed earlier by another build of wetbed ({}; this is {}): run again", earlier,
                       engine_identity());
  return false;
}

namespace {

// What the forms of a sweep share while they are read: the file, its [sweep] table, the
// overrides of every run, and the problems found (each naming the file and key).
struct SweepReader {
  const std::string& path;
  const toml::table& s;
  fs::path base;                    // case files are relative to the sweep file
  std::vector<std::string> common;  // sweep.set and --set
  std::vector<std::string>& problems;

  Entry entry(const std::string& case_file, const std::string& name) const {
    Entry e;
    e.case_path = (base / case_file).lexically_normal().string();
    e.name = name;
    e.overrides = common;
    return e;
  }
  // An array of "key=value" strings into `out`; false when it is not one.
  static bool strings(const toml::node* n, std::vector<std::string>& out) {
    const toml::array* a = n->as_array();
    for (std::size_t k = 0; a && k < a->size(); ++k)
      if (auto text = a->get(k)->value<std::string>()) out.push_back(*text);
      else return false;
    return a != nullptr;
  }

  // cases = ["a.toml", ...]
  void cases(std::vector<Entry>& entries) const {
    const toml::array* a = s["cases"].as_array();
    for (std::size_t k = 0; a && k < a->size(); ++k) {
      auto c = a->get(k)->value<std::string>();
      if (!c) {
        a = nullptr;
        break;
      }
      entries.push_back(entry(*c, fs::path(*c).stem().string()));
    }
    if (!a || a->empty()) problems.push_back(path + ": sweep.cases: must be a non-empty array of case files");
  }

  // One case under named sets of overrides: runs = [{name = "...", set = ["k=v", ...]}, ...].
  void named_runs(std::vector<Entry>& entries) const {
    auto c = s["case"].value<std::string>();
    const toml::array* runs = s["runs"].as_array();
    if (!c) problems.push_back(path + ": sweep.case: must be a case file name");
    if (s.contains("key") || s.contains("values"))
      problems.push_back(path + ": sweep: give either key and values or runs with sweep.case, not both");
    if (!runs || runs->empty())
      problems.push_back(path +
                         ": sweep.runs: must be a non-empty array of {name = \"...\", set = [...]} tables");
    if (!c || !runs) return;
    for (std::size_t k = 0; k < runs->size(); ++k) {
      const toml::table* r = runs->get(k)->as_table();
      const std::optional<std::string> name = r ? (*r)["name"].value<std::string>() : std::nullopt;
      if (!name || name->empty() || safe_word(*name) != *name || *name == "." || *name == "..") {
        problems.push_back(
            fmt::format("{}: sweep.runs: element {} needs a name of letters, digits, '.', '-', '+' "
                        "and '_' (its output directory)",
                        path, k));
        continue;
      }
      Entry e = entry(*c, *name);
      for (auto&& [rk, rv] : *r)
        if (rk.str() != "name" && rk.str() != "set")
          problems.push_back(
              fmt::format("{}: sweep.runs: run {}: unknown key {} (name, set)", path, *name, rk.str()));
      if (const toml::node* set = r->get("set"); set && !strings(set, e.overrides))
        problems.push_back(
            fmt::format("{}: sweep.runs: run {}: set must be an array of \"key=value\" "
                        "strings",
                        path, *name));
      entries.push_back(std::move(e));
    }
  }

  // One case over the values of one key: case = "...", key = "...", values = [...].
  void values(std::vector<Entry>& entries) const {
    auto c = s["case"].value<std::string>();
    auto key = s["key"].value<std::string>();
    const toml::array* values = s["values"].as_array();
    if (!c) problems.push_back(path + ": sweep.case: must be a case file name");
    if (!key) problems.push_back(path + ": sweep.key: is required with sweep.case (the dotted key to vary)");
    if (!values || values->empty())
      problems.push_back(path + ": sweep.values: is required with sweep.case (a non-empty array)");
    if (!c || !key || !values || values->empty()) return;
    const std::string leaf = key->substr(key->rfind('.') + 1);
    for (std::size_t k = 0; k < values->size(); ++k) {
      const std::string text = toml_value_text(*values->get(k));
      if (text.empty()) {
        problems.push_back(
            fmt::format("{}: sweep.values: element {} must be a number, string or boolean", path, k));
        continue;
      }
      Entry e = entry(*c, fs::path(*c).stem().string() + "-" + leaf + "-" + safe_word(text));
      e.overrides.push_back(*key + "=" + text);
      entries.push_back(std::move(e));
    }
  }
};

// The sweep's [sweep] table, with its keys checked; nullptr when there is none.
const toml::table* sweep_table(const std::string& path, const toml::table& t,
                               std::vector<std::string>& problems) {
  const toml::table* s = t["sweep"].as_table();
  if (!s) {
    problems.push_back(path + ": sweep: is required (a [sweep] table)");
    return nullptr;
  }
  for (auto&& [k, v] : t)
    if (k.str() != "sweep")
      problems.push_back(fmt::format("{}: {}: unknown table (a sweep file holds [sweep])", path, k.str()));
  for (auto&& [k, v] : *s) {
    const std::string key(k.str());
    if (key != "cases" && key != "case" && key != "key" && key != "values" && key != "runs" && key != "set" &&
        key != "out")
      problems.push_back(
          fmt::format("{}: sweep.{}: unknown key (cases, case, key, values, runs, set, out)", path, key));
  }
  return s;
}

// sweep.out, relative to the sweep file; runs/<sweep name> by default.
std::string sweep_out(const std::string& path, const toml::table& s, std::vector<std::string>& problems) {
  const std::string stem = fs::path(path).stem().string();
  if (auto o = s["out"].value<std::string>()) {
    fs::path p(*o);
    return (p.is_relative() ? fs::path(path).parent_path() / p : p).lexically_normal().string();
  }
  if (s.contains("out")) problems.push_back(path + ": sweep.out: must be a string (a directory)");
  return "runs/" + stem.substr(0, stem.find('.'));
}

// Reads the sweep file into entries; problems name the file and key.
std::vector<Entry> read_sweep(const std::string& path, const SweepOptions& options,
                              std::vector<std::string>& problems, std::string& out_dir) {
  std::vector<Entry> entries;
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    problems.push_back(
        fmt::format("{}:{}:{}: {}", path, e.source().begin.line, e.source().begin.column, e.description()));
    return entries;
  }
  const toml::table* s = sweep_table(path, t, problems);
  if (!s) return entries;
  SweepReader reader{path, *s, fs::path(path).parent_path(), {}, problems};
  if (const toml::node* n = s->get("set"); n && !SweepReader::strings(n, reader.common))
    problems.push_back(path + ": sweep.set: must be an array of \"key=value\" strings");
  reader.common.insert(reader.common.end(), options.overrides.begin(), options.overrides.end());
  out_dir = sweep_out(path, *s, problems);
  const bool list = s->contains("cases"), one = s->contains("case");
  if (list && s->contains("runs")) {
    problems.push_back(
        path + ": sweep.runs: goes with sweep.case (one case under named overrides), not sweep.cases");
    return entries;
  }
  if (list == one) {
    problems.push_back(path + ": sweep: give either cases = [...] or case = \"...\" with key and values");
    return entries;
  }
  if (list) reader.cases(entries);
  else if (s->contains("runs")) reader.named_runs(entries);
  else reader.values(entries);
  std::vector<std::string> names;
  names.reserve(entries.size());
  for (const Entry& e : entries) names.push_back(e.name);
  std::sort(names.begin(), names.end());
  if (std::adjacent_find(names.begin(), names.end()) != names.end())
    problems.push_back(path + ": sweep: two runs would have the same name (and output directory)");
  return entries;
}

}  // namespace

bool plan_sweep(const std::string& path, const SweepOptions& options, SweepPlan& plan, bool print) {
  std::vector<std::string> problems;
  plan.path = path;
  plan.entries = read_sweep(path, options, problems, plan.out_dir);
  for (Entry& e : plan.entries) {
    try {
      e.rc = load_case(e.case_path, e.overrides);
      e.rc.name = e.name;
      e.out_dir = (fs::path(plan.out_dir) / e.name).string();
      e.done = completed_before(e, options.other_builds);
    } catch (const CaseError& err) {
      for (const auto& p : err.problems()) problems.push_back(fmt::format("{} (run {})", p, e.name));
    }
  }
  if (!problems.empty()) {
    if (print) {
      fmt::print(stderr, "wetbed: the sweep was refused:\n");
      for (const auto& p : problems) fmt::print(stderr, "  {}\n", p);
    }
    return false;
  }
  for (const Entry& e : plan.entries)
    if (print && !options.quiet && !e.note.empty()) fmt::print("wetbed sweep: {}: {}\n", e.name, e.note);
  for (std::size_t k = 0; k < plan.entries.size(); ++k)
    if (plan.entries[k].done) plan.entries[k].status = "done earlier";
    else {
      plan.entries[k].status = "not started";
      plan.todo.push_back(k);
    }
  return true;
}

int run_entry(Entry& e, int threads, const SweepOptions& options,
              const std::function<void(double, std::int64_t)>& on_progress,
              const std::atomic<int>* threads_wanted) {
  h5::silence_errors();  // HDF5's error stack is per thread
  RunOptions ro;
  ro.out_dir = e.out_dir;
  ro.threads = threads;
  ro.threads_wanted = threads_wanted;
  ro.quiet = true;
  ro.command_line = options.command_line + " [run " + e.name + "]";
  // An unfinished run of the same resolved case continues from its checkpoint.
  std::optional<Checkpoint> ckpt;
  const std::string ckpt_file = checkpoint_path(e.out_dir, e.name);
  if (fs::exists(ckpt_file)) {
    try {
      ckpt = read_checkpoint(ckpt_file);
      if (!same_resolved_case(ckpt->case_toml, e.rc)) ckpt.reset();  // another case: start afresh
      else if (!options.other_builds && ckpt->engine != engine_identity()) {
        fmt::print(stderr,
                   "\nwetbed: run {}: its checkpoint is from another build of wetbed ({}; this is {}), "
                   "starting afresh (--keep-other-builds continues it)\n",
                   e.name, ckpt->engine.empty() ? "unrecorded" : ckpt->engine, engine_identity());
        ckpt.reset();
      }
    } catch (const std::exception& err) {
      // Not started afresh: that would overwrite the run's outputs so far.
      fmt::print(stderr, "\nwetbed: run {}: not continued: {}; remove {} to run it afresh\n", e.name,
                 err.what(), ckpt_file);
      e.status = "failed";
      return exit_run_failed;
    }
  }
  const std::int64_t base = ckpt ? ckpt->step : 0;  // rates count this process's steps only
  const auto particles = static_cast<std::int64_t>(e.rc.scene.particle_count);
  std::int64_t steps_done = 0;
  ro.on_progress = [&](double t, std::int64_t steps) {
    steps_done = (steps - base) * particles;
    if (on_progress) on_progress(t, steps_done);
  };
  if (ckpt) {
    ro.resume = &*ckpt;
    ro.resume_path = ckpt_file;
    e.resumed_from = ckpt->time;
  }
  int code = exit_run_failed;
  const auto start = std::chrono::steady_clock::now();
  try {
    code = run_case(e.rc, ro);
  } catch (const std::exception& err) {
    fmt::print(stderr, "\nwetbed: run {} failed: {}\n", e.name, err.what());
  }
  e.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  e.rate = e.wall > 0 ? static_cast<double>(steps_done) / e.wall : 0.0;
  e.status = code == exit_ok ? "completed" : code >= 128 ? "interrupted" : "failed";
  return code;
}

int finish_sweep(const SweepPlan& plan, const SweepOptions& options) {
  const std::vector<Entry>& entries = plan.entries;
  // The sweep's own record: every run, its status and where its output is.
  fs::create_directories(plan.out_dir);
  Json j;
  j["sweep"] = plan.path;
  j["runs"] = Json::array();
  for (const Entry& e : entries) {
    Json r;
    r["name"] = e.name;
    r["case"] = e.case_path;
    r["status"] = e.status;
    r["h5"] = (fs::path(e.out_dir) / (e.name + ".h5")).string();
    r["wall_seconds"] = json_number(e.wall);
    if (e.rank >= 0) r["rank"] = e.rank;
    j["runs"].push_back(std::move(r));
  }
  write_text_file((fs::path(plan.out_dir) / "sweep.json").string(), json_text(j));
  auto count = [&](const char* status) {
    return std::count_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.status == status; });
  };
  if (!options.quiet) {
    fmt::print(
        "wetbed sweep {}: {} completed, {} failed, {} done earlier{}\n", plan.path, count("completed"),
        count("failed"), count("done earlier"),
        count("interrupted") + count("not started") > 0
            ? fmt::format(", {} interrupted, {} not started", count("interrupted"), count("not started"))
            : std::string());
    for (const Entry& e : entries)
      fmt::print("  {:<36} {:<13} {}\n", e.name, e.status,
                 e.status == "done earlier" || e.status == "not started"
                     ? std::string()
                     : fmt::format("{:.1f} s wall, {:.3g} particle-steps/s{}{}", e.wall, e.rate,
                                   e.resumed_from >= 0 ? fmt::format(" (resumed at {:.4g} s)", e.resumed_from)
                                                       : std::string(),
                                   e.rank >= 0 ? fmt::format(" on rank {}", e.rank) : std::string()));
    fmt::print("  list              {}\n", (fs::path(plan.out_dir) / "sweep.json").string());
  }
  if (interrupt_signal() != 0) return 128 + interrupt_signal();
  return count("failed") + count("interrupted") > 0 ? exit_run_failed : exit_ok;
}

namespace {

// The threads each run of a sweep is to use: per_run while runs wait; once none waits,
// share() hands the cores of the finished runs to those still running, so that a sweep
// keeps every core busy to its end. The bits do not depend on it (engine/parallel.hpp).
class CoreShares {
 public:
  CoreShares(std::size_t runs, int cores, int per_run) : cores_(cores), wanted_(runs), active_(runs) {
    for (auto& w : wanted_) w = per_run;
    for (auto& a : active_) a = false;
  }
  void begin(std::size_t slot) { active_[slot] = true; }
  void end(std::size_t slot) { active_[slot] = false; }
  const std::atomic<int>* wanted(std::size_t slot) const { return &wanted_[slot]; }
  // in_flight: the runs taken from the queue and not finished. One just taken but not yet
  // begun, or just ended but not yet counted, waits for the next call.
  void share(int in_flight) {
    std::vector<std::size_t> now;
    for (std::size_t k = 0; k < active_.size(); ++k)
      if (active_[k]) now.push_back(k);
    if (now.empty() || static_cast<int>(now.size()) != in_flight) return;
    const int n = static_cast<int>(now.size());
    // More runs than cores (--jobs above --threads): a share of 0 leaves a run as it is.
    for (int i = 0; i < n; ++i)
      wanted_[now[static_cast<std::size_t>(i)]] = cores_ / n + (i < cores_ % n ? 1 : 0);
  }

 private:
  int cores_;
  std::vector<std::atomic<int>> wanted_;
  std::vector<std::atomic<bool>> active_;
};

// Simulated time and particle-steps of each run so far, and where each began in this
// process (a resumed one at its checkpoint's time, so that the ETA comes from the time
// simulated here, not from what earlier processes did), for the one progress line.
struct RunTally {
  explicit RunTally(std::size_t runs) : time(runs), steps(runs), start(runs) {
    for (std::size_t k = 0; k < runs; ++k) {
      time[k] = 0.0;
      steps[k] = 0;
      start[k] = 0.0;
    }
  }
  void show(Progress& progress, const std::vector<std::size_t>& todo, const std::string& what) const {
    double t = 0.0, t_start = 0.0;
    std::int64_t n = 0;
    for (std::size_t k : todo) {
      t += time[k];
      t_start += start[k];
      n += steps[k];
    }
    progress.set_start_time(t_start);
    progress.update(t, n, what);
  }
  std::vector<std::atomic<double>> time;
  std::vector<std::atomic<std::int64_t>> steps;
  std::vector<std::atomic<double>> start;
};

}  // namespace

int run_sweep(const std::string& path, const SweepOptions& options) {
  SweepPlan plan;
  if (!plan_sweep(path, options, plan, true)) return exit_bad_input;
  FolderLock lock;  // one sweep at a time into its folder (each run also locks its own)
  std::string why;
  if (!lock.acquire(plan.out_dir, why)) {
    fmt::print(stderr, "wetbed sweep {}: refused: {}\n", path, why);
    return exit_bad_input;
  }
  if (lock.unguarded()) fmt::print(stderr, "wetbed sweep {}: warning: {}\n", path, why);
  std::vector<Entry>& entries = plan.entries;
  const std::vector<std::size_t>& todo = plan.todo;
  const int cores = options.threads > 0 ? options.threads
                                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min<int>(options.jobs > 0 ? options.jobs : cores,
                                             static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  const int per_run = std::max(1, cores / jobs);
  if (!options.quiet)
    fmt::print("wetbed sweep {}: {} runs ({} done earlier), {} at a time on {} thread{} each; output in {}\n",
               path, entries.size(), entries.size() - todo.size(), jobs, per_run, per_run > 1 ? "s" : "",
               plan.out_dir);
  std::fflush(stdout);

  RunTally tally(entries.size());
  double total_time = 0.0;
  for (std::size_t k : todo) total_time += entries[k].rc.scene.duration;
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0}, failed{0}, running{0};
  CoreShares shares(entries.size(), cores, per_run);
  auto worker = [&] {
    for (std::size_t q = next++; q < todo.size() && interrupt_signal() == 0; q = next++) {
      const std::size_t slot = todo[q];
      shares.begin(slot);
      const int code = run_entry(
          entries[slot], per_run, options,
          [&, slot](double t, std::int64_t steps) {
            // run_entry sets resumed_from before the run's first record reaches here. A
            // resumed run still queued counts from 0 until then, so the ETA is high until it
            // starts.
            tally.start[slot] = std::max(0.0, entries[slot].resumed_from);
            tally.time[slot] = t;
            tally.steps[slot] = steps;
          },
          shares.wanted(slot));
      shares.end(slot);
      if (code != exit_ok) ++failed;
      ++finished;
    }
    --running;
  };
  Progress progress("sweep " + fs::path(path).stem().string(), total_time, 1, options.quiet);
  std::vector<std::thread> pool;
  install_interrupt_handlers();  // a signal stops the running cases cleanly and starts no more
  for (int j = 0; j < jobs && !todo.empty(); ++j) {
    ++running;
    pool.emplace_back(worker);
  }
  while (running.load() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    // Once no run waits, the cores of the finished runs go to those still running.
    if (next.load() >= todo.size()) shares.share(static_cast<int>(todo.size()) - finished.load());
    tally.show(progress, todo,
               fmt::format("runs {}/{} finished{}", finished.load(), todo.size(),
                           failed.load() ? fmt::format(", {} failed", failed.load()) : ""));
  }
  for (auto& th : pool) th.join();
  progress.finish();
  return finish_sweep(plan, options);
}

}  // namespace wetbed::io
