#pragma once
// `wetbed sweep SWEEP.toml`: many cases, several at a time, each in its own TBB arena.
//
//   [sweep]
//   cases = ["a.toml", "b.toml"]           # a list of cases (run names: their stems), or
//   case = "wet.toml"                      # one case over the values of one key
//   key = "liquid.relative_volume"         #   (run names: <stem>-<last key part>-<value>)
//   values = [0.0, 1e-5, 1e-4]
//   set = ["run.duration=0.2"]             # optional overrides for every run
//   out = "../runs/x"                      # optional, relative to the sweep file
//                                          #   (default runs/<sweep file stem>)
//
// Every case is read and checked before any runs; a refused case refuses the sweep. Runs
// whose output holds a completed summary of the same resolved case by the same build of
// wetbed are not run again, so a sweep that stopped is resumed by running it again (runs
// and checkpoints of another build are redone unless SweepOptions::other_builds). A failed run is reported and the
// others go on. One progress line for the whole sweep; out/sweep.json lists the runs.
#include <string>
#include <vector>

namespace wetbed::io {

struct SweepOptions {
  int jobs = 0;                        // runs at a time; 0: min(runs to do, cores)
  int threads = 0;                     // threads in all; 0: every core
  std::vector<std::string> overrides;  // --set, applied after the sweep's own `set`
  bool quiet = false;
  // Take runs completed by another build of wetbed as done (default: run them again).
  bool other_builds = false;
  std::string command_line;
};

// Returns the exit code: 0 all completed, 1 a run failed, 2 the sweep was refused.
int run_sweep(const std::string& path, const SweepOptions& options);

}  // namespace wetbed::io
