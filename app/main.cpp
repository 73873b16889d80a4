// froth: two-dimensional dry soap froths. The sub-commands are in app/dispatch.cpp.
#include <csignal>
#include <string>
#include <vector>

#include "app/cli.hpp"

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) makes writes fail with EFBIG, reported like a full disk,
  // instead of killing the program with a half-written temporary left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  return froth::cli::dispatch(std::vector<std::string>(argv + 1, argv + argc));
}
