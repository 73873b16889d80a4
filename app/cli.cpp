#include "app/cli.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "geometry/errors.hpp"

namespace froth::cli {

bool parse(const std::vector<std::string>& args, const po::options_description& opts,
           const po::positional_options_description& pos, po::variables_map& vm,
           const std::string& usage) {
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << usage << "\n\n" << opts << '\n';
      return false;
    }
  try {
    po::store(po::command_line_parser(args).options(opts).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see --help)");
  }
  return true;
}

void refuse_overwrite(const std::string& path, bool force) {
  if (!force && std::filesystem::exists(path))
    throw InputError(path + " exists; use --force to overwrite it");
}

std::filesystem::path script_path(const std::string& name) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("FROTH_SCRIPTS")) return fs::path(env) / name;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
    if (fs::exists(p / "scripts" / name)) return p / "scripts" / name;
  return {};
}

}  // namespace froth::cli
