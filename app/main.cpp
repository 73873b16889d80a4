// froth: two-dimensional dry soap froths. Dispatches the sub-commands; every error that
// reaches here becomes a message on stderr and a documented exit status.
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "app/cli.hpp"
#include "geometry/errors.hpp"

namespace {

const char* kUsage =
    "froth: two-dimensional dry soap froths\n"
    "\n"
    "usage: froth <command> [options]    (froth <command> --help for its options)\n"
    "\n"
    "commands:\n"
    "  generate   make a random periodic Voronoi froth or a hexagonal froth (HDF5 snapshot)\n"
    "  validate   check every invariant of a froth and print its statistics\n"
    "  export     write a froth as SVG, VTK PolyData, CGAL arrangement or Surface Evolver file\n"
    "  run        run the force-based vertex model on a scene into a run directory\n"
    "\n"
    "exit status: 0 success (valid froth), 1 invalid froth or failed run, 2 unusable input\n"
    "(nothing was changed), 3 interrupted, or the machine failed (full disk, file size limit,\n"
    "I/O error, out of memory): files written before are intact, a run resumes with --resume";

}  // namespace

int main(int argc, char** argv) {
  using namespace froth;
  if (argc < 2) {
    std::cerr << kUsage << '\n';
    return cli::kBadInput;
  }
  // A file size limit (ulimit -f) makes writes fail with EFBIG, reported like a full disk,
  // instead of killing the program with a half-written temporary left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  const std::string cmd = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage << '\n';
      return cli::kOk;
    }
    if (cmd == "generate") return cli::cmd_generate(args);
    if (cmd == "validate") return cli::cmd_validate(args);
    if (cmd == "export") return cli::cmd_export(args);
    if (cmd == "run") return cli::cmd_run(args);
    std::cerr << "froth: unknown command '" << cmd << "'\n\n" << kUsage << '\n';
    return cli::kBadInput;
  } catch (const InputError& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return cli::kBadInput;
  } catch (const ResourceError& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return cli::kResumable;
  } catch (const Error& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return cli::kInvalid;
  } catch (const std::bad_alloc&) {
    std::cerr << "froth " << cmd << ": out of memory (a memory limit, ulimit -v?); files written "
                 "before are intact\n";
    return cli::kResumable;
  } catch (const std::filesystem::filesystem_error& e) {
    // Unreadable, missing or looping paths, a read-only file system: the user's to fix; a full
    // disk or an I/O error: the machine's.
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    const int c = e.code().value();
    return (c == ENOSPC || c == EDQUOT || c == EIO || c == EFBIG) ? cli::kResumable : cli::kBadInput;
  } catch (const std::system_error& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return cli::kResumable;
  }
}
