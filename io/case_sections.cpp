#include "io/case_sections.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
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

std::string format_number(double v) { return fmt::format("{:.6g}", v); }

// One material table (particles or walls), defaults from `fallback` when given.
Material read_material(Reader& r, const std::string& table, const Material* fallback) {
  Material m;
  // A value inherited from `fallback` was checked where it was given.
  auto get = [&](const char* name, double Material::*field, const char* unit) {
    const std::string key = table + "." + name;
    const bool given = r.has(key);
    auto v = r.real(key, fallback ? std::optional<double>(fallback->*field) : std::nullopt, unit);
    if (v) m.*field = *v;
    return given ? v : std::nullopt;
  };
  if (auto v = get("normal_stiffness", &Material::normal_stiffness, "N/m"); v && !(*v > 0.0))
    r.fail(table + ".normal_stiffness", "must be > 0 N/m (got " + format_number(*v) + ")");
  if (auto v = get("tangential_stiffness", &Material::tangential_stiffness, "N/m"); v && !(*v > 0.0))
    r.fail(table + ".tangential_stiffness", "must be > 0 N/m (got " + format_number(*v) + ")");
  if (auto v = get("restitution", &Material::restitution, ""); v && !(*v > 0.0 && *v <= 1.0))
    r.fail(table + ".restitution", "must lie in (0, 1] (got " + format_number(*v) + ")");
  if (auto v = get("friction", &Material::friction, ""); v && !(*v >= 0.0))
    r.fail(table + ".friction", "must be >= 0 (got " + format_number(*v) + ")");
  return m;
}

// packing.method = "file": a snapshot of an earlier run, checked against the particles.
void read_packing_file(Reader& r, Scene& s, bool geometry_ok, const std::string& source) {
  // The other packing keys may stay in the file (switching method by --set); unused.
  for (const char* k : {"packing.region_min", "packing.region_max", "packing.seed", "packing.initial_speed",
                        "packing.lattice_spacing"})
    r.has(k);
  // A snapshot of an earlier run; a relative path is relative to the case file, and the
  // resolved case holds the absolute path so that it runs from anywhere.
  auto file = r.raw("packing.file");
  const auto* text = file ? file->as_string() : nullptr;
  if (!text) {
    r.fail("packing.file", "is required with packing.method = \"file\" (a run's .h5 file)");
    return;
  }
  std::filesystem::path path(text->get());
  if (path.is_relative()) path = std::filesystem::path(source).parent_path() / path;
  s.packing.file = std::filesystem::absolute(path).lexically_normal().string();
  r.assign("packing.file", s.packing.file);
  if (auto v = r.integer("packing.snapshot", -1)) s.packing.snapshot = *v;
  if (!geometry_ok) return;
  try {
    const SnapshotShape shape = snapshot_shape(s.packing.file);
    if (shape.particles != s.particle_count)
      r.fail("particles.count", fmt::format("is {}, but packing.file {} holds {} particles", s.particle_count,
                                            s.packing.file, shape.particles));
    const std::int64_t k = s.packing.snapshot;
    if (k >= shape.frames || k < -shape.frames)
      r.fail("packing.snapshot", fmt::format("{} holds snapshots 0..{} (or -1..-{}); got {}", s.packing.file,
                                             shape.frames - 1, shape.frames, k));
  } catch (const std::exception& e) {
    r.fail("packing.file", e.what());
  }
}

// The region against the box, and whether the particles fit it.
void check_packing_region(Reader& r, const Scene& s) {
  const double radius = 0.5 * s.diameter;
  const Vec3& lo = s.packing.region_min;
  const Vec3& hi = s.packing.region_max;
  const bool lattice = s.packing.method == PackingMethod::Lattice;
  for (int a = 0; a < 3; ++a) {
    const char axis = "xyz"[a];
    const double tol = radius * 1e-9;
    if (lo[a] < radius - tol || hi[a] > s.box[a] - radius + tol) {
      r.fail(lo[a] < radius - tol ? "packing.region_min" : "packing.region_max",
             fmt::format("particle centres must stay one radius ({} m) inside the box along {} "
                         "(box 0..{} m)",
                         format_number(radius), axis, format_number(s.box[a])));
      return;
    }
    if (hi[a] < lo[a]) {
      r.fail("packing.region_max", fmt::format("lies below packing.region_min along {}", axis));
      return;
    }
  }
  if (lattice) {
    const std::size_t sites = lattice_site_count(s);
    if (sites < static_cast<std::size_t>(s.particle_count))
      r.fail("particles.count",
             fmt::format("{} particles do not fit the {} sites of the lattice "
                         "in packing.region (spacing {} m)",
                         s.particle_count, sites, format_number(s.packing.lattice_spacing)));
  } else {
    // Centres within the region: the particles themselves occupy it grown by a radius.
    const Vec3 extent = (s.packing.region_max - s.packing.region_min).array() + s.diameter;
    const double region_volume = extent.prod();
    const double solid = s.particle_count * std::numbers::pi / 6.0 * std::pow(s.diameter, 3);
    if (solid > max_random_insertion_fraction * region_volume)
      r.fail("particles.count",
             fmt::format("{} particles of {} m would fill {:.0f} % of packing.region; random "
                         "insertion places at most {:.0f} % (enlarge the region, or use "
                         "packing.method = \"lattice\")",
                         s.particle_count, format_number(s.diameter), 100.0 * solid / region_volume,
                         100.0 * max_random_insertion_fraction));
  }
}

void read_packing(Reader& r, Scene& s, bool geometry_ok, const std::string& source) {
  const double radius = 0.5 * s.diameter;
  if (auto v = r.choice("packing.tags", std::string("median_height"), {"median_height", "none"}))
    s.packing.tag_by_median_height = *v == "median_height";
  auto method = r.choice("packing.method", std::string("random"), {"random", "lattice", "file"});
  s.packing.method = !method                ? PackingMethod::Random
                     : *method == "lattice" ? PackingMethod::Lattice
                     : *method == "file"    ? PackingMethod::File
                                            : PackingMethod::Random;
  if (s.packing.method == PackingMethod::File) {
    read_packing_file(r, s, geometry_ok, source);
    return;
  }
  if (r.has("packing.file")) r.fail("packing.file", "is used only with packing.method = \"file\"");
  // Default region: the whole box, one radius in from each wall.
  auto lo = r.vec3("packing.region_min", Vec3::Constant(radius), "m");
  auto hi = r.vec3("packing.region_max", s.box - Vec3::Constant(radius), "m");
  if (auto seed = r.integer("packing.seed", 1)) {
    if (*seed < 0) r.fail("packing.seed", "must be >= 0");
    else s.packing.seed = static_cast<std::uint64_t>(*seed);
  }
  if (auto v = r.real("packing.initial_speed", 0.0, "m/s")) {
    if (*v < 0.0) r.fail("packing.initial_speed", "must be >= 0 m/s (got " + format_number(*v) + ")");
    s.packing.initial_speed = *v;
  }
  const bool lattice = s.packing.method == PackingMethod::Lattice;
  if (lattice) {
    if (auto v = r.real("packing.lattice_spacing", std::nullopt, "m")) {
      s.packing.lattice_spacing = *v;
      if (geometry_ok && !(*v >= s.diameter))
        r.fail("packing.lattice_spacing",
               fmt::format("must be at least the particle diameter {} m, or the particles start "
                           "overlapping (got {})",
                           format_number(s.diameter), format_number(*v)));
    }
  } else if (r.has("packing.lattice_spacing")) {
    r.fail("packing.lattice_spacing", "is used only with packing.method = \"lattice\"");
  }
  if (!lo || !hi || !geometry_ok || !r.ok()) return;
  s.packing.region_min = *lo;
  s.packing.region_max = *hi;
  check_packing_region(r, s);
}

void read_liquid(Reader& r, Scene& s) {
  Liquid& q = s.liquid;
  if (auto v = r.real("liquid.relative_volume", 0.0, "")) {
    q.relative_volume = *v;
    if (!(*v >= 0.0 && *v < 1.0))
      r.fail("liquid.relative_volume",
             "must lie in [0, 1): V* is the liquid volume per particle "
             "volume, 0 for a dry scene (got " +
                 format_number(*v) + ")");
  }
  if (auto v = r.real("liquid.surface_tension", 0.0728, "N/m")) {
    q.surface_tension = *v;
    if (!(*v >= 0.0)) r.fail("liquid.surface_tension", "must be >= 0 N/m (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("liquid.contact_angle", 0.0, "rad")) {
    q.contact_angle = *v;
    if (!(*v >= 0.0 && *v <= std::numbers::pi / 2.0))
      r.fail("liquid.contact_angle", "must lie in [0, pi/2] rad (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("liquid.viscosity", 1.0e-3, "Pa s")) {
    q.viscosity = *v;
    if (!(*v >= 0.0)) r.fail("liquid.viscosity", "must be >= 0 Pa s (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("liquid.h_min", 1.0e-5, "m")) {
    q.h_min = *v;
    if (!(*v > 0.0))
      r.fail("liquid.h_min",
             "must be > 0 m: the viscous force diverges as 1/H (got " + format_number(*v) + ")");
  }
  if (auto v = r.choice("liquid.formation", std::string("paper"), {"paper", "contact"}))
    q.formation = *v == "contact" ? BridgeFormation::Contact : BridgeFormation::Paper;
  if (auto v = r.choice("liquid.lubrication_radius", std::string("paper"), {"paper", "reduced"}))
    q.lubrication_radius = *v == "reduced" ? LubricationRadius::Reduced : LubricationRadius::Paper;
  if (auto v = r.boolean("liquid.wall_bridges", true)) q.wall_bridges = *v;
  if (auto v = r.boolean("liquid.bridge_table", false)) q.bridge_table = *v;
  if (auto v = r.real("liquid.bridge_volume_fraction", 1.0 / 12.0, "")) {
    q.bridge_volume_fraction = *v;
    if (!(*v > 0.0 && *v <= 0.5))
      r.fail("liquid.bridge_volume_fraction",
             "must lie in (0, 0.5]: the share of a particle's liquid in each of its half-bridges "
             "(the paper's 1/12; a pair bridge then holds 2 x it of one particle's liquid; got " +
                 format_number(*v) + ")");
  }
}

// The pendular bridge model (eq. 13-20) holds while the bridges on one sphere stay apart:
// refused where a pair bridge's half-filling angle at contact, phi = (4 V/(pi R^3))^(1/4)
// (eq. 15 at H -> 0), exceeds 30 degrees (neighbouring bridges of a packed sphere merge
// there: the funicular regime), warned from 15 degrees (V* = 5.3e-3 with 12 half-bridges).
constexpr double pendular_limit = std::numbers::pi / 6.0, pendular_warning = std::numbers::pi / 12.0;

// Bridges that the model cannot describe are refused, bridges that rupture inside H_min
// are noted: they exist only at gaps where the force laws are evaluated at H_min.
void check_bridges(Reader& r, const Scene& s, ResolvedCase& out) {
  const Liquid& q = s.liquid;
  if (!q.wet() || !(s.diameter > 0.0)) return;
  const BridgeConstants c = BridgeConstants::from(q);
  const double radius = 0.5 * s.diameter;
  const double v_pair = c.pair_volume(radius, radius);
  const double phi = std::pow(4.0 * v_pair / (std::numbers::pi * std::pow(radius, 3)), 0.25);
  const double v_limit = q.relative_volume * std::pow(pendular_limit / phi, 4);
  if (phi > pendular_limit) {
    r.fail("liquid.relative_volume",
           fmt::format("V* = {} makes pair bridges with a half-filling angle of {:.0f} degrees at contact; "
                       "the pendular bridge model holds below {:.0f} degrees, where the bridges on one "
                       "sphere stay apart (V* < {:.2g} with liquid.bridge_volume_fraction = {})",
                       format_number(q.relative_volume), phi * 180.0 / std::numbers::pi,
                       pendular_limit * 180.0 / std::numbers::pi, v_limit,
                       format_number(q.bridge_volume_fraction)));
    return;
  }
  if (phi > pendular_warning)
    out.warnings.push_back(
        fmt::format("liquid.relative_volume = {}: pair bridges fill {:.0f} degrees of "
                    "the sphere at contact, near the end of the pendular regime "
                    "({:.0f} degrees, V* = {:.2g})",
                    format_number(q.relative_volume), phi * 180.0 / std::numbers::pi,
                    pendular_limit * 180.0 / std::numbers::pi, v_limit));
  const double h_pair = kernels::rupture_distance(q.contact_angle, v_pair);
  const double h_wall = kernels::rupture_distance(q.contact_angle, c.wall_volume(radius));
  if (!(q.h_min < h_pair)) {
    r.fail("liquid.h_min", fmt::format("{} m is not below the pair bridges' rupture distance H_cr = {} m: "
                                       "no bridge could act outside the H_min clamp (the paper's 1e-5 m "
                                       "is a surface roughness; give a smaller liquid.h_min)",
                                       format_number(q.h_min), format_number(h_pair)));
    return;
  }
  if (q.wall_bridges && h_wall <= q.h_min)
    out.notes.push_back(
        fmt::format("liquid: the particle-wall rupture distance H_cr = {} m lies at or "
                    "below liquid.h_min = {} m: wall bridges exist only at gaps below "
                    "H_min, where every force law is evaluated at H_min",
                    format_number(h_wall), format_number(q.h_min)));
}

// gas.superficial_velocity (constant U) or gas.inflow (a schedule of [t, U] points).
void read_inflow(Reader& r, Gas& g) {
  const bool constant = r.has("gas.superficial_velocity");
  toml::node* schedule = r.raw("gas.inflow");
  if (constant && schedule) {
    r.fail("gas.inflow",
           "give either gas.superficial_velocity (constant U) or gas.inflow "
           "(a schedule), not both");
  } else if (schedule) {
    const toml::array* a = schedule->as_array();
    g.inflow.clear();
    bool good = a && !a->empty();
    double last_t = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; good && k < a->size(); ++k) {
      const toml::array* pt = (*a)[k].as_array();
      std::optional<double> t, u;
      if (pt && pt->size() == 2) {
        t = (*pt)[0].value<double>();
        u = (*pt)[1].value<double>();
      }
      if (!t || !u || !std::isfinite(*t) || !std::isfinite(*u) || *t <= last_t) good = false;
      else {
        g.inflow.emplace_back(*t, *u);
        last_t = *t;
      }
    }
    if (!good)
      r.fail("gas.inflow",
             "must be a list of [time s, U m/s] points with increasing times, "
             "e.g. [[0.0, 0.9], [15.0, 0.9], [25.0, 0.0]]");
  } else if (auto v = r.real("gas.superficial_velocity", 0.0, "m/s")) {
    g.inflow = {{0.0, *v}};
  }
}

void read_gas(Reader& r, Scene& s, bool geometry_ok) {
  Gas& g = s.gas;
  toml::node* table = r.raw("gas");
  if (!table) return;
  if (!table->is_table()) {
    r.fail("gas", "must be a table ([gas])");
    return;
  }
  g.enabled = true;
  if (toml::node* n = r.raw("gas.cells")) {
    const toml::array* a = n->as_array();
    bool good = a && a->size() == 3;
    for (std::size_t k = 0; good && k < 3; ++k) {
      auto v = (*a)[k].value_exact<std::int64_t>();
      if (!v || *v < 2 || *v > 100000) good = false;
      else g.cells[k] = static_cast<int>(*v);
    }
    if (!good) r.fail("gas.cells", "must be three integers >= 2 (cells along x, y, z)");
  } else {
    r.fail("gas.cells", "is required with [gas] (three integers: cells along x, y, z)");
  }
  if (auto v = r.real("gas.density", 1.205, "kg/m^3")) {
    g.density = *v;
    if (!(*v > 0.0)) r.fail("gas.density", "must be > 0 kg/m^3 (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("gas.viscosity", 1.8e-5, "Pa s")) {
    g.viscosity = *v;
    if (!(*v > 0.0)) r.fail("gas.viscosity", "must be > 0 Pa s (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("gas.dt", 1e-4, "s")) {
    g.dt = *v;
    if (!(*v > 0.0)) r.fail("gas.dt", "must be > 0 s (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("gas.max_cfl", 0.5, "")) {
    g.max_cfl = *v;
    if (!(*v >= 0.0))
      r.fail("gas.max_cfl", "must be >= 0 (the largest CFL number of a gas solve; 0 = no limit)");
  }
  read_inflow(r, g);
  if (auto v = r.choice("gas.y_walls", std::string("no-slip"), {"no-slip", "free-slip"}))
    g.free_slip_y = *v == "free-slip";
  if (auto v = r.choice("gas.drag", std::string("paper"), {"paper", "blend"}))
    g.drag = *v == "blend" ? DragLaw::Blend : DragLaw::Paper;
  if (auto v = r.choice("gas.void_fraction", std::string("trilinear"), {"trilinear", "centroid"}))
    g.void_fraction = *v == "centroid" ? VoidFraction::Centroid : VoidFraction::Trilinear;
  if (auto v = r.real("gas.eps_min", 0.3, "")) {
    g.eps_min = *v;
    if (!(*v > 0.0 && *v < 1.0)) r.fail("gas.eps_min", "must lie in (0, 1) (got " + format_number(*v) + ")");
  }
  if (auto v = r.choice("gas.solver", std::string("auto"), {"auto", "cholesky", "cg"}))
    g.solver = *v == "cholesky" ? GasSolverKind::Cholesky
               : *v == "cg"     ? GasSolverKind::ConjugateGradient
                                : GasSolverKind::Auto;
  if (auto v = r.real("gas.tolerance", 1e-10, "")) {
    g.tolerance = *v;
    if (!(*v > 0.0 && *v < 1e-2))
      r.fail("gas.tolerance", "must lie in (0, 1e-2): the relative residual of the iterative solves");
  }
  if (auto v = r.integer("gas.max_iterations", 2000)) {
    if (*v < 1) r.fail("gas.max_iterations", "must be >= 1");
    else g.max_iterations = static_cast<int>(*v);
  }
  if (geometry_ok && r.ok())
    for (int a = 0; a < 3; ++a)
      if (s.box[a] / g.cells[a] < s.diameter) {
        r.fail("gas.cells",
               fmt::format("cells along {} are {} m, smaller than a particle ({} m): the "
                           "volume-averaged gas needs cells of a few diameters",
                           "xyz"[a], format_number(s.box[a] / g.cells[a]), format_number(s.diameter)));
        break;
      }
}

// A list of numbers (e.g. profile heights); nullopt after a reported problem.
std::optional<std::vector<double>> read_reals(Reader& r, const std::string& key, std::vector<double> fallback,
                                              const char* what) {
  toml::node* n = r.raw(key);
  if (!n) {
    toml::array a;
    for (const double v : fallback) a.push_back(v);
    r.assign(key, std::move(a));
    return fallback;
  }
  const toml::array* a = n->as_array();
  std::vector<double> out;
  bool good = a != nullptr;
  for (std::size_t k = 0; good && k < a->size(); ++k) {
    auto v = (*a)[k].value<double>();
    if (!v || !std::isfinite(*v)) good = false;
    else out.push_back(*v);
  }
  if (!good) {
    r.fail(key, fmt::format("must be an array of numbers ({})", what));
    return std::nullopt;
  }
  return out;
}

// analysis.average: the window of the time averages; a shortened run's second half.
void read_analysis_window(Reader& r, Scene& s, ResolvedCase& out) {
  Analysis& an = s.analysis;
  auto window = read_reals(r, "analysis.average", {5.0, 15.0}, "[start, end] in s");
  if (window && window->size() != 2) {
    r.fail("analysis.average", "must be [start, end] in s");
    window.reset();
  }
  if (window) {
    const double t0 = (*window)[0], t1 = (*window)[1];
    if (!(t0 >= 0.0 && t1 > t0)) {
      r.fail("analysis.average", fmt::format("must be [start, end] with 0 <= start < end (got [{}, {}])",
                                             format_number(t0), format_number(t1)));
    } else if (an.enabled && s.duration > 0.0 && t0 >= s.duration) {
      // A shortened run (e.g. --set run.duration=1) averages over its second half.
      an.average_start = 0.5 * s.duration;
      an.average_end = s.duration;
      r.assign("analysis.average", toml::array{an.average_start, an.average_end});
      out.notes.push_back(
          fmt::format("analysis.average [{}, {}] s starts after the run's end ({} s): "
                      "averaging over [{}, {}] s instead",
                      format_number(t0), format_number(t1), format_number(s.duration),
                      format_number(an.average_start), format_number(an.average_end)));
    } else {
      an.average_start = t0;
      an.average_end = t1;
    }
  }
}

// The v_z and granular-temperature profiles: heights, slab, bins.
void read_analysis_profiles(Reader& r, Scene& s, bool physics_ok) {
  Analysis& an = s.analysis;
  // Default: the paper's heights that lie inside the box (a small box keeps fewer).
  std::vector<double> heights_default;
  for (const double z : {0.010, 0.020, 0.030})
    if (!physics_ok || z < s.box.z()) heights_default.push_back(z);
  if (auto h = read_reals(r, "analysis.profile_heights", heights_default, "heights in m")) {
    an.profile_heights = *h;
    for (const double z : *h)
      if (physics_ok && !(z > 0.0 && z < s.box.z())) {
        r.fail("analysis.profile_heights", fmt::format("{} m lies outside the box (0..{} m)",
                                                       format_number(z), format_number(s.box.z())));
        break;
      }
  }
  if (auto v = r.real("analysis.slab", 2e-3, "m")) {
    an.slab = *v;
    if (!(*v > 0.0)) r.fail("analysis.slab", "must be > 0 m (the thickness of a profile slab)");
  }
  if (auto v = r.real("analysis.bin", 2e-3, "m")) {
    an.bin = *v;
    if (!(*v > 0.0)) r.fail("analysis.bin", "must be > 0 m (the width of a profile and map bin)");
  }
}

// The Lacey mixing index: sample cells, their fill, the plateau.
void read_analysis_mixing(Reader& r, Scene& s, bool physics_ok) {
  Analysis& an = s.analysis;
  // Sample cells of the mixing index: the gas grid (the paper's choice), else cells of
  // about the paper's 3.67 x 3.33 x 5 mm, three diameters.
  std::vector<double> cells_default(3, 1.0);
  for (int a = 0; a < 3; ++a)
    cells_default[static_cast<std::size_t>(a)] =
        s.gas.enabled ? s.gas.cells[a]
                      : std::max(1.0, std::floor(s.box[a] / std::max(3.0 * s.diameter, 1e-12)));
  // (Without valid particles and gas there is no default to offer; the key is still read.)
  if (!physics_ok) cells_default.assign(3, 1.0);
  if (auto c = read_reals(r, "analysis.mixing_cells", cells_default, "three integers")) {
    bool good = c->size() == 3;
    for (std::size_t k = 0; good && k < 3; ++k)
      good = (*c)[k] >= 1.0 && (*c)[k] <= 1e5 && (*c)[k] == std::floor((*c)[k]);
    if (!good) r.fail("analysis.mixing_cells", "must be three integers >= 1 (sample cells along x, y, z)");
    else {
      for (int a = 0; a < 3; ++a) an.mixing_cells[a] = static_cast<int>((*c)[static_cast<std::size_t>(a)]);
      r.assign("analysis.mixing_cells",
               toml::array{std::int64_t{an.mixing_cells[0]}, std::int64_t{an.mixing_cells[1]},
                           std::int64_t{an.mixing_cells[2]}});
    }
  }
  if (auto v = r.integer("analysis.mixing_min_particles", 5)) {
    if (*v < 1) r.fail("analysis.mixing_min_particles", "must be >= 1");
    else an.mixing_min_particles = static_cast<int>(*v);
  }
  if (auto v = r.real("analysis.mixing_plateau", 0.95, "")) {
    an.mixing_plateau = *v;
    if (!(*v > 0.0 && *v <= 1.0)) r.fail("analysis.mixing_plateau", "must lie in (0, 1]");
  }
}

// The pressure-drop spectra's Welch segments.
void read_analysis_spectrum(Reader& r, Scene& s) {
  Analysis& an = s.analysis;
  if (auto v = r.real("analysis.spectrum_segment", 2.0, "s")) {
    an.spectrum_segment = *v;
    if (!(*v > 0.0)) r.fail("analysis.spectrum_segment", "must be > 0 s (the Welch segment length)");
  }
  if (auto v = r.real("analysis.spectrum_segment_long", 5.0, "s")) {
    an.spectrum_segment_long = *v;
    if (!(*v > 0.0))
      r.fail("analysis.spectrum_segment_long", "must be > 0 s (the fine spectrum's Welch segment length)");
  }
}

// [analysis] (MODEL.md 7): on by default for scenes with gas.
void read_analysis(Reader& r, Scene& s, ResolvedCase& out, bool physics_ok) {
  if (auto v = r.boolean("analysis.enabled", s.gas.enabled)) s.analysis.enabled = *v;
  read_analysis_window(r, s, out);
  read_analysis_profiles(r, s, physics_ok);
  read_analysis_mixing(r, s, physics_ok);
  read_analysis_spectrum(r, s);
}

// box, physics and particles.
void read_particles(Reader& r, Scene& s) {
  if (auto v = r.vec3("box.size", std::nullopt, "m")) s.box = *v;
  if (auto v = r.vec3("physics.gravity", Vec3(0.0, 0.0, -9.81), "m/s^2")) s.gravity = *v;
  if (auto v = r.boolean("physics.rotation", true)) s.rotation = *v;
  if (auto v = r.integer("particles.count", std::nullopt)) {
    if (*v <= 0 || *v > 2000000000) r.fail("particles.count", "must be between 1 and 2e9");
    else s.particle_count = static_cast<int>(*v);
  }
  if (auto v = r.real("particles.diameter", std::nullopt, "m")) {
    s.diameter = *v;
    if (!(*v > 0.0)) r.fail("particles.diameter", "must be > 0 m (got " + format_number(*v) + ")");
  }
  if (auto v = r.real("particles.density", std::nullopt, "kg/m^3")) {
    s.density = *v;
    if (!(*v > 0.0)) r.fail("particles.density", "must be > 0 kg/m^3 (got " + format_number(*v) + ")");
  }
}

// The floor's vibration (walls.vibration_*): dry scenes without gas only.
void read_floor(Reader& r, Scene& s) {
  if (auto v = r.real("walls.vibration_amplitude", 0.0, "m")) {
    s.floor_vibration.amplitude = *v;
    if (!(*v >= 0.0)) r.fail("walls.vibration_amplitude", "must be >= 0 m (0: the floor stands still)");
  }
  if (s.floor_vibration.amplitude > 0.0) {
    if (auto v = r.real("walls.vibration_period", std::nullopt, "s")) {
      s.floor_vibration.period = *v;
      if (!(*v > 0.0)) r.fail("walls.vibration_period", "must be > 0 s");
    }
    if (auto v = r.real("walls.vibration_start", 0.0, "s")) {
      s.floor_vibration.start = *v;
      if (!(*v >= 0.0)) r.fail("walls.vibration_start", "must be >= 0 s (the floor starts at z = 0)");
    }
    // The walls are told apart by which half of the box a particle is in.
    if (s.box.z() > 0.0 && s.diameter > 0.0 &&
        !(2.0 * s.floor_vibration.amplitude < 0.5 * s.box.z() - s.diameter))
      r.fail("walls.vibration_amplitude", "is too large for the box: the floor's top (2 A = " +
                                              format_number(2.0 * s.floor_vibration.amplitude) +
                                              " m) must stay a diameter below half the box height");
  } else {
    for (const char* k : {"walls.vibration_period", "walls.vibration_start"})
      if (r.has(k)) r.fail(k, "needs walls.vibration_amplitude > 0 (the floor stands still without it)");
  }
}

// run.duration, the box against the particles, [neighbors] and [guards]; whether the
// geometry is valid (the sections after it check against it).
bool read_run_and_neighbours(Reader& r, Scene& s) {
  if (auto v = r.real("run.duration", std::nullopt, "s")) {
    s.duration = *v;
    if (!(*v > 0.0)) r.fail("run.duration", "must be > 0 s (got " + format_number(*v) + ")");
  }
  const bool geometry_ok = r.ok();
  if (geometry_ok) {
    for (int a = 0; a < 3; ++a)
      if (!(s.box[a] >= 2.0 * s.diameter)) {
        r.fail("box.size", fmt::format("every side must be at least two particle diameters "
                                       "({} m); side {} is {} m",
                                       format_number(2.0 * s.diameter), "xyz"[a], format_number(s.box[a])));
        break;
      }
  }
  if (auto v = r.real("neighbors.skin", 0.1 * std::max(s.diameter, 0.0), "m")) {
    s.skin = *v;
    if (geometry_ok && !(*v > 0.0)) r.fail("neighbors.skin", "must be > 0 m (got " + format_number(*v) + ")");
  }
  if (auto v = r.integer("neighbors.reorder_every", 10)) {
    if (*v < 0) r.fail("neighbors.reorder_every", "must be >= 0 (0 never reorders)");
    s.reorder_every = static_cast<int>(*v);
  }
  if (auto v = r.real("guards.max_overlap", 0.05, "")) {
    s.max_overlap = *v;
    if (!(*v >= 0.0 && *v < 1.0))
      r.fail("guards.max_overlap",
             "must lie in [0, 1): the largest overlap as a fraction of the "
             "smaller radius before the run stops (0: no guard; got " +
                 format_number(*v) + ")");
  }
  return geometry_ok;
}

// [output]: record, snapshot and checkpoint intervals.
void read_output(Reader& r, Scene& s, bool physics_ok) {
  if (auto v = r.real("output.timeseries_interval", 1e-3, "s")) {
    s.timeseries_interval = *v;
    if (!(*v > 0.0)) r.fail("output.timeseries_interval", "must be > 0 s");
    else if (physics_ok && s.dt > 0.0 && *v < s.dt)
      r.fail("output.timeseries_interval", "must be at least one time step (" + format_number(s.dt) + " s)");
  }
  if (auto v = r.real("output.snapshot_interval", s.duration > 0 ? s.duration / 20.0 : 0.0, "s")) {
    s.snapshot_interval = *v;
    if (!(*v >= 0.0)) r.fail("output.snapshot_interval", "must be >= 0 s (0: first and last state only)");
  }
  // Checkpoints every 2 % of the run by default: a crash loses at most that much.
  if (auto v = r.real("output.checkpoint_interval",
                      s.duration > 0 ? std::max(s.duration / 50.0, s.timeseries_interval) : 0.0, "s")) {
    s.checkpoint_interval = *v;
    if (!(*v >= 0.0)) r.fail("output.checkpoint_interval", "must be >= 0 s (0: only when interrupted)");
  }
}

}  // namespace wetbed::io::case_detail
