// Helpers shared by the tests: froths with known properties and a scratch directory.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "geometry/froth.hpp"
#include "geometry/generate.hpp"

namespace froth::test {

// Sets the OpenMP thread count for its lifetime and restores the one it found when it dies,
// also when an ASSERT_* leaves the test early (without OpenMP: nothing to set).
class ThreadCountGuard {
 public:
  ThreadCountGuard() {
#ifdef _OPENMP
    saved_ = omp_get_max_threads();
#endif
  }
  explicit ThreadCountGuard(int threads) : ThreadCountGuard() { set(threads); }
  ~ThreadCountGuard() { set(saved_); }
  ThreadCountGuard(const ThreadCountGuard&) = delete;
  ThreadCountGuard& operator=(const ThreadCountGuard&) = delete;
  void set(int threads) {
#ifdef _OPENMP
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
  }

 private:
  int saved_ = 1;
};

inline Froth hex_froth_of(int64_t n) {
  GenerateParams p;
  p.bubbles = n;
  p.lattice = Lattice::Hex;
  return generate_froth(p);
}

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

// The length of the shortest periodic image of displacement d, by brute force over the images
// (kx, ky) with |kx|, |ky| <= reach.
inline double shortest_image(const Box& box, Vec2 d, int reach) {
  double best = INFINITY;
  for (int ky = -reach; ky <= reach; ++ky)
    for (int kx = -reach; kx <= reach; ++kx) best = std::min(best, norm(d + box.image_offset(kx, ky)));
  return best;
}

// A whole file as a string (empty if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

#ifdef FROTH_EXE
// `froth ARGS` with its exit status and what it printed (the suite's froth program).
struct CommandResult {
  int status;
  std::string out, err;
};
inline CommandResult froth_command(const std::string& args, const ScratchDir& dir) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = std::string(FROTH_EXE) + " " + args + " > " + out + " 2> " + err;
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}
#endif

}  // namespace froth::test

namespace froth::test {

// The boundary of every bubble as a vertex list (counter-clockwise), in bubble order.
inline void bubble_cycles(const Froth& f, std::vector<int32_t>& offsets, std::vector<int32_t>& cycles) {
  offsets.assign(1, 0);
  cycles.clear();
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    int32_t h = f.bubble_he[b];
    do {
      cycles.push_back(f.he_origin[h]);
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    offsets.push_back(static_cast<int32_t>(cycles.size()));
  }
}

// A T1 on film e, done on the bubble boundaries and rebuilt: the film's two bubbles A (left)
// and B (right) lose it and a side each, the bubbles C at its tail and D at its head gain a
// new film of the same length, perpendicular, at the same midpoint. On a hexagonal froth this
// makes a 5-7-5-7 defect. Gas is kept per bubble. For tests only (no geometry checks).
inline Froth t1_by_rebuild(const Froth& f, int32_t e) {
  const int32_t h = 2 * e, u = f.he_origin[h], v = f.head(h);
  const int32_t A = f.he_bubble[h], B = f.he_bubble[h ^ 1];
  auto third = [&](int32_t w) {
    for (int j = 0; j < 3; ++j) {
      const int32_t b = f.he_bubble[f.vertex_he[3 * w + j]];
      if (b != A && b != B) return b;
    }
    return int32_t{-1};
  };
  const int32_t C = third(u), D = third(v);
  std::vector<int32_t> offsets, cycles;
  bubble_cycles(f, offsets, cycles);
  std::vector<std::vector<int32_t>> cyc(f.num_bubbles());
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    cyc[b].assign(cycles.begin() + offsets[b], cycles.begin() + offsets[b + 1]);
  auto erase_vertex = [](std::vector<int32_t>& c, int32_t w) { c.erase(std::find(c.begin(), c.end(), w)); };
  auto insert_before = [](std::vector<int32_t>& c, int32_t at, int32_t w) {
    c.insert(std::find(c.begin(), c.end(), at), w);
  };
  erase_vertex(cyc[A], v);      // A: ... u v ... -> ... u ...
  erase_vertex(cyc[B], u);      // B: ... v u ... -> ... v ...
  insert_before(cyc[C], u, v);  // C: ... u ... -> ... v u ...
  insert_before(cyc[D], v, u);  // D: ... v ... -> ... u v ...
  offsets.assign(1, 0);
  cycles.clear();
  for (const auto& c : cyc) {
    cycles.insert(cycles.end(), c.begin(), c.end());
    offsets.push_back(static_cast<int32_t>(cycles.size()));
  }
  std::vector<double> x = f.x, y = f.y;
  const Vec2 c = f.chord(h), mid = f.pos(u) + 0.5 * c;
  const Vec2 left{-c.y * 0.5, c.x * 0.5};  // half the film, turned to A's side
  x[u] = mid.x + left.x;
  y[u] = mid.y + left.y;
  x[v] = mid.x - left.x;
  y[v] = mid.y - left.y;
  Froth g = build_froth(f.box, x, y, offsets, cycles);
  g.gas = f.gas;
  return g;
}

// A hexagonal froth with film e shrunk to length 1 and the two walls of its left bubble that
// flank it bent into that bubble by x = kappa d / 2 = s each.
inline Froth converging_walls(double s, int32_t e) {
  Froth f = hex_froth_of(16);
  const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
  const Vec2 c = f.chord(2 * e), mid = f.pos(u) + 0.5 * c;
  const Vec2 half = (0.5 / norm(c)) * c;
  const Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
  f.x[u] = pu.x;
  f.y[u] = pu.y;
  f.x[v] = pv.x;
  f.y[v] = pv.y;
  const int32_t b = f.he_bubble[2 * e];
  int32_t prev = f.bubble_he[b];
  while (f.he_next[prev] != 2 * e) prev = f.he_next[prev];
  for (int32_t h : {prev, f.he_next[2 * e]}) {
    const double k = -2.0 * s / norm(f.chord(h));  // bulging to the left of h: into b
    f.kappa[h >> 1] = (h & 1) ? -k : k;
  }
  fill_gas(f, 1.0);
  return f;
}

}  // namespace froth::test
