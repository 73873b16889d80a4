// froth: two-dimensional dry soap froths. Dispatches the sub-commands; every error that
// reaches here becomes a message on stderr and a documented exit status.
#include <iostream>
#include <string>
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
    "exit status: 0 success (valid froth), 1 invalid froth or failed run, 2 unusable input,\n"
    "3 run interrupted (resumable)";

}  // namespace

int main(int argc, char** argv) {
  using namespace froth;
  if (argc < 2) {
    std::cerr << kUsage << '\n';
    return cli::kBadInput;
  }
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
  } catch (const Error& e) {
    std::cerr << "froth " << cmd << ": " << e.what() << '\n';
    return cli::kInvalid;
  }
}
