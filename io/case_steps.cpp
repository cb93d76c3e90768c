// run.dt, the gas sub-steps and the resources a case needs.
#include "io/case_sections.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include <unistd.h>

#include <fmt/format.h>

#include "engine/dem/packing.hpp"
#include "engine/liquid/bridge_model.hpp"
#include "engine/time_step.hpp"
#include "io/initial_state.hpp"
#include "kernels/bridge.hpp"
#include "kernels/contact.hpp"
#include "kernels/drag.hpp"

namespace wetbed::io::case_detail {

namespace {

// liquid.lubrication: "explicit", "implicit", or "auto" (implicit exactly when the
// explicit lubrication force would bound the step below the contact's).
std::string read_lubrication(Reader& r) {
  return r.choice("liquid.lubrication", std::string("auto"), {"auto", "explicit", "implicit"})
      .value_or("auto");
}

}  // namespace

// The particle step divides the gas step: auto steps are rounded down to dt_g/n, given
// steps must divide it.
void fit_gas_substeps(Reader& r, Scene& s, ResolvedCase& out) {
  Gas& g = s.gas;
  if (!g.enabled || !(s.dt > 0.0) || !(g.dt > 0.0)) return;
  // The particles hold their drag for a gas step (engine/time_step.hpp, MODEL.md 6):
  // refused above the relaxation time, noted otherwise.
  const DragRelaxation drag = drag_relaxation(s);
  const double tau = drag.tau, u_max = drag.u_max, e = drag.eps;
  if (g.dt > tau) {
    r.fail("gas.dt", fmt::format("{} s exceeds the particle drag relaxation time {} s (rho_p (1 - "
                                 "eps)/beta at eps_min = {} and U = {} m/s): the drag the particles "
                                 "hold over a gas step would overshoot; use gas.dt <= {} s",
                                 format_number(g.dt), format_number(tau), format_number(e),
                                 format_number(u_max), format_number(0.1 * tau)));
    return;
  }
  out.notes.push_back(
      fmt::format("gas.dt = {} s: 1/{:.0f} of the shortest drag relaxation time "
                  "{} s (eps_min, U = {} m/s)",
                  format_number(g.dt), tau / g.dt, format_number(tau), format_number(u_max)));
  const double ratio = g.dt / s.dt;
  if (s.dt_bound == TimeStepBound::Explicit) {
    const double n = std::round(ratio);
    if (!(n <= static_cast<double>(std::numeric_limits<int>::max()))) {
      r.fail("run.dt", fmt::format("{} s makes {:.3g} particle steps per gas step of {} s: more than "
                                   "any run can make",
                                   format_number(s.dt), ratio, format_number(g.dt)));
      return;
    }
    if (n < 1.0 || std::abs(ratio - n) > 1e-9 * ratio) {
      r.fail("run.dt", fmt::format("{} s must divide gas.dt = {} s into a whole number of particle "
                                   "steps (it gives {:.6g}); try {} s or \"auto\"",
                                   format_number(s.dt), format_number(g.dt), ratio,
                                   format_number(g.dt / std::ceil(ratio))));
      return;
    }
    g.substeps = static_cast<int>(n);
    return;
  }
  // At most 2^31 - 1 particle steps per gas step (an int); far more than any sensible case.
  if (!(std::ceil(ratio * (1.0 - 1e-12)) <= static_cast<double>(std::numeric_limits<int>::max()))) {
    r.fail("gas.dt", fmt::format("{} s would take {:.3g} particle steps of {} s each: more than any "
                                 "run can make (check material.normal_stiffness and run.dt)",
                                 format_number(g.dt), ratio, format_number(s.dt)));
    return;
  }
  g.substeps = static_cast<int>(std::ceil(ratio * (1.0 - 1e-12)));
  s.dt = g.dt / g.substeps;
  r.assign("run.dt", s.dt);
  out.notes.push_back(
      fmt::format("dt rounded down to {} s so that {} particle steps make one gas "
                  "step of {} s",
                  format_number(s.dt), g.substeps, format_number(g.dt)));
}

void read_time_step(Reader& r, Scene& s, ResolvedCase& out, bool physics_ok) {
  const ParticleStepBounds bounds = particle_step_bounds(s);
  const std::string lubrication = read_lubrication(r);
  double t_c = bounds.explicit_lubrication.t_c;
  std::string which = bounds.explicit_lubrication.which;
  bool viscous_bound = bounds.explicit_lubrication.viscous;
  // Implicit lubrication removes the viscous bound: "auto" takes it exactly when that
  // bound would be the tighter one.
  s.liquid.implicit_lubrication =
      s.liquid.wet() && (lubrication == "implicit" || (lubrication == "auto" && viscous_bound));
  if (s.liquid.implicit_lubrication) {
    if (viscous_bound)
      out.notes.push_back(
          fmt::format("lubrication implicit (liquid.lubrication = \"{}\"): the explicit "
                      "viscous force would need dt < {} s ({}); the step follows "
                      "the contact instead",
                      lubrication, format_number(t_c / 5.0), which));
    else out.notes.emplace_back("lubrication implicit (liquid.lubrication = \"implicit\")");
    t_c = bounds.contact.t_c;
    which = bounds.contact.which;
    viscous_bound = false;
  }
  if (auto f = r.real("run.dt_factor", 20.0, "")) {
    s.dt_factor = *f;
    if (!(*f >= 5.0))
      r.fail("run.dt_factor", "must be >= 5 (dt = t_c / dt_factor; t_c/5 is the stability limit)");
  }
  bool is_auto = false;
  auto dt = r.real_or_auto("run.dt", "s", is_auto);
  // Where a given step above t_c/10 was shown accurate for this case: it turns the
  // warning into a note that cites it.
  const auto evidence = r.text("run.dt_evidence");
  if (!physics_ok) return;
  if (is_auto) {
    s.dt = t_c / s.dt_factor;
    s.dt_bound = viscous_bound ? TimeStepBound::Viscous : TimeStepBound::Contact;
    r.assign("run.dt", s.dt);
    out.notes.push_back(fmt::format("dt = {} s = t_c/{} of the fastest contact ({}, t_c = {} s)",
                                    format_number(s.dt), format_number(s.dt_factor), which,
                                    format_number(t_c)));
    return;
  }
  if (!dt) return;
  s.dt = *dt;
  s.dt_bound = TimeStepBound::Explicit;
  if (!(*dt > 0.0)) {
    r.fail("run.dt", "must be > 0 s (got " + format_number(*dt) + ")");
  } else if (*dt > t_c / 5.0) {
    r.fail("run.dt", fmt::format("{} s is above the stability bound t_c/5 = {} s of the fastest "
                                 "contact ({}, t_c = {} s); use at most {} s, or \"auto\"",
                                 format_number(*dt), format_number(t_c / 5.0), which, format_number(t_c),
                                 format_number(t_c / 20.0)));
  } else {
    out.notes.push_back(fmt::format("dt = {} s (given), t_c/{} of the fastest contact ({})",
                                    format_number(*dt), format_number(t_c / *dt), which));
    if (*dt > t_c / 10.0) {
      const std::string above =
          fmt::format("run.dt = {} s is above t_c/10 = {} s", format_number(*dt), format_number(t_c / 10.0));
      if (evidence)
        out.notes.push_back(above + "; its accuracy for this case (run.dt_evidence): " + *evidence);
      else
        out.warnings.push_back(above +
                               ": stable but inaccurate contacts; t_c/20 is recommended, or show this "
                               "step accurate for the case (wetbed convergence) and cite it in "
                               "run.dt_evidence");
    }
  }
}

// What a case asks of the machine, refused before any work where no run could give it.
// The rate is generous (about 4 x the engine's fastest on 2 cores), so that a refusal
// is beyond doubt; the memory per particle, neighbour cell and gas cell is an upper
// bound of the engine's (summary.json's memory_parts: ~460-660 B per particle).
constexpr double generous_rate = 1e8;            // particle-steps per second
constexpr double longest_run = 365.0 * 86400.0;  // s of wall time
constexpr double longest_record = 86400.0;       // s of wall time between records
constexpr double bytes_per_particle = 1000.0, bytes_per_grid_cell = 32.0, bytes_per_gas_cell = 1000.0;

std::string wall_time_text(double seconds) {
  if (seconds < 86400.0 * 365.0 * 10.0) return fmt::format("{:.3g} days", seconds / 86400.0);
  return fmt::format("{:.3g} years", seconds / (86400.0 * 365.0));
}

void check_resources(Reader& r, const Scene& s) {
  if (!(s.dt > 0.0) || !std::isfinite(s.dt)) {
    r.fail("run.dt", fmt::format("the particle time step came out as {} s: it must be a finite number "
                                 "> 0 (check material.normal_stiffness and the density)",
                                 format_number(s.dt)));
    return;
  }
  const double n = std::max(1.0, static_cast<double>(s.particle_count));
  const double steps = s.duration / s.dt;
  if (!(steps * n / generous_rate <= longest_run))
    r.fail("run.duration",
           fmt::format("{} s takes {:.3g} steps of {} s: {} of wall time for {} particles "
                       "even at {:.0e} particle-steps/s",
                       format_number(s.duration), steps, format_number(s.dt),
                       wall_time_text(steps * n / generous_rate), s.particle_count, generous_rate));
  const double per_record = s.timeseries_interval / s.dt;
  if (!(per_record * n / generous_rate <= longest_record))
    r.fail("output.timeseries_interval",
           fmt::format("{} s is {:.3g} steps of {} s: {} of wall time between records (and checkpoints) "
                       "even at {:.0e} particle-steps/s",
                       format_number(s.timeseries_interval), per_record, format_number(s.dt),
                       wall_time_text(per_record * n / generous_rate), generous_rate));
  // Memory: particles, the neighbour search's cells (at least a diameter plus the skin
  // wide) and the gas cells, against the machine's memory.
  double grid_cells = 1.0, gas_cells = 0.0;
  for (int a = 0; a < 3; ++a) grid_cells *= std::max(1.0, std::floor(s.box[a] / (s.diameter + s.skin)));
  if (s.gas.enabled) gas_cells = static_cast<double>(s.gas.cells[0]) * s.gas.cells[1] * s.gas.cells[2];
  const double parts[3] = {n * bytes_per_particle, grid_cells * bytes_per_grid_cell,
                           gas_cells * bytes_per_gas_cell};
  const double need = parts[0] + parts[1] + parts[2];
  double have = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  // A container's or a batch job's limit, where it is lower (cgroup v2, then v1).
  for (const char* limit : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(limit);
    double bytes = 0.0;
    if (in >> bytes && bytes > 0.0) have = std::min(have, bytes);
  }
  // The grid indexes cells by int and by 21 bits per axis (engine/dem/cell_grid.hpp).
  bool grid_too_fine = grid_cells > static_cast<double>(std::numeric_limits<int>::max());
  for (int a = 0; a < 3; ++a) grid_too_fine |= s.box[a] / (s.diameter + s.skin) > 2097152.0;
  if (need > have || grid_too_fine) {
    const char* key = parts[1] >= parts[0] && parts[1] >= parts[2] ? "box.size"
                      : parts[2] >= parts[0]                       ? "gas.cells"
                                                                   : "particles.count";
    r.fail(key, fmt::format("the case needs about {:.3g} GB ({} particles, {:.3g} neighbour-search cells of "
                            "{} m, {:.3g} gas cells){}; this machine has {:.3g} GB",
                            need / 1e9, s.particle_count, grid_cells, format_number(s.diameter + s.skin),
                            gas_cells, grid_too_fine ? ", more cells than the neighbour grid can index" : "",
                            have / 1e9));
  }
}

}  // namespace wetbed::io::case_detail
