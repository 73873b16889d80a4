// Measurements that must not depend on the method that stepped the froth (docs/methods.md):
// what each integrator, at its own steps, reports of the same physical events.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "app/run_dir.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace {

using froth::test::ScratchDir;
using froth::test::slurp;

// The rows of events.csv that name bubble `id` first (the bubble a T2 removes) or among the
// four of a T1, split into cells.
std::vector<std::vector<std::string>> events_of(const std::string& csv, const std::string& id) {
  std::vector<std::vector<std::string>> out;
  for (const std::string& row : froth::cli::split(csv, '\n')) {
    const std::vector<std::string> c = froth::cli::split(row, ',');
    if (c.size() < 12 || c[0] == "step") continue;
    for (const std::string& b : froth::cli::split(c[6], ';'))
      if (b == id) {
        out.push_back(c);
        break;
      }
  }
  return out;
}

}  // namespace

// The side number of a vanishing bubble is the one it had when its area first fell below
// ell^2 (MODEL.md §5). tests/data/t1_in_the_step_of_ell_crossing.h5: 300 random bubbles at
// D = 1, t~ = 66 of forward Euler at dt = 0.001 from seed 8. Bubble 25 is four-sided and
// shrinking; its area falls below ell^2 and then, 0.443 later, a T1 on one of its films takes a
// side (4 -> 3), and it vanishes 0.11 after that as a triangle that was four-sided at ell^2:
// T2_4. A multirate step ends in the substep where that film falls below rc, the same step in
// which the area crossed ell^2; the side number was taken after the step's processes and gave
// 3 at every slow step from 0.1 to 1 (the triangle bias of multirate's T2_3 share). Every
// method must give Euler's 4, with the T1 and the T2 on the same bubbles at Euler's times
// (within 0.01: the methods' steps near the events are 0.001-0.01, multirate's end on the
// trigger's substep; measured within 0.003).
TEST(EveryMethod, GivesTheSidesAtEll2OfABubbleWhoseT1EndsTheStepOfItsCrossing) {
  ScratchDir dir("ell_crossing");
  const std::string start = std::string(FROTH_SOURCE_DIR) + "/tests/data/t1_in_the_step_of_ell_crossing.h5";
  std::ofstream(dir.file("s.ini")) << "[froth]\ninput = " << start << "\n[model]\nD = 1\n"
                                   << "[integrator]\nthreads = 1\n[stop]\nt_tilde = 1\nbubbles = 0\n"
                                   << "[output]\nseries_first = 100\nvalidate_steps = 1\n";
  struct Method {
    const char* name;
    const char* dt;
  };
  const Method reference{"euler", "0.001"};
  std::vector<std::vector<std::string>> ref;
  for (const Method& m : {reference, Method{"euler", "0.01"}, Method{"heun", "0.01"}, Method{"adaptive", "0.01"},
                          Method{"multirate", "0.1"}, Method{"multirate", "0.2"}, Method{"multirate", "0.4"},
                          Method{"multirate", "1"}}) {
    const std::string label = std::string(m.name) + " " + m.dt, out = dir.file(std::string(m.name) + "_" + m.dt);
    const froth::test::CommandResult r = froth::test::froth_command(
        "run " + dir.file("s.ini") + " -o " + out + " --set integrator.method=" + m.name + " --set integrator.dt=" + m.dt,
        dir);
    ASSERT_EQ(r.status, 0) << label << ": " << r.err;
    const auto ev = events_of(slurp(out + "/events.csv"), "25");
    ASSERT_EQ(ev.size(), 2u) << label << "\n" << slurp(out + "/events.csv");
    // The T1 on one of bubble 25's films, 4 sides before and 3 after (its place in the list of
    // four is the first: the bubbles on either side of the film come first).
    EXPECT_EQ(ev[0][3], "T1") << label;
    EXPECT_EQ(ev[0][6].substr(0, 3), "25;") << label;
    EXPECT_EQ(ev[0][10].substr(0, 2), "4;") << label;
    EXPECT_EQ(ev[0][11].substr(0, 2), "3;") << label;
    // Its T2: three-sided now, four-sided at ell^2.
    EXPECT_EQ(ev[1][3], "T2") << label;
    EXPECT_EQ(ev[1][6].substr(0, 3), "25;") << label;
    EXPECT_EQ(ev[1][4], "3") << label;
    EXPECT_EQ(ev[1][5], "4") << label << ": the sides at ell^2";
    if (ref.empty()) ref = ev;
    for (size_t k = 0; k < 2; ++k)
      EXPECT_NEAR(std::stod(ev[k][1]), std::stod(ref[k][1]), 0.01) << label << " event " << k << " time";
    EXPECT_TRUE(froth::validate(froth::read_snapshot(out + "/final.h5")).valid()) << label;
  }
}

namespace {

// Per side number n, over the rows of structure.csv with t~ in [from, to] where both are
// defined: the mean and standard error over rows of dadt - dadt_track, and the mean of
// dadt_track.
struct RateAgreement {
  int rows = 0;
  double diff = 0, diff_se = 0, track = 0;
};
std::map<int, RateAgreement> rate_agreement(const std::string& csv, double from, double to) {
  const std::vector<std::string> lines = froth::cli::split(csv, '\n');
  const std::vector<std::string> head = froth::cli::split(lines.at(0), ',');
  const auto col = [&](const char* name) {
    return static_cast<size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const size_t ct = col("t_tilde"), cn = col("n"), ca = col("dadt"), ck = col("dadt_track");
  std::map<int, std::vector<std::pair<double, double>>> by_n;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> c = froth::cli::split(lines[i], ',');
    if (c.size() != head.size()) continue;
    const double t = std::stod(c[ct]), a = std::stod(c[ca]), k = std::stod(c[ck]);
    if (t >= from && t <= to && std::isfinite(a) && std::isfinite(k)) by_n[std::stoi(c[cn])].push_back({a - k, k});
  }
  std::map<int, RateAgreement> out;
  for (const auto& [n, v] : by_n) {
    RateAgreement r;
    r.rows = static_cast<int>(v.size());
    for (const auto& [d, k] : v) {
      r.diff += d / r.rows;
      r.track += k / r.rows;
    }
    double ss = 0.0;
    for (const auto& [d, k] : v) ss += (d - r.diff) * (d - r.diff);
    r.diff_se = r.rows > 1 ? std::sqrt(ss / (r.rows - 1) / r.rows) : NAN;
    out[n] = r;
  }
  return out;
}

}  // namespace

// <dA/dt>_n two ways (structure.csv, analysis/structure.hpp): the model's instantaneous rate
// at the row's state and the areas' actual change since the row before, both over the bubbles
// no process touched in between. 1000 random bubbles at the reference setting, rows every
// 0.4 t~ (2 time units), compared over t~ 30-100 for n = 4-9 (30-300 bubbles per class):
// every method's two agree within 1% of von Neumann's rate for n (of its scale (pi / 3) D
// sigma for n = 6), the standard for Euler, plus three standard errors over rows. What
// is left is a method's offset from the froth's slow manifold; measured, the largest
// |difference| is 1e-4 for Euler and Heun, 0.0027 for adaptive (n = 8), 0.0023 for multirate
// at 0.2 (n = 4, 0.55% of its rate) and 1e-4 with every bubble's curvatures implicit. Without
// the drift of the Laplace values in multirate's implicit step (integrator.drift = 0, the step
// before) four-sided bubbles' was 0.011, and it fails here. (Over all bubbles, those just after
// a process among them, the issue that asked for this test saw 0.026 under multirate for n = 6
// and 8.) And the rates
// along the trajectory are the physics, not the method's: each method's within the same 1% of
// forward Euler's (whose own at dt = 0.001 are within 1e-5 of those at 0.01).
TEST(EveryMethod, MeasuresTheSameAreaRatesPerSideNumberInstantaneouslyAndAlongTheTrajectory) {
  ScratchDir dir("area_rates");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 1000\nseed = 4343\n[integrator]\nthreads = 1\n"
                                   << "[stop]\nt_tilde = 100\nbubbles = 0\n[output]\nseries_interval = 0.4\n";
  // 1% of von Neumann's rate for n-sided bubbles, of its scale for n = 6.
  const double scale = 0.2 * std::numbers::pi / 3.0;
  const auto tolerance = [&](int n) { return 0.01 * scale * std::max(1, std::abs(n - 6)); };
  struct Method {
    const char* name;
    const char* sets;
  };
  std::map<int, RateAgreement> reference;
  int runs = 0;
  for (const Method& m : {Method{"euler 0.01", ""},
                          Method{"heun 0.01", "integrator.method=heun"}, Method{"adaptive", "integrator.method=adaptive"},
                          Method{"multirate 0.2", "integrator.method=multirate --set integrator.dt=0.2"},
                          Method{"multirate 0.2, every bubble implicit",
                                 "integrator.method=multirate --set integrator.dt=0.2 --set integrator.stiff_threshold=0"}}) {
    const std::string out = dir.file("run_" + std::to_string(runs++));
    const std::string sets = *m.sets ? std::string(" --set ") + m.sets : std::string();
    const froth::test::CommandResult r =
        froth::test::froth_command("run " + dir.file("s.ini") + " -o " + out + sets, dir);
    ASSERT_EQ(r.status, 0) << m.name << ": " << r.err;
    const std::map<int, RateAgreement> a = rate_agreement(slurp(out + "/structure.csv"), 30.0, 100.0);
    for (int n = 4; n <= 9; ++n) {
      ASSERT_TRUE(a.count(n)) << m.name << " n = " << n;
      const RateAgreement& x = a.at(n);
      EXPECT_GT(x.rows, 150) << m.name << " n = " << n;
      EXPECT_LT(std::fabs(x.diff), tolerance(n) + 3.0 * x.diff_se)
          << m.name << " n = " << n << ": instantaneous - trajectory " << x.diff << " +- " << x.diff_se;
      if (!reference.empty()) {
        EXPECT_NEAR(x.track, reference.at(n).track, tolerance(n)) << m.name << " n = " << n << ": along the trajectory";
      }
      std::printf("%-38s n = %d  trajectory %.5f  instantaneous - trajectory %+.5f +- %.5f\n", m.name, n, x.track,
                  x.diff, x.diff_se);
    }
    if (reference.empty()) reference = a;
  }
  // The instantaneous rates of multirate's state before its stiff curvatures saw the drift of
  // their Laplace values: four-sided bubbles' off by more than the tolerance.
  const std::string out = dir.file("no_drift");
  ASSERT_EQ(froth::test::froth_command("run " + dir.file("s.ini") + " -o " + out +
                                           " --set integrator.method=multirate --set integrator.dt=0.2 --set "
                                           "integrator.drift=0",
                                       dir).status,
            0);
  const RateAgreement four = rate_agreement(slurp(out + "/structure.csv"), 30.0, 100.0).at(4);
  std::printf("multirate 0.2 without the drift: n = 4  instantaneous - trajectory %+.5f +- %.5f\n", four.diff,
              four.diff_se);
  EXPECT_GT(std::fabs(four.diff), tolerance(4) + 3.0 * four.diff_se) << four.diff;
}
