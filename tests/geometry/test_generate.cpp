// Generation: random periodic Voronoi froths, Lloyd relaxation, hexagonal froths, and the
// degenerate inputs that must give a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/errors.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;
using froth::test::random_froth;

namespace {

std::string problems(const ValidationReport& r) {
  std::string s;
  for (const Problem& p : r.problems) s += p.kind + ": " + p.message + "\n";
  return s;
}

double area_sum_error(const Froth& f) {
  double total = 0.0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) total += bubble_area(f, b);
  return std::fabs(total - f.box.area()) / f.box.area();
}

}  // namespace

TEST(Generate, RandomFrothsAreValidForManySeedsAndSizes) {
  for (int64_t n : {20, 37, 100, 500, 2000}) {
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      const Froth f = random_froth(n, seed);
      const ValidationReport r = validate(f);
      ASSERT_TRUE(r.valid()) << "n=" << n << " seed=" << seed << "\n" << problems(r);
      EXPECT_EQ(f.num_bubbles(), n);
      EXPECT_EQ(f.num_vertices(), 2 * n);  // three-fold vertices on a torus: V = 2F, E = 3F
      EXPECT_EQ(f.num_films(), 3 * n);
      // Round-off of a sum of n areas, each from O(10) products of O(L) coordinates.
      EXPECT_LT(area_sum_error(f), 1e-12);
    }
  }
}

TEST(Generate, LargeRandomFrothsAreValid) {
  for (int64_t n : {10'000, 100'000}) {
    const Froth f = random_froth(n, 7);
    const ValidationReport r = validate(f);
    ASSERT_TRUE(r.valid()) << problems(r);
    const FrothStats s = froth_stats(f);
    EXPECT_NEAR(s.mean_sides, 6.0, 1e-12);
    // Poisson-Voronoi: mu2 = 1.781 and E/E_hex = 2 / sqrt(2 sqrt 3) = 1.0746 (mean perimeter
    // 4 sqrt(<A>)). With 1e4 cells the sampling error of mu2 is about 0.03, of E/E_hex 0.002.
    EXPECT_NEAR(s.mu2, 1.781, 0.1);
    EXPECT_NEAR(s.energy_ratio, 2.0 / std::sqrt(2.0 * std::sqrt(3.0)), 0.006);
    EXPECT_LT(area_sum_error(f), 1e-12);
  }
}

TEST(Generate, DeterministicForASeed) {
  const Froth a = random_froth(300, 42), b = random_froth(300, 42), c = random_froth(300, 43);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.he_next, b.he_next);
  EXPECT_EQ(a.he_origin, b.he_origin);
  EXPECT_EQ(a.gas, b.gas);
  EXPECT_NE(a.x, c.x);
}

TEST(Generate, GasIsPressureTimesArea) {
  GenerateParams p;
  p.bubbles = 200;
  p.pressure = 2.5;
  const Froth f = generate_froth(p);
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    EXPECT_DOUBLE_EQ(f.gas[b] / bubble_area(f, b), 2.5);
}

TEST(Generate, HexagonalFrothIsRegularAndBalanced) {
  for (int64_t n : {12, 48, 100, 10'000}) {
    GenerateParams p;
    p.bubbles = n;
    p.lattice = Lattice::Hex;
    const Froth f = generate_froth(p);
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    const FrothStats s = froth_stats(f);
    ASSERT_EQ(s.p.size(), 1u);
    EXPECT_EQ(s.p.begin()->first, 6);
    EXPECT_EQ(s.mu2, 0.0);
    // E / E_hex = 1 to round-off: E sums 3n film lengths, a relative error of at most
    // 3n * eps; each area is A0 up to the round-off of the vertex coordinates, eps * L per
    // coordinate times the perimeter O(sqrt(A0)).
    const double eps = std::numeric_limits<double>::epsilon();
    const double L = std::max(f.box.Lx, f.box.Ly), side = std::sqrt(1e3);
    EXPECT_NEAR(s.energy_ratio, 1.0, 3.0 * static_cast<double>(n) * eps);
    for (int32_t b = 0; b < f.num_bubbles(); ++b)
      EXPECT_NEAR(bubble_area(f, b), 1e3, 16.0 * eps * L * side);
    // Forces balanced: the three unit tangents at every vertex sum to zero (120 degrees), to
    // the direction error of chords between coordinates rounded at eps * L: about
    // eps * L / film length per tangent, three tangents, two ends each.
    const double force_tol = 6.0 * eps * L / (side * 0.62);
    double worst = 0.0;
    for (int32_t v = 0; v < f.num_vertices(); ++v) {
      Vec2 sum{0.0, 0.0};
      for (int j = 0; j < 3; ++j) sum = sum + f.arc(f.vertex_he[3 * v + j]).ta;
      worst = std::max(worst, norm(sum));
    }
    EXPECT_LT(worst, force_tol);
  }
}

TEST(Generate, HexShapeFitsTheLattice) {
  int32_t nx, ny;
  hex_shape(10'000, nx, ny);
  EXPECT_EQ(nx * ny, 10'000);
  EXPECT_EQ(ny % 2, 0);
  EXPECT_THROW(hex_shape(7, nx, ny), InputError);
  EXPECT_THROW(hex_shape(10'001, nx, ny), InputError);
}

TEST(Generate, LloydLowersMu2MonotonicallyOnAverage) {
  // Centroidal relaxation orders the froth. Averaged over 12 seeds of 400 bubbles the mean of
  // mu2 falls at every step; the sampling error of each mean (about 0.02) is below the steps
  // measured here for the first iterations, and later steps are checked as non-increasing
  // within that error.
  const int iterations[] = {0, 1, 2, 4, 8};
  double mean[5] = {0, 0, 0, 0, 0};
  const int seeds = 12;
  for (int k = 0; k < 5; ++k)
    for (int s = 1; s <= seeds; ++s)
      mean[k] += froth_stats(random_froth(400, s, iterations[k])).mu2 / seeds;
  for (int k = 1; k < 5; ++k) EXPECT_LT(mean[k], mean[k - 1]) << "after " << iterations[k];
  EXPECT_LT(mean[4], 0.5 * mean[0]);
}

TEST(Generate, CocircularPointsAreRefused) {
  // A square lattice: every Voronoi vertex is four-fold.
  std::vector<Vec2> pts;
  const int m = 8;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) pts.push_back({i + 0.5, j + 0.5});
  try {
    voronoi_froth(m, pts);
    FAIL() << "square lattice accepted";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("cocircular"), std::string::npos) << e.what();
  }
}

TEST(Generate, DuplicatePointsAreRefused) {
  std::vector<Vec2> pts;
  const Froth f = random_froth(100, 3);
  for (int32_t b = 0; b < f.num_bubbles(); ++b) pts.push_back(bubble_centroid(f, b));
  pts.push_back(pts[17]);
  try {
    voronoi_froth(f.box.Lx, pts);
    FAIL() << "duplicate accepted";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos) << e.what();
  }
}

TEST(Generate, TooFewPointsAreRefused) {
  try {
    random_froth(3, 1);
    FAIL() << "three bubbles accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
}

TEST(Generate, SmallRandomFrothsAreValidOrRefusedClearly) {
  // Below about 20 points some seeds cannot tile the torus without a bubble bordering itself;
  // those must be refused, and every froth that is made must be valid.
  int made = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    for (int64_t n : {9, 12, 16}) {
      try {
        const Froth f = random_froth(n, seed);
        ASSERT_TRUE(validate(f).valid()) << n << " " << seed << problems(validate(f));
        ++made;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GT(made, 0);
}

TEST(Generate, BadParametersAreInputErrors) {
  GenerateParams p;
  p.bubbles = 0;
  EXPECT_THROW(generate_froth(p), InputError);
  p.bubbles = 100;
  p.mean_area = -1.0;
  EXPECT_THROW(generate_froth(p), InputError);
  p.mean_area = 1.0;
  p.pressure = 0.0;
  EXPECT_THROW(generate_froth(p), InputError);
  p.pressure = 1.0;
  p.lloyd = -2;
  EXPECT_THROW(generate_froth(p), InputError);
}
