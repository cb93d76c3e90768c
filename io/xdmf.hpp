#pragma once
// The XDMF (version 2) sidecar that lets ParaView open a run's particle snapshots: a
// temporal collection of point clouds whose arrays are hyperslabs of the HDF5 datasets.
#include <array>
#include <string>
#include <vector>

namespace wetbed::io {

struct XdmfArray {
  std::string name;     // shown in ParaView
  std::string dataset;  // HDF5 path, e.g. /snapshots/velocity
  int components;       // 1 or 3
  bool per_frame;       // (frames, N[, 3]) or static (N[, 3])
  bool integer;
};

// Write `path` (through a temporary file and a rename, so a reader never sees half a
// file) describing `frame_times.size()` frames of `particles` points stored in `h5_name`
// (relative to the XDMF file), with geometry at /snapshots/position.
void write_particle_xdmf(const std::string& path, const std::string& h5_name, std::size_t particles,
                         const std::vector<double>& frame_times, const std::vector<XdmfArray>& arrays);

// The gas fields of each snapshot (void_fraction, pressure, velocity under
// /snapshots/gas, cell-centred, [frame][z][y][x]) on a uniform grid of `cells` cells of
// size `spacing` from the origin.
void write_gas_xdmf(const std::string& path, const std::string& h5_name, const std::array<int, 3>& cells,
                    const std::array<double, 3>& spacing, const std::vector<double>& frame_times);

}  // namespace wetbed::io
