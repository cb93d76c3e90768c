#pragma once
// The state of a running simulation as named flat arrays, for checkpoints. The
// engine fills it (save_state) and reads it back (restore_state); io/checkpoint writes it
// to HDF5. Every value is kept bit for bit (doubles as doubles, every integer type as
// int64), so a restored run continues with the same bytes as one never stopped.
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace wetbed {

class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StateArchive {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;

  template <class Container>
  void put_reals(const std::string& name, const Container& c) {
    reals[name].assign(c.begin(), c.end());
  }
  template <class Container>
  void put_ints(const std::string& name, const Container& c) {
    std::vector<std::int64_t>& v = ints[name];
    v.clear();
    v.reserve(c.size());
    for (const auto x : c) v.push_back(static_cast<std::int64_t>(x));
  }
  void put_real(const std::string& name, double x) { reals[name] = {x}; }
  void put_int(const std::string& name, std::int64_t x) { ints[name] = {x}; }

  const std::vector<double>& real_array(const std::string& name) const {
    const auto it = reals.find(name);
    if (it == reals.end()) throw StateError("the checkpoint has no state '" + name + "'");
    return it->second;
  }
  const std::vector<std::int64_t>& int_array(const std::string& name) const {
    const auto it = ints.find(name);
    if (it == ints.end()) throw StateError("the checkpoint has no state '" + name + "'");
    return it->second;
  }
  // Into a container of the archived size (resized to it).
  template <class Container>
  void get_reals(const std::string& name, Container& c) const {
    const std::vector<double>& v = real_array(name);
    c.assign(v.begin(), v.end());
  }
  template <class Container>
  void get_ints(const std::string& name, Container& c) const {
    using T = typename Container::value_type;
    const std::vector<std::int64_t>& v = int_array(name);
    c.resize(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) c[k] = static_cast<T>(v[k]);
  }
  // Into a container that must already have the archived size (a fixed layout).
  template <class Container>
  void get_reals_sized(const std::string& name, Container& c) const {
    const std::vector<double>& v = real_array(name);
    if (v.size() != c.size())
      throw StateError("the checkpoint's '" + name + "' has " + std::to_string(v.size()) +
                       " values where this case has " + std::to_string(c.size()));
    std::copy(v.begin(), v.end(), c.begin());
  }
  double real(const std::string& name) const {
    const std::vector<double>& v = real_array(name);
    if (v.size() != 1) throw StateError("the checkpoint's '" + name + "' is not one value");
    return v[0];
  }
  std::int64_t integer(const std::string& name) const {
    const std::vector<std::int64_t>& v = int_array(name);
    if (v.size() != 1) throw StateError("the checkpoint's '" + name + "' is not one value");
    return v[0];
  }
  bool has(const std::string& name) const { return reals.count(name) || ints.count(name); }
};

}  // namespace wetbed
