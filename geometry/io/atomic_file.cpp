#include "geometry/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <vector>

#include "geometry/errors.hpp"

namespace froth {

bool machine_error(int err) {
  return err == ENOSPC || err == EDQUOT || err == EFBIG || err == EROFS || err == EIO || err == ENOMEM;
}

void throw_write_error(const std::string& path, int err, const std::string& doing) {
  const std::string why = err ? std::strerror(err) : "unknown error";
  switch (err) {
    case ENOSPC:
    case EDQUOT:
      throw ResourceError("cannot " + doing + " " + path + ": " + why +
                          " (free some space; files written before are intact)");
    case EFBIG:
      throw ResourceError("cannot " + doing + " " + path + ": " + why +
                          " (a file size limit, ulimit -f?; files written before are intact)");
    case EROFS:
      throw ResourceError("cannot " + doing + " " + path + ": " + why +
                          " (make it writable, or write elsewhere; files written before are intact)");
    case EIO:
    case ENOMEM:
    case 0:
      throw ResourceError("cannot " + doing + " " + path + ": " + why);
    default:
      throw InputError("cannot " + doing + " " + path + ": " + why);
  }
}

namespace {

void sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) {
    if (directory) return;  // (best effort: some systems do not open directories)
    throw_write_error(path, errno);
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // A directory on a file system without fsync for it (EINVAL) is as durable as it gets.
  if (rc != 0 && !(directory && (err == EINVAL || err == EBADF))) throw_write_error(path, err, "sync");
}

// Writes size bytes to fd, retrying short and interrupted writes: 0, or the errno of the
// write that failed (ENOSPC for one that wrote nothing).
int write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return 0;
}

}  // namespace

void sync_file(const std::string& path) { sync_path(path, false); }

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = path + ".tmp";
  try {
    write(tmp);
    sync_path(tmp, false);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw_write_error(path, err, "rename to");
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  sync_path(dir.empty() ? "." : dir.string(), true);
}

void write_bytes(const std::string& path, const std::string& name, const char* data, size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error(name, errno);
  if (const int err = write_all(fd, data, size)) {
    ::close(fd);
    throw_write_error(name, err);
  }
  if (::close(fd) != 0) throw_write_error(name, errno);
}

namespace {

// A stream buffer over a file descriptor that remembers the first failed write's errno.
class CheckedFileBuf : public std::streambuf {
 public:
  explicit CheckedFileBuf(int fd) : fd_(fd), buf_(1 << 20) { setp(buf_.data(), buf_.data() + buf_.size()); }
  int error() const { return err_; }
  // Writes out what is buffered; false (error() set) if the file did not take it all.
  bool flush_all() {
    if (err_ == 0) err_ = write_all(fd_, pbase(), static_cast<size_t>(pptr() - pbase()));
    setp(buf_.data(), buf_.data() + buf_.size());
    return err_ == 0;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!flush_all()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush_all() ? 0 : -1; }

 private:
  int fd_;
  std::vector<char> buf_;
  int err_ = 0;
};

}  // namespace

void write_stream_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  write_atomically(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw_write_error(path, errno);
    CheckedFileBuf buf(fd);
    std::ostream out(&buf);
    try {
      write(out);
      out.flush();
    } catch (...) {
      ::close(fd);
      throw;
    }
    const int err = buf.error() ? buf.error() : (out ? 0 : EIO);
    if (err) {
      ::close(fd);
      throw_write_error(path, err);
    }
    if (::close(fd) != 0) throw_write_error(path, errno);
  });
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) { write_bytes(tmp, path, text.data(), text.size()); });
}

}  // namespace froth
