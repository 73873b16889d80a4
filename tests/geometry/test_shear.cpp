// The sheared box and the stress tensor (geometry/shear.hpp, MODEL.md §8): the minimum image
// of every film of sheared random froths by brute force, the lattice reduction, validation and
// the stress's film part against quadrature and its trace against the film energy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/shear.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

TEST(Shear, EveryFilmIsItsNearestImageAtHalfABoxOfTilt) {
  // Random froths sheared affinely in ten steps to tilt Lx/2 (the largest a reduced box has):
  // each film's chord is the shortest of its images (to round-off, 1e-12 of the box), the
  // froth is valid, exact checks included, and the box's area is tiled as before (the sum of
  // the bubbles' areas, to 1e-12).
  for (uint64_t seed : {3u, 17u, 40u}) {
    Froth f = test::random_froth(300, seed);
    const double target = 0.5 * f.box.Lx / f.box.Ly;
    for (int k = 0; k < 10; ++k) shear_affinely(f, target / 10);
    EXPECT_NEAR(f.box.tilt, 0.5 * f.box.Lx, 1e-12 * f.box.Lx);
    for (int32_t e = 0; e < f.num_films(); ++e) {
      const Vec2 raw = f.pos(f.he_origin[2 * e + 1]) - f.pos(f.he_origin[2 * e]);
      EXPECT_NEAR(norm(f.chord(2 * e)), test::shortest_image(f.box, raw, 3), 1e-12 * f.box.scale()) << e;
    }
    const ValidationReport r = validate(f);
    EXPECT_TRUE(r.valid()) << (r.problems.empty() ? "" : r.problems[0].message);
    double total = 0.0;
    for (int32_t b = 0; b < f.num_bubbles(); ++b) total += bubble_area(f, b);
    EXPECT_NEAR(total, f.box.area(), 1e-12 * f.box.area());
  }
}

TEST(Shear, TheLatticeReductionChangesNothingButRoundOff) {
  // Across the reduction at tilt Lx/2 (strain 1/2 for a square box) by a strain of 2e-12:
  // energy, stress and every bubble's area move by what the strain moves them (about 1e-12
  // relative) plus round-off; 1e-10 relative bounds both with room, while a wrong image would
  // move a film by a whole period.
  Froth f = test::random_froth(200, 8);
  test::curve_films(f, 0.2, 3);
  fill_gas(f, 1.0);
  shear_affinely(f, 0.5 * f.box.Lx / f.box.Ly - 1e-12);
  const Froth before = f;
  shear_affinely(f, 2e-12);
  EXPECT_GT(before.box.tilt, 0.0);
  EXPECT_LT(f.box.tilt, 0.0);  // reduced
  const FrothStats a = froth_stats(before), b = froth_stats(f);
  EXPECT_NEAR(a.energy, b.energy, 1e-10 * a.energy);
  const Stress sa = froth_stress(before), sb = froth_stress(f);
  const double scale = sa.film_trace();
  EXPECT_NEAR(sa.film_xx, sb.film_xx, 1e-10 * scale);
  EXPECT_NEAR(sa.film_xy, sb.film_xy, 1e-10 * scale);
  EXPECT_NEAR(sa.film_yy, sb.film_yy, 1e-10 * scale);
  for (int32_t k = 0; k < f.num_bubbles(); ++k)
    EXPECT_NEAR(bubble_area(before, k), bubble_area(f, k), 1e-10 * bubble_area(before, k)) << k;
  EXPECT_TRUE(validate(f).valid());
}

// int t t^T ds along the arc by Simpson's rule over 4000 intervals (the integrand is a smooth
// trigonometric function of arc length: error ~ (s/4000)^4, below 1e-13 relative here).
void quadrature(Vec2 c, double kappa, double& xx, double& xy, double& yy) {
  const ArcGeometry g = arc_geometry(c, kappa);
  const int n = 4000;
  xx = xy = yy = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    // The tangent turns by kappa per length from ta.
    const double l = g.s * i / n, turn = kappa * l;
    const Vec2 t{g.ta.x * std::cos(turn) - g.ta.y * std::sin(turn), g.ta.x * std::sin(turn) + g.ta.y * std::cos(turn)};
    xx += w * t.x * t.x;
    xy += w * t.x * t.y;
    yy += w * t.y * t.y;
  }
  const double h = g.s / n / 3.0;
  xx *= h;
  xy *= h;
  yy *= h;
}

TEST(Stress, TheFilmIntegralIsExactForArcs) {
  // Against quadrature for chords of every direction and curvatures from straight through
  // tiny (the series branch) to almost a semicircle, to 1e-12 of the arc length; its trace is
  // the arc length to round-off.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), len(0.5, 20.0), curl(-0.999, 0.999);
  for (int i = 0; i < 300; ++i) {
    const double d = len(rng), th = angle(rng);
    const Vec2 c{d * std::cos(th), d * std::sin(th)};
    const double x = i < 20 ? 0.0 : i < 60 ? 1e-6 * curl(rng) : curl(rng);  // |kappa| d / 2
    const double kappa = 2.0 * x / d;
    double xx, xy, yy, qx, qxy, qy;
    film_tangent_integral(c, kappa, xx, xy, yy);
    quadrature(c, kappa, qx, qxy, qy);
    const double s = arc_geometry(c, kappa).s;
    EXPECT_NEAR(xx, qx, 1e-12 * s) << i;
    EXPECT_NEAR(xy, qxy, 1e-12 * s) << i;
    EXPECT_NEAR(yy, qy, 1e-12 * s) << i;
    EXPECT_NEAR(xx + yy, s, 2e-15 * s) << i;  // about ten roundings apart
  }
}

TEST(Stress, TheFilmTraceIsTheEnergyOverTheBoxAndARotationRotatesTheTensor) {
  // Film trace = E / A_box to round-off (a sum of arc lengths computed two ways: 1e-13
  // relative over 600 films). A quarter turn of the froth ((x, y) -> (Ly - y, x) in the box
  // Ly x Lx: a proper rotation, so each bubble keeps its counter-clockwise order and each film
  // its curvature) turns the tensor: xx <-> yy, xy -> -xy, the pressure part unchanged.
  Froth f = test::random_froth(200, 5);
  test::curve_films(f, 0.3, 9);
  fill_gas(f, 1.0);
  const Stress s = froth_stress(f);
  EXPECT_NEAR(s.film_trace(), froth_stats(f).energy / f.box.area(), 1e-13 * s.film_trace());
  Froth r = f;
  r.box = Box{f.box.Ly, f.box.Lx};
  for (int32_t v = 0; v < f.num_vertices(); ++v) {
    const Vec2 p = r.box.wrap({f.box.Ly - f.y[v], f.x[v]});
    r.x[v] = p.x;
    r.y[v] = p.y;
  }
  ASSERT_TRUE(validate(r).valid());
  const Stress t = froth_stress(r);
  const double scale = s.film_trace();
  EXPECT_NEAR(t.film_xx, s.film_yy, 1e-13 * scale);
  EXPECT_NEAR(t.film_yy, s.film_xx, 1e-13 * scale);
  EXPECT_NEAR(t.film_xy, -s.film_xy, 1e-13 * scale);
  EXPECT_EQ(t.pressure, s.pressure);
  // A rotation of one film by any angle rotates its integral: R T R^T.
  const Vec2 c{3.0, 1.0};
  const double kappa = 0.2, phi = 0.7;
  double xx, xy, yy, rx, rxy, ry;
  film_tangent_integral(c, kappa, xx, xy, yy);
  const double cs = std::cos(phi), sn = std::sin(phi);
  film_tangent_integral({cs * c.x - sn * c.y, sn * c.x + cs * c.y}, kappa, rx, rxy, ry);
  EXPECT_NEAR(rx, cs * cs * xx - 2 * cs * sn * xy + sn * sn * yy, 1e-13);
  EXPECT_NEAR(rxy, cs * sn * (xx - yy) + (cs * cs - sn * sn) * xy, 1e-13);
  EXPECT_NEAR(ry, sn * sn * xx + 2 * cs * sn * xy + cs * cs * yy, 1e-13);
}

}  // namespace
}  // namespace froth
