#pragma once
// One writer per output folder: a run (and a sweep, and `wetbed run --resume`) holds an
// flock on <folder>/.wetbed.lock, which names its pid, for as long as it writes there. A
// second writer is refused before it touches anything; the lock of a process that died
// is gone with it (the kernel releases flocks), so a stale file never blocks.
#include <string>

namespace wetbed::io {

class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_), unlocked_(o.unlocked_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&& o) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  // Creates the folder if needed and locks it. False, with `why` naming the folder and
  // the holder's pid (or the system's reason), when that cannot be done. True with
  // `why` set (a warning) on a filesystem that has no locks: the folder is unguarded.
  bool acquire(const std::string& folder, std::string& why);
  bool held() const { return fd_ >= 0; }
  bool unguarded() const { return unlocked_; }

 private:
  int fd_ = -1;
  bool unlocked_ = false;
};

}  // namespace wetbed::io
