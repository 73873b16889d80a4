#include "app/cli.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "geometry/errors.hpp"

extern char** environ;

namespace froth::cli {
namespace {

std::atomic<int> g_stop{0};
extern "C" void on_stop(int sig) { g_stop.store(sig); }

}  // namespace

int run_program(const std::vector<std::string>& argv) {
  std::vector<std::string> words = argv;
  std::vector<char*> ptrs;
  for (std::string& w : words) ptrs.push_back(w.data());
  ptrs.push_back(nullptr);
  std::fflush(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, ptrs[0], nullptr, nullptr, ptrs.data(), environ) != 0) return -1;
  int st = 0;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool parse(const std::vector<std::string>& args, const po::options_description& opts, const Positional& positional,
           po::variables_map& vm, const std::string& usage) {
  po::positional_options_description pos;
  for (const auto& [name, count] : positional) pos.add(name, count);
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
  // Installed (cmake --install): PREFIX/bin/froth with PREFIX/share/froth/scripts.
  const fs::path installed = exe.parent_path().parent_path() / "share" / "froth" / "scripts" / name;
  if (fs::exists(installed)) return installed;
  // In a build tree: the source tree's scripts/ above it.
  for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
    if (fs::exists(p / "scripts" / name)) return p / "scripts" / name;
  return {};
}

void draw_with_script(const std::string& what, const std::string& name, const std::vector<std::string>& args,
                      const std::string& made) {
  const char* python = "/usr/bin/python3";
  const std::filesystem::path script = script_path(name);
  if (script.empty() || !std::filesystem::exists(script) || !std::filesystem::exists(python)) {
    std::printf("%s: not made (no scripts/%s or no %s; set FROTH_SCRIPTS to froth's scripts folder and "
                "apt-get install python3-matplotlib)\n", what.c_str(), name.c_str(), python);
    return;
  }
  std::vector<std::string> argv = {python, script.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const int code = run_program(argv);
  if (code == 0) {
    if (!made.empty()) std::printf("%s: %s\n", what.c_str(), made.c_str());
  } else if (code == 3) {
    std::printf("%s: not made: matplotlib is missing (apt-get install python3-matplotlib); the tables are "
                "written\n", what.c_str());
  } else {
    std::printf("%s: %s failed (status %d, its message above); the tables are written\n", what.c_str(),
                script.c_str(), code);
  }
  std::fflush(stdout);
}

StopSignals::StopSignals() {
  g_stop.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a signal only sets a flag: reads and writes carry on
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int StopSignals::received() { return g_stop.load(); }

}  // namespace froth::cli
