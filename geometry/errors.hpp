// Typed errors. InputError is bad input from a user (a file, a flag, a scene): the program
// prints its message and exits with status 2. GeometryError is a froth that cannot be built
// (degenerate points, too few points); it also reaches the user as a message.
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

}  // namespace froth
