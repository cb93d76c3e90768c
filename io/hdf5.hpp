#pragma once
// A thin RAII layer over the HDF5 C API: owned handles, growable datasets that take one
// row at a time, and attributes. Files are written for single-writer/multiple-reader
// (SWMR) access, so a file stays readable up to its last flushed record even when the
// writing process is killed.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace wetbed::io::h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// HDF5 prints its error stack by default, per thread in a thread-safe build: every thread
// that works with files calls this first; we report failures in our own words.
inline void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// HDF5 prints its error stack by default; while probing a file we report the reason
// ourselves, then restore the default.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// An owned hid_t, closed with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close, const std::string& what);
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

template <class T>
hid_t native_type();
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native_type<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
inline hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
inline hid_t native_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}

// A dataset of shape (rows, row_shape...) that grows by whole rows.
class RowSeries {
 public:
  RowSeries() = default;
  RowSeries(hid_t parent, const std::string& name, hid_t type, std::vector<hsize_t> row_shape,
            hsize_t chunk_rows);
  // An existing series of the file, cut to its first keep_rows rows (a resumed run).
  static RowSeries open(hid_t parent, const std::string& name, hid_t type, hsize_t keep_rows);
  void append(const void* row);
  template <class T>
  void append_value(T v) {
    append(&v);
  }
  hsize_t rows() const { return rows_; }

 private:
  Handle dataset_;
  hid_t type_ = H5I_INVALID_HID;
  std::vector<hsize_t> row_shape_;
  hsize_t rows_ = 0;
};

class File {
 public:
  // Create (truncate) a file in the newest format, as SWMR needs.
  // userblock: bytes reserved at the start of the file for the caller (0, or a power of
  // two >= 512), which HDF5 skips.
  static File create(const std::string& path, hsize_t userblock = 0);
  // Open an existing file for reading and writing (not SWMR), e.g. to add a summary.
  static File open_rw(const std::string& path);
  hid_t id() const { return file_.get(); }
  hid_t group(const std::string& path);  // created on first use, owned by the file
  void start_swmr();                     // after this, no new objects or attributes may be created
  void flush();
  void close();

 private:
  Handle file_;
  std::string path_;
  std::vector<std::pair<std::string, Handle>> groups_;
};

void write_attribute(hid_t obj, const std::string& name, const std::string& value);
void write_attribute(hid_t obj, const std::string& name, double value);
void write_attribute(hid_t obj, const std::string& name, std::int64_t value);

double read_double_attribute(hid_t obj, const char* name);
std::int64_t read_int_attribute(hid_t obj, const char* name);
std::string read_string_attribute(hid_t obj, const char* name);  // fixed or variable length

// A whole dataset, flattened (double or int64).
template <class T>
std::vector<T> read_vector(hid_t parent, const std::string& name);
// The names of a group's members.
std::vector<std::string> child_names(hid_t group);

// A fixed-size dataset written at once.
template <class T>
void write_array(hid_t parent, const std::string& name, const std::vector<T>& data,
                 std::vector<hsize_t> shape);

}  // namespace wetbed::io::h5
