// Observables by side number (analysis/structure.hpp) on froths with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "analysis/structure.hpp"
#include "dynamics/integrate/euler.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/rates.hpp"
#include "geometry/generate.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

constexpr double kPi = std::numbers::pi;

RateView view(const Rates& r) { return {r.vx.data(), r.vy.data(), r.dkappa.data(), r.dgas.data()}; }

const SideClass* of(const Structure& s, int n) {
  for (const SideClass& c : s.classes)
    if (c.n == n) return &c;
  return nullptr;
}

TEST(Structure, CornerAnglesOfACurvedFilmInAHexagonalFroth) {
  // In a regular hexagonal froth every corner is 2 pi / 3. Curving one film so that its
  // tangents turn by alpha at both ends (kappa = 2 sin(alpha) / d, bulging to the right,
  // arc.hpp) opens the two corners of its left bubble by alpha and closes the two of its
  // right bubble by alpha; every other corner stays. Round-off of atan2 on O(1) values: 1e-12.
  Froth f = test::hex_froth_of(48);
  const int32_t e = 40;
  const double alpha = 0.2;
  f.kappa[e] = 2.0 * std::sin(alpha) / norm(f.chord(2 * e));
  ASSERT_TRUE(validate(f).valid());
  for (int32_t h = 0; h < f.num_halfedges(); ++h) {
    double expect = 2.0 * kPi / 3.0;
    const int32_t in = [&] {
      for (int32_t g = 0; g < f.num_halfedges(); ++g)
        if (f.he_next[g] == h) return g;
      return -1;
    }();
    if (h == 2 * e || in == 2 * e) expect += alpha;          // left bubble's two corners
    if (h == 2 * e + 1 || in == 2 * e + 1) expect -= alpha;  // right bubble's two corners
    EXPECT_NEAR(corner_angle(f, h), expect, 1e-12) << "half-edge " << h;
  }
}

TEST(Structure, CountsLewisAndAboavAfterOneT1) {
  // A T1 in a 48-bubble hexagonal froth: the film's two bubbles become pentagons, the two at
  // its ends heptagons. By hand: a pentagon's neighbours are both heptagons and three
  // hexagons, m(5) = (7 + 7 + 3 * 6) / 5 = 6.4; a heptagon's are both pentagons, the other
  // heptagon and four hexagons, m(7) = (5 + 5 + 7 + 4 * 6) / 7 = 41 / 7.
  Froth f = test::hex_froth_of(48);
  const int32_t e = 40;
  const int32_t A = f.he_bubble[2 * e];
  TopologyEngine topo(ModelParams{});
  std::vector<TopoEvent> ev;
  std::string why;
  // Squeeze the film and force the T1 through a contact (it must change the topology).
  const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
  const Vec2 mid = f.pos(u) + 0.5 * f.chord(2 * e), half = (0.0025 / norm(f.chord(2 * e))) * f.chord(2 * e);
  const Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
  f.x[u] = pu.x, f.y[u] = pu.y, f.x[v] = pv.x, f.y[v] = pv.y;
  // The walls flanking e in its left bubble A: the films before and after 2e around A.
  int32_t before = 2 * e;
  while (f.he_next[before] != 2 * e) before = f.he_next[before];
  const std::array<int32_t, 2> w = {before >> 1, f.he_next[2 * e] >> 1};
  (void)A;
  ASSERT_TRUE(topo.t1(f, e, 0.1, ev, why, &w)) << why;
  ASSERT_TRUE(validate(f).valid());
  Rates r;
  r.resize(f);  // zero rates: only the counts are asked for here
  const Structure s = measure_structure(f, view(r), 1.0, 0.2, 0.01);
  ASSERT_EQ(s.classes.size(), 3u);
  EXPECT_EQ(of(s, 5)->count, 2);
  EXPECT_EQ(of(s, 6)->count, 44);
  EXPECT_EQ(of(s, 7)->count, 2);
  EXPECT_DOUBLE_EQ(of(s, 5)->p, 2.0 / 48);
  EXPECT_NEAR(of(s, 5)->aboav_m, 6.4, 1e-14);
  EXPECT_NEAR(of(s, 7)->aboav_m, 41.0 / 7.0, 1e-14);
  // Lewis: every class's area share adds up to the box (sum p(n) <A_n>/<A> = 1).
  double sum = 0.0;
  for (const SideClass& c : s.classes) sum += c.p * c.area_ratio;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.ell2, 0.01 * std::sqrt(f.box.area() / 48));
}

TEST(Structure, AreaRateIsTheDerivativeOfTheArea) {
  // dA_b/dt from the rates against a central difference of the areas along the same rates:
  // the difference quotient's error is O(h^2) ~ 1e-12 of the rate scale at h = 1e-6 (plus
  // round-off of the areas, ~1e-13 * A / h ~ 1e-4 absolute for A ~ 1e3: the tolerance).
  Froth f = test::random_froth(200, 9, 1);
  test::curve_films(f, 0.05, 3);
  fill_gas(f, 1.0);
  ModelParams m;
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  const double h = 1e-6;
  auto moved = [&](double dt) {
    Froth g = f;
    for (int32_t v = 0; v < g.num_vertices(); ++v) {
      const Vec2 p = g.box.wrap({g.x[v] + dt * r.vx[v], g.y[v] + dt * r.vy[v]});
      g.x[v] = p.x;
      g.y[v] = p.y;
    }
    for (int32_t e = 0; e < g.num_films(); ++e) g.kappa[e] += dt * r.dkappa[e];
    return g;
  };
  const Froth plus = moved(h), minus = moved(-h);
  double worst = 0.0, scale = 0.0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    const double fd = (bubble_area(plus, b) - bubble_area(minus, b)) / (2 * h);
    const double exact = area_rate(f, view(r), b);
    worst = std::max(worst, std::fabs(fd - exact));
    scale = std::max(scale, std::fabs(exact));
  }
  EXPECT_GT(scale, 1.0);  // the froth is far from rest: the check has something to check
  EXPECT_LT(worst, 2e-4);
}

TEST(Structure, GasRatesObeyTheTurningAngleIdentityAtLaplaceCurvatures) {
  // Vertices held (gamma = 0) and gas fixed (D = 0), curvatures relax to their Laplace values
  // at rate Gamma sigma = 0.5: after t = 60 they are there to e^-30 of the initial offset. The
  // gas rates evaluated then with D = 0.2 obey, bubble by bubble and so per side number,
  // dN_b/dt = D sigma [(pi/3)(n - 6) - sum of the corner deviations of b]: equal to round-off
  // (1e-9 of D sigma pi / 3 ~ 0.2), while von Neumann's value differs by the angle term.
  Froth f = test::random_froth(300, 21);
  fill_gas(f, 1.0);
  // Pressures a little apart, so that the Laplace curvatures stay far below a semicircle.
  for (int32_t b = 0; b < f.num_bubbles(); ++b) f.gas[b] *= 1.0 + 0.002 * std::sin(1.7 * b);
  ModelParams relax;
  relax.gamma = 0.0;
  relax.D = 0.0;
  RateEvaluator eval(relax);
  Rates r;
  ForwardEuler euler;
  for (int k = 0; k < 6000; ++k) {
    eval.evaluate(f, r);
    euler.advance(f, r, eval, 0.01);
  }
  ModelParams m;  // D = 0.2, sigma = 1
  RateEvaluator at(m);
  at.evaluate(f, r);
  double worst = 0.0, angle_term = 0.0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    const int n = f.sides(b);
    double dev = 0.0;
    int32_t h = f.bubble_he[b];
    do {
      dev += corner_angle(f, h) - 2.0 * kPi / 3.0;
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    const double predicted = m.D * m.sigma * ((kPi / 3.0) * (n - 6) - dev);
    worst = std::max(worst, std::fabs(r.dgas[b] - predicted));
    angle_term = std::max(angle_term, std::fabs(m.D * m.sigma * dev));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(angle_term, 1e-3);  // Voronoi corners are far from 120 degrees: the term matters
  const Structure s = measure_structure(f, view(r), m.sigma, m.D, m.rc);
  for (const SideClass& c : s.classes) {
    EXPECT_NEAR(c.dndt, c.dndt_angle, 1e-9) << c.n;
    EXPECT_DOUBLE_EQ(c.dndt_von_neumann, m.D * m.sigma * (kPi / 3.0) * (c.n - 6));
    // Bubble by bubble: the angle-corrected law holds for each (the same 1e-9), von Neumann's
    // misses each by its angle term.
    EXPECT_LT(c.dndt_angle_rms, 1e-9) << c.n;
    EXPECT_GT(c.dndt_von_neumann_rms, 1e-4) << c.n;
  }
}

TEST(Structure, ByBubbleInParallelSummedInBubbleOrder) {
  // measure_structure works per bubble in parallel and sums by side number on one thread, in
  // bubble and corner order: the same bits on one thread and two, and the bits of sums taken
  // bubble by bubble, corner by corner, as written here.
  Froth f = test::random_froth(3000, 23);
  fill_gas(f, 1.0);
  ModelParams m;
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  ForwardEuler euler;
  euler.advance(f, r, eval, 0.01);  // curved films, moving vertices
  eval.evaluate(f, r);
  test::ThreadCountGuard threads(1);
  const Structure one = measure_structure(f, view(r), m.sigma, m.D, m.rc);
  for (int n : {5, 6, 7}) {
    int64_t count = 0, corners = 0;
    double area = 0.0, aboav = 0.0, dtheta = 0.0, dadt = 0.0;
    for (int32_t b = 0; b < f.num_bubbles(); ++b) {
      if (f.sides(b) != n) continue;
      ++count;
      area += bubble_area(f, b);
      double neighbours = 0.0;
      int32_t h = f.bubble_he[b];
      do {
        neighbours += f.sides(f.he_bubble[h ^ 1]);
        dtheta += corner_angle(f, h) - 2.0 * kPi / 3.0;
        ++corners;
        h = f.he_next[h];
      } while (h != f.bubble_he[b]);
      aboav += neighbours / n;
      dadt += area_rate(f, view(r), b);
    }
    const SideClass* c = of(one, n);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->count, count);
    EXPECT_EQ(c->area_ratio, area / static_cast<double>(count) / (f.box.area() / f.num_bubbles()));
    EXPECT_EQ(c->aboav_m, aboav / static_cast<double>(count));
    EXPECT_EQ(c->dtheta, dtheta / static_cast<double>(corners));
    EXPECT_EQ(c->dadt, dadt / static_cast<double>(count));
  }
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP: no second thread to compare the sums of one thread with";
#endif
  threads.set(2);
  const Structure two = measure_structure(f, view(r), m.sigma, m.D, m.rc);
  ASSERT_EQ(one.classes.size(), two.classes.size());
  for (size_t i = 0; i < one.classes.size(); ++i) {
    const SideClass &a = one.classes[i], &b = two.classes[i];
    EXPECT_EQ(a.count, b.count);
    for (auto [x, y] : {std::pair{a.area_ratio, b.area_ratio}, {a.aboav_m, b.aboav_m}, {a.dtheta, b.dtheta},
                        {a.dadt, b.dadt}, {a.dndt, b.dndt}})
      EXPECT_EQ(x, y) << "n = " << a.n;
  }
}

}  // namespace
}  // namespace froth
