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
inline std::string json_text(const Json& j) { return j.dump(2) + "\n"; }

}  // namespace wetbed::io
