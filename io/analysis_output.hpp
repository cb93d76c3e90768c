#pragma once
// The /analysis group of a run file (MODEL.md 7): written once at the end of a run from
// the BedAnalysis results, read back by `wetbed report`.
//
//   /analysis                 attributes: the headline figures (window, pressure drop and
//                             bed height mean/std, dominant frequency, final mixing index,
//                             mixing time, U_mf fit, defluidisation time)
//   /analysis/spectrum        frequency (Hz), power (Pa^2/Hz): Welch PSD of the pressure drop
//   /analysis/profiles        heights, x (m); vz, theta, theta_zz, frames: [height][x]
//   /analysis/map             x, z (m); vz (m/s), count (particles per frame): [z][x]
//   /timeseries/mixing_index  (written record by record with the other series)
#include <hdf5.h>

#include <map>
#include <string>
#include <vector>

#include "engine/analysis/bed_analysis.hpp"

namespace wetbed::io {

void write_analysis(hid_t file, const BedResults& r);

// The headline figures of one run file, for the report.
struct RunReport {
  std::string path, name, status;
  bool has_analysis = false;
  bool from_series = false;  // no /analysis: figures computed from the time series so far
  double duration = 0.0, wall_seconds = 0.0, particle_steps_per_second = 0.0;
  double relative_volume = 0.0, superficial_velocity = 0.0;  // of the case
  double weight_per_area = 0.0;                              // Pa
  std::map<std::string, double> figures;                     // the /analysis attributes by name
};
// Throws h5::Error naming the file when it is no run file.
RunReport read_run_report(const std::string& path);

// A whole dataset of a file as doubles, row-major, with its shape; empty when absent.
struct Array {
  std::vector<double> data;
  std::vector<std::size_t> shape;
};
Array read_array(const std::string& file, const std::string& dataset);

}  // namespace wetbed::io
