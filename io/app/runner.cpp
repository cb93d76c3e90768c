#include "io/app/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/analysis/bed_analysis.hpp"
#include "engine/dem/packing.hpp"
#include "engine/errors.hpp"
#include "io/app/folder_lock.hpp"
#include "io/app/interrupt.hpp"
#include "io/app/progress.hpp"
#include "io/checkpoint.hpp"
#include "io/initial_state.hpp"

namespace wetbed::io {

namespace {

// Steps per interval, at least 1; an interval longer than any run counts as 2^62 steps.
std::int64_t steps_for(double interval, double dt) {
  const double steps = interval / dt;
  if (!(steps < 4.6e18)) return std::int64_t{1} << 62;
  return std::max<std::int64_t>(1, std::llround(steps));
}

void print_summary(const ResolvedCase& rc, const RunSummary& s, const std::string& h5) {
  const Diagnostics& d = s.final_state;
  const Scene& sc = rc.scene;
  const double radius = 0.5 * sc.diameter;
  fmt::print("wetbed run {}: {}\n", rc.name, s.status);
  if (!s.message.empty()) fmt::print("  error             {}\n", s.message);
  fmt::print("  simulated         {:.4f} s in {} steps of {:.4g} s\n", d.time, s.steps, sc.dt);
  fmt::print("  wall time         {:.1f} s on {} {}: {:.3g} particle-steps/s\n", s.wall_seconds,
             s.threads == s.threads_start ? fmt::format("{}", s.threads)
                                          : fmt::format("{} then {}", s.threads_start, s.threads),
             s.threads == 1 && s.threads_start == 1 ? "thread" : "threads", s.particle_steps_per_second);
  fmt::print(
      "  memory            {:.1f} MB for the particles, pairs and cells ({:.0f} B per particle; "
      "the gas and the output not counted)\n",
      static_cast<double>(s.memory_bytes) * 1e-6,
      static_cast<double>(s.memory_bytes) /
          static_cast<double>(std::max<std::int64_t>(1, sc.particle_count)));
  if (!s.memory_parts.empty()) {
    std::string parts;
    for (const auto& [name, bytes] : s.memory_parts)
      if (bytes > 0)
        parts += fmt::format(
            "{}{} {:.0f}", parts.empty() ? "" : ", ", name,
            static_cast<double>(bytes) / static_cast<double>(std::max<std::int64_t>(1, sc.particle_count)));
    fmt::print("                    of which (B per particle): {}\n", parts);
  }
  double stepping = 0.0;
  for (const auto& part : s.phase_seconds) stepping += part.second;
  if (stepping > 0.0) {
    std::string parts;
    for (const auto& [name, seconds] : s.phase_seconds)
      if (seconds >= 0.005 * stepping)
        parts += fmt::format("{}{} {:.0f} %", parts.empty() ? "" : ", ", name, 100.0 * seconds / stepping);
    fmt::print("  time by part      {} (of {:.1f} s stepping)\n", parts, stepping);
  }
  fmt::print("  kinetic energy    {:.4g} J translational, {:.4g} J rotational\n", d.kinetic_energy,
             d.rotational_energy);
  fmt::print(
      "  contacts          {} particle-particle, {} particle-wall; max overlap {:.3g} m "
      "({:.2f} % of the radius)\n",
      d.pair_contacts, d.wall_contacts, d.max_overlap, 100.0 * d.max_overlap / radius);
  const double w = s.weight > 0 ? s.weight : 1.0;
  fmt::print(
      "  wall forces       floor {:.6g} N = {:.4f} x the bed weight ({:.6g} N); all walls "
      "together {:.4f} x\n",
      d.floor_force, d.floor_force / w, s.weight, d.wall_support / w);
  fmt::print("  bed height        {:.2f} mm (95 % of the particle centres below)\n", 1e3 * d.bed_height);
  fmt::print("  clamps            {} normal-force clamps{}{}; {} pair histories lost\n",
             d.normal_force_clamps,
             d.wet ? fmt::format(", {} bridge evaluations at H < H_min", d.h_min_clamps) : "",
             d.gas ? fmt::format(", {} void-fraction clamps", d.void_fraction_clamps) : "", d.history_lost);
  if (d.wet)
    fmt::print(
        "  liquid bridges    {} particle-particle, {} particle-wall alive; {} formed, {} "
        "ruptured; dissipated {:.4g} J viscous, {:.4g} J capillary\n",
        d.bridges, d.wall_bridges, d.bridges_formed, d.bridges_ruptured, d.viscous_work, d.capillary_work);
  if (d.gas) {
    const double area = sc.box.x() * sc.box.y();
    fmt::print(
        "  gas               U = {:.4g} m/s; pressure drop {:.4g} Pa = {:.4f} x the bed weight "
        "per area ({:.4g} Pa); {} gas steps of {:.4g} s ({} particle steps each)\n",
        d.superficial_velocity, d.pressure_drop, d.pressure_drop * area / w, s.weight / area, d.gas_steps,
        sc.gas.dt, sc.gas.substeps);
    fmt::print(
        "  gas solver        last step: {} velocity + {} pressure iterations, residuals {:.2g} / "
        "{:.2g}, mass residual {:.2g} m/s, CFL {:.3g}; min void fraction {:.3f}, {} eps clamps; "
        "drag imbalance {:.2g}\n",
        d.momentum_iterations, d.pressure_iterations, d.momentum_residual, d.pressure_residual,
        d.mass_residual, d.gas_cfl, d.min_void_fraction, d.void_fraction_clamps, d.drag_imbalance);
    if (d.gas_cfl_substepped > 0)
      fmt::print(
          "  gas CFL limit     {} of {} gas steps split into sub-steps to keep CFL <= {} "
          "(gas.max_cfl); {} solves in all\n",
          d.gas_cfl_substepped, d.gas_steps, sc.gas.max_cfl, d.gas_solves);
  }
  fmt::print("  output            {} (+ .xdmf for ParaView{}, .summary.json, .resolved.toml)\n", h5,
             d.gas ? ", .gas.xdmf for the gas fields" : "");
  std::fflush(stdout);
}

void print_analysis(const BedResults& r, double weight_per_area) {
  const WindowFigures& f = r.figures;
  fmt::print("  analysis          averages over {:.3g}-{:.3g} s ({} frames; +- the standard error):\n",
             r.window_start, r.window_end, f.frames);
  fmt::print(
      "    pressure drop   {:.4g} +- {:.2g} Pa = {:.4f} x the bed weight per area; std {:.3g} +- {:.2g} Pa\n",
      f.pressure_drop_mean.value, f.pressure_drop_mean.error,
      weight_per_area > 0 ? f.pressure_drop_mean.value / weight_per_area : 0.0, f.pressure_drop_std.value,
      f.pressure_drop_std.error);
  fmt::print("      (distributor) {:.4g} +- {:.2g} Pa = {:.4f} x; std {:.3g} +- {:.2g} Pa\n",
             f.face_pressure_drop_mean.value, f.face_pressure_drop_mean.error,
             weight_per_area > 0 ? f.face_pressure_drop_mean.value / weight_per_area : 0.0,
             f.face_pressure_drop_std.value, f.face_pressure_drop_std.error);
  fmt::print("    bed height      {:.2f} +- {:.2f} mm; std {:.2f} +- {:.2f} mm\n",
             1e3 * f.bed_height_mean.value, 1e3 * f.bed_height_mean.error, 1e3 * f.bed_height_std.value,
             1e3 * f.bed_height_std.error);
  if (pressure_is_still(f))
    fmt::print("    pressure peak   none: the pressure drop does not fluctuate (std {:.2g} Pa)\n",
               f.pressure_drop_std.value);
  else
    fmt::print(
        "    pressure peak   {:.3g} +- {:.2g} Hz (Welch, {:.3g} s segments); {:.3g} +- {:.2g} Hz ({:.3g} "
        "s)\n",
        f.dominant_frequency.value, f.dominant_frequency.error, r.spectrum_segment,
        f.dominant_frequency_long.value, f.dominant_frequency_long.error, r.spectrum_segment_long);
  fmt::print(
      "    mixing          Lacey index {:.3f} at the start, {:.3f} +- {:.3f} over the window "
      "(paper's sigma_r: {:.3f}); {}\n",
      r.mixing_start, f.mixing_final.value, f.mixing_final.error, f.mixing_final_paper.value,
      f.mixing_final.value - r.mixing_start < 0.5 ? std::string("not mixed yet (no mixing time)")
      : std::isfinite(r.mixing_time) ? fmt::format("95 % of it reached at {:.3f} s", r.mixing_time)
                                     : std::string("95 % of it never reached"));
  if (r.ramp) {
    const MinimumFluidisation& m = r.minimum_fluidisation;
    std::string text;
    if (r.ramp_frames == 0)
      text = fmt::format("the ramp ({:.3g}-{:.3g} s) lies beyond the run", r.ramp_start, r.ramp_end);
    else if (m.found)
      text = fmt::format("U_mf = {:.4f} m/s, reached at t = {:.3f} s (ramp {:.3g}-{:.3g} s{})", m.velocity,
                         r.defluidisation_time, r.ramp_start, r.ramp_end,
                         r.ramp_complete ? "" : ", run ended on it");
    else
      text = fmt::format("no U_mf on the ramp{}: no fixed-bed line meets a plateau",
                         r.ramp_complete ? "" : " so far (the run ended on it)");
    fmt::print("    defluidisation  {}\n", text);
  }
  std::fflush(stdout);
}

// The simulation a run starts from: its checkpoint's state, the packing file's snapshot, or
// the scene's packing; nullptr when that cannot be (said on stderr).
std::unique_ptr<Simulation> make_simulation(const ResolvedCase& rc, const RunOptions& options) {
  const Scene& scene = rc.scene;
  try {
    if (options.resume) return std::make_unique<Simulation>(scene, options.resume->state, options.threads);
    if (scene.packing.method == PackingMethod::File)
      return std::make_unique<Simulation>(scene, load_initial_state(scene), options.threads);
    return std::make_unique<Simulation>(scene, options.threads);
  } catch (const StateError& e) {
    fmt::print(stderr, "{}: the checkpoint does not fit the case: {}\n", options.resume_path, e.what());
  } catch (const PackingError& e) {
    fmt::print(stderr, "{}: {}: {}\n", rc.source, e.key(), e.what());
  } catch (const h5::Error& e) {  // the snapshot file changed since the case was read
    fmt::print(stderr, "{}: packing.file: {}\n", rc.source, e.what());
  }
  return nullptr;
}

// Every how many steps a run records, snapshots and checkpoints.
struct Schedule {
  std::int64_t total, records, snapshots, checkpoints;  // checkpoints 0: none

  explicit Schedule(const Scene& scene) {
    total = std::max<std::int64_t>(1, std::llround(scene.duration / scene.dt));
    records = steps_for(scene.timeseries_interval, scene.dt);
    snapshots = scene.snapshot_interval > 0 ? steps_for(scene.snapshot_interval, scene.dt) : total;
    // Checkpoints fall on time-series records (so that the outputs line up on resume).
    checkpoints =
        scene.checkpoint_interval > 0
            ? records * std::max<std::int64_t>(
                            1, (steps_for(scene.checkpoint_interval, scene.dt) + records - 1) / records)
            : 0;
  }
  // The next step after s that writes something.
  std::int64_t next(std::int64_t s) const {
    return std::min({total, (s / records + 1) * records, (s / snapshots + 1) * snapshots});
  }
  bool record_at(std::int64_t s) const { return s % records == 0 || s == total; }
  bool snapshot_at(std::int64_t s) const { return s % snapshots == 0 || s == total; }
  bool checkpoint_at(std::int64_t s) const { return checkpoints > 0 && s % checkpoints == 0 && s < total; }
};

// One run of a case, from its start (or checkpoint) to its end, a failure or a signal.
class CaseRun {
 public:
  CaseRun(const ResolvedCase& rc, const RunOptions& options, std::unique_ptr<Simulation> sim,
          std::unique_ptr<BedAnalysis> analysis, const std::string& out_dir)
      : rc_(rc),
        options_(options),
        sim_(std::move(sim)),
        analysis_(std::move(analysis)),
        output_(out_dir, rc, *sim_, options.command_line, options.resume),
        schedule_(rc.scene),
        out_dir_(out_dir),
        ckpt_path_(checkpoint_path(out_dir, rc.name)),
        first_step_(sim_->step()),
        prior_wall_(options.resume ? options.resume->wall_seconds : 0.0),
        progress_(rc.name, static_cast<double>(schedule_.total) * rc.scene.dt, sim_->particles().size(),
                  options.quiet, sim_->time()) {
    summary_.threads = summary_.threads_start = sim_->threads();
    summary_.weight = sim_->weight();
    last_ = sim_->diagnostics();
  }

  int run() {
    if (!options_.resume) {  // a resumed run wrote its first record and snapshot before
      record();
      snapshot();
    } else if (!options_.quiet) {
      fmt::print(stderr, "wetbed: resuming {} at step {} (t = {:.6g} s) from {}\n", rc_.name, sim_->step(),
                 sim_->time(), options_.resume_path);
    }
    try {
      steps();
      if (summary_.status.empty()) summary_.status = "completed";
    } catch (const SimulationError& e) {
      progress_.finish();
      summary_.status = "failed";
      summary_.message = e.what();
      fmt::print(stderr, "wetbed: run {} stopped: {}\n", rc_.name, e.what());
      if (last_snapshot_ != sim_->step()) {
        output_.snapshot(*sim_);
        fmt::print(stderr, "wetbed: the state at the failure is the last snapshot in {}\n",
                   output_.h5_path());
      }
      last_ = sim_->diagnostics();
    }
    return finish();
  }

 private:
  void record() {
    output_.record(last_, analysis_ ? analysis_->observe(sim_->particles(), last_) : LaceyIndex{});
  }
  void snapshot() {
    output_.snapshot(*sim_);
    last_snapshot_ = sim_->step();
  }

  // Steps go in chunks of about a tenth of a second of wall time, so that a signal is
  // answered within about a second wherever the run is (a record may be hours of steps
  // away). Chunks do not change the bits: advance(n) is n single steps.
  void advance_to(std::int64_t target) {
    using Clock = std::chrono::steady_clock;
    while (sim_->step() < target && interrupt_signal() == 0) {
      if (options_.threads_wanted) {
        const int wanted = options_.threads_wanted->load(std::memory_order_relaxed);
        if (wanted > 0 && wanted != sim_->threads()) {
          sim_->set_threads(wanted);
          summary_.threads = std::max(summary_.threads, sim_->threads());
        }
      }
      const Clock::time_point t0 = Clock::now();
      sim_->advance(std::min(chunk_, target - sim_->step()));
      const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      if (seconds < 0.05) chunk_ = std::min<std::int64_t>(2 * chunk_, std::int64_t{1} << 40);
      else if (seconds > 0.2) chunk_ = std::max<std::int64_t>(1, chunk_ / 2);
    }
  }

  // From record to record (and snapshot to snapshot) to the end or a signal.
  void steps() {
    while (sim_->step() < schedule_.total) {
      const std::int64_t s = sim_->step();
      advance_to(schedule_.next(s));
      // A signal before any step of this stretch: straight to the stop (the record and
      // snapshot of this step were written when it was reached).
      const bool moved = sim_->step() != s;
      if (moved && schedule_.record_at(sim_->step())) {
        last_ = sim_->diagnostics();
        record();
        if (options_.on_progress) options_.on_progress(sim_->time(), sim_->step());
        progress_.update(
            sim_->time(), sim_->step() - first_step_,
            fmt::format("contacts {}{}{}  KE {:.3g} J", last_.pair_contacts + last_.wall_contacts,
                        last_.wet ? fmt::format("  bridges {}", last_.bridges + last_.wall_bridges) : "",
                        last_.gas ? fmt::format("  dp {:.1f} Pa", last_.pressure_drop) : "",
                        last_.kinetic_energy));
      }
      if (moved && schedule_.snapshot_at(sim_->step())) snapshot();
      const bool checkpointed = moved && schedule_.checkpoint_at(sim_->step());
      if (checkpointed) write_checkpoint_now();
      // A signal stops the run at the step it arrived in (a record or not): the checkpoint
      // there continues it with the same bytes.
      if (const int sig = interrupt_signal(); sig != 0 && sim_->step() < schedule_.total) {
        stop(sig, checkpointed);
        return;
      }
    }
  }

  void stop(int sig, bool checkpointed) {
    stop_signal_ = sig;
    if (!checkpointed) write_checkpoint_now();
    progress_.finish();
    summary_.status = "interrupted";
    summary_.message =
        fmt::format("stopped by {} at step {} (t = {:.6g} s); continue with wetbed run --resume {}",
                    signal_name(sig), sim_->step(), sim_->time(), ckpt_path_);
    fmt::print(stderr, "wetbed: run {} {}; its outputs are complete up to there\n", rc_.name,
               summary_.message);
    // The last state as a snapshot for viewing (a resumed run drops it again).
    if (last_snapshot_ != sim_->step()) snapshot();
  }

  void write_checkpoint_now() {
    Checkpoint c;
    c.case_toml = rc_.resolved_toml;
    c.case_name = rc_.name;
    c.case_source = rc_.source;
    c.out_dir = std::filesystem::absolute(out_dir_).lexically_normal().string();
    c.command_line = options_.command_line;
    c.step = sim_->step();
    c.time = sim_->time();
    c.wall_seconds = prior_wall_ + progress_.elapsed();
    sim_->save_state(c.state);
    if (analysis_) analysis_->save_state(c.state);
    output_.save_state(c);
    try {  // a checkpoint that cannot be written (disk full) must not end a long run
      write_checkpoint(ckpt_path_, c);
      failed_checkpoints_ = 0;
    } catch (const std::exception& e) {
      if (failed_checkpoints_++ == 0)  // one message until a checkpoint is written again
        fmt::print(stderr,
                   "wetbed: run {}: the checkpoint at step {} was not written (the run goes on; "
                   "the previous checkpoint, if any, stays): {}\n",
                   rc_.name, sim_->step(), e.what());
    }
  }

  // The summary and the analysis written, printed; the run's exit code.
  int finish() {
    progress_.finish();
    RunSummary& summary = summary_;
    summary.wall_seconds = prior_wall_ + progress_.elapsed();
    summary.steps = sim_->step();
    summary.particle_steps_per_second =
        summary.wall_seconds > 0 ? static_cast<double>(summary.steps) *
                                       static_cast<double>(sim_->particles().size()) / summary.wall_seconds
                                 : 0.0;
    summary.final_state = last_;
    summary.memory_bytes = sim_->memory_bytes();
    summary.memory_parts = sim_->memory_breakdown();
    for (const auto& [part, seconds] : sim_->phase_seconds().parts())
      summary.phase_seconds.emplace_back(part, seconds);
    std::optional<BedResults> results;
    if (analysis_) results = analysis_->results();
    output_.finish(summary, results ? &*results : nullptr);
    if (summary.status == "completed") {
      std::error_code ignored;  // a finished run, its outputs written, needs no checkpoint
      std::filesystem::remove(ckpt_path_, ignored);
    }
    if (!options_.quiet) {
      print_summary(rc_, summary, output_.h5_path());
      if (results) print_analysis(*results, summary.weight / (rc_.scene.box.x() * rc_.scene.box.y()));
    }
    if (summary.status == "interrupted") return 128 + stop_signal_;
    return summary.status == "completed" ? exit_ok : exit_run_failed;
  }

  const ResolvedCase& rc_;
  const RunOptions& options_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<BedAnalysis> analysis_;
  RunOutput output_;
  Schedule schedule_;
  std::string out_dir_, ckpt_path_;
  std::int64_t first_step_;
  double prior_wall_;
  Progress progress_;
  RunSummary summary_;
  Diagnostics last_;
  std::int64_t last_snapshot_ = -1;
  std::int64_t chunk_ = 1;
  int failed_checkpoints_ = 0;
  int stop_signal_ = 0;
};

}  // namespace

int run_case(const ResolvedCase& rc, const RunOptions& options) {
  const std::string out_dir = options.out_dir.empty() ? "runs/" + rc.name : options.out_dir;
  if (!options.quiet)
    for (const auto& n : rc.notes) spdlog::info("{}", n);
  for (const auto& w : rc.warnings) spdlog::warn("{}", w);

  install_interrupt_handlers();
  h5::silence_errors();  // in this thread too (a sweep's runs have threads of their own)
  FolderLock lock;       // before anything in the folder is touched
  std::string why;
  if (!lock.acquire(out_dir, why)) {
    fmt::print(stderr, "wetbed: run {} refused: {}\n", rc.name, why);
    return exit_bad_input;
  }
  if (lock.unguarded()) spdlog::warn("{}", why);
  std::unique_ptr<Simulation> sim = make_simulation(rc, options);
  if (!sim) return exit_bad_input;
  std::unique_ptr<BedAnalysis> analysis;
  if (rc.scene.analysis.enabled) {
    analysis = std::make_unique<BedAnalysis>(rc.scene);
    try {  // before the output, which cuts the run file back to the checkpoint
      if (options.resume) analysis->restore_state(options.resume->state);
    } catch (const StateError& e) {
      fmt::print(stderr, "{}: the checkpoint does not fit the case: {}\n", options.resume_path, e.what());
      return exit_bad_input;
    }
  }
  CaseRun run(rc, options, std::move(sim), std::move(analysis), out_dir);
  return run.run();
}

}  // namespace wetbed::io
