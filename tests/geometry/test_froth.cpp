// The half-edge network (geometry/froth.hpp): built from bubble boundaries it is the froth
// they describe, its areas fill the box, its arrays stay in step, and its topology stamp
// changes with every copy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/errors.hpp"
#include "geometry/froth.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

TEST(Froth, RebuiltFromItsBoundariesItIsTheSameFroth) {
  const Froth f = test::random_froth(200, 5);
  std::vector<int32_t> offsets, cycles;
  test::bubble_cycles(f, offsets, cycles);
  Froth g = build_froth(f.box, f.x, f.y, offsets, cycles);
  EXPECT_TRUE(std::all_of(g.gas.begin(), g.gas.end(), [](double n) { return n == 0.0; }));  // no gas yet
  g.gas = f.gas;
  ASSERT_TRUE(validate(g).valid());
  ASSERT_EQ(g.num_bubbles(), f.num_bubbles());
  EXPECT_EQ(g.num_films(), f.num_films());
  EXPECT_EQ(g.num_vertices(), f.num_vertices());
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    EXPECT_EQ(g.sides(b), f.sides(b));
    EXPECT_DOUBLE_EQ(bubble_area(g, b), bubble_area(f, b));
  }
  EXPECT_TRUE(sizes_in_step(g));
}

TEST(Froth, AreasFillTheBoxToRoundOff) {
  // Straight and curved films: every segment is added to one bubble and taken from the other,
  // so the areas sum to the box area to the round-off of the sums (1e-12 relative).
  Froth f = test::random_froth(300, 6);
  test::curve_films(f, 0.3, 6);
  double total = 0.0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    const double A = bubble_area(f, b);
    EXPECT_GT(A, 0.0);
    total += A;
  }
  EXPECT_NEAR(total, f.box.area(), 1e-12 * f.box.area());
  // The centroid of every bubble is inside the box.
  for (int32_t b = 0; b < f.num_bubbles(); ++b) EXPECT_TRUE(f.box.contains(bubble_centroid(f, b)));
}

TEST(Froth, ArraysOutOfStepAreSeen) {
  Froth f = test::hex_froth_of(16);
  EXPECT_TRUE(sizes_in_step(f));
  f.film_fresh_until.pop_back();
  EXPECT_FALSE(sizes_in_step(f));
  f = test::hex_froth_of(16);
  f.vertex_he.push_back(0);
  EXPECT_FALSE(sizes_in_step(f));
}

TEST(Froth, EveryCopyHasAFreshTopologyStamp) {
  const Froth f = test::hex_froth_of(16);
  Froth g = f;
  EXPECT_NE(g.topology.value(), f.topology.value());
  const uint64_t before = g.topology.value();
  g.topology.renew();
  EXPECT_NE(g.topology.value(), before);
}

TEST(Froth, BoundariesThatDoNotMakeAFrothAreRefused) {
  const Froth f = test::hex_froth_of(16);
  std::vector<int32_t> offsets, cycles;
  test::bubble_cycles(f, offsets, cycles);
  std::swap(cycles[0], cycles[1]);  // the first bubble's boundary out of order
  EXPECT_THROW(build_froth(f.box, f.x, f.y, offsets, cycles), GeometryError);
}

}  // namespace
}  // namespace froth
