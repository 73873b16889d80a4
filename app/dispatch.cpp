// froth's sub-commands behind one function: every error that reaches here becomes a message
// on stderr and a documented exit status (cli.hpp), so that main() and the fuzz targets run
// exactly what a user runs.
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "app/cli.hpp"
#include "geometry/errors.hpp"
#include "geometry/version.hpp"

namespace froth::cli {

const char* const kUsage =
    "froth: two-dimensional dry soap froths\n"
    "\n"
    "usage: froth <command> [options]    (froth <command> --help for its options;\n"
    "       froth --version)\n"
    "\n"
    "commands:\n"
    "  generate   make a random periodic Voronoi froth or a hexagonal froth (HDF5 snapshot)\n"
    "  validate   check every invariant of a froth and print its statistics\n"
    "  export     write a froth as SVG, VTK PolyData, CGAL arrangement or Surface Evolver file\n"
    "  run        run the force-based vertex model on a scene into a run directory\n"
    "  ensemble   run many samples of a scene (seeds derived from its seed), J at a time\n"
    "  analyze    scaling values with errors and binned time series of runs or ensembles\n"
    "  bench      precision: error against CPU time of every method and model level\n"
    "  shear      quasi-static shear of a froth: strain increments, each relaxed, stress and T1s\n"
    "  movie      a video (mp4 or gif) of a run from its snapshots, t~ and N in every frame\n"
    "  sweep      an ensemble at every point of a grid of scene values, analysed: sweep.csv\n"
    "\n"
    "exit status: 0 success (valid froth), 1 invalid froth or failed run, 2 unusable input\n"
    "(nothing was changed), 3 interrupted, or the machine failed (full disk, file size limit,\n"
    "I/O error, out of memory): files written before are intact, a run resumes with --resume";

Command find_command(const std::string& name) {
  static const std::pair<const char*, Command> table[] = {
      {"generate", cmd_generate}, {"validate", cmd_validate}, {"export", cmd_export},
      {"run", cmd_run},           {"ensemble", cmd_ensemble}, {"analyze", cmd_analyze},
      {"bench", cmd_bench},       {"shear", cmd_shear},       {"movie", cmd_movie},
      {"sweep", cmd_sweep}};
  for (const auto& [n, c] : table)
    if (name == n) return c;
  return nullptr;
}

int dispatch(const std::vector<std::string>& argv) {
  if (argv.empty()) {
    std::cerr << kUsage << '\n';
    return kBadInput;
  }
  const std::string& cmd = argv[0];
  const std::vector<std::string> args(argv.begin() + 1, argv.end());
  try {
    if (cmd == "--version" || cmd == "version") {
      std::cout << version_text() << '\n';
      return kOk;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage << '\n';
      return kOk;
    }
    if (const Command c = find_command(cmd)) return c(args);
    std::cerr << "froth: unknown command '" << cmd << "'\n\n" << kUsage << '\n';
    return kBadInput;
  } catch (const InputError& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return kBadInput;
  } catch (const ResourceError& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return kResumable;
  } catch (const Error& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return kInvalid;
  } catch (const std::bad_alloc&) {
    std::cerr << "froth " << cmd << ": out of memory (a memory limit, ulimit -v?); files written "
                 "before are intact\n";
    return kResumable;
  } catch (const std::filesystem::filesystem_error& e) {
    // Unreadable, missing or looping paths: the user's to fix; a full disk, an I/O error or a
    // read-only file system: the machine's.
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return machine_error(e.code().value()) ? kResumable : kBadInput;
  } catch (const std::system_error& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return kResumable;
  }
}

}  // namespace froth::cli
