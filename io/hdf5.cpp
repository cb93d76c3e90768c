#include "io/hdf5.hpp"

#include <cerrno>
#include <cstring>
#include <numeric>

namespace wetbed::io::h5 {

namespace {
// The system's reason for a failed call, where it is one a user can act on (the disk
// full, a file-size limit, no permission); HDF5's own error stack is never printed.
std::string system_reason() {
  const int e = errno;
  switch (e) {
    case ENOSPC:
    case EFBIG:
    case EDQUOT:
    case EIO:
    case EROFS:
    case EACCES:
    case EPERM: return std::string(": ") + std::strerror(e);
    default: return "";
  }
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Error("HDF5: " + what + " failed" + system_reason());
}
}  // namespace

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id < 0) throw Error("HDF5: " + what + " failed" + system_reason());
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = H5I_INVALID_HID;
}

RowSeries::RowSeries(hid_t parent, const std::string& name, hid_t type, std::vector<hsize_t> row_shape,
                     hsize_t chunk_rows)
    : type_(type), row_shape_(std::move(row_shape)) {
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (const hsize_t d : row_shape_) {
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), H5Sclose,
               "dataspace for " + name);
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "properties for " + name);
  check(H5Pset_chunk(props.get(), static_cast<int>(chunk.size()), chunk.data()), "chunking " + name);
  dataset_ =
      Handle(H5Dcreate2(parent, name.c_str(), type, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT),
             H5Dclose, "creating dataset " + name);
}

RowSeries RowSeries::open(hid_t parent, const std::string& name, hid_t type, hsize_t keep_rows) {
  RowSeries s;
  s.type_ = type;
  s.dataset_ = Handle(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  Handle space(H5Dget_space(s.dataset_.get()), H5Sclose, "dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1) throw Error("HDF5: " + name + " is not a series");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  if (dims[0] < keep_rows)
    throw Error("HDF5: " + name + " has " + std::to_string(dims[0]) + " rows, fewer than the " +
                std::to_string(keep_rows) + " to keep");
  s.row_shape_.assign(dims.begin() + 1, dims.end());
  dims[0] = keep_rows;
  check(H5Dset_extent(s.dataset_.get(), dims.data()), "truncating " + name);
  s.rows_ = keep_rows;
  return s;
}

void RowSeries::append(const void* row) {
  std::vector<hsize_t> dims{rows_ + 1}, start{rows_}, count{1};
  for (const hsize_t d : row_shape_) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(dataset_.get(), dims.data()), "growing a dataset");
  Handle file_space(H5Dget_space(dataset_.get()), H5Sclose, "dataspace");
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "selecting a row");
  Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                   "memory dataspace");
  check(H5Dwrite(dataset_.get(), type_, mem_space.get(), file_space.get(), H5P_DEFAULT, row),
        "writing a row");
  ++rows_;
}

File File::create(const std::string& path, hsize_t userblock) {
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
  check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "choosing the file format");
  Handle creation(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "file creation properties");
  if (userblock > 0) check(H5Pset_userblock(creation.get(), userblock), "reserving the user block");
  File f;
  f.file_ = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()), H5Fclose,
                   "creating " + path);
  f.path_ = path;
  return f;
}

File File::open_rw(const std::string& path) {
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
  check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST),
        "choosing the file format");  // what SWMR needs when writing resumes
  File f;
  f.file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, access.get()), H5Fclose, "opening " + path);
  f.path_ = path;
  return f;
}

hid_t File::group(const std::string& path) {
  for (auto& [name, h] : groups_)
    if (name == path) return h.get();
  hid_t id = H5Lexists(file_.get(), path.c_str(), H5P_DEFAULT) > 0
                 ? H5Gopen2(file_.get(), path.c_str(), H5P_DEFAULT)
                 : H5Gcreate2(file_.get(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  groups_.emplace_back(path, Handle(id, H5Gclose, "group " + path));
  return groups_.back().second.get();
}

void File::start_swmr() { check(H5Fstart_swmr_write(file_.get()), "starting SWMR writing"); }
void File::flush() { check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), "writing " + path_ + " (flushing)"); }
void File::close() {
  groups_.clear();
  file_.reset();
}

void write_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), std::max<std::size_t>(1, value.size())), "string size");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string encoding");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "attribute " + name);
  check(H5Awrite(attr.get(), type.get(), value.empty() ? " " : value.c_str()), "writing attribute " + name);
}

namespace {
template <class T>
void write_scalar_attribute(hid_t obj, const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle attr(H5Acreate2(obj, name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "attribute " + name);
  check(H5Awrite(attr.get(), native_type<T>(), &value), "writing attribute " + name);
}
}  // namespace

void write_attribute(hid_t obj, const std::string& name, double value) {
  write_scalar_attribute(obj, name, value);
}
void write_attribute(hid_t obj, const std::string& name, std::int64_t value) {
  write_scalar_attribute(obj, name, value);
}

double read_double_attribute(hid_t obj, const char* name) {
  Handle at(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, std::string("reading attribute ") + name);
  double v = 0.0;
  if (H5Aread(at.get(), H5T_NATIVE_DOUBLE, &v) < 0) throw Error(std::string("reading attribute ") + name);
  return v;
}

std::string read_string_attribute(hid_t obj, const char* name) {
  Handle at(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, std::string("reading attribute ") + name);
  Handle type(H5Aget_type(at.get()), H5Tclose, "reading a type");
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    if (H5Aread(at.get(), mem.get(), &text) < 0) throw Error(std::string("reading attribute ") + name);
    std::string out = text ? text : "";
    Handle space(H5Aget_space(at.get()), H5Sclose, "space");
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &text);
    return out;
  }
  const std::size_t n = H5Tget_size(type.get());
  std::string out(n, '\0');
  if (H5Aread(at.get(), type.get(), out.data()) < 0) throw Error(std::string("reading attribute ") + name);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

std::int64_t read_int_attribute(hid_t obj, const char* name) {
  Handle at(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, std::string("reading attribute ") + name);
  std::int64_t v = 0;
  if (H5Aread(at.get(), H5T_NATIVE_INT64, &v) < 0) throw Error(std::string("reading attribute ") + name);
  return v;
}

template <class T>
std::vector<T> read_vector(hid_t parent, const std::string& name) {
  Handle ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  Handle space(H5Dget_space(ds.get()), H5Sclose, "dataspace of " + name);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) throw Error("HDF5: the size of " + name + " is unknown");
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n > 0)
    check(H5Dread(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + name);
  return out;
}
template std::vector<double> read_vector(hid_t, const std::string&);
template std::vector<std::int64_t> read_vector(hid_t, const std::string&);

std::vector<std::string> child_names(hid_t group) {
  std::vector<std::string> names;
  auto visit = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t idx = 0;
  check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, visit, &names), "listing a group");
  return names;
}

template <class T>
void write_array(hid_t parent, const std::string& name, const std::vector<T>& data,
                 std::vector<hsize_t> shape) {
  const hsize_t total = std::accumulate(shape.begin(), shape.end(), hsize_t{1}, std::multiplies<>());
  if (total != data.size()) throw Error("HDF5: shape does not match data for " + name);
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
               "dataspace for " + name);
  Handle ds(
      H5Dcreate2(parent, name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, "creating dataset " + name);
  check(H5Dwrite(ds.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "writing " + name);
}

template void write_array(hid_t, const std::string&, const std::vector<double>&, std::vector<hsize_t>);
template void write_array(hid_t, const std::string&, const std::vector<std::int32_t>&, std::vector<hsize_t>);
template void write_array(hid_t, const std::string&, const std::vector<std::int64_t>&, std::vector<hsize_t>);

}  // namespace wetbed::io::h5
