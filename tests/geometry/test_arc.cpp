// Film arc geometry (MODEL.md §2): exact straight films, series without cancellation, the
// semicircle limit, and agreement with independent long-double formulas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "geometry/arc.hpp"

using namespace froth;

TEST(Arc, StraightFilmIsExact) {
  const Vec2 c{3.0, 4.0};
  const ArcGeometry g = arc_geometry(c, 0.0);
  EXPECT_EQ(g.d, 5.0);
  EXPECT_EQ(g.s, 5.0);
  EXPECT_EQ(g.S, 0.0);
  EXPECT_EQ(g.h, 0.0);
  EXPECT_EQ(g.ta.x, 0.6);
  EXPECT_EQ(g.ta.y, 0.8);
  EXPECT_EQ(g.tb.x, -0.6);
  EXPECT_EQ(g.tb.y, -0.8);
}

// Reference values in long double from the closed forms (no series).
static void reference(long double d, long double kappa, long double& s, long double& S) {
  const long double alpha = std::asin(kappa * d / 2);
  s = d * alpha / std::sin(alpha);
  S = (alpha - std::sin(alpha) * std::cos(alpha)) / (kappa * kappa);
}

TEST(Arc, MatchesClosedFormsAcrossCurvatures) {
  // From kappa d / 2 = 1e-3 (where the closed form in long double is still accurate to
  // ~1e-13 relative) to the semicircle: relative error 1e-13 covers double round-off of
  // asin/sin/cos and the 1e-19 / x^2 cancellation of the long-double reference.
  const double d = 2.5;
  for (double x = 1e-3; x <= 1.0; x *= 1.37) {
    for (double sign : {1.0, -1.0}) {
      const double kappa = sign * 2.0 * x / d;
      const ArcGeometry g = arc_geometry({d, 0.0}, kappa);
      long double s, S;
      reference(d, kappa, s, S);
      EXPECT_NEAR(g.s, static_cast<double>(s), 1e-13 * g.s) << x;
      EXPECT_NEAR(g.S, static_cast<double>(S), 1e-12 * std::fabs(g.S)) << x;
      EXPECT_EQ(std::signbit(g.S), std::signbit(kappa));
    }
  }
}

TEST(Arc, SmallCurvatureLimits) {
  // S -> kappa d^3 / 12 and s -> d (1 + (kappa d)^2 / 24) with relative corrections of order
  // (kappa d)^2: at kappa d = 2e-8 they are far below round-off, so agreement is to 1e-15.
  const double d = 1.7;
  for (double kd : {2e-8, 2e-12, 2e-300}) {
    const double kappa = kd / d;
    const ArcGeometry g = arc_geometry({0.0, d}, kappa);
    EXPECT_NEAR(g.S, kappa * d * d * d / 12.0, 1e-15 * std::fabs(kappa * d * d * d / 12.0));
    EXPECT_NEAR(g.s, d, 1e-15 * d);
    EXPECT_NEAR(g.h, kappa * d * d / 8.0, 1e-15 * std::fabs(kappa * d * d / 8.0));
  }
}

namespace {

// The two ratios in long double (64-bit mantissa, 2^11 times finer than double): the power
// series summed to convergence below u = 1/2, the closed forms above (no cancellation there).
ArcRatios reference_ratios(long double x) {
  const long double u = x * x;
  if (u < 0.5L) {
    long double c = 1.0L, pu = 1.0L, length = 0.0L, area = 0.0L;
    for (int n = 0; n < 200; ++n) {
      length += c * pu / (2 * n + 1);
      area += 2.0L * c * pu / (2 * n + 3);
      c *= (2.0L * n + 1.0L) / (2.0L * n + 2.0L);  // C(2n, n) / 4^n
      pu *= u;
    }
    return {static_cast<double>(length), static_cast<double>(area)};
  }
  const long double alpha = std::asin(x), cosa = std::sqrt(1.0L - u);
  return {static_cast<double>(alpha / x), static_cast<double>((alpha - x * cosa) / (u * x))};
}

}  // namespace

TEST(Arc, RatiosMatchLongDoubleAcrossTheRange) {
  // Series (u <= 0.15): positive coefficients and u >= 0, so no cancellation; each of the ~10
  // roundings on Estrin's chain costs at most half an ulp: 10 eps / 2 ~ 1.1e-15 relative.
  // Closed forms (u > 0.15): asin and sqrt within an ulp, amplified at most 10x by the
  // cancellation in alpha - x cos(alpha) at the switch: 1e-14 for the area, 1e-15 for length.
  const double eps = std::numeric_limits<double>::epsilon();
  const double xs = std::sqrt(kArcSeriesU);
  std::vector<double> xs_tested = {0.0, 1e-300, 1e-8, 1e-4, std::nextafter(xs, 0.0), xs,
                                   std::nextafter(xs, 1.0), 0.999, 1.0};
  for (int i = 1; i < 2000; ++i) xs_tested.push_back(i / 2000.0);
  double worst_series = 0.0, worst_closed_area = 0.0, worst_closed_length = 0.0;
  for (double x0 : xs_tested)
    for (double x : {x0, -x0}) {
      const ArcRatios got = arc_ratios(x), want = reference_ratios(x);
      const double el = std::fabs(got.length - want.length) / want.length;
      const double ea = std::fabs(got.area - want.area) / want.area;
      if (x * x <= kArcSeriesU) {
        worst_series = std::max({worst_series, el, ea});
      } else {
        worst_closed_length = std::max(worst_closed_length, el);
        worst_closed_area = std::max(worst_closed_area, ea);
      }
    }
  EXPECT_LE(worst_series, 5.0 * eps);
  EXPECT_LE(worst_closed_length, 1e-15);
  EXPECT_LE(worst_closed_area, 1e-14);
  // Exact at a straight film.
  EXPECT_EQ(arc_ratios(0.0).length, 1.0);
  EXPECT_EQ(arc_ratios(0.0).area, 2.0 / 3.0);
  // The semicircle: alpha = pi/2, cos = 0.
  EXPECT_NEAR(arc_ratios(1.0).length, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(arc_ratios(1.0).area, std::numbers::pi / 2, 1e-15);
  std::printf("arc ratios, worst relative error: series %.2g, closed form length %.2g, area %.2g\n",
              worst_series, worst_closed_length, worst_closed_area);
}

TEST(Arc, SemicircleLimit) {
  const double d = 2.0, kappa = 2.0 / d;  // kappa d / 2 = 1: a half circle of radius 1
  bool beyond = true;
  const ArcGeometry g = arc_geometry({d, 0.0}, kappa, &beyond);
  EXPECT_FALSE(beyond);
  EXPECT_NEAR(g.s, std::numbers::pi, 1e-15);
  EXPECT_NEAR(g.S, std::numbers::pi / 2.0, 1e-15);
  EXPECT_NEAR(g.h, 1.0, 1e-15);
  // Tangents perpendicular to the chord, both pointing to the right of it (bulge side).
  EXPECT_NEAR(g.ta.x, 0.0, 1e-15);
  EXPECT_NEAR(g.ta.y, -1.0, 1e-15);
  EXPECT_NEAR(g.tb.y, -1.0, 1e-15);
  arc_geometry({d, 0.0}, kappa * (1.0 + 1e-12), &beyond);
  EXPECT_TRUE(beyond);
}

TEST(Arc, TangentsAndPointsFollowTheCircle) {
  const Vec2 c{1.0, 2.0};
  for (double x : {-0.9, -0.3, 1e-6, 0.5, 0.99}) {
    const double kappa = 2.0 * x / norm(c);
    const ArcGeometry g = arc_geometry(c, kappa);
    // The far end of the arc is the chord; its middle is the sagitta off the chord's middle.
    const Vec2 end = arc_point(g, g.s), mid = arc_point(g, 0.5 * g.s);
    EXPECT_NEAR(end.x, c.x, 1e-14);
    EXPECT_NEAR(end.y, c.y, 1e-14);
    EXPECT_NEAR(mid.x, 0.5 * c.x + g.h * g.n.x, 1e-14);
    EXPECT_NEAR(mid.y, 0.5 * c.y + g.h * g.n.y, 1e-14);
    // Unit tangents, mirror images about the chord's normal.
    EXPECT_NEAR(norm(g.ta), 1.0, 1e-15);
    EXPECT_NEAR(dot(g.ta, g.u), -dot(g.tb, g.u), 1e-15);
    EXPECT_NEAR(dot(g.ta, g.n), dot(g.tb, g.n), 1e-15);
    // kappa > 0 bulges to the right: the midpoint is on the side of n.
    EXPECT_EQ(dot(mid - 0.5 * c, g.n) > 0, kappa > 0);
  }
}

TEST(Arc, SubdivisionMeetsTolerance) {
  const ArcGeometry g = arc_geometry({10.0, 0.0}, 0.15);
  const double tol = 1e-3;
  const int m = arc_pieces(g, tol);
  const double beta = std::fabs(g.alpha) / m;  // half-turn of each piece
  EXPECT_LE((1.0 - std::cos(beta)) / 0.15, tol);
  EXPECT_EQ(arc_pieces(arc_geometry({10.0, 0.0}, 0.0), tol), 1);
}
