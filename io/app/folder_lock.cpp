#include "io/app/folder_lock.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

namespace wetbed::io {

FolderLock& FolderLock::operator=(FolderLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    unlocked_ = o.unlocked_;
    o.fd_ = -1;
  }
  return *this;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

bool FolderLock::acquire(const std::string& folder, std::string& why) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) {
    why = fmt::format("{}: cannot create the output folder: {}", folder, ec.message());
    return false;
  }
  const std::string path = (std::filesystem::path(folder) / ".wetbed.lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    why = fmt::format("{}: cannot open {}: {}", folder, path, std::strerror(errno));
    return false;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == ENOLCK || err == ENOSYS || err == EOPNOTSUPP || err == EINVAL) {
      // A filesystem without locks (some network and FUSE mounts): the run goes on
      // unguarded rather than not at all.
      why = fmt::format(
          "{}: the filesystem cannot lock {} ({}): a second run into this folder "
          "would not be refused",
          folder, path, std::strerror(err));
      unlocked_ = true;
      if (fd_ >= 0) ::close(fd_);
      fd_ = fd;
      return true;
    }
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (err == EWOULDBLOCK)
      why = fmt::format(
          "{} is in use by another wetbed run (pid {}); wait for it to end, or stop it "
          "(a run stopped by SIGINT/SIGTERM continues with wetbed run --resume)",
          folder, n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "unknown");
    else why = fmt::format("{}: cannot lock {}: {}", folder, path, std::strerror(err));
    return false;
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; a second writer is still refused.
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  return true;
}

}  // namespace wetbed::io
