#pragma once
// The case-file reader: typed values by dotted key, every key it is asked for recorded,
// defaults written back so that the table ends up fully resolved, and every problem
// collected (file, key, reason) instead of stopping at the first one. Unknown keys are
// refused, with the nearest known key when one is within two edits.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "kernels/vec.hpp"

namespace wetbed::io::case_detail {

// The number of single-character edits that turn a into b (Levenshtein).
std::size_t edit_distance(const std::string& a, const std::string& b);

// "a.b.c" -> {"a", "b", "c"}.
std::vector<std::string> split_path(const std::string& key);

// Reads typed values by dotted key, records every key it knows, writes defaults back so
// that the table ends up fully resolved, and collects problems instead of stopping at
// the first one.
class Reader {
 public:
  Reader(toml::table& table, std::string source, std::set<std::string> overridden)
      : table_(table), source_(std::move(source)), overridden_(std::move(overridden)) {}

  void fail(const std::string& key, const std::string& reason) {
    const std::string where = overridden_.count(key) ? " (from --set)" : "";
    problems_.push_back(fmt::format("{}: {}{}: {}", source_, key, where, reason));
  }
  bool ok() const { return problems_.empty(); }
  const std::vector<std::string>& problems() const { return problems_; }

  bool has(const std::string& key) {
    known_.insert(key);
    return node(key) != nullptr;
  }

  std::optional<double> real(const std::string& key, std::optional<double> fallback, const char* unit) {
    known_.insert(key);
    toml::node* n = node(key);
    if (!n) return missing_or_default(key, fallback, unit);
    if (auto v = n->value_exact<double>()) return finite(key, *v);
    if (auto v = n->value_exact<std::int64_t>()) return static_cast<double>(*v);
    fail(key, fmt::format("must be a number{}", unit_suffix(unit)));
    return std::nullopt;
  }

  std::optional<std::int64_t> integer(const std::string& key, std::optional<std::int64_t> fallback) {
    known_.insert(key);
    toml::node* n = node(key);
    if (!n) {
      if (!fallback) {
        fail(key, "is required (an integer)");
        return std::nullopt;
      }
      assign(key, *fallback);
      return fallback;
    }
    if (auto v = n->value_exact<std::int64_t>()) return *v;
    fail(key, "must be an integer");
    return std::nullopt;
  }

  std::optional<bool> boolean(const std::string& key, bool fallback) {
    known_.insert(key);
    toml::node* n = node(key);
    if (!n) {
      assign(key, fallback);
      return fallback;
    }
    if (auto v = n->value_exact<bool>()) return *v;
    fail(key, "must be true or false");
    return std::nullopt;
  }

  std::optional<std::string> choice(const std::string& key, std::optional<std::string> fallback,
                                    const std::vector<std::string>& choices) {
    known_.insert(key);
    toml::node* n = node(key);
    std::string allowed;
    for (const auto& c : choices) allowed += (allowed.empty() ? "\"" : ", \"") + c + "\"";
    if (!n) {
      if (!fallback) {
        fail(key, "is required (one of " + allowed + ")");
        return std::nullopt;
      }
      assign(key, *fallback);
      return fallback;
    }
    auto v = n->value_exact<std::string>();
    if (!v || std::find(choices.begin(), choices.end(), *v) == choices.end()) {
      fail(key, "must be one of " + allowed);
      return std::nullopt;
    }
    return v;
  }

  // An optional free text: nullopt when absent (nothing written back); a present value
  // must be a non-empty string.
  std::optional<std::string> text(const std::string& key) {
    known_.insert(key);
    toml::node* n = node(key);
    if (!n) return std::nullopt;
    auto v = n->value_exact<std::string>();
    if (!v || v->empty()) {
      fail(key, "must be a non-empty string");
      return std::nullopt;
    }
    return v;
  }

  std::optional<Vec3> vec3(const std::string& key, std::optional<Vec3> fallback, const char* unit) {
    known_.insert(key);
    toml::node* n = node(key);
    if (!n) {
      if (!fallback) {
        fail(key, fmt::format("is required (three numbers{})", unit_suffix(unit)));
        return std::nullopt;
      }
      assign(key, toml::array{fallback->x(), fallback->y(), fallback->z()});
      return fallback;
    }
    const toml::array* a = n->as_array();
    Vec3 out;
    bool good = a && a->size() == 3;
    for (std::size_t k = 0; good && k < 3; ++k) {
      if (auto v = (*a)[k].value<double>()) out[static_cast<Eigen::Index>(k)] = *v;
      else good = false;
    }
    if (!good || !out.allFinite()) {
      fail(key, fmt::format("must be an array of three numbers{}", unit_suffix(unit)));
      return std::nullopt;
    }
    return out;
  }

  // The node at key: a number or "auto". Returns nullopt for "auto".
  std::optional<double> real_or_auto(const std::string& key, const char* unit, bool& is_auto) {
    known_.insert(key);
    toml::node* n = node(key);
    is_auto = false;
    if (!n) {
      assign(key, std::string("auto"));
      is_auto = true;
      return std::nullopt;
    }
    if (auto s = n->value_exact<std::string>()) {
      if (*s == "auto") {
        is_auto = true;
        return std::nullopt;
      }
    }
    if (auto v = n->value_exact<double>()) return finite(key, *v);
    if (auto v = n->value_exact<std::int64_t>()) return static_cast<double>(*v);
    fail(key, fmt::format("must be a number{} or \"auto\"", unit_suffix(unit)));
    return std::nullopt;
  }

  // The raw node at key (nullptr when absent), for values of a shape of their own.
  toml::node* raw(const std::string& key) {
    known_.insert(key);
    return node(key);
  }

  template <class T>
  void assign(const std::string& key, T&& value) {
    auto parts = split_path(key);
    toml::table* t = &table_;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
      auto [it, inserted] = t->insert(parts[k], toml::table{});
      t = it->second.as_table();
      if (!t) return;  // a scalar where a table belongs; reported as a type error elsewhere
    }
    t->insert_or_assign(parts.back(), std::forward<T>(value));
  }

  // Refuse every key that no reader asked for.
  void check_unknown() { walk(table_, ""); }

 private:
  toml::node* node(const std::string& key) {
    toml::node* n = &table_;
    for (const auto& part : split_path(key)) {
      toml::table* t = n->as_table();
      if (!t) return nullptr;
      n = t->get(part);
      if (!n) return nullptr;
    }
    return n;
  }

  std::optional<double> finite(const std::string& key, double v) {
    if (!std::isfinite(v)) {
      fail(key, "must be finite");
      return std::nullopt;
    }
    return v;
  }

  std::optional<double> missing_or_default(const std::string& key, std::optional<double> fallback,
                                           const char* unit) {
    if (!fallback) {
      fail(key, fmt::format("is required (a number{})", unit_suffix(unit)));
      return std::nullopt;
    }
    assign(key, *fallback);
    return fallback;
  }

  static std::string unit_suffix(const char* unit) {
    return unit && *unit ? std::string(", in ") + unit : std::string();
  }

  void walk(const toml::table& t, const std::string& prefix) {
    for (auto&& [k, v] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const toml::table* sub = v.as_table()) {
        const bool known_table = std::any_of(
            known_.begin(), known_.end(), [&](const std::string& q) { return q.rfind(key + ".", 0) == 0; });
        if (known_table) {
          walk(*sub, key);
          continue;
        }
      } else if (known_.count(key)) {
        continue;
      }
      std::string best;
      std::size_t best_d = 3;
      for (const auto& q : known_) {
        const std::size_t d = edit_distance(key, q);
        if (d < best_d) best_d = d, best = q;
      }
      fail(key, best.empty() ? "unknown key" : "unknown key (did you mean " + best + "?)");
    }
  }

  toml::table& table_;
  std::string source_;
  std::set<std::string> overridden_;
  std::set<std::string> known_;
  std::vector<std::string> problems_;
};

}  // namespace wetbed::io::case_detail
