// The contact screen (dynamics/processes/contact.hpp): every contact is found in the step it appears,
// never one that is not there; converging walls trigger, a near miss does not, and so do
// their mirror images; the runs that used to die (seed 103 of the issue, seeds 62 and 65 of the
// campaign), cut down to a few dozen bubbles, now run on.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "dynamics/integrate/euler.hpp"
#include "dynamics/processes/contact.hpp"
#include "dynamics/processes/resolve_contact.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/exact/exact_checks.hpp"
#include "geometry/generate.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

// Exact: films cross or touch away from shared vertices, or leave a vertex out of order.
bool exactly_invalid(const Froth& f, std::string& what) {
  ValidationReport v;
  check_vertex_order_exact(f, v);
  check_crossings_exact(f, v);
  if (!v.problems.empty()) what = v.problems.front().message;
  return !v.valid();
}

struct Screened {
  RateEvaluator eval;
  Rates r;
  ForwardEuler euler;
  ContactScreen screen;
  explicit Screened(const ModelParams& m) : eval(m) {
    eval.set_envelope(&screen.envelope_center(), screen.envelope_width());
    euler.set_motion(&screen.motion());
  }
  bool contact(const Froth& f, Contact& c) {
    eval.evaluate(f, r);
    return screen.update(f, eval, c);
  }
};

// The mirror image x -> Lx - x of a froth: bubble boundaries reversed, every curvature
// negated as seen along the same pair of vertices.
Froth mirror(const Froth& f) {
  std::vector<int32_t> offsets{0}, cycles;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    std::vector<int32_t> cyc;
    int32_t h = f.bubble_he[b];
    do {
      cyc.push_back(f.he_origin[h]);
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
    cycles.insert(cycles.end(), cyc.rbegin(), cyc.rend());
    offsets.push_back(static_cast<int32_t>(cycles.size()));
  }
  std::vector<double> x(f.x.size());
  for (size_t v = 0; v < x.size(); ++v) x[v] = f.x[v] == 0.0 ? 0.0 : f.box.Lx - f.x[v];
  Froth g = build_froth(f.box, x, f.y, offsets, cycles);
  std::map<std::pair<int32_t, int32_t>, int32_t> film;
  for (int32_t e = 0; e < f.num_films(); ++e) film[{f.he_origin[2 * e], f.he_origin[2 * e + 1]}] = e;
  for (int32_t e = 0; e < g.num_films(); ++e) {
    const int32_t u = g.he_origin[2 * e], v = g.he_origin[2 * e + 1];
    if (auto it = film.find({u, v}); it != film.end()) g.kappa[e] = -f.kappa[it->second];
    else g.kappa[e] = f.kappa[film.at({v, u})];
  }
  g.gas = f.gas;
  return g;
}

TEST(Contact, ScreenFindsEveryContactInTheStepItAppears) {
  // Random froths stepped by forward Euler while every film's curvature is driven at its own
  // random rate (|dx/dt| up to 0.3 per unit time) and every vertex is kicked by a random
  // displacement of up to 0.05 a step (its path accounted as the integrator does), so that
  // films bulge and are pushed into one another. At
  // every step the screen's verdict must equal the exact check of the whole froth (crossings,
  // touching, cyclic order at vertices): a contact is reported in the step it first exists,
  // and nothing is reported that is not there. The screen works incrementally between
  // full checks, as in runs.
  ModelParams m;
  m.rc = 1e-9;  // no topological process is due; this test is about the screen alone
  int contacts = 0, steps = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Froth f = test::random_froth(30, seed, 2);
    Screened s(m);
    std::mt19937_64 rng(seed);
    std::vector<double> drive(f.num_films());
    auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1p-53 * 2.0 - 1.0; };
    for (double& q : drive) q = 0.3 * uniform();
    const double dt = 0.01;
    for (int k = 0; k < 4000; ++k, ++steps) {
      Contact c;
      s.eval.evaluate(f, s.r);
      if (s.eval.flags().failed()) break;  // an arc beyond a semicircle first
      const bool screened = s.screen.update(f, s.eval, c);
      std::string what;
      const bool invalid = exactly_invalid(f, what);
      ASSERT_EQ(screened, invalid) << "seed " << seed << " step " << k << ": screen says "
                                   << (screened ? c.describe() : "nothing") << ", exact check says "
                                   << (invalid ? what : "valid");
      if (screened) {
        ++contacts;
        break;
      }
      s.euler.advance(f, s.r, s.eval, dt);
      for (int32_t e = 0; e < f.num_films(); ++e) f.kappa[e] += dt * drive[e] * 2.0 / norm(f.chord(2 * e));
      VertexMotion& mo = s.screen.motion();
      for (int32_t v = 0; v < f.num_vertices(); ++v) {
        const Vec2 kick{0.05 * uniform(), 0.05 * uniform()};
        const Vec2 p = f.box.wrap(f.pos(v) + kick);
        f.x[v] = p.x;
        f.y[v] = p.y;
        mo.path[v] += (std::fabs(kick.x) + std::fabs(kick.y)) * (1.0 + 1e-12) + 1e-12;
        mo.over += mo.path[v] > static_cast<double>(mo.limit[v]);
      }
      f.time += dt;
    }
  }
  EXPECT_GE(contacts, 10) << "too few trials ended in a contact for the test to mean much";
  EXPECT_GT(steps, 1000);
}

// Bisects the bend at which the walls first touch; checks both sides of it exactly.
void check_threshold(const std::function<Froth(double)>& make, int32_t flanked, double& threshold) {
  ModelParams m;
  auto touches = [&](const Froth& f, Contact& c) {
    Screened s(m);
    return s.contact(f, c);
  };
  Contact c;
  ASSERT_FALSE(touches(make(0.0), c)) << c.describe();
  ASSERT_TRUE(touches(make(0.95), c));
  double lo = 0.0, hi = 0.95;
  for (int i = 0; i < 50 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (touches(make(mid), c) ? hi : lo) = mid;
  }
  threshold = lo;
  std::string what;
  const Froth miss = make(lo), hit = make(hi);
  EXPECT_FALSE(touches(miss, c)) << c.describe();
  EXPECT_FALSE(exactly_invalid(miss, what)) << what;  // the near miss is a valid froth
  ASSERT_TRUE(touches(hit, c));
  EXPECT_TRUE(exactly_invalid(hit, what));
  EXPECT_FALSE(c.adjacent);
  EXPECT_EQ(c.between, flanked) << c.describe();
}

TEST(Contact, ConvergingWallsTriggerANearMissDoesNotAndMirrorImagesAgree) {
  // The walls are each about 20 long and start 1 apart at 120 degrees to the short film; bent
  // into their bubble they converge and first touch at one bend s*. Below s* by 1e-12 the
  // screen must stay silent on a froth that is exactly valid; above, it must name the two
  // walls and the film they flank. The mirror image has the same s*, to the bisection's
  // resolution plus round-off of the mirrored coordinates (1e-9).
  for (int32_t e : {0, 5}) {
    double direct = 0.0, mirrored = 0.0;
    check_threshold([&](double s) { return test::converging_walls(s, e); }, e, direct);
    // In the mirror image film ids differ: find the film that joins the same vertices.
    const Froth m0 = mirror(test::converging_walls(0.0, e));
    const Froth f0 = test::converging_walls(0.0, e);
    int32_t me = -1;
    for (int32_t k = 0; k < m0.num_films(); ++k) {
      const int32_t a = m0.he_origin[2 * k], b = m0.he_origin[2 * k + 1];
      if ((a == f0.he_origin[2 * e] && b == f0.he_origin[2 * e + 1]) ||
          (b == f0.he_origin[2 * e] && a == f0.he_origin[2 * e + 1]))
        me = k;
    }
    ASSERT_GE(me, 0);
    check_threshold([&](double s) { return mirror(test::converging_walls(s, e)); }, me, mirrored);
    EXPECT_GT(direct, 0.2);
    EXPECT_NEAR(direct, mirrored, 1e-9) << "film " << e;
  }
}

TEST(Contact, AContactWhoseT1WouldBeMacroscopicIsFlattenedUnderTheMicroscopicRule) {
  // The converging walls of hex_froth_of(16) (every bubble above ell^2 = 0.1) touching
  // across film e: under model.t1 = all the T1 on e is done (the run logs it as a contact);
  // under model.t1 = microscopic that T1 would be macroscopic, so the two walls are flattened
  // instead: one flatten event, the topology and every vertex as they were, the walls clear.
  const int32_t e = 0;
  double threshold = 0.0;
  check_threshold([&](double s) { return test::converging_walls(s, e); }, e, threshold);
  for (T1Rule rule : {T1Rule::All, T1Rule::Microscopic}) {
    ModelParams m;
    m.t1 = rule;
    Froth f = test::converging_walls(std::min(0.95, threshold + 0.02), e);
    const Froth before = f;
    Screened sc(m);
    Contact c;
    ASSERT_TRUE(sc.contact(f, c));
    ASSERT_EQ(c.between, e) << c.describe();
    TopologyEngine topo(m);
    EXPECT_EQ(topo.t1_blocked(f, e, 0.1), rule == T1Rule::Microscopic);
    std::vector<TopoEvent> events;
    std::string why;
    ASSERT_TRUE(resolve_contact(f, topo, sc.screen, c, 0.1, events, why)) << why;
    std::string what;
    EXPECT_FALSE(exactly_invalid(f, what)) << what;
    EXPECT_TRUE(validate(f).valid());
    ASSERT_EQ(events.size(), 1u);
    if (rule == T1Rule::All) {  // the T1 (logged as a contact by the run)
      EXPECT_EQ(events[0].kind, EventKind::T1);
      EXPECT_NE(f.he_origin, before.he_origin);
      continue;
    }
    EXPECT_EQ(events[0].kind, EventKind::Flatten);
    EXPECT_EQ(f.he_origin, before.he_origin);
    EXPECT_EQ(f.he_bubble, before.he_bubble);
    EXPECT_EQ(f.x, before.x);
    EXPECT_EQ(f.y, before.y);
    Screened again(m);
    EXPECT_FALSE(again.contact(f, c)) << c.describe();
  }
}

struct Quiet : RunObserver {
  void row(const SeriesRow&) override {}
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void event(const TopoEvent& e, const SeriesRow& w) override { kinds.push_back(event_kind_name(e.kind) + std::string("@") + std::to_string(w.step)); }
  void failure(const Froth&, const std::string&) override {}
  std::vector<std::string> kinds;
};

TEST(Contact, LocalCatchUpAfterProcessesMissesNothing) {
  // After topological processes the screen catches up locally (after_processes). An
  // unrelaxed random froth coarsening fast (D = 1) has hundreds of T1s and T2s in its first
  // steps; at every step a fresh screen checks the whole froth as well and the run stops if
  // it finds a contact the running screen did not. Full validation every 50 steps.
  test::ThreadCountGuard one_thread(1);
  for (uint64_t seed : {3, 4}) {
    Froth f = test::random_froth(150, seed, 0, 30.0);  // small bubbles: fast coarsening
    ModelParams m;
    m.D = 1.0;
    RunParams p;
    p.t_tilde_end = 0;
    p.stop_bubbles = 60;
    p.max_steps = 6000;
    p.checkpoint_steps = 0;
    p.checkpoint_seconds = 0;
    p.validate_steps = 50;
    p.audit_contacts = true;
    RunState s;
    Quiet q;
    const RunResult r = run(f, m, p, s, q);
    EXPECT_EQ(r.end, RunEnd::Finished) << r.reason;
    EXPECT_GT(s.events, 60) << "seed " << seed;
    EXPECT_GT(r.contact_local_checks, 30);
    EXPECT_TRUE(validate(f).valid());
  }
}

RunParams reproducer_run(bool contacts, int64_t steps, bool validate_processes) {
  RunParams p;
  p.dt = 0.01;
  p.threads = 1;
  p.t_tilde_end = 0;
  p.stop_bubbles = 0;
  p.max_steps = steps;
  p.checkpoint_steps = 0;
  p.checkpoint_seconds = 0;
  p.validate_steps = 0;  // (the exact check of 1000 bubbles is slow here; the end is validated)
  p.validate_processes = validate_processes;  // full validation after every process
  p.contacts = contacts;
  return p;
}


// The seeds whose runs used to die, cut down to the few bubbles that matter. A random froth of
// data/scenes/long.ini is the Voronoi froth of random_points(1000, 1000, seed). The points
// within a square window of side W around the point of one bubble, in a periodic box of side
// W, make a froth whose cells near the centre are the very cells of the 1000-bubble froth
// (they start as they did) and whose outer cells close the box. With the model of the
// reference setting, 20-30 such bubbles rerun the contact of the full run: the same walls of
// the same bubbles meet, a few dozen steps earlier or later than in the full froth.
struct CutDown {
  Froth froth;
  std::vector<int64_t> origin;  // bubble -> its id in the 1000-bubble froth
};

CutDown cut_down(uint64_t seed, int32_t bubble, double W) {
  const double L = 1000.0;  // sqrt(1000 bubbles * mean area 1000)
  const std::vector<Vec2> pts = random_points(1000, L, seed);
  const Vec2 c = pts[static_cast<size_t>(bubble)];
  std::vector<Vec2> window;
  CutDown d;
  for (size_t i = 0; i < pts.size(); ++i) {
    double dx = pts[i].x - c.x, dy = pts[i].y - c.y;
    dx -= L * std::round(dx / L);
    dy -= L * std::round(dy / L);
    if (std::fabs(dx) < W / 2 && std::fabs(dy) < W / 2) {
      window.push_back({dx + W / 2, dy + W / 2});
      d.origin.push_back(static_cast<int64_t>(i));
    }
  }
  d.froth = voronoi_froth(W, window);
  fill_gas(d.froth, 1.0);
  return d;
}

// Records the contact events (kind@step:bubbles, ids of the 1000-bubble froth).
struct ContactLog : RunObserver {
  explicit ContactLog(const std::vector<int64_t>& o) : origin(o) {}
  void row(const SeriesRow&) override {}
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void event(const TopoEvent& e, const SeriesRow& w) override {
    if (e.kind != EventKind::Contact && e.kind != EventKind::Flatten) return;
    std::string s = event_kind_name(e.kind) + std::string(":");
    for (size_t i = 0; i < e.bubbles.size(); ++i) {
      if (i) s += ';';
      s += std::to_string(origin.at(static_cast<size_t>(e.bubbles[i])));
    }
    events.push_back(s);
    if (first_step < 0) first_step = w.step;
  }
  void failure(const Froth&, const std::string&) override {}
  const std::vector<int64_t>& origin;
  std::vector<std::string> events;
  int64_t first_step = -1;
};

struct Reproducer {
  uint64_t seed;
  int32_t bubble;     // the bubble around which the froth is cut
  int64_t steps;      // run this long (past the contacts of the full run)
  std::vector<std::string> expected;  // the contact events of the full run, in order
};

void check_reproducer(const Reproducer& rep) {
  // One thread, as the scene has it (the driver leaves the thread count to its caller).
  test::ThreadCountGuard one_thread(1);
  ModelParams m;  // the reference setting of data/scenes/long.ini
  m.D = 0.2;
  m.rc = 0.01;
  int64_t first_contact = -1;
  {
    CutDown d = cut_down(rep.seed, rep.bubble, 150.0);
    ASSERT_GE(d.froth.num_bubbles(), 15);
    ASSERT_LE(d.froth.num_bubbles(), 40);
    RunState s;
    ContactLog log(d.origin);
    RunParams p = reproducer_run(true, rep.steps, true);  // full validation after every process
    p.validate_steps = 10;                                  // and every 10 steps
    // A fresh screen checks the whole froth after every step as well: the running screen,
    // which takes each contact's step and its travel back (took_step_back), misses nothing.
    p.audit_contacts = true;
    const RunResult r = run(d.froth, m, p, s, log);
    EXPECT_EQ(r.end, RunEnd::Finished) << r.reason;
    EXPECT_GT(r.contact_travel_taken_back, 0);  // the audit above covered the cheaper way back
    ASSERT_TRUE(validate(d.froth).valid());
    ASSERT_GE(log.events.size(), rep.expected.size());
    for (size_t i = 0; i < rep.expected.size(); ++i)
      EXPECT_EQ(log.events[i], rep.expected[i]) << "contact event " << i;
    first_contact = log.first_step;
  }
  {
    // Without the screen the same froth is found crossed (or out of cyclic order) by the
    // validation of every 10 steps, within 10 steps of where the screen saw the contact.
    CutDown d = cut_down(rep.seed, rep.bubble, 150.0);
    RunState s;
    ContactLog log(d.origin);
    RunParams p = reproducer_run(false, rep.steps, false);
    p.validate_steps = 10;
    const RunResult r = run(d.froth, m, p, s, log);
    EXPECT_EQ(r.end, RunEnd::Failed);
    EXPECT_GE(r.step, first_contact);
    EXPECT_LE(r.step, first_contact + 10) << r.reason;
  }
}

TEST(Contact, Seed103CutDownRunsOnThroughItsContact) {
  // The reproducer of the issue: seed 103 died at step 1393, the two walls of bubble 370
  // flanking film 1137 (0.11 long) having crossed at step 1375. With the screen, the step that
  // makes them touch is taken back and the contact T1 done on bubbles 351, 370, 371, 368 (its
  // walls converge, so they are flattened to half their curvature); later the same walls, now
  // meeting at the new vertex, would cross again and are flattened.
  check_reproducer({103, 370, 1500, {"contact:351;370;371;368", "flatten:370;368;371"}});
}

TEST(Contact, Seed62CutDownRunsOnThroughItsContacts) {
  // Seed 62 (campaign, early part): two contact T1s in bubble 829, then two walls of 829 at
  // one vertex close on each other again and again and are flattened each time.
  check_reproducer({62, 829, 3200, {"contact:829;830;827;844", "contact:829;844;827;828",
                                    "flatten:829;827;828", "flatten:829;827;828"}});
}

TEST(Contact, Seed65CutDownRunsOnThroughItsContact) {
  // Seed 65 (campaign, early part): two walls of bubble 336 meeting at a vertex close on each
  // other at step 791 of the full run; they are flattened.
  check_reproducer({65, 338, 1000, {"flatten:336;338;337"}});
}

// A cut-down froth (W = 150, as check_reproducer), repeated k x k in a box of
// side k W: the Voronoi froth of its window's points and their copies, so that each copy is
// the same froth as the cut-down one up to the rounding of its shifted coordinates.
Froth repeated_cut_down(uint64_t seed, int32_t bubble, int k = 1) {
  const double W = 150.0;
  const CutDown d = cut_down(seed, bubble, W);
  std::vector<Vec2> pts;
  const double L = 1000.0;
  const std::vector<Vec2> all = random_points(1000, L, seed);
  const Vec2 c = all[static_cast<size_t>(bubble)];
  for (size_t i = 0; i < all.size(); ++i) {
    double dx = all[i].x - c.x, dy = all[i].y - c.y;
    dx -= L * std::round(dx / L);
    dy -= L * std::round(dy / L);
    if (std::fabs(dx) < W / 2 && std::fabs(dy) < W / 2)
      for (int i1 = 0; i1 < k; ++i1)
        for (int j1 = 0; j1 < k; ++j1) pts.push_back({dx + W / 2 + i1 * W, dy + W / 2 + j1 * W});
  }
  Froth f = voronoi_froth(k * W, pts);
  fill_gas(f, 1.0);
  EXPECT_EQ(f.num_bubbles(), k * k * d.froth.num_bubbles());
  return f;
}

TEST(Contact, AMethodOfVariableStepsHandlesTheContactsOfAStepTogether) {
  // In a large froth a long step holds many contacts, each of which took the whole step back
  // and again: the cost of a step grew with the froth's size squared. Four copies of the
  // cut-down froth of seed 103 side by side meet their contacts in the same steps. Multirate
  // (a method of variable steps: the screen collects every contact of the step) takes each
  // such step back once for all four copies, as often as for one copy alone, and handles
  // four times the contacts; forward Euler, the paper's method, keeps its one contact per
  // step taken back (its trajectories are the reference's). Full validation after every
  // process and every 10 steps; a fresh screen audits every step.
  test::ThreadCountGuard one_thread(1);
  ModelParams m;  // the reference setting, as check_reproducer
  m.D = 0.2;
  m.rc = 0.01;
  struct Counted {
    RunResult r;
    int64_t contacts = 0;  // contact T1s and flattens
  };
  auto run_one = [&](int k, const std::string& method, double dt, int64_t steps) {
    Froth f = repeated_cut_down(103, 370, k);
    RunParams p = reproducer_run(true, steps, true);
    p.integrator = method;
    p.dt = dt;
    p.validate_steps = 10;
    p.audit_contacts = true;
    RunState s;
    std::vector<int64_t> origin(static_cast<size_t>(f.num_bubbles()));
    ContactLog log(origin);
    Counted c;
    c.r = run(f, m, p, s, log);
    c.contacts = static_cast<int64_t>(log.events.size());
    EXPECT_EQ(c.r.end, RunEnd::Finished) << method << " x" << k * k << ": " << c.r.reason;
    EXPECT_TRUE(validate(f).valid());
    return c;
  };
  // One copy and four of the same run: four times the contacts; the steps taken back once
  // for all four (collected) or once for each copy's contacts.
  auto compare = [&](const std::string& method, double dt, int64_t steps, bool collected) {
    const Counted one = run_one(1, method, dt, steps), four = run_one(2, method, dt, steps);
    std::printf("%s: one copy %lld contacts, %lld steps taken back; four copies %lld, %lld\n", method.c_str(),
                static_cast<long long>(one.contacts), static_cast<long long>(one.r.contact_retakes),
                static_cast<long long>(four.contacts), static_cast<long long>(four.r.contact_retakes));
    ASSERT_GT(one.contacts, 0) << method;
    EXPECT_EQ(four.contacts, 4 * one.contacts) << method;
    EXPECT_EQ(four.r.contact_retakes, (collected ? 1 : 4) * one.r.contact_retakes) << method;
  };
  compare("multirate", 0.2, 100, true);
  compare("euler", 0.01, 1500, false);
}

TEST(Contact, FilmsThatALongStepBulgesBackAreFlattenedWhereTheStepLeftThem) {
  // Seed 62's cut-down froth (Seed62CutDownRunsOnThroughItsContacts): after two contact T1s
  // in bubble 829 two of its walls at one vertex close on each other again and again. At
  // multirate's slow step of 1, longer than the films' curvature relaxation, flattening them
  // on the froth before the step did not last: the step taken again bulged them back, every
  // time. Multirate now flattens such films on the state its step made when that clears them,
  // and takes the step back only for the rest. Full validation after every process and every
  // 10 steps; a fresh screen audits every step.
  test::ThreadCountGuard one_thread(1);
  ModelParams m;  // the reference setting, as check_reproducer
  m.D = 0.2;
  m.rc = 0.01;
  Froth f = repeated_cut_down(62, 829);
  RunParams p = reproducer_run(true, 50, true);
  p.integrator = "multirate";
  p.dt = 1.0;
  p.validate_steps = 10;
  p.audit_contacts = true;
  RunState s;
  std::vector<int64_t> origin(static_cast<size_t>(f.num_bubbles()));
  ContactLog log(origin);
  const RunResult r = run(f, m, p, s, log);
  int64_t t1s = 0, flattens = 0;
  for (const std::string& e : log.events) (e.rfind("contact:", 0) == 0 ? t1s : flattens) += 1;
  std::printf("%lld contact T1s, %lld flattens, %lld steps taken back in %lld steps\n",
              static_cast<long long>(t1s), static_cast<long long>(flattens),
              static_cast<long long>(r.contact_retakes), static_cast<long long>(r.step));
  EXPECT_EQ(r.end, RunEnd::Finished) << r.reason;
  EXPECT_TRUE(validate(f).valid());
  // Measured: 2 contact T1s and 7 flattens, the step taken back for the T1s only. Before, 166
  // flattens in these 50 steps, the step taken back for each.
  EXPECT_GE(t1s, 1);
  EXPECT_GE(flattens, 1);
  EXPECT_EQ(r.contact_retakes, t1s);
  EXPECT_LT(flattens, 20);
}

}  // namespace
}  // namespace froth
