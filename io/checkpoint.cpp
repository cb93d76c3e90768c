#include "io/checkpoint.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "io/engine_identity.hpp"
#include "io/hdf5.hpp"

namespace wetbed::io {

namespace {
constexpr const char* format_name = "wetbed checkpoint 1";

// Integrity: the file's first 512 bytes (an HDF5 user block, which HDF5 skips) hold
// "wetbed checkpoint digest <hex> bytes <n>\n" and zeros; the digest is 64-bit FNV-1a over
// every byte after the block. A changed, truncated or extended file fails the check.
constexpr std::size_t user_block = 512;
constexpr const char* digest_magic = "wetbed checkpoint digest ";

// FNV-1a over the bytes of `path` from `offset` on, read in blocks; the byte count too.
std::uint64_t file_digest(const std::string& path, std::size_t offset, std::size_t& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read: " + std::strerror(errno));
  in.seekg(static_cast<std::streamoff>(offset));
  std::uint64_t h = 0xcbf29ce484222325ULL;
  std::vector<char> buf(1 << 20);
  bytes = 0;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    for (std::size_t k = 0; k < n; ++k) {
      h ^= static_cast<unsigned char>(buf[k]);
      h *= 0x100000001b3ULL;
    }
    bytes += n;
  }
  if (in.bad()) throw std::runtime_error(path + ": reading failed: " + std::strerror(errno));
  return h;
}

std::string read_head(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read: " + std::strerror(errno));
  std::string head(n, '\0');
  in.read(head.data(), static_cast<std::streamsize>(n));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::string block_text(std::uint64_t digest, std::size_t bytes) {
  return fmt::format("{}{:016x} bytes {}\n", digest_magic, digest, bytes);
}

// Verifies a checkpoint's digest. False for a file written before digests (an HDF5
// signature at byte 0); throws naming the file when the digest does not hold.
bool verify_digest(const std::string& path) {
  const std::string head = read_head(path, user_block);
  static const char hdf5_signature[] = "\x89HDF\r\n\x1a\n";
  if (head.compare(0, 8, hdf5_signature, 8) == 0) return false;
  auto damaged = [&](const std::string& why) {
    return std::runtime_error(path + ": the checkpoint is damaged (" + why +
                              "); it is refused, and the "
                              "run's files are left as they are");
  };
  if (head.size() < user_block || head.compare(0, std::strlen(digest_magic), digest_magic) != 0)
    throw damaged("its integrity block is missing or changed");
  std::size_t rest = 0;
  const std::uint64_t digest = file_digest(path, user_block, rest);
  const std::string expect = block_text(digest, rest);
  if (head.compare(0, expect.size(), expect) != 0)
    throw damaged("its contents do not match the digest written with it: changed or truncated since");
  for (std::size_t k = expect.size(); k < user_block; ++k)
    if (head[k] != '\0') throw damaged("its integrity block is changed");
  return true;
}

void write_digest(const std::string& path) {
  std::size_t rest = 0;
  const std::uint64_t digest = file_digest(path, user_block, rest);
  std::string block = block_text(digest, rest);
  block.resize(user_block, '\0');
  std::fstream out(path, std::ios::binary | std::ios::in | std::ios::out);
  out.seekp(0);
  out.write(block.data(), static_cast<std::streamsize>(block.size()));
  out.flush();
  if (!out) throw std::runtime_error(path + ": writing its digest failed: " + std::strerror(errno));
}

// The checkpoint written to `tmp` with its digest, and verified as it lies on disk.
void write_verified(const std::string& tmp, const Checkpoint& c) {
  {
    h5::File f = h5::File::create(tmp, user_block);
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
  // The previous checkpoint stays until this one is verified as it lies on disk: its
  // digest, its bytes on the device (fsync), and HDF5 opening it.
  write_digest(tmp);
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int err = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) throw std::runtime_error(tmp + ": writing it to disk failed: " + std::strerror(err));
  verify_digest(tmp);
  h5::Handle check(H5Fopen(tmp.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                   "opening " + tmp + " to verify it");
}

}  // namespace

std::string checkpoint_path(const std::string& out_dir, const std::string& case_name) {
  return (std::filesystem::path(out_dir) / (case_name + ".checkpoint.h5")).string();
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".tmp";
  try {
    write_verified(tmp, c);
    std::filesystem::rename(tmp, path);
  } catch (...) {  // a full disk: no temporary file left behind, the previous one whole
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

Checkpoint read_checkpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such checkpoint file");
  Checkpoint c;
  c.verified = verify_digest(path);
  try {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "opening " + path + " (not an HDF5 file?)");
    if (H5Lexists(file.get(), "/meta", H5P_DEFAULT) <= 0)
      throw std::runtime_error(path + ": not a wetbed checkpoint (no /meta group)");
    h5::Handle meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose, "opening /meta");
    if (H5Aexists(meta.get(), "format") <= 0 ||
        h5::read_string_attribute(meta.get(), "format") != format_name)
      throw std::runtime_error(path + ": not a checkpoint of this format (" + format_name + ")");
    c.case_toml = h5::read_string_attribute(meta.get(), "case");
    c.case_name = h5::read_string_attribute(meta.get(), "case_name");
    c.case_source = h5::read_string_attribute(meta.get(), "case_source");
    c.out_dir = h5::read_string_attribute(meta.get(), "out_dir");
    c.command_line = h5::read_string_attribute(meta.get(), "command_line");
    if (H5Aexists(meta.get(), "wetbed_build") > 0)
      c.engine = h5::read_string_attribute(meta.get(), "wetbed_build");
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
