#pragma once
// The pieces of a sweep shared by the threaded runner (io/app/sweep.cpp) and the MPI one
// (io/app/sweep_mpi.cpp): the plan (every run read and checked), one run (resumed from its
// checkpoint when it has one), and the record at the end (sweep.json and the table).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/app/sweep.hpp"
#include "io/case_file.hpp"

namespace wetbed::io {

struct Entry {
  std::string name, case_path;
  std::vector<std::string> overrides;
  ResolvedCase rc;
  std::string out_dir;
  bool done = false;           // completed earlier with the same resolved case and build
  std::string note;            // why a completed earlier run is run again (another build)
  std::string status;          // completed, failed, interrupted, not started, done earlier
  double resumed_from = -1.0;  // s, when continued from a checkpoint
  int rank = -1;               // the MPI rank that ran it (MPI sweeps)
  double wall = 0.0, rate = 0.0;
};

struct SweepPlan {
  std::string path, out_dir;
  std::vector<Entry> entries;
  std::vector<std::size_t> todo;  // entries to run, in order
};

// Reads and checks every run; false (with the problems printed when `print`) if refused.
bool plan_sweep(const std::string& path, const SweepOptions& options, SweepPlan& plan, bool print);
// True when the entry's output directory holds a completed run of the same resolved case
// by this build of wetbed (io/engine_identity.hpp), or by any build when other_builds.
// A completed run by another build is not done: e.note then says so.
bool completed_before(Entry& e, bool other_builds);
// Runs one entry on `threads` threads; on_progress(t, particle-steps done). Returns the
// run's exit code and sets the entry's status, wall time and rate. With threads_wanted the
// run moves to that many threads whenever it changes (RunOptions::threads_wanted).
int run_entry(Entry& e, int threads, const SweepOptions& options,
              const std::function<void(double, std::int64_t)>& on_progress,
              const std::atomic<int>* threads_wanted = nullptr);
// Writes out/sweep.json, prints the table; returns the sweep's exit code.
int finish_sweep(const SweepPlan& plan, const SweepOptions& options);

}  // namespace wetbed::io
