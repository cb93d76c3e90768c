#pragma once
// `wetbed convergence CASE.toml --vary KEY=V1,V2,...`: one case over a list of numerical
// settings. The finest setting is the reference; for each other setting the
// error of the observables that matter against it, beside the wall time it cost (a
// work-precision table), printed and written as out/convergence.{json,csv}, and drawn as
// out/convergence.png by scripts/plot_convergence.py.
//
// KEY is a case key (run.dt, gas.dt, ...) or an alias: dt (run.dt), grid (gas.cells,
// values AxBxC). Finest: the smallest value of a step, the most cells of a grid.
// Observables: runs of one or two particles: the final velocity of particle 0 (for a
// rebound, the rebound velocity); runs with analyses: the time-averaged pressure drop,
// the v_z profile at the height nearest 20 mm (relative L2 against the reference's), the
// mixing time.
#include <string>
#include <vector>

namespace wetbed::io {

struct ConvergenceOptions {
  std::vector<std::string> vary;       // "KEY=V1,V2,..." (one)
  std::vector<std::string> overrides;  // --set for every run
  std::string out_dir;                 // default runs/<case>-convergence
  int threads = 0;
  bool quiet = false;
  std::string command_line;
};

int run_convergence(const std::string& case_path, const ConvergenceOptions& options);

}  // namespace wetbed::io
