#pragma once
// Running one case: the simulation with its outputs, progress and summary.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_output.hpp"

namespace wetbed::io {

struct RunOptions {
  std::string out_dir;       // default runs/<case name>
  int threads = 0;           // 0: what TBB finds
  bool quiet = false;        // no progress line, no summary print
  std::string command_line;  // recorded in the output
  // Called at every time-series record with the simulated time and the steps done.
  std::function<void(double, std::int64_t)> on_progress;
  // Continue a checkpointed run (the case must be the checkpoint's; see io/checkpoint.hpp).
  const Checkpoint* resume = nullptr;
  std::string resume_path;  // named in messages
  // When set, the run moves to this many threads between chunks of steps (a sweep gives a
  // run the cores its finished neighbours left); the results stay the same bits.
  const std::atomic<int>* threads_wanted = nullptr;
};

// Exit codes of the command line.
inline constexpr int exit_ok = 0;
inline constexpr int exit_run_failed = 1;
inline constexpr int exit_bad_input = 2;

// Run to the end; returns the exit code. Writes outputs as it goes.
int run_case(const ResolvedCase& rc, const RunOptions& options);

}  // namespace wetbed::io
