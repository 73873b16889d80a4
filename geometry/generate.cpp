#include "geometry/generate.hpp"

#include "geometry/version.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "geometry/errors.hpp"

namespace froth {

std::string lattice_name(Lattice l) { return l == Lattice::Hex ? "hex" : "random"; }

void hex_shape(int64_t bubbles, int32_t& nx, int32_t& ny) {
  // nx >= 3 and ny >= 4 keep every bubble away from its own periodic images (no bubble
  // borders itself) and every film well below half the box, as minimum-image chords need.
  double best = std::numeric_limits<double>::infinity();
  nx = ny = 0;
  for (int64_t r = 4; r * 3 <= bubbles; r += 2) {
    if (bubbles % r != 0) continue;
    const int64_t c = bubbles / r;
    if (c < 3 || c > std::numeric_limits<int32_t>::max()) continue;
    const double aspect =
        std::fabs(std::log(static_cast<double>(c) / (static_cast<double>(r) * std::sqrt(3.0) / 2)));
    if (aspect < best) {
      best = aspect;
      nx = static_cast<int32_t>(c);
      ny = static_cast<int32_t>(r);
    }
  }
  if (nx == 0)
    throw InputError("--lattice hex needs --bubbles = nx * ny with ny even, ny >= 4 and nx >= 3 "
                     "(for example 12, 24, 48, 100, 10000); " +
                     std::to_string(bubbles) + " has no such factorisation");
}

Froth hex_froth(int32_t nx, int32_t ny, double mean_area) {
  if (nx < 3 || ny < 4 || ny % 2 != 0)
    throw GeometryError("hex_froth: need nx >= 3 and an even ny >= 4");
  const double a = std::sqrt(2.0 * mean_area / std::sqrt(3.0));  // centre spacing
  const double R = a / std::sqrt(3.0);                            // circumradius
  const Box box{nx * a, ny * 1.5 * R};
  const int32_t n = nx * ny;
  auto cell = [&](int32_t r, int32_t c) {
    r = ((r % ny) + ny) % ny;
    c = ((c % nx) + nx) % nx;
    return r * nx + c;
  };
  // Two vertices per hexagon: its top corner T = 2 id and its upper-right corner U = 2 id + 1.
  std::vector<double> x(2 * static_cast<size_t>(n)), y(2 * static_cast<size_t>(n));
  std::vector<int32_t> offsets{0}, cycles;
  cycles.reserve(6 * static_cast<size_t>(n));
  for (int32_t r = 0; r < ny; ++r) {
    for (int32_t c = 0; c < nx; ++c) {
      const double cx = (c + 0.5 * (r & 1) + 0.25) * a, cy = (r + 0.5) * 1.5 * R;
      const int32_t id = cell(r, c);
      const Vec2 t = box.wrap({cx, cy + R});
      const Vec2 u = box.wrap({cx + 0.5 * a, cy + 0.5 * R});
      x[2 * id] = t.x;
      y[2 * id] = t.y;
      x[2 * id + 1] = u.x;
      y[2 * id + 1] = u.y;
      const int32_t lower_left = cell(r - 1, c - ((r & 1) ? 0 : 1));
      const int32_t lower_right = cell(r - 1, c + ((r & 1) ? 1 : 0));
      // Corners counter-clockwise from 30 degrees: UR, T, UL, LL, B, LR.
      const int32_t corners[6] = {2 * id + 1,          2 * id,          2 * cell(r, c - 1) + 1,
                                  2 * lower_left,      2 * lower_left + 1, 2 * lower_right};
      cycles.insert(cycles.end(), corners, corners + 6);
      offsets.push_back(static_cast<int32_t>(cycles.size()));
    }
  }
  return build_froth(box, std::move(x), std::move(y), offsets, cycles);
}

namespace {

// Uniform double in [0, 1) from the top 53 bits: the same on every standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

template <class T>
std::string text(T v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Sorts points along a Morton (Z-order) curve on a 2^16 grid, so that bubbles near in space
// are near in memory (a uniform random order would make every pass over the froth jump).
// Stable, hence deterministic.
void spatial_order(std::vector<Vec2>& pts, double L) {
  auto spread = [](uint32_t v) {
    uint64_t x = v;
    x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
    x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
    x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
    x = (x | (x << 2)) & 0x3333333333333333ull;
    x = (x | (x << 1)) & 0x5555555555555555ull;
    return x;
  };
  std::vector<std::pair<uint64_t, Vec2>> keyed(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto qx = static_cast<uint32_t>(std::min(65535.0, pts[i].x / L * 65536.0));
    const auto qy = static_cast<uint32_t>(std::min(65535.0, pts[i].y / L * 65536.0));
    keyed[i] = {spread(qx) | (spread(qy) << 1), pts[i]};
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < pts.size(); ++i) pts[i] = keyed[i].second;
}

}  // namespace

std::vector<Vec2> random_points(int64_t n, double L, uint64_t seed) {
  const Box box{L, L};
  std::mt19937_64 rng(seed);
  std::vector<Vec2> pts(static_cast<size_t>(n));
  for (auto& q : pts) {
    const double qx = L * uniform01(rng);
    const double qy = L * uniform01(rng);
    q = box.wrap({qx, qy});
  }
  spatial_order(pts, L);
  return pts;
}

Froth generate_froth(const GenerateParams& p) {
  if (p.bubbles < 1) throw InputError("--bubbles must be at least 1 (got " + text(p.bubbles) + ")");
  if (p.bubbles > 50'000'000) throw InputError("--bubbles is limited to 5e7");
  // Bounded so that box sides and areas stay far inside double range (1e300 used to get
  // through here and fail in the triangulation, exit 1).
  if (!(p.mean_area >= 1e-100 && p.mean_area <= 1e100))
    throw InputError("--mean-area must be a number between 1e-100 and 1e100 (got " + text(p.mean_area) + ")");
  if (!(p.pressure > 0.0) || !std::isfinite(p.pressure))
    throw InputError("--pressure must be a positive number (got " + text(p.pressure) + ")");
  if (p.lloyd < 0) throw InputError("--lloyd must be >= 0 (got " + text(p.lloyd) + ")");

  Froth f;
  if (p.lattice == Lattice::Hex) {
    int32_t nx = 0, ny = 0;
    hex_shape(p.bubbles, nx, ny);
    f = hex_froth(nx, ny, p.mean_area);
    f.meta["hex_nx"] = text(nx);
    f.meta["hex_ny"] = text(ny);
  } else {
    const int32_t n = static_cast<int32_t>(p.bubbles);
    const double L = std::sqrt(static_cast<double>(n) * p.mean_area);
    std::vector<Vec2> pts = random_points(n, L, p.seed);
    try {
      f = voronoi_froth(L, pts);
      for (int it = 0; it < p.lloyd; ++it) {
        for (int32_t b = 0; b < n; ++b) pts[b] = bubble_centroid(f, b);
        f = voronoi_froth(L, pts);
      }
    } catch (const GeometryError& e) {
      throw InputError(std::string("cannot make a random froth of ") + text(n) +
                       " bubbles: " + e.what());
    }
  }
  fill_gas(f, p.pressure);
  f.meta["generator"] = "froth generate";
  f.meta["froth_version"] = version_text();
  f.meta["bubbles"] = text(p.bubbles);
  f.meta["mean_area"] = text(p.mean_area);
  f.meta["seed"] = text(p.seed);
  f.meta["pressure"] = text(p.pressure);
  f.meta["lloyd"] = text(p.lloyd);
  f.meta["lattice"] = lattice_name(p.lattice);
  return f;
}

}  // namespace froth
