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
#include "engine/errors.hpp"
#include "engine/dem/packing.hpp"
#include "io/checkpoint.hpp"
#include "io/initial_state.hpp"
#include "io/app/folder_lock.hpp"
#include "io/app/interrupt.hpp"
#include "io/app/progress.hpp"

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
  fmt::print("  wall time         {:.1f} s on {} threads: {:.3g} particle-steps/s\n",
             s.wall_seconds, s.threads, s.particle_steps_per_second);
  fmt::print("  memory            {:.1f} MB for the particles, pairs and cells ({:.0f} B per particle; "
             "the gas and the output not counted)\n",
             static_cast<double>(s.memory_bytes) * 1e-6,
             static_cast<double>(s.memory_bytes) / static_cast<double>(std::max<std::int64_t>(1, sc.particle_count)));
  if (!s.memory_parts.empty()) {
    std::string parts;
    for (const auto& [name, bytes] : s.memory_parts)
      if (bytes > 0)
        parts += fmt::format("{}{} {:.0f}", parts.empty() ? "" : ", ", name,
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
  fmt::print("  kinetic energy    {:.4g} J translational, {:.4g} J rotational\n",
             d.kinetic_energy, d.rotational_energy);
  fmt::print("  contacts          {} particle-particle, {} particle-wall; max overlap {:.3g} m "
             "({:.2f} % of the radius)\n",
             d.pair_contacts, d.wall_contacts, d.max_overlap, 100.0 * d.max_overlap / radius);
  const double w = s.weight > 0 ? s.weight : 1.0;
  fmt::print("  wall forces       floor {:.6g} N = {:.4f} x the bed weight ({:.6g} N); all walls "
             "together {:.4f} x\n", d.floor_force, d.floor_force / w, s.weight, d.wall_support / w);
  fmt::print("  bed height        {:.2f} mm (95 % of the particle centres below)\n",
             1e3 * d.bed_height);
  fmt::print("  clamps            {} normal-force clamps{}{}; {} pair histories lost\n",
             d.normal_force_clamps, d.wet ? fmt::format(", {} bridge evaluations at H < H_min", d.h_min_clamps) : "",
             d.gas ? fmt::format(", {} void-fraction clamps", d.void_fraction_clamps) : "", d.history_lost);
  if (d.wet)
    fmt::print("  liquid bridges    {} particle-particle, {} particle-wall alive; {} formed, {} "
               "ruptured; dissipated {:.4g} J viscous, {:.4g} J capillary\n",
               d.bridges, d.wall_bridges, d.bridges_formed, d.bridges_ruptured, d.viscous_work,
               d.capillary_work);
  if (d.gas) {
    const double area = sc.box.x() * sc.box.y();
    fmt::print("  gas               U = {:.4g} m/s; pressure drop {:.4g} Pa = {:.4f} x the bed weight "
               "per area ({:.4g} Pa); {} gas steps of {:.4g} s ({} particle steps each)\n",
               d.superficial_velocity, d.pressure_drop, d.pressure_drop * area / w, s.weight / area,
               d.gas_steps, sc.gas.dt, sc.gas.substeps);
    fmt::print("  gas solver        last step: {} velocity + {} pressure iterations, residuals {:.2g} / "
               "{:.2g}, mass residual {:.2g} m/s, CFL {:.3g}; min void fraction {:.3f}, {} eps clamps; "
               "drag imbalance {:.2g}\n",
               d.momentum_iterations, d.pressure_iterations, d.momentum_residual, d.pressure_residual,
               d.mass_residual, d.gas_cfl, d.min_void_fraction, d.void_fraction_clamps, d.drag_imbalance);
    if (d.gas_cfl_substepped > 0)
      fmt::print("  gas CFL limit     {} of {} gas steps split into sub-steps to keep CFL <= {} "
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
  fmt::print("    pressure drop   {:.4g} +- {:.2g} Pa = {:.4f} x the bed weight per area; std {:.3g} +- {:.2g} Pa\n",
             f.pressure_drop_mean.value, f.pressure_drop_mean.error,
             weight_per_area > 0 ? f.pressure_drop_mean.value / weight_per_area : 0.0,
             f.pressure_drop_std.value, f.pressure_drop_std.error);
  fmt::print("      (distributor) {:.4g} +- {:.2g} Pa = {:.4f} x; std {:.3g} +- {:.2g} Pa\n",
             f.face_pressure_drop_mean.value, f.face_pressure_drop_mean.error,
             weight_per_area > 0 ? f.face_pressure_drop_mean.value / weight_per_area : 0.0,
             f.face_pressure_drop_std.value, f.face_pressure_drop_std.error);
  fmt::print("    bed height      {:.2f} +- {:.2f} mm; std {:.2f} +- {:.2f} mm\n", 1e3 * f.bed_height_mean.value,
             1e3 * f.bed_height_mean.error, 1e3 * f.bed_height_std.value, 1e3 * f.bed_height_std.error);
  fmt::print("    pressure peak   {:.3g} +- {:.2g} Hz (Welch, {:.3g} s segments); {:.3g} +- {:.2g} Hz ({:.3g} s)\n",
             f.dominant_frequency.value, f.dominant_frequency.error, r.spectrum_segment,
             f.dominant_frequency_long.value, f.dominant_frequency_long.error, r.spectrum_segment_long);
  fmt::print("    mixing          Lacey index {:.3f} at the start, {:.3f} +- {:.3f} over the window "
             "(paper's sigma_r: {:.3f}); {}\n",
             r.mixing_start, f.mixing_final.value, f.mixing_final.error, f.mixing_final_paper.value,
             f.mixing_final.value - r.mixing_start < 0.5 ? std::string("not mixed yet (no mixing time)")
             : std::isfinite(r.mixing_time) ? fmt::format("95 % of it reached at {:.3f} s", r.mixing_time)
                                            : std::string("95 % of it never reached"));
  if (r.ramp) {
    const MinimumFluidisation& m = r.minimum_fluidisation;
    std::string text;
    if (r.ramp_frames == 0) text = fmt::format("the ramp ({:.3g}-{:.3g} s) lies beyond the run", r.ramp_start, r.ramp_end);
    else if (m.found)
      text = fmt::format("U_mf = {:.4f} m/s, reached at t = {:.3f} s (ramp {:.3g}-{:.3g} s{})", m.velocity,
                         r.defluidisation_time, r.ramp_start, r.ramp_end, r.ramp_complete ? "" : ", run ended on it");
    else
      text = fmt::format("no U_mf on the ramp{}: no fixed-bed line meets a plateau",
                         r.ramp_complete ? "" : " so far (the run ended on it)");
    fmt::print("    defluidisation  {}\n", text);
  }
  std::fflush(stdout);
}

}  // namespace

int run_case(const ResolvedCase& rc, const RunOptions& options) {
  const Scene& scene = rc.scene;
  const std::string out_dir = options.out_dir.empty() ? "runs/" + rc.name : options.out_dir;
  if (!options.quiet)
    for (const auto& n : rc.notes) spdlog::info("{}", n);
  for (const auto& w : rc.warnings) spdlog::warn("{}", w);

  install_interrupt_handlers();
  h5::silence_errors();  // in this thread too (a sweep's runs have threads of their own)
  FolderLock lock;  // before anything in the folder is touched
  if (std::string why; !lock.acquire(out_dir, why)) {
    fmt::print(stderr, "wetbed: run {} refused: {}\n", rc.name, why);
    return exit_bad_input;
  } else if (lock.unguarded()) {
    spdlog::warn("{}", why);
  }
  const Checkpoint* resume = options.resume;
  std::unique_ptr<Simulation> sim;
  try {
    sim = resume ? std::make_unique<Simulation>(scene, resume->state, options.threads)
          : scene.packing.method == PackingMethod::File
              ? std::make_unique<Simulation>(scene, load_initial_state(scene), options.threads)
              : std::make_unique<Simulation>(scene, options.threads);
  } catch (const StateError& e) {
    fmt::print(stderr, "{}: the checkpoint does not fit the case: {}\n", options.resume_path, e.what());
    return exit_bad_input;
  } catch (const PackingError& e) {
    fmt::print(stderr, "{}: {}: {}\n", rc.source, e.key(), e.what());
    return exit_bad_input;
  } catch (const h5::Error& e) {  // the snapshot file changed since the case was read
    fmt::print(stderr, "{}: packing.file: {}\n", rc.source, e.what());
    return exit_bad_input;
  }
  std::unique_ptr<BedAnalysis> analysis;
  if (scene.analysis.enabled) {
    analysis = std::make_unique<BedAnalysis>(scene);
    try {  // before the output, which cuts the run file back to the checkpoint
      if (resume) analysis->restore_state(resume->state);
    } catch (const StateError& e) {
      fmt::print(stderr, "{}: the checkpoint does not fit the case: {}\n", options.resume_path, e.what());
      return exit_bad_input;
    }
  }
  RunOutput output(out_dir, rc, *sim, options.command_line, resume);
  auto record = [&](const Diagnostics& d) {
    output.record(d, analysis ? analysis->observe(sim->particles(), d) : LaceyIndex{});
  };
  const std::int64_t total = std::max<std::int64_t>(1, std::llround(scene.duration / scene.dt));
  const std::int64_t ts_every = steps_for(scene.timeseries_interval, scene.dt);
  const std::int64_t snap_every =
      scene.snapshot_interval > 0 ? steps_for(scene.snapshot_interval, scene.dt) : total;
  const double weight = sim->weight();

  // Checkpoints fall on time-series records (so that the outputs line up on resume).
  const std::int64_t ckpt_every =
      scene.checkpoint_interval > 0
          ? ts_every * std::max<std::int64_t>(1, (steps_for(scene.checkpoint_interval, scene.dt) + ts_every - 1) / ts_every)
          : 0;
  const std::string ckpt_path = checkpoint_path(out_dir, rc.name);
  const std::int64_t first_step = sim->step();
  const double prior_wall = resume ? resume->wall_seconds : 0.0;

  Progress progress(rc.name, static_cast<double>(total) * scene.dt, sim->particles().size(),
                    options.quiet, sim->time());
  int failed_checkpoints = 0;
  auto write_ckpt = [&] {
    Checkpoint c;
    c.case_toml = rc.resolved_toml;
    c.case_name = rc.name;
    c.case_source = rc.source;
    c.out_dir = std::filesystem::absolute(out_dir).lexically_normal().string();
    c.command_line = options.command_line;
    c.step = sim->step();
    c.time = sim->time();
    c.wall_seconds = prior_wall + progress.elapsed();
    sim->save_state(c.state);
    if (analysis) analysis->save_state(c.state);
    output.save_state(c);
    try {  // a checkpoint that cannot be written (disk full) must not end a long run
      write_checkpoint(ckpt_path, c);
      failed_checkpoints = 0;
    } catch (const std::exception& e) {
      if (failed_checkpoints++ == 0)  // one message until a checkpoint is written again
        fmt::print(stderr, "wetbed: run {}: the checkpoint at step {} was not written (the run goes on; "
                           "the previous checkpoint, if any, stays): {}\n", rc.name, sim->step(), e.what());
    }
  };
  RunSummary summary;
  summary.threads = sim->threads();
  summary.weight = weight;
  Diagnostics last = sim->diagnostics();
  std::int64_t last_snapshot = -1;
  int stop_signal = 0;
  if (!resume) {  // a resumed run wrote its first record and snapshot before
    record(last);
    output.snapshot(*sim);
    last_snapshot = 0;
  } else if (!options.quiet) {
    fmt::print(stderr, "wetbed: resuming {} at step {} (t = {:.6g} s) from {}\n", rc.name, sim->step(),
               sim->time(), options.resume_path);
  }
  // Steps go in chunks of about a tenth of a second of wall time, so that a signal is
  // answered within about a second wherever the run is (a record may be hours of steps
  // away). Chunks do not change the bits: advance(n) is n single steps.
  std::int64_t chunk = 1;
  auto advance_to = [&](std::int64_t target) {
    using Clock = std::chrono::steady_clock;
    while (sim->step() < target && interrupt_signal() == 0) {
      const Clock::time_point t0 = Clock::now();
      sim->advance(std::min(chunk, target - sim->step()));
      const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      if (seconds < 0.05) chunk = std::min<std::int64_t>(2 * chunk, std::int64_t{1} << 40);
      else if (seconds > 0.2) chunk = std::max<std::int64_t>(1, chunk / 2);
    }
  };
  try {
    while (sim->step() < total) {
      const std::int64_t s = sim->step();
      const std::int64_t next =
          std::min({total, (s / ts_every + 1) * ts_every, (s / snap_every + 1) * snap_every});
      advance_to(next);
      // A signal before any step of this stretch: straight to the stop (the record and
      // snapshot of this step were written when it was reached).
      const bool moved = sim->step() != s;
      if (moved && (sim->step() % ts_every == 0 || sim->step() == total)) {
        last = sim->diagnostics();
        record(last);
        if (options.on_progress) options.on_progress(sim->time(), sim->step());
        progress.update(sim->time(), sim->step() - first_step,
                        fmt::format("contacts {}{}{}  KE {:.3g} J", last.pair_contacts + last.wall_contacts,
                                    last.wet ? fmt::format("  bridges {}", last.bridges + last.wall_bridges) : "",
                                    last.gas ? fmt::format("  dp {:.1f} Pa", last.pressure_drop) : "",
                                    last.kinetic_energy));
      }
      if (moved && (sim->step() % snap_every == 0 || sim->step() == total)) {
        output.snapshot(*sim);
        last_snapshot = sim->step();
      }
      if (moved && ckpt_every > 0 && sim->step() % ckpt_every == 0 && sim->step() < total) write_ckpt();
      // A signal stops the run at the step it arrived in (a record or not): the checkpoint
      // there continues it with the same bytes.
      if (const int sig = interrupt_signal(); sig != 0 && sim->step() < total) {
        stop_signal = sig;
        if (!moved || ckpt_every == 0 || sim->step() % ckpt_every != 0) write_ckpt();
        progress.finish();
        summary.status = "interrupted";
        summary.message = fmt::format("stopped by {} at step {} (t = {:.6g} s); continue with "
                                      "wetbed run --resume {}",
                                      signal_name(sig), sim->step(), sim->time(), ckpt_path);
        fmt::print(stderr, "wetbed: run {} {}; its outputs are complete up to there\n", rc.name,
                   summary.message);
        // The last state as a snapshot for viewing (a resumed run drops it again).
        if (last_snapshot != sim->step()) {
          output.snapshot(*sim);
          last_snapshot = sim->step();
        }
        break;
      }
    }
    if (summary.status.empty()) summary.status = "completed";
  } catch (const SimulationError& e) {
    progress.finish();
    summary.status = "failed";
    summary.message = e.what();
    fmt::print(stderr, "wetbed: run {} stopped: {}\n", rc.name, e.what());
    if (last_snapshot != sim->step()) {
      output.snapshot(*sim);
      fmt::print(stderr, "wetbed: the state at the failure is the last snapshot in {}\n",
                 output.h5_path());
    }
    last = sim->diagnostics();
  }
  progress.finish();
  summary.wall_seconds = prior_wall + progress.elapsed();
  summary.steps = sim->step();
  summary.particle_steps_per_second =
      summary.wall_seconds > 0
          ? static_cast<double>(summary.steps) * static_cast<double>(sim->particles().size()) /
                summary.wall_seconds
          : 0.0;
  summary.final_state = last;
  summary.memory_bytes = sim->memory_bytes();
  summary.memory_parts = sim->memory_breakdown();
  for (const auto& [part, seconds] : sim->phase_seconds().parts()) summary.phase_seconds.emplace_back(part, seconds);
  std::optional<BedResults> results;
  if (analysis) results = analysis->results();
  output.finish(summary, results ? &*results : nullptr);
  if (summary.status == "completed") {
    std::error_code ignored;  // a finished run, its outputs written, needs no checkpoint
    std::filesystem::remove(ckpt_path, ignored);
  }
  if (!options.quiet) {
    print_summary(rc, summary, output.h5_path());
    if (results) print_analysis(*results, weight / (scene.box.x() * scene.box.y()));
  }
  if (summary.status == "interrupted") return 128 + stop_signal;
  return summary.status == "completed" ? exit_ok : exit_run_failed;
}

}  // namespace wetbed::io
