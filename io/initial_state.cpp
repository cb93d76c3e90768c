#include "io/initial_state.hpp"

#include <hdf5.h>

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "engine/dem/packing.hpp"
#include "io/hdf5.hpp"

namespace wetbed::io {

namespace {

h5::Handle open_file(const std::string& path) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) throw std::runtime_error("cannot open " + path + " as an HDF5 file");
  return h5::Handle(f, H5Fclose, "opening " + path);
}

h5::Handle open_dataset(hid_t file, const std::string& path, const std::string& name) {
  if (H5Lexists(file, "/snapshots", H5P_DEFAULT) <= 0 || H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw std::runtime_error(path + " has no " + name + " (not a wetbed run file?)");
  return h5::Handle(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name);
}

std::vector<hsize_t> dims_of(hid_t ds) {
  h5::Handle space(H5Dget_space(ds), H5Sclose, "dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return d;
}

// Row `frame` of a (frames, n, 3) dataset.
std::vector<double> read_frame(hid_t file, const std::string& path, const std::string& name, hsize_t frame) {
  h5::Handle ds = open_dataset(file, path, name);
  const std::vector<hsize_t> d = dims_of(ds.get());
  if (d.size() != 3 || d[2] != 3 || frame >= d[0])
    throw std::runtime_error(fmt::format("{}: {} has an unexpected shape", path, name));
  h5::Handle space(H5Dget_space(ds.get()), H5Sclose, "dataspace");
  const hsize_t start[3] = {frame, 0, 0}, count[3] = {1, d[1], 3};
  H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  h5::Handle mem(H5Screate_simple(3, count, nullptr), H5Sclose, "memory space");
  std::vector<double> out(d[1] * 3);
  if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error(path + ": cannot read " + name);
  return out;
}

}  // namespace

SnapshotShape snapshot_shape(const std::string& path) {
  h5::QuietErrors quiet;
  h5::Handle f = open_file(path);
  h5::Handle ds = open_dataset(f.get(), path, "/snapshots/position");
  const std::vector<hsize_t> d = dims_of(ds.get());
  if (d.size() != 3 || d[2] != 3)
    throw std::runtime_error(path + ": /snapshots/position has an unexpected shape");
  return {static_cast<std::int64_t>(d[0]), static_cast<std::int64_t>(d[1])};
}

ParticleStore load_initial_state(const Scene& scene) {
  h5::QuietErrors quiet;
  const std::string& path = scene.packing.file;
  const SnapshotShape shape = snapshot_shape(path);
  if (shape.particles != scene.particle_count)
    throw PackingError("packing.file", fmt::format("{} holds {} particles, particles.count is {}", path,
                                                   shape.particles, scene.particle_count));
  const std::int64_t k =
      scene.packing.snapshot < 0 ? shape.frames + scene.packing.snapshot : scene.packing.snapshot;
  if (k < 0 || k >= shape.frames)
    throw PackingError("packing.snapshot", fmt::format("{} holds snapshots 0..{} (or -1..-{})", path,
                                                       shape.frames - 1, shape.frames));
  h5::Handle f = open_file(path);
  const auto frame = static_cast<hsize_t>(k);
  const std::vector<double> x = read_frame(f.get(), path, "/snapshots/position", frame);
  const std::vector<double> v = read_frame(f.get(), path, "/snapshots/velocity", frame);
  const std::vector<double> w = read_frame(f.get(), path, "/snapshots/angular_velocity", frame);
  {
    h5::Handle ds(H5Dopen2(f.get(), "/particles/radius", H5P_DEFAULT), H5Dclose, "opening /particles/radius");
    std::vector<double> radius(static_cast<std::size_t>(shape.particles));
    if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, radius.data()) < 0)
      throw std::runtime_error(path + ": cannot read /particles/radius");
    for (std::size_t i = 0; i < radius.size(); ++i)
      if (std::abs(radius[i] - 0.5 * scene.diameter) > 1e-12 * scene.diameter)
        throw PackingError("packing.file", fmt::format("{}: particle {} has radius {} m, the case's "
                                                       "particles.diameter gives {} m",
                                                       path, i, radius[i], 0.5 * scene.diameter));
  }
  std::vector<Vec3> pos(static_cast<std::size_t>(shape.particles)), vel(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    pos[i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    vel[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    for (int a = 0; a < 3; ++a)
      if (!(pos[i][a] >= 0.0 && pos[i][a] <= scene.box[a]))
        throw PackingError("packing.file", fmt::format("{}: particle {} lies outside the box along {} "
                                                       "({} m)",
                                                       path, i, "xyz"[a], pos[i][a]));
  }
  ParticleStore p = particles_at(scene, pos, vel);  // ids 0..n-1 in the file's id order
  for (std::size_t i = 0; i < pos.size(); ++i)
    p.set_angular_velocity(i, Vec3(w[3 * i], w[3 * i + 1], w[3 * i + 2]));
  return p;
}

}  // namespace wetbed::io
