// FROTH_ASSERT(condition, message): a cheap check of an invariant of the code (ids in range,
// array sizes in step, counts consistent) in builds with FROTH_ASSERTS defined (the debug,
// sanitizer and fuzz builds: CMakeLists.txt), compiled to nothing in the release build. A
// failed assertion is a bug in froth, never bad input (bad files, flags and scenes raise a
// typed error at the app boundary, errors.hpp): it prints the condition, the message and where,
// and aborts.
#pragma once

#ifdef FROTH_ASSERTS
namespace froth {
[[noreturn]] void assertion_failed(const char* condition, const char* message, const char* file, int line);
}  // namespace froth
#define FROTH_ASSERT(condition, message) \
  ((condition) ? (void)0 : ::froth::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
// Not evaluated, but still compiled: an assertion cannot rot in the release build.
#define FROTH_ASSERT(condition, message) ((void)sizeof(!(condition)))
#endif
