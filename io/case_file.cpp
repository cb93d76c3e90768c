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

ResolvedCase resolve(toml::table& table, const std::string& source, const std::set<std::string>& overridden) {
  Reader r(table, source, overridden);
  ResolvedCase out;
  out.source = source;
  out.name = std::filesystem::path(source).stem().string();
  Scene& s = out.scene;

  read_particles(r, s);
  s.particle_material = read_material(r, "material", nullptr);
  s.wall_material = read_material(r, "walls", &s.particle_material);
  read_floor(r, s);
  const bool geometry_ok = read_run_and_neighbours(r, s);
  read_liquid(r, s);
  if (r.ok()) check_bridges(r, s, out);
  read_gas(r, s, geometry_ok);
  if (s.floor_vibration.amplitude > 0.0 && (s.gas.enabled || s.liquid.wet()))
    r.fail("walls.vibration_amplitude",
           "a vibrating floor works in dry scenes without gas only (the gas "
           "grid and the wall bridges assume a floor at z = 0)");
  const bool physics_ok = r.ok();  // particles, materials, liquid, gas and box are valid
  read_packing(r, s, physics_ok, source);
  read_time_step(r, s, out, physics_ok);
  if (physics_ok) fit_gas_substeps(r, s, out);
  read_output(r, s, physics_ok);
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
    if (!t) throw CaseError({fmt::format("{}: --set {}: {} is not a table", source, assignment, parts[k])});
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
    throw CaseError({fmt::format("{}:{}:{}: {}", source, e.source().begin.line, e.source().begin.column,
                                 e.description())});
  }
  return load_parsed(std::move(table), source, overrides);
}

bool same_resolved_case(const std::string& recorded, const ResolvedCase& now) {
  if (recorded == now.resolved_toml) return true;
  try {
    return load_case_text(recorded, now.source).resolved_toml == now.resolved_toml;
  } catch (const std::exception&) {
    return false;  // no longer a valid case (a key since removed or renamed): another case
  }
}

ResolvedCase load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw CaseError({fmt::format("{}: cannot open the case file", path)});
  std::stringstream buffer;
  buffer << in.rdbuf();
  return load_case_text(buffer.str(), path, overrides);
}

}  // namespace wetbed::io
