// Fuzz target: the snapshot reader, as `froth validate FILE` and `froth export FILE --format
// svg` run it. Any input must end in an exit status (0-3) with a message; a crash, a leak, an
// overflow or undefined behaviour found by the sanitizers is a bug.
#include <cstdlib>

#include "app/cli.hpp"
#include "fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using froth::fuzz::scratch;
  const std::string in = scratch() + "/in.h5", svg = scratch() + "/out.svg";
  froth::fuzz::put(in, data, size);
  const int v = froth::cli::dispatch({"validate", in});
  if (v < 0 || v > 3) std::abort();
  if (v == 0) {
    const int e = froth::cli::dispatch({"export", in, "--format", "svg", "-o", svg, "--force"});
    if (e < 0 || e > 3) std::abort();
  }
  return 0;
}
