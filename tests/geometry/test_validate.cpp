// validate() must catch what breaks a froth, and its exact crossing test must agree with an
// independent brute-force reference (dense polylines, all pairs, all periodic images).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "geometry/exact/arrangement.hpp"
#include "geometry/exact/exact_checks.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;
using froth::test::curve_films;
using froth::test::random_froth;

namespace {

bool has(const ValidationReport& r, const std::string& kind) {
  return std::any_of(r.problems.begin(), r.problems.end(),
                     [&](const Problem& p) { return p.kind == kind; });
}

// Do segments p0p1 and q0q1 intersect (double precision, proper or touching)?
bool segments_meet(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const double d1 = cross(p1 - p0, q0 - p0), d2 = cross(p1 - p0, q1 - p0);
  const double d3 = cross(q1 - q0, p0 - q0), d4 = cross(q1 - q0, p1 - q0);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

std::vector<Vec2> polyline(const Froth& f, int32_t e, Vec2 shift) {
  const ArcGeometry g = f.arc(2 * e);
  const Vec2 a = f.pos(f.he_origin[2 * e]) + shift;
  const int m = f.kappa[e] == 0.0 ? 1 : 256;
  std::vector<Vec2> pts;
  for (int k = 0; k <= m; ++k) pts.push_back(k == m ? a + f.chord(2 * e) : a + arc_point(g, g.s * k / m));
  return pts;
}

// Pairs of films that cross away from shared vertices, by brute force. Pieces of the two
// polylines that touch a shared vertex are left out (they meet there by construction).
std::set<std::pair<int32_t, int32_t>> reference_crossings(const Froth& f) {
  std::set<std::pair<int32_t, int32_t>> out;
  std::vector<std::vector<Vec2>> lines;
  for (int32_t i = 0; i < f.num_films(); ++i) lines.push_back(polyline(f, i, {0, 0}));
  auto box_of = [](const std::vector<Vec2>& p, double& x0, double& x1, double& y0, double& y1) {
    x0 = y0 = 1e300;
    x1 = y1 = -1e300;
    for (const Vec2& q : p) {
      x0 = std::min(x0, q.x);
      x1 = std::max(x1, q.x);
      y0 = std::min(y0, q.y);
      y1 = std::max(y1, q.y);
    }
  };
  for (int32_t i = 0; i < f.num_films(); ++i) {
    const std::vector<Vec2>& pi = lines[i];
    double ax0, ax1, ay0, ay1;
    box_of(pi, ax0, ax1, ay0, ay1);
    for (int32_t j = i + 1; j < f.num_films(); ++j) {
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy) {
          std::vector<Vec2> pj = lines[j];
          for (Vec2& q : pj) q = q + Vec2{sx * f.box.Lx, sy * f.box.Ly};
          double bx0, bx1, by0, by1;
          box_of(pj, bx0, bx1, by0, by1);
          if (bx0 > ax1 || ax0 > bx1 || by0 > ay1 || ay0 > by1) continue;  // polylines apart
          for (size_t a = 0; a + 1 < pi.size(); ++a)
            for (size_t b = 0; b + 1 < pj.size(); ++b) {
              const bool shared = norm(pi[a] - pj[b]) < 1e-9 || norm(pi[a] - pj[b + 1]) < 1e-9 ||
                                  norm(pi[a + 1] - pj[b]) < 1e-9 ||
                                  norm(pi[a + 1] - pj[b + 1]) < 1e-9;
              if (!shared && segments_meet(pi[a], pi[a + 1], pj[b], pj[b + 1])) out.insert({i, j});
            }
        }
    }
  }
  return out;
}

std::set<std::pair<int32_t, int32_t>> reported_crossings(const ValidationReport& r) {
  std::set<std::pair<int32_t, int32_t>> out;
  for (const Problem& p : r.problems)
    if (p.kind == "films_cross") out.insert({static_cast<int32_t>(p.ids[0]), static_cast<int32_t>(p.ids[1])});
  return out;
}

}  // namespace

TEST(Validate, CurvedValidFrothPasses) {
  Froth f = random_froth(300, 5, 6);
  curve_films(f, 0.3, 9);
  fill_gas(f, 1.0);
  const ValidationReport r = validate(f);
  EXPECT_TRUE(r.valid()) << (r.problems.empty() ? "" : r.problems[0].message);
  const ArrangementSummary a = circle_segment_arrangement_summary(f);
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(a.stray_vertices, 0);
}

TEST(Validate, StraightCrossingsMatchBruteForce) {
  // Displace single vertices by up to a film length (many land across other films, some
  // across the periodic box edge) and compare the exact verdict with the reference.
  std::mt19937_64 rng(11);
  int crossed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Froth f = random_froth(40, 100 + trial, 2);
    const int32_t v = static_cast<int32_t>(rng() % f.num_vertices());
    const double len = std::sqrt(f.box.area() / f.num_bubbles());
    const double ang = static_cast<double>(rng() >> 11) * 0x1p-53 * 2 * M_PI;
    const Vec2 p = f.box.wrap(f.pos(v) + Vec2{0.9 * len * std::cos(ang), 0.9 * len * std::sin(ang)});
    f.x[v] = p.x;
    f.y[v] = p.y;
    ValidationReport r;
    check_crossings_exact(f, r);
    const auto ref = reference_crossings(f);
    EXPECT_EQ(reported_crossings(r), ref) << "trial " << trial;
    crossed += !ref.empty();
  }
  EXPECT_GT(crossed, 5);  // the test exercised crossings, not only clean froths
}

TEST(Validate, LocalCheckWithTheIndexFindsWhatTheScanFinds) {
  // The index is built on the clean froth; then vertices move (up to a film length, across
  // the box edge too) and a film curves, each changed film touched after its change, as the
  // processes of a step do.
  // For every vertex, check_local with the index must report exactly what the full scan does.
  std::mt19937_64 rng(5);
  int crossed = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Froth f = random_froth(300, 40 + trial, 1);
    curve_films(f, 0.02, 60 + trial);
    LocalCheckIndex index;
    index.build(f);
    const double len = std::sqrt(f.box.area() / f.num_bubbles());
    for (int k = 0; k < 3; ++k) {
      const int32_t v = static_cast<int32_t>(rng() % f.num_vertices());
      const double ang = static_cast<double>(rng() >> 11) * 0x1p-53 * 2 * M_PI;
      const Vec2 p = f.box.wrap(f.pos(v) + Vec2{0.9 * len * std::cos(ang), 0.9 * len * std::sin(ang)});
      f.x[v] = p.x;
      f.y[v] = p.y;
      for (int j = 0; j < 3; ++j) index.touch(f, f.vertex_he[3 * v + j] >> 1);
    }
    const int32_t e = static_cast<int32_t>(rng() % f.num_films());
    f.kappa[e] = 1.8 / norm(f.chord(2 * e));  // close to a semicircle: it bulges far
    index.touch(f, e);
    for (int32_t v = 0; v < f.num_vertices(); ++v) {
      ValidationReport scan, indexed;
      check_local(f, {v}, scan);
      check_local(f, {v}, indexed, &index);
      EXPECT_EQ(reported_crossings(indexed), reported_crossings(scan)) << "trial " << trial << " vertex " << v;
      EXPECT_EQ(indexed.problems_total, scan.problems_total);
      crossed += has(scan, "films_cross");
    }
  }
  EXPECT_GT(crossed, 20);  // the comparison saw crossings, not only clean neighbourhoods
}

TEST(Validate, CurvedCrossingsMatchBruteForceAndArrangement) {
  // Bend one film at a time to 0.999 of a semicircle, to either side: some of these cross a
  // neighbour, most do not. Three independent verdicts must agree: the exact pair test, a
  // dense-polyline brute force, and stray vertices of CGAL's circle-segment arrangement.
  Froth base = random_froth(24, 3, 3);
  int crossed = 0, cases = 0;
  for (int32_t e = 0; e < base.num_films(); e += 3) {
    for (double side : {1.0, -1.0}) {
      Froth f = base;
      f.kappa[e] = side * 0.999 * 2.0 / norm(f.chord(2 * e));
      ValidationReport r;
      check_crossings_exact(f, r);
      const auto ref = reference_crossings(f);
      EXPECT_EQ(reported_crossings(r), ref) << "film " << e << " side " << side;
      const ArrangementSummary a = circle_segment_arrangement_summary(f);
      EXPECT_EQ(a.stray_vertices > 0, !ref.empty()) << "film " << e;
      crossed += !ref.empty();
      ++cases;
    }
  }
  EXPECT_GT(crossed, 0);
  EXPECT_LT(crossed, cases);
}

TEST(Validate, AllFilmsCurvedMatchBruteForce) {
  // Every film curved at random up to 0.95 of a semicircle, to either side: froths with many
  // crossings and froths with none, where every pair goes through the double-precision
  // filter or the exact circular kernel.
  int crossed = 0, clean = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    Froth f = random_froth(30, 40 + seed, 3);
    curve_films(f, seed % 3 == 0 ? 0.95 : 0.4, seed);
    ValidationReport r;
    check_crossings_exact(f, r);
    const auto ref = reference_crossings(f);
    EXPECT_EQ(reported_crossings(r), ref) << "seed " << seed;
    (ref.empty() ? clean : crossed) += 1;
  }
  EXPECT_GT(crossed, 0);
  EXPECT_GT(clean, 0);
}

TEST(Validate, SwappedVerticesAreCaught) {
  Froth f = random_froth(200, 8, 2);
  std::swap(f.x[3], f.x[250]);
  std::swap(f.y[3], f.y[250]);
  const ValidationReport r = validate(f);
  EXPECT_FALSE(r.valid());
  // Films now cross; vertex order and areas break too, unless the geometry check already
  // stopped the exact checks (it does so only for unusable coordinates).
  EXPECT_TRUE(has(r, "films_cross") || has(r, "area") || has(r, "long_film"));
}

TEST(Validate, MirroredFrothHasWrongOrientation) {
  Froth f = random_froth(100, 2);
  for (double& x : f.x) x = std::nextafter(f.box.Lx, 0.0) - x;
  const ValidationReport r = validate(f);
  EXPECT_TRUE(has(r, "area"));
}

TEST(Validate, VertexOrderIsChecked) {
  // Mirroring the geometry reverses the angular order of the films at every vertex while the
  // network still lists them clockwise: every vertex must be reported.
  Froth f = random_froth(100, 4);
  for (double& x : f.x) x = std::nextafter(f.box.Lx, 0.0) - x;
  ValidationReport r;
  check_vertex_order_exact(f, r);
  EXPECT_EQ(r.problems_total, f.num_vertices());
}

TEST(Validate, StructuralDamageIsNamed) {
  {
    Froth f = random_froth(50, 1);
    f.he_bubble[7] = f.he_bubble[6];  // film 3 now has one bubble on both sides
    const ValidationReport r = validate(f);
    EXPECT_TRUE(has(r, "film_same_bubble"));
    EXPECT_TRUE(has(r, "next_bubble"));
  }
  {
    Froth f = random_froth(50, 1);
    f.he_next[10] = 12345678;
    EXPECT_TRUE(has(validate(f), "index_range"));
  }
  {
    Froth f = random_froth(50, 1);
    std::swap(f.he_next[4], f.he_next[20]);
    EXPECT_FALSE(validate(f).valid());
  }
  {
    Froth f = random_froth(50, 1);
    f.kappa[5] = 2.5 / norm(f.chord(10));
    EXPECT_TRUE(has(validate(f), "beyond_semicircle"));
  }
  {
    Froth f = random_froth(50, 1);
    f.bubble_id[3] = f.bubble_id[4];
    EXPECT_TRUE(has(validate(f), "bubble_id"));
  }
  {
    Froth f = random_froth(50, 1);
    f.gas[9] = -1.0;
    EXPECT_TRUE(has(validate(f), "gas"));
  }
}

TEST(LocalCheckIndex, APersistentIndexHoldsEveryFilmWhileTheFrothMovesLessThanHalfItsMargin) {
  // A run keeps the index of its local checks from step to step (TopologyEngine::keep_index)
  // while no vertex has moved more than half its margin. Built on a random froth, then every
  // vertex moved by a random displacement of length 0.49 margin and every film given a random
  // curvature up to 0.95 of a semicircle: for every query box (the box of a film's chord disc,
  // which holds its arc), every film whose disc box meets it, in any periodic image, must be
  // among the candidates. Moves of four margins (half a grid cell) must break it for some
  // pair: the test sees a stale index.
  for (double fraction : {0.49, 4.0}) {
    Froth f = test::random_froth(3000, 11);
    LocalCheckIndex index;
    index.build(f, true);
    const double margin = index.margin();
    ASSERT_GT(margin, 0.0);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int32_t v = 0; v < f.num_vertices(); ++v) {
      // The worst case for the bound: both ends of a film moving apart along it. Random
      // directions, each vertex the full distance.
      const double a = 2.0 * M_PI * u(rng), d = fraction * margin;
      const Vec2 p = f.box.wrap({f.x[v] + d * std::cos(a), f.y[v] + d * std::sin(a)});
      f.x[v] = p.x;
      f.y[v] = p.y;
    }
    for (int32_t e = 0; e < f.num_films(); ++e)
      f.kappa[e] = (2.0 * u(rng) - 1.0) * 0.95 * 2.0 / norm(f.chord(2 * e));
    auto disc = [&](int32_t e, Vec2& mid, double& r) {
      const Vec2 c = f.chord(2 * e);
      mid = f.pos(f.he_origin[2 * e]) + 0.5 * c;
      r = 0.5 * norm(c);
    };
    int64_t needed = 0, missing = 0;
    for (int32_t e = 0; e < f.num_films(); e += 7) {
      Vec2 me;
      double re;
      disc(e, me, re);
      const std::vector<int32_t> got = index.candidate_list(me.x - re, me.x + re, me.y - re, me.y + re, f.num_films());
      const std::set<int32_t> have(got.begin(), got.end());
      for (int32_t o = 0; o < f.num_films(); ++o) {
        Vec2 mo;
        double ro;
        disc(o, mo, ro);
        const Vec2 d = f.box.min_image(mo - me);
        if (std::fabs(d.x) > re + ro || std::fabs(d.y) > re + ro) continue;
        ++needed;
        missing += !have.count(o);
      }
    }
    EXPECT_GT(needed, 10000);
    if (fraction < 0.5) EXPECT_EQ(missing, 0) << "of " << needed;
    else EXPECT_GT(missing, 0) << "of " << needed;
  }
}
