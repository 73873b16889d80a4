#include "geometry/assert.hpp"

#include <cstdio>
#include <cstdlib>

#ifdef FROTH_ASSERTS
namespace froth {

void assertion_failed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "froth: internal error: %s:%d: %s (%s)\n", file, line, message, condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace froth
#endif
