// The rates of MODEL.md §3 on froths whose answers are known: a hexagonal froth at rest,
// signs of the curvature and gas terms, and the agreement of the flat passes with the
// geometry layer's own arc and area formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "dynamics/rates.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/validate.hpp"
#include "geometry/stats.hpp"
#include "support.hpp"

using namespace froth;

namespace {

Froth hex(int64_t n) { return test::hex_froth_of(n); }

}  // namespace

TEST(Rates, HexagonalFrothIsAtRest) {
  const Froth f = hex(48);
  RateEvaluator eval(ModelParams{});
  Rates r;
  eval.evaluate(f, r);
  // Round-off bounds: unit tangents from chords of coordinates rounded at eps L over films of
  // length l (velocity, as in the generation test); pressures equal to eps L l / A relative,
  // so curvature and gas rates are that times Gamma and D * perimeter.
  const double eps = std::numeric_limits<double>::epsilon();
  const double L = std::max(f.box.Lx, f.box.Ly), l = 0.62 * std::sqrt(1e3);
  const double vtol = 6.0 * eps * L / l, ptol = 16.0 * eps * L * std::sqrt(1e3) / 1e3;
  for (int32_t v = 0; v < f.num_vertices(); ++v) EXPECT_LT(std::hypot(r.vx[v], r.vy[v]), vtol);
  for (double k : r.dkappa) EXPECT_LT(std::fabs(k), 0.5 * 2 * ptol);
  for (double g : r.dgas) EXPECT_LT(std::fabs(g), 0.2 * 6 * l * 2 * ptol);
  EXPECT_FALSE(eval.flags().triggered());
  EXPECT_FALSE(eval.flags().failed());
}

TEST(Rates, PassesAgreeWithTheGeometryLayer) {
  Froth f = test::random_froth(200, 3, 4);
  test::curve_films(f, 0.3, 2);
  fill_gas(f, 1.0);
  RateEvaluator eval(ModelParams{});
  Rates r;
  eval.evaluate(f, r);
  // Same formulas, evaluated in a different order: agreement to a few ulps.
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    EXPECT_NEAR(eval.area()[b], bubble_area(f, b), 1e-12 * 1e3);
    EXPECT_EQ(eval.sides()[b], f.sides(b));
  }
  for (int32_t e = 0; e < f.num_films(); ++e) EXPECT_NEAR(eval.arc_length(e), f.arc(2 * e).s, 1e-12 * 40);
  EXPECT_NEAR(eval.total_length(), froth_stats(f).energy, 1e-12 * froth_stats(f).energy);
  EXPECT_NEAR(eval.total_area(), f.box.area(), 1e-12 * f.box.area());
}

TEST(Rates, SignsFollowThePressures) {
  // Raise one bubble's gas: its pressure goes up, so its films curve to bulge away from it
  // (dkappa has the sign that increases the arc's bulge outward), it loses gas to every
  // neighbour, and the total gas rate is zero to round-off.
  Froth f = hex(48);
  const int32_t b = 17;
  f.gas[b] *= 1.1;
  const ModelParams p;
  RateEvaluator eval(p);
  Rates r;
  eval.evaluate(f, r);
  EXPECT_LT(r.dgas[b], 0.0);
  double total = 0.0, scale = 0.0;
  for (double g : r.dgas) {
    total += g;
    scale += std::fabs(g);
  }
  EXPECT_LT(std::fabs(total), 1e-14 * scale);
  int32_t h = f.bubble_he[b];
  do {
    const int32_t e = h >> 1;
    // Seen from half-edge h (bubble b on its left), kappa > 0 bulges away from b.
    const double dk = (h & 1) ? -r.dkappa[e] : r.dkappa[e];
    EXPECT_GT(dk, 0.0);
    EXPECT_NEAR(dk, p.Gamma * (eval.pressure()[b] - eval.pressure()[f.he_bubble[h ^ 1]]), 1e-15);
    EXPECT_GT(r.dgas[f.he_bubble[h ^ 1]], 0.0);
    h = f.he_next[h];
  } while (h != f.bubble_he[b]);
}

TEST(Rates, TriggersAndFailuresAreFlagged) {
  Froth f = test::random_froth(100, 1, 3);
  ModelParams p;
  p.rc = 1e6;  // every film is "short", every bubble "small"
  RateEvaluator eval(p);
  Rates r;
  eval.evaluate(f, r);
  EXPECT_EQ(eval.flags().short_films, f.num_films());
  EXPECT_EQ(eval.flags().small_bubbles, f.num_bubbles());
  EXPECT_EQ(static_cast<int32_t>(eval.short_films().size()), f.num_films());
  RateEvaluator ok(ModelParams{});
  f.kappa[7] = 3.0 / std::sqrt(f.box.area() / f.num_bubbles());
  f.kappa[7] = 2.5 / norm(f.chord(14));
  f.gas[3] = std::numeric_limits<double>::quiet_NaN();
  ok.evaluate(f, r);
  EXPECT_TRUE(ok.flags().failed());
  EXPECT_EQ(ok.failing_films(), std::vector<int32_t>{7});
  EXPECT_EQ(ok.failing_bubbles(), std::vector<int32_t>{3});
}

namespace {

struct QuietRun : RunObserver {
  void row(const SeriesRow&) override {}
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void event(const TopoEvent&, const SeriesRow&) override { ++events; }
  void failure(const Froth&, const std::string&) override {}
  int64_t events = 0;
};

}  // namespace

TEST(Rates, LocalUpdateAfterProcessesGivesTheBitsOfAFullEvaluation) {
  // After every topological process the driver re-evaluates only what it changed
  // (RateEvaluator::update); with audit_local_rates it evaluates the whole froth as well,
  // after every process and at the start of the next step (where the layout update() left,
  // with bubbles moved to its end, is evaluated in full), and stops at the first bit that
  // differs. Unrelaxed random froths coarsening fast (D = 1) have hundreds of T1s and T2s;
  // 1200 bubbles span several blocks of 256 films, bubbles and vertices. Each model level.
  test::ThreadCountGuard one_thread(1);
  struct Case {
    int bubbles;
    uint64_t seed;
    CurvatureLevel level;
    double D, mean_area;
    int64_t stop_bubbles, steps;
  };
  for (const Case& c : {Case{1200, 5, CurvatureLevel::Dynamic, 1.0, 30.0, 600, 20000},
                        Case{400, 6, CurvatureLevel::Dynamic, 1.0, 30.0, 60, 20000},
                        Case{400, 7, CurvatureLevel::Straight, 1.0, 30.0, 100, 20000},
                        Case{400, 8, CurvatureLevel::Dynamic, 0.0, 100.0, 0, 3000}}) {
    Froth f = test::random_froth(c.bubbles, c.seed, 0, c.mean_area);
    ModelParams m;
    m.D = c.D;
    m.curvature = c.level;
    RunParams p;
    p.t_tilde_end = 0;
    p.stop_bubbles = c.stop_bubbles;
    p.max_steps = c.steps;
    p.checkpoint_steps = 0;
    p.checkpoint_seconds = 0;
    p.validate_steps = 0;
    p.audit_local_rates = true;
    RunState s;
    QuietRun q;
    const RunResult r = run(f, m, p, s, q);
    EXPECT_EQ(r.end, RunEnd::Finished) << "seed " << c.seed << ": " << r.reason;
    EXPECT_GE(q.events, c.D > 0 ? 100 : 5) << "seed " << c.seed;
    EXPECT_TRUE(validate(f).valid());
  }
}

TEST(Rates, BlockScansListWhatAScanOfEveryElementLists) {
  // short_films, small_bubbles and unrecorded_below scan only the blocks of 256 whose counts
  // (or smallest unrecorded area) say they hold one. Against the definitions applied to every
  // film and bubble, on a froth of 2000 bubbles (24 film blocks, 8 bubble blocks) with rc
  // large enough that a few percent of films and bubbles trigger; then again after side
  // numbers are recorded for half of the bubbles below ell^2 (which leaves the blocks'
  // smallest areas low, so those blocks are scanned again and must still list only the rest).
  Froth f = test::random_froth(2000, 11, 0, 1e3);
  ModelParams m;
  m.rc = 4.0;  // films of a random froth of mean area 1e3: a few percent below 4; 10 rc^2 = 160
  RateEvaluator eval(m);
  Rates r;
  eval.evaluate(f, r);
  std::vector<int32_t> shorts, smalls;
  for (int32_t e = 0; e < f.num_films(); ++e)
    if (norm(f.chord(2 * e)) < m.rc) shorts.push_back(e);
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    if (eval.area()[b] < 10.0 * m.rc * m.rc) smalls.push_back(b);
  ASSERT_GT(shorts.size(), 20u);
  ASSERT_GT(smalls.size(), 5u);
  EXPECT_EQ(eval.short_films(), shorts);
  EXPECT_EQ(eval.small_bubbles(), smalls);
  const double ell2 = 400.0;
  auto below = [&] {
    std::vector<int32_t> out;
    for (int32_t b = 0; b < f.num_bubbles(); ++b)
      if (f.bubble_sides_at_ell[b] == 0 && eval.area()[b] < ell2) out.push_back(b);
    return out;
  };
  const std::vector<int32_t> first = below();
  ASSERT_GT(first.size(), 40u);
  EXPECT_EQ(eval.unrecorded_below(f, ell2), first);
  for (size_t i = 0; i < first.size(); i += 2) f.bubble_sides_at_ell[first[i]] = eval.sides()[first[i]];
  EXPECT_EQ(eval.unrecorded_below(f, ell2), below());
  EXPECT_EQ(below().size(), first.size() / 2);
  // A threshold below every area lists nothing, and one above all lists every unrecorded one.
  EXPECT_TRUE(eval.unrecorded_below(f, 0.0).empty());
  EXPECT_EQ(eval.unrecorded_below(f, 1e30).size(), static_cast<size_t>(f.num_bubbles()) - (first.size() + 1) / 2);
}
