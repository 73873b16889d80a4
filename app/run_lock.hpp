// One froth process per directory: an exclusive flock(2) on DIR/.lock, held for the life of
// the object. The kernel drops it when the process ends, however it ends, so a killed run
// leaves no stale lock. (Two processes resuming one run directory would interleave and cut
// back each other's event log; two ensembles in one directory would run samples twice.)
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "app/run_dir.hpp"
#include "geometry/errors.hpp"

namespace froth::cli {

class RunLock {
 public:
  explicit RunLock(const std::filesystem::path& dir, const char* what = "froth run") {
    const std::string path = (dir / run_file::kLock).string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError("cannot create " + path + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      ::close(fd_);
      std::string holder = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "";
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw InputError(dir.string() + " is in use by another " + what +
                       (holder.empty() ? "" : " (process " + holder + ")") +
                       "; let it finish or stop it first");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
      // The pid is only for the message above; the lock itself holds.
    }
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace froth::cli
