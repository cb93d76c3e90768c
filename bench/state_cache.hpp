#pragma once
// What the benchmarks share: simulation states cached as checkpoint files, and the time of
// a step by part as counters.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"

namespace wetbed::bench {

// A key without the resolved case's first line, which names the file it was read from:
// the same case read from another checkout (bench/ab.py's worktree of the base) is the
// same key.
inline std::string_view without_source_line(std::string_view key) {
  constexpr std::string_view head = "# wetbed resolved case:";
  if (key.substr(0, head.size()) != head) return key;
  const std::size_t end = key.find('\n');
  return end == std::string_view::npos ? std::string_view() : key.substr(end + 1);
}

// The state in the checkpoint at `path` when it was made as `key` says (the checkpoint's
// case text holds the key, compared without its source line); otherwise make() runs the
// simulation there, and its state is written to `path` and returned. `what` names the
// work in the message printed before it.
template <class Make>
StateArchive cached_state(const std::string& path, const std::string& key, const char* what, Make&& make) {
  if (std::filesystem::exists(path)) {
    try {
      io::Checkpoint c = io::read_checkpoint(path);
      if (without_source_line(c.case_toml) == without_source_line(key)) return std::move(c.state);
    } catch (const std::exception&) {
    }
  }
  std::fprintf(stderr, "%s (once; cached in %s)...\n", what, path.c_str());
  const std::unique_ptr<Simulation> sim = make();
  io::Checkpoint c;
  c.case_toml = key;
  c.step = sim->step();
  c.time = sim->time();
  sim->save_state(c.state);
  io::write_checkpoint(path, c);
  return std::move(c.state);
}

// Counters us_<part>: microseconds a step in each part of the step.
inline void part_counters(benchmark::State& state, const std::vector<std::pair<const char*, double>>& parts,
                          std::int64_t steps) {
  for (const auto& [name, seconds] : parts)
    if (seconds > 0.0) state.counters[std::string("us_") + name] = 1e6 * seconds / static_cast<double>(steps);
}

}  // namespace wetbed::bench
