#include "io/case_file.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/case_reader.hpp"
#include "io/case_sections.hpp"
#include "io/toml_text.hpp"

namespace wetbed::io {

namespace {

using namespace case_detail;

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}


ResolvedCase resolve(toml::table& table, const std::string& source,
                     const std::set<std::string>& overridden) {
  Reader r(table, source, overridden);
  ResolvedCase out;
  out.source = source;
  out.name = std::filesystem::path(source).stem().string();
  Scene& s = out.scene;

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
  s.particle_material = read_material(r, "material", nullptr);
  s.wall_material = read_material(r, "walls", &s.particle_material);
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
    if (s.box.z() > 0.0 && s.diameter > 0.0 && !(2.0 * s.floor_vibration.amplitude < 0.5 * s.box.z() - s.diameter))
      r.fail("walls.vibration_amplitude", "is too large for the box: the floor's top (2 A = " +
                                              format_number(2.0 * s.floor_vibration.amplitude) +
                                              " m) must stay a diameter below half the box height");
  } else {
    for (const char* k : {"walls.vibration_period", "walls.vibration_start"})
      if (r.has(k)) r.fail(k, "needs walls.vibration_amplitude > 0 (the floor stands still without it)");
  }

  if (auto v = r.real("run.duration", std::nullopt, "s")) {
    s.duration = *v;
    if (!(*v > 0.0)) r.fail("run.duration", "must be > 0 s (got " + format_number(*v) + ")");
  }
  const bool geometry_ok = r.ok();
  if (geometry_ok) {
    for (int a = 0; a < 3; ++a)
      if (!(s.box[a] >= 2.0 * s.diameter)) {
        r.fail("box.size", fmt::format("every side must be at least two particle diameters "
                                       "({} m); side {} is {} m", format_number(2.0 * s.diameter),
                                       "xyz"[a], format_number(s.box[a])));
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
      r.fail("guards.max_overlap", "must lie in [0, 1): the largest overlap as a fraction of the "
                                   "smaller radius before the run stops (0: no guard; got " +
                                       format_number(*v) + ")");
  }
  read_liquid(r, s);
  if (r.ok()) check_bridges(r, s, out);
  read_gas(r, s, geometry_ok);
  if (s.floor_vibration.amplitude > 0.0 && (s.gas.enabled || s.liquid.wet()))
    r.fail("walls.vibration_amplitude", "a vibrating floor works in dry scenes without gas only (the gas "
                                        "grid and the wall bridges assume a floor at z = 0)");
  const bool physics_ok = r.ok();  // particles, materials, liquid, gas and box are valid
  read_packing(r, s, physics_ok, source);
  read_time_step(r, s, out, physics_ok);
  if (physics_ok) fit_gas_substeps(r, s, out);
  if (auto v = r.real("output.timeseries_interval", 1e-3, "s")) {
    s.timeseries_interval = *v;
    if (!(*v > 0.0)) r.fail("output.timeseries_interval", "must be > 0 s");
    else if (physics_ok && s.dt > 0.0 && *v < s.dt) r.fail("output.timeseries_interval", "must be at least one time step (" + format_number(s.dt) + " s)");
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
  read_analysis(r, s, out, physics_ok);
  if (r.ok()) check_resources(r, s);
  r.check_unknown();
  if (!r.ok()) throw CaseError(r.problems());
  std::ostringstream text;
  text << "# wetbed resolved case: every key, defaults filled in (from " << source << ")\n";
  write_toml(text, table, "");
  out.resolved_toml = text.str();
  return out;
}

// Split "a.b=value" and parse the value as TOML (a bare word becomes a string).
void apply_override(toml::table& table, const std::string& assignment, const std::string& source,
                    std::set<std::string>& overridden) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError({fmt::format("{}: --set {}: expected key=value", source, assignment)});
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table holder;
  try {
    holder = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", value);
  }
  auto parts = split_path(key);
  toml::table* t = &table;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    auto [it, inserted] = t->insert(parts[k], toml::table{});
    t = it->second.as_table();
    if (!t)
      throw CaseError({fmt::format("{}: --set {}: {} is not a table", source, assignment, parts[k])});
  }
  t->insert_or_assign(parts.back(), std::move(*holder.get("v")));
  overridden.insert(key);
}

ResolvedCase load_parsed(toml::table table, const std::string& source,
                         const std::vector<std::string>& overrides) {
  std::set<std::string> overridden;
  for (const auto& o : overrides) apply_override(table, o, source, overridden);
  return resolve(table, source, overridden);
}

}  // namespace

CaseError::CaseError(const std::vector<std::string>& problems)
    : std::runtime_error(join_lines(problems)), problems_(problems) {}

ResolvedCase load_case_text(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw CaseError({fmt::format("{}:{}:{}: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description())});
  }
  return load_parsed(std::move(table), source, overrides);
}

ResolvedCase load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw CaseError({fmt::format("{}: cannot open the case file", path)});
  std::stringstream buffer;
  buffer << in.rdbuf();
  return load_case_text(buffer.str(), path, overrides);
}

}  // namespace wetbed::io
