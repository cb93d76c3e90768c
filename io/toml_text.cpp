#include "io/toml_text.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

namespace wetbed::io {

void write_toml_value(std::ostream& out, const toml::node& v) {
  if (const auto* d = v.as_floating_point()) {
    char buf[32];
    const double x = d->get();
    const auto res = std::to_chars(buf, buf + sizeof buf, x);
    std::string text(buf, res.ptr);
    if (std::isfinite(x) && text.find_first_of(".eEn") == std::string::npos) text += ".0";
    out << text;
  } else if (const auto* a = v.as_array()) {
    out << "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      out << (k ? ", " : "");
      write_toml_value(out, *a->get(k));
    }
    out << "]";
  } else {
    toml::table holder;
    holder.insert("v", v);
    std::ostringstream one;
    one << holder;  // "v = <value>"
    out << one.str().substr(one.str().find('=') + 2);
  }
}

void write_toml(std::ostream& out, const toml::table& t, const std::string& prefix) {
  for (const auto& [key, v] : t)
    if (!v.is_table()) {
      out << key.str() << " = ";
      write_toml_value(out, v);
      out << "\n";
    }
  for (const auto& [key, v] : t)
    if (const toml::table* sub = v.as_table()) {
      const std::string name =
          prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      out << "\n[" << name << "]\n";
      write_toml(out, *sub, name);
    }
}

std::string toml_value_text(const toml::node& v) {
  if (const auto* d = v.as_floating_point()) {
    std::string text = fmt::format("{}", d->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // stays a float
    return text;
  }
  if (const auto* i = v.as_integer()) return fmt::format("{}", i->get());
  if (const auto* b = v.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = v.as_string()) return "\"" + s->get() + "\"";
  return {};
}

}  // namespace wetbed::io
