// The periodic box (geometry/box.hpp): minimum images, wrapping, the images' integer shifts,
// and the exact period cells and crossings the arrangements use.
#include <gtest/gtest.h>

#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "geometry/box.hpp"
#include "support.hpp"

namespace froth {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1p-53);
}

// Untilted and sheared boxes (MODEL.md §8), up to the reduced limit |tilt| = Lx/2 both ways.
std::vector<Box> boxes() {
  std::vector<Box> out;
  for (const Box base : {Box{10.0, 10.0}, Box{7.0, 13.0}, Box{13.0, 7.0}})
    for (double t : {0.0, 0.3, 0.5, -0.5, -0.17}) out.push_back(Box{base.Lx, base.Ly, t * base.Lx});
  return out;
}

TEST(Box, MinImageIsTheShortestOfTheNeighbouringImages) {
  // Brute force over the images: min_image is the shortest of them (to round-off of the
  // subtraction: 1e-12 of the box), at every reduced tilt; untilted, its components are
  // within half a period.
  std::mt19937_64 rng(1);
  for (const Box& box : boxes()) {
    for (int i = 0; i < 2000; ++i) {
      const Vec2 d{uniform(rng, -3 * box.Lx, 3 * box.Lx), uniform(rng, -3 * box.Ly, 3 * box.Ly)};
      const Vec2 m = box.min_image(d);
      EXPECT_NEAR(norm(m), test::shortest_image(box, d, 5), 1e-12 * box.scale()) << box.tilt;
      // m is an image of d: their difference is a lattice vector.
      int kx, ky;
      box.image_shift(d, kx, ky);
      const Vec2 s = d + box.image_offset(kx, ky);
      EXPECT_NEAR(s.x, m.x, 1e-12 * box.scale());
      EXPECT_NEAR(s.y, m.y, 1e-12 * box.scale());
      if (box.tilt == 0.0) {
        EXPECT_LE(std::fabs(m.x), 0.5 * box.Lx);
        EXPECT_LE(std::fabs(m.y), 0.5 * box.Ly);
      }
    }
  }
}

TEST(Box, LatticeReductionKeepsTheLatticeAndEveryImage) {
  // a2 -> a2 - a1 past Lx/2: the same lattice, so a displacement's minimum image is the same
  // vector (to round-off), and the strain sets the reduced tilt.
  std::mt19937_64 rng(5);
  Box box{7.0, 13.0};
  box.set_strain(0.5 * box.Lx / box.Ly + 1e-3);
  EXPECT_TRUE(box.is_reduced());
  EXPECT_NEAR(box.tilt, 1e-3 * box.Ly - 0.5 * box.Lx, 1e-12);
  const Box unreduced{box.Lx, box.Ly, box.tilt + box.Lx};
  for (int i = 0; i < 1000; ++i) {
    const Vec2 d{uniform(rng, -2 * box.Lx, 2 * box.Lx), uniform(rng, -2 * box.Ly, 2 * box.Ly)};
    const Vec2 m = box.min_image(d);
    EXPECT_NEAR(norm(m), test::shortest_image(unreduced, d, 5), 1e-12 * box.scale());
  }
  for (double strain : {0.0, 0.25, 1.0, 2.0 / std::sqrt(3.0), 5.0, -3.3}) {
    box.set_strain(strain);
    EXPECT_TRUE(box.is_reduced()) << strain;
    const double k = (strain * box.Ly - box.tilt) / box.Lx;  // a whole number of periods
    EXPECT_NEAR(k, std::nearbyint(k), 1e-12) << strain;
  }
}

TEST(Box, TheInBoxFormAndTheIntegerShiftGiveTheSameImage) {
  // Displacements between positions inside the box: the comparison form, the rounding form
  // and the integer shift agree bit for bit.
  // Sheared, the in-box form holds for what it is for: displacements shorter than half the
  // shorter period (films); the integer shift gives the same image to round-off.
  std::mt19937_64 rng(2);
  for (const Box& box : boxes()) {
    const double half = 0.5 * std::min(box.Lx, box.Ly);
    for (int i = 0; i < 5000; ++i) {
      const Vec2 a = box.wrap({uniform(rng, 0, box.Lx), uniform(rng, 0, box.Ly)});
      const Vec2 b = box.wrap({uniform(rng, 0, box.Lx), uniform(rng, 0, box.Ly)});
      const Vec2 d = b - a, m = box.min_image(d), c = box.min_image_in_box(d);
      if (std::fabs(std::fabs(m.x) - 0.5 * box.Lx) < 1e-9 || std::fabs(std::fabs(m.y) - 0.5 * box.Ly) < 1e-9)
        continue;  // exactly half a period: two images of one length
      if (box.tilt != 0.0 && norm(m) >= half) continue;
      EXPECT_EQ(c.x, m.x);
      EXPECT_EQ(c.y, m.y);
      int kx, ky;
      box.image_shift(d, kx, ky);
      const Vec2 s = d + box.image_offset(kx, ky);
      if (box.tilt == 0.0) {
        EXPECT_EQ(s.x, m.x);
        EXPECT_EQ(s.y, m.y);
      } else {
        EXPECT_NEAR(s.x, m.x, 1e-12 * box.scale());
        EXPECT_NEAR(s.y, m.y, 1e-12 * box.scale());
      }
      EXPECT_TRUE(box.is_unambiguous_image(m));
    }
    EXPECT_FALSE(box.is_unambiguous_image({0.5 * box.Lx, 0.0}));
    if (box.tilt == 0.0) {
      EXPECT_FALSE(box.is_unambiguous_image({0.0, -0.5 * box.Ly}));
    }
  }
}

TEST(Box, WrapPutsEveryPositionInsideTheBox) {
 for (const Box& box : boxes()) {
  std::mt19937_64 rng(3);
  std::vector<Vec2> cases = {{-0.0, 0.0}, {7.0, 13.0}, {-1e-17, -1e-17}, {std::nextafter(7.0, 0.0), 0.0},
                             {-7.0, 26.0}, {1e6 + 0.25, -1e6 - 0.5}};
  for (int i = 0; i < 1000; ++i) cases.push_back({uniform(rng, -1e3, 1e3), uniform(rng, -1e3, 1e3)});
  for (const Vec2 p : cases) {
    const Vec2 w = box.wrap(p);
    EXPECT_TRUE(box.contains(w)) << p.x << ", " << p.y;
    // The same point modulo the periods, to the rounding of the subtraction.
    const Vec2 back = box.min_image(w - p);
    EXPECT_LE(norm(back), 1e-15 * (std::fabs(p.x) + std::fabs(p.y) + box.scale()));
  }
  EXPECT_FALSE(box.contains({box.Lx, 1.0}));
  EXPECT_FALSE(box.contains({1.0, -1e-300}));
  EXPECT_FALSE(box.contains({NAN, 1.0}));
  EXPECT_TRUE(box.contains({0.0, 0.0}));
 }
}

TEST(Box, PeriodCellsAndCrossingsAreExact) {
  // In exact rationals: the cell of a point holds it, and the crossings of a segment are
  // exactly the parameters where it meets a period line; between two crossings the segment
  // stays in one cell.
  using Q = CGAL::Exact_rational;
  auto to_double = [](const Q& v) { return CGAL::to_double(v); };
  for (const Box& box : boxes()) {
  const Q Lx(box.Lx), Ly(box.Ly), tilt(box.tilt);
  std::mt19937_64 rng(4);
  for (int i = 0; i < 300; ++i) {
    const Q px(uniform(rng, -10, 20)), py(uniform(rng, -15, 30)), qx(uniform(rng, -10, 20)), qy(uniform(rng, -15, 30));
    long kx, ky;
    box.cell(px, py, to_double, kx, ky);
    EXPECT_TRUE(Ly * Q(ky) <= py && py < Ly * Q(ky + 1));
    const Q sx = px - tilt * Q(ky);  // the point moved into its row's image of the box
    EXPECT_TRUE(Lx * Q(kx) <= sx && sx < Lx * Q(kx + 1));
    std::vector<Q> ts{Q(0), Q(1)};
    box.period_crossings(px, py, qx, qy, to_double, ts);
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    for (size_t k = 1; k + 1 < ts.size(); ++k) {  // each inner parameter is on a period line
      const Q x(px + ts[k] * (qx - px)), y(py + ts[k] * (qy - py));
      long cx, cy;
      box.cell(x, y, to_double, cx, cy);
      EXPECT_TRUE(x - tilt * Q(cy) == Lx * Q(cx) || y == Ly * Q(cy));
    }
    for (size_t k = 0; k + 1 < ts.size(); ++k) {  // pieces: both ends' midpoints in one cell
      const Q a((3 * ts[k] + ts[k + 1]) / 4), b((ts[k] + 3 * ts[k + 1]) / 4);
      const Q ax_(px + a * (qx - px)), ay_(py + a * (qy - py)), bx_(px + b * (qx - px)), by_(py + b * (qy - py));
      long ax, ay, bx, by;
      box.cell(ax_, ay_, to_double, ax, ay);
      box.cell(bx_, by_, to_double, bx, by);
      EXPECT_EQ(ax, bx);
      EXPECT_EQ(ay, by);
    }
  }
  }
}

}  // namespace
}  // namespace froth
