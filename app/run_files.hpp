// Reading what a run directory holds, for the commands that look at finished runs
// (ensemble, analyze).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace froth::cli {

// The run directory of sample k of an ensemble (froth ensemble): sample_NNN.
inline std::string sample_name(int64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "sample_%03lld", static_cast<long long>(k));
  return buf;
}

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

// The number after "key": in a run directory's summary.json (its top level: the keys froth run
// writes there are distinct); NaN if there is none.
inline double summary_number(const std::filesystem::path& dir, const std::string& key) {
  const std::string s = read_text(dir / "summary.json");
  const std::string k = "\"" + key + "\": ";
  const size_t a = s.find(k);
  if (a == std::string::npos) return NAN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str() + a + k.size(), &end);
  return end == s.c_str() + a + k.size() ? NAN : v;
}

}  // namespace froth::cli
