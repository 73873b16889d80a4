// Helpers shared by the tests: froths with known properties and a scratch directory.
#pragma once

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include "geometry/froth.hpp"
#include "geometry/generate.hpp"

namespace froth::test {

inline Froth random_froth(int64_t n, uint64_t seed, int lloyd = 0, double mean_area = 1e3) {
  GenerateParams p;
  p.bubbles = n;
  p.seed = seed;
  p.lloyd = lloyd;
  p.mean_area = mean_area;
  return generate_froth(p);
}

// Gives every film a curvature with |kappa| d / 2 = amplitude * U(-1, 1): curved enough to
// exercise the arc code, small enough that a relaxed froth stays valid.
inline void curve_films(Froth& f, double amplitude, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const double d = norm(f.chord(2 * e));
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53 * 2.0 - 1.0;
    f.kappa[e] = 2.0 * amplitude * u / d;
  }
}

// A fresh directory under the build tree's temp area, removed when the object dies.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("froth_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace froth::test
