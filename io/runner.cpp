#include "io/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/errors.hpp"
#include "engine/packing.hpp"
#include "io/initial_state.hpp"
#include "io/progress.hpp"

namespace wetbed::io {

namespace {

std::int64_t steps_for(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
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
  }
  fmt::print("  output            {} (+ .xdmf for ParaView{}, .summary.json, .resolved.toml)\n", h5,
             d.gas ? ", .gas.xdmf for the gas fields" : "");
  std::fflush(stdout);
}

}  // namespace

int run_case(const ResolvedCase& rc, const RunOptions& options) {
  const Scene& scene = rc.scene;
  const std::string out_dir = options.out_dir.empty() ? "runs/" + rc.name : options.out_dir;
  for (const auto& n : rc.notes) spdlog::info("{}", n);
  for (const auto& w : rc.warnings) spdlog::warn("{}", w);

  std::unique_ptr<Simulation> sim;
  try {
    sim = scene.packing.method == PackingMethod::File
              ? std::make_unique<Simulation>(scene, load_initial_state(scene), options.threads)
              : std::make_unique<Simulation>(scene, options.threads);
  } catch (const PackingError& e) {
    fmt::print(stderr, "{}: {}: {}\n", rc.source, e.key(), e.what());
    return exit_bad_input;
  } catch (const h5::Error& e) {  // the snapshot file changed since the case was read
    fmt::print(stderr, "{}: packing.file: {}\n", rc.source, e.what());
    return exit_bad_input;
  }
  RunOutput output(out_dir, rc, *sim, options.command_line);
  const std::int64_t total = std::max<std::int64_t>(1, std::llround(scene.duration / scene.dt));
  const std::int64_t ts_every = steps_for(scene.timeseries_interval, scene.dt);
  const std::int64_t snap_every =
      scene.snapshot_interval > 0 ? steps_for(scene.snapshot_interval, scene.dt) : total;
  const double weight = sim->weight();

  Progress progress(rc.name, static_cast<double>(total) * scene.dt, sim->particles().size(),
                    options.quiet);
  RunSummary summary;
  summary.threads = sim->threads();
  summary.weight = weight;
  Diagnostics last = sim->diagnostics();
  output.record(last);
  output.snapshot(*sim);
  std::int64_t last_snapshot = 0;
  try {
    while (sim->step() < total) {
      const std::int64_t s = sim->step();
      const std::int64_t next =
          std::min({total, (s / ts_every + 1) * ts_every, (s / snap_every + 1) * snap_every});
      sim->advance(next - s);
      if (sim->step() % ts_every == 0 || sim->step() == total) {
        last = sim->diagnostics();
        output.record(last);
        progress.update(sim->time(), sim->step(),
                        fmt::format("contacts {}{}{}  KE {:.3g} J", last.pair_contacts + last.wall_contacts,
                                    last.wet ? fmt::format("  bridges {}", last.bridges + last.wall_bridges) : "",
                                    last.gas ? fmt::format("  dp {:.1f} Pa", last.pressure_drop) : "",
                                    last.kinetic_energy));
      }
      if (sim->step() % snap_every == 0 || sim->step() == total) {
        output.snapshot(*sim);
        last_snapshot = sim->step();
      }
    }
    summary.status = "completed";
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
  summary.wall_seconds = progress.elapsed();
  summary.steps = sim->step();
  summary.particle_steps_per_second =
      summary.wall_seconds > 0
          ? static_cast<double>(summary.steps) * static_cast<double>(sim->particles().size()) /
                summary.wall_seconds
          : 0.0;
  summary.final_state = last;
  output.finish(summary);
  if (!options.quiet) print_summary(rc, summary, output.h5_path());
  return summary.status == "completed" ? exit_ok : exit_run_failed;
}

}  // namespace wetbed::io
