// Typed errors. InputError is bad input from a user (a file, a flag, a scene): the program
// prints its message and exits with status 2. GeometryError is a froth that cannot be built
// (degenerate points, too few points); it also reaches the user as a message. ResourceError
// is the machine failing a command that was fine (a full disk, a file size limit, an I/O
// error, no memory): status 3, and every file written before is intact (a run resumes from
// its last checkpoint).
#pragma once

#include <stdexcept>
#include <string>

namespace froth {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public Error {
 public:
  using Error::Error;
};

class GeometryError : public Error {
 public:
  using Error::Error;
};

class ResourceError : public Error {
 public:
  using Error::Error;
};

// Whether errno `err` is the machine's trouble (a full disk, a quota, a file size limit, a
// read-only file system, an I/O error, no memory): exit status 3 rather than 2.
bool machine_error(int err);

// The error for a failed write of `path` with errno `err`: ResourceError where machine_error
// says so (a run stopped by one resumes from its last checkpoint); InputError otherwise (a
// missing directory, no permission: fix the path and rerun).
[[noreturn]] void throw_write_error(const std::string& path, int err, const std::string& doing = "write");

}  // namespace froth
