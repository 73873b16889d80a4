// The pieces the commands share (app/cli.hpp): the stop signals and drawing with a script.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/cli.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using froth::test::ScratchDir;

namespace {

int g_old_handler_calls = 0;
extern "C" void count_signal(int) { ++g_old_handler_calls; }

using froth::test::slurp;

}  // namespace

TEST(StopSignals, ASignalSetsTheFlagAndTheOldHandlersComeBack) {
  struct sigaction counting {}, before_int {}, before_term {};
  counting.sa_handler = count_signal;
  sigemptyset(&counting.sa_mask);
  sigaction(SIGINT, &counting, &before_int);
  sigaction(SIGTERM, &counting, &before_term);
  g_old_handler_calls = 0;
  {
    const froth::cli::StopSignals stop;
    EXPECT_EQ(froth::cli::StopSignals::received(), 0);
    raise(SIGTERM);
    EXPECT_EQ(froth::cli::StopSignals::received(), SIGTERM);
    raise(SIGINT);
    EXPECT_EQ(froth::cli::StopSignals::received(), SIGINT);
    EXPECT_EQ(g_old_handler_calls, 0);
  }
  {
    const froth::cli::StopSignals again;  // a new one starts with no signal
    EXPECT_EQ(froth::cli::StopSignals::received(), 0);
  }
  raise(SIGINT);
  raise(SIGTERM);
  EXPECT_EQ(g_old_handler_calls, 2);
  sigaction(SIGINT, &before_int, nullptr);
  sigaction(SIGTERM, &before_term, nullptr);
}

// froth analyze draws its figures with scripts/plots/figures.py: here stand-ins that record their
// arguments and exit 0, 3 (no matplotlib) or 1, found through FROTH_SCRIPTS, for an output
// folder whose name a shell would have split.
TEST(DrawWithScript, WhatCameOfTheScriptIsSaid) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 to run the stand-ins";
  ScratchDir dir("draw_with_script");
  const std::string run = dir.file("run");
  const std::string make = std::string(FROTH_EXE) + " run " + FROTH_SOURCE_DIR +
                           "/data/scenes/demo.ini -o " + run +
                           " --set froth.bubbles=60 --set stop.t_tilde=1 --set output.snapshot_t_tilde= > /dev/null 2>&1";
  ASSERT_EQ(std::system(make.c_str()), 0);
  const std::string out = dir.file("it's out");
  struct Case {
    const char* exit_code;
    std::string said;
  };
  for (const Case& c : {Case{"0", "tables: "}, Case{"3", "figures: not made: matplotlib is missing"},
                        Case{"1", "failed (status 1, its message above)"}}) {
    const std::string scripts = dir.file(std::string("scripts") + c.exit_code);
    fs::create_directories(scripts + "/plots");
    std::ofstream(scripts + "/plots/figures.py") << "import sys\nopen(sys.argv[1] + '/args.txt', 'w').write('|'.join(sys.argv[1:]))\n"
                                           << "sys.exit(" << c.exit_code << ")\n";
    fs::remove_all(out);
    const std::string cmd = "FROTH_SCRIPTS=" + scripts + " " + FROTH_EXE + " analyze " + run + " -o \"" + out +
                            "\" > " + dir.file("said.txt") + " 2>&1";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 0) << slurp(dir.file("said.txt"));  // the tables stand without figures
    EXPECT_NE(slurp(dir.file("said.txt")).find(c.said), std::string::npos) << slurp(dir.file("said.txt"));
    EXPECT_EQ(slurp(out + "/args.txt"), out);
  }
  const std::string none = "FROTH_SCRIPTS=" + dir.file("nowhere") + " " + FROTH_EXE + " analyze " + run + " -o " +
                           dir.file("o2") + " > " + dir.file("said.txt") + " 2>&1";
  EXPECT_EQ(std::system(none.c_str()), 0);
  EXPECT_NE(slurp(dir.file("said.txt")).find("figures: not made (no scripts/plots/figures.py"), std::string::npos)
      << slurp(dir.file("said.txt"));
}
