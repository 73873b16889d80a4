// Reading what a run directory holds, for the commands that look at finished runs
// (ensemble, analyze).
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace froth::cli {

// The whole file (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// "finished", "failed", "interrupted", ... from a run directory's summary.json; "" if none.
inline std::string run_status(const std::filesystem::path& dir) {
  const std::string s = read_text(dir / "summary.json");
  const std::string key = "\"status\": \"";
  const size_t a = s.find(key);
  if (a == std::string::npos) return "";
  const size_t b = s.find('"', a + key.size());
  return b == std::string::npos ? "" : s.substr(a + key.size(), b - a - key.size());
}

}  // namespace froth::cli
