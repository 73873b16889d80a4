// Fuzz target: resuming a run from a damaged checkpoint. A small run directory is made once;
// every input becomes its checkpoint.h5 (the other files restored first) and `froth run
// --resume DIR` runs on it for at most 20 further steps. Any input must end in an exit status
// (0-3), never a crash; a refused checkpoint must leave the directory's other files unchanged.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/cli.hpp"
#include "fuzz/fuzz_common.hpp"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const fs::path& pristine() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(froth::fuzz::scratch()) / "pristine";
    fs::create_directories(d);
    const fs::path scene = d / "tiny.ini";
    std::ofstream(scene) << "[froth]\nbubbles = 30\nseed = 1\n[stop]\nt_tilde = 0\nsteps = 40\n"
                            "[output]\ncheckpoint_steps = 20\nvalidate_steps = 10\n";
    if (froth::cli::dispatch({"run", scene.string(), "-o", (d / "run").string(), "--force"}) != 0)
      std::abort();
    return d / "run";
  }();
  return dir;
}

// fs::copy_file, again when a signal cut it short: libFuzzer's timeout alarm (SIGALRM, every
// second) interrupts the copy's sendfile with EINTR, which copy_file reports as an error. (It
// did once in 139,268 executions, crashing the harness before froth ran.)
void copy_retrying(const fs::path& from, const fs::path& to) {
  for (int attempt = 0;; ++attempt) {
    std::error_code ec;
    fs::remove(to, ec);
    if (fs::copy_file(from, to, ec)) return;
    if (ec != std::errc::interrupted || attempt == 100) throw fs::filesystem_error("fuzz_resume: copy", from, to, ec);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path& src = pristine();
  const fs::path dir = fs::path(froth::fuzz::scratch()) / "resumed";
  fs::remove_all(dir);
  fs::create_directories(dir / "snapshots");
  for (const char* f : {"scene.ini", "initial.h5", "timeseries.csv", "events.csv"})
    copy_retrying(src / f, dir / f);
  froth::fuzz::put((dir / "checkpoint.h5").string(), data, size);
  const std::string series = slurp(dir / "timeseries.csv");
  const int s = froth::cli::dispatch({"run", "--resume", dir.string(), "--set", "stop.steps=60",
                                      "--set", "stop.wall_seconds=2"});
  if (s < 0 || s > 3) std::abort();
  if (s == 2 && slurp(dir / "timeseries.csv") != series) std::abort();  // refused: nothing changed
  return 0;
}
