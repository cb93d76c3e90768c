#pragma once
// JSON text for the files and --json outputs wetbed writes by hand (summary.json,
// sweep.json, convergence.json, wetbed report --json): one escaper for every string.
#include <cstdio>
#include <string>

namespace wetbed::io {

// s as a JSON string literal, quotes included: ", \ and control characters escaped.
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace wetbed::io
