#pragma once
// Everything one run writes into its output directory:
//   <name>.h5            the resolved case (/case), time series (/timeseries/*), particle
//                        snapshots (/snapshots/*), static particle data (/particles/*),
//                        and at the end a /summary group;
//   <name>.xdmf          the ParaView view of the particle snapshots;
//   <name>.gas.xdmf      the ParaView view of the gas fields (scenes with gas);
//   <name>.resolved.toml the case with every default, runnable as it is;
//   <name>.summary.json  the summary for scripts.
// Each record is flushed as it is written (SWMR file), so a killed run leaves a file
// that reads correctly up to its last record.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/bed_analysis.hpp"
#include "engine/diagnostics.hpp"
#include "engine/simulation.hpp"
#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"

namespace wetbed::io {

struct RunSummary {
  std::string status;   // "completed", "failed" or "interrupted"
  std::string message;  // the error, when failed
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  double particle_steps_per_second = 0.0;
  int threads = 0;               // the most the run used (a sweep may add threads to a run)
  int threads_start = 0;         // what it began with
  std::size_t memory_bytes = 0;  // the particle phase (Simulation::memory_bytes) at the end
  std::vector<std::pair<std::string, std::size_t>> memory_parts;  // its parts (memory_breakdown)
  // Where this process's steps spent their time (Simulation::phase_seconds), by part; a
  // resumed run's earlier processes are not included.
  std::vector<std::pair<std::string, double>> phase_seconds;
  Diagnostics final_state;
  double weight = 0.0;  // total particle weight, N
};

class RunOutput {
 public:
  // With `resume`, continues the run file of a checkpointed run (see io/checkpoint.hpp).
  RunOutput(const std::string& directory, const ResolvedCase& rc, const Simulation& sim,
            const std::string& command_line, const Checkpoint* resume = nullptr);
  ~RunOutput();

  // One time-series record; the mixing index (both forms) is written when the run has
  // analyses.
  void record(const Diagnostics& d, const LaceyIndex& mixing = {});
  void snapshot(const Simulation& sim);
  // Closes the file with the summary and, when given, the analysis results.
  void finish(const RunSummary& summary, const BedResults* analysis = nullptr);

  // The output's part of a checkpoint: rows written, snapshot times, event totals.
  void save_state(Checkpoint& c) const;

  const std::string& h5_path() const { return h5_path_; }
  const std::string& json_path() const { return json_path_; }

 private:
  struct Series;
  struct SeriesOpener;
  void write_static(const ResolvedCase& rc, const Simulation& sim, const std::string& command_line);
  void open_timeseries(const SeriesOpener& open);
  void open_gas_fields(const Simulation& sim, const SeriesOpener& open, bool new_run);
  void open_particle_snapshots(const SeriesOpener& open);
  void write_units();
  std::string h5_path_, xdmf_path_, json_path_, h5_name_, gas_xdmf_path_;
  std::size_t particles_ = 0;
  bool wet_ = false;
  bool gas_ = false;
  bool analysis_ = false;
  GasGrid grid_;
  h5::File file_;
  std::unique_ptr<Series> series_;
  std::vector<double> frame_times_;
  std::vector<double> buffer_;
  std::vector<std::int32_t> bridge_buffer_;
};

}  // namespace wetbed::io
