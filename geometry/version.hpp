// Which froth this is: its version, the git commit of the source it was built from ("-dirty"
// when that tree had uncommitted changes, "unknown" when it was not a git checkout) and the
// build type. froth --version prints them; summary.json, analysis.json and the snapshots froth
// writes record them (version_text). Defined by a file cmake/version.cmake writes at build time.
#pragma once

#include <string>

namespace froth {

const char* version();
const char* version_commit();
const char* version_build();

// "froth 0.1.0 (commit 0123456789ab, Release)".
inline std::string version_text() {
  return std::string("froth ") + version() + " (commit " + version_commit() + ", " + version_build() + ")";
}

}  // namespace froth
