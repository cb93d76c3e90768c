#pragma once
// JSON through nlohmann::json (Debian's nlohmann-json3-dev): every file and --json output
// wetbed writes (summary.json, sweep.json, convergence.json, wetbed report --json) and
// reads (summary.json when a sweep resumes). Keys keep the order they are set in.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace wetbed::io {

using Json = nlohmann::ordered_json;

// A number, or null where it is not finite (JSON has no NaN).
inline Json json_number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// The text of a JSON document as wetbed writes it: two-space indents, a final newline.
// Text that is not UTF-8 (a Latin-1 path) is written with U+FFFD where it fails, not refused.
inline std::string json_text(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace wetbed::io
