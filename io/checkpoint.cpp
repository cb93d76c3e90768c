#include "io/checkpoint.hpp"

#include <filesystem>
#include <stdexcept>

#include "io/hdf5.hpp"
#include "io/engine_identity.hpp"

namespace wetbed::io {

namespace {
constexpr const char* format_name = "wetbed checkpoint 1";
}

std::string checkpoint_path(const std::string& out_dir, const std::string& case_name) {
  return (std::filesystem::path(out_dir) / (case_name + ".checkpoint.h5")).string();
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".tmp";
  {
    h5::File f = h5::File::create(tmp);
    const hid_t meta = f.group("/meta");
    h5::write_attribute(meta, "format", std::string(format_name));
    h5::write_attribute(meta, "wetbed_version", std::string(WETBED_VERSION));
    h5::write_attribute(meta, "wetbed_build", engine_identity());
    h5::write_attribute(meta, "case", c.case_toml);
    h5::write_attribute(meta, "case_name", c.case_name);
    h5::write_attribute(meta, "case_source", c.case_source);
    h5::write_attribute(meta, "out_dir", c.out_dir);
    h5::write_attribute(meta, "command_line", c.command_line);
    h5::write_attribute(meta, "step", c.step);
    h5::write_attribute(meta, "time", c.time);
    h5::write_attribute(meta, "records", c.records);
    h5::write_attribute(meta, "snapshots", c.snapshots);
    h5::write_attribute(meta, "wall_seconds", c.wall_seconds);
    f.group("/state");
    const hid_t reals = f.group("/state/real");
    for (const auto& [name, v] : c.state.reals) h5::write_array(reals, name, v, {v.size()});
    const hid_t ints = f.group("/state/int");
    for (const auto& [name, v] : c.state.ints) h5::write_array(ints, name, v, {v.size()});
    f.flush();
    f.close();
  }
  std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such checkpoint file");
  Checkpoint c;
  try {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "opening " + path + " (not an HDF5 file?)");
    if (H5Lexists(file.get(), "/meta", H5P_DEFAULT) <= 0)
      throw std::runtime_error(path + ": not a wetbed checkpoint (no /meta group)");
    h5::Handle meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose, "opening /meta");
    if (H5Aexists(meta.get(), "format") <= 0 || h5::read_string_attribute(meta.get(), "format") != format_name)
      throw std::runtime_error(path + ": not a checkpoint of this format (" + format_name + ")");
    c.case_toml = h5::read_string_attribute(meta.get(), "case");
    c.case_name = h5::read_string_attribute(meta.get(), "case_name");
    c.case_source = h5::read_string_attribute(meta.get(), "case_source");
    c.out_dir = h5::read_string_attribute(meta.get(), "out_dir");
    c.command_line = h5::read_string_attribute(meta.get(), "command_line");
    if (H5Aexists(meta.get(), "wetbed_build") > 0) c.engine = h5::read_string_attribute(meta.get(), "wetbed_build");
    c.step = h5::read_int_attribute(meta.get(), "step");
    c.time = h5::read_double_attribute(meta.get(), "time");
    c.records = h5::read_int_attribute(meta.get(), "records");
    c.snapshots = h5::read_int_attribute(meta.get(), "snapshots");
    c.wall_seconds = h5::read_double_attribute(meta.get(), "wall_seconds");
    h5::Handle reals(H5Gopen2(file.get(), "/state/real", H5P_DEFAULT), H5Gclose, "opening /state/real");
    for (const std::string& name : h5::child_names(reals.get()))
      c.state.reals[name] = h5::read_vector<double>(reals.get(), name);
    h5::Handle ints(H5Gopen2(file.get(), "/state/int", H5P_DEFAULT), H5Gclose, "opening /state/int");
    for (const std::string& name : h5::child_names(ints.get()))
      c.state.ints[name] = h5::read_vector<std::int64_t>(ints.get(), name);
  } catch (const h5::Error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return c;
}

}  // namespace wetbed::io
