#pragma once
// Checkpoints: <run>.checkpoint.h5 beside the run's outputs, written at
// output.checkpoint_interval of simulated time (at a time-series record) and when a run
// is interrupted (SIGINT, SIGTERM; at the step it stopped). `wetbed run --resume FILE` continues from one
// and gives the same bytes (particles, gas, time series, snapshots, analyses) as the run
// never stopped; a sweep resumes its unfinished runs from theirs.
//
//   /meta           attributes: format, wetbed_version, wetbed_build (io/engine_identity.hpp),
//                   case (the resolved TOML), case_name,
//                   case_source, out_dir, command_line, step, time, records (time-series
//                   rows written), snapshots (snapshot rows written), wall_seconds
//   /state/real/*   the simulation's and the analyses' state (engine StateArchive), and the
//   /state/int/*    output's (output.frame_times, output.last_events)
//
// Integrity: the first 512 bytes (an HDF5 user block) hold a digest of every byte after
// them; read_checkpoint refuses a file whose digest fails before anything is touched. The
// file is written under a temporary name, verified as it lies on disk and only then
// renamed over the previous one, so a crash or a full disk leaves the previous whole.
#include <cstdint>
#include <string>

#include "engine/state/state_archive.hpp"

namespace wetbed::io {

struct Checkpoint {
  std::string case_toml, case_name, case_source, out_dir, command_line;
  // The build of wetbed that wrote it (io/engine_identity.hpp; "" in the oldest checkpoints).
  std::string engine;
  std::int64_t step = 0;
  double time = 0.0;
  std::int64_t records = 0, snapshots = 0;
  double wall_seconds = 0.0;  // of the run up to the checkpoint
  bool verified = false;      // its digest held (false: written before digests)
  StateArchive state;
};

// The checkpoint path of a run's outputs.
std::string checkpoint_path(const std::string& out_dir, const std::string& case_name);

void write_checkpoint(const std::string& path, const Checkpoint& c);
// Throws std::runtime_error naming the file and the reason when it is no checkpoint or a
// damaged one. A checkpoint from before digests is read unverified (verified = false).
Checkpoint read_checkpoint(const std::string& path);

}  // namespace wetbed::io
