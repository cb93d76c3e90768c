#pragma once
// TOML text that wetbed writes: the resolved case (every key, each float in the shortest
// decimal form that reads back to the same double, which toml++'s own printer does not
// give: it writes 0.97 as 0.96999999999999997), and a sweep value as the text of an
// override and of its run's name.
#include <ostream>
#include <string>

#include <toml++/toml.h>

namespace wetbed::io {

// One value (a float, an array of them, or anything toml++ prints itself).
void write_toml_value(std::ostream& out, const toml::node& v);
// A table: its keys, then its sub-tables as [prefix.key] sections.
void write_toml(std::ostream& out, const toml::table& t, const std::string& prefix = "");
// A number, string or boolean as TOML text ("" for anything else). Floats in fmt's
// shortest form (0.0001, not to_chars' 1e-04): it names a sweep's runs and their folders.
std::string toml_value_text(const toml::node& v);

}  // namespace wetbed::io
