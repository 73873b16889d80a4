// Topological processes (MODEL.md §4) on constructed froths: topology, geometry and counts
// afterwards, with the full validate after every process.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "dynamics/processes/hold.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/bookkeeping.hpp"
#include "geometry/errors.hpp"
#include "geometry/exact/exact_checks.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

using namespace froth;

namespace {

std::string problems(const ValidationReport& r) {
  std::string s;
  for (const Problem& p : r.problems) s += p.kind + ": " + p.message + "\n";
  return s;
}

Froth hex(int64_t n) { return test::hex_froth_of(n); }

enum class Process { T1, T2 };

// The side bookkeeping of MODEL.md §9 (geometry/bookkeeping.hpp) holds on every event.
void expect_side_bookkeeping(const std::vector<TopoEvent>& events) {
  SideBookkeeping check;
  for (const TopoEvent& e : events)
    EXPECT_EQ(check.add({event_kind_name(e.kind), e.repair.triangle_pair, e.bubbles, e.sides_before, e.sides_after}), "");
  EXPECT_EQ(check.finish(), "");
}

// One process on film or bubble `which` through a fresh engine (ell^2 = 0.1), then the full
// validate; its events in ev. Call it under ASSERT_NO_FATAL_FAILURE.
void process(Froth& f, Process kind, int32_t which, std::vector<TopoEvent>& ev) {
  TopologyEngine topo(ModelParams{});
  std::string why;
  ev.clear();
  ASSERT_TRUE(kind == Process::T1 ? topo.t1(f, which, 0.1, ev, why) : topo.t2(f, which, 0.1, ev, why))
      << why;
  ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
  ASSERT_NO_FATAL_FAILURE(expect_side_bookkeeping(ev));
}

// Side number of every bubble by stable id.
std::map<int64_t, int> sides_by_id(const Froth& f) {
  std::map<int64_t, int> m;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) m[f.bubble_id[b]] = f.sides(b);
  return m;
}

// Pairs of stable ids of bubbles that share a film.
std::set<std::pair<int64_t, int64_t>> adjacency(const Froth& f) {
  std::set<std::pair<int64_t, int64_t>> s;
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const int64_t a = f.bubble_id[f.he_bubble[2 * e]], b = f.bubble_id[f.he_bubble[2 * e + 1]];
    s.insert({std::min(a, b), std::max(a, b)});
  }
  return s;
}

int32_t bubble_with_sides(const Froth& f, int n) {
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    if (f.sides(b) == n) return b;
  return -1;
}

// The mirror image x -> Lx - x: the same bubbles with every boundary reversed.
Froth mirror(const Froth& f) {
  std::vector<int32_t> offsets, cycles;
  test::bubble_cycles(f, offsets, cycles);
  for (size_t b = 0; b + 1 < offsets.size(); ++b)
    std::reverse(cycles.begin() + offsets[b], cycles.begin() + offsets[b + 1]);
  std::vector<double> x = f.x;
  for (double& v : x) v = f.box.Lx - v;
  Froth g = build_froth(f.box, x, f.y, offsets, cycles);
  g.gas = f.gas;
  return g;
}

// Moves the two vertices of film e symmetrically toward its midpoint until it has `length`:
// a film about to trigger, in an otherwise regular neighbourhood.
void shrink_film(Froth& f, int32_t e, double length) {
  const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
  const Vec2 c = f.chord(2 * e), mid = f.pos(u) + 0.5 * c;
  const Vec2 half = (0.5 * length / norm(c)) * c;
  const Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
  f.x[u] = pu.x;
  f.y[u] = pu.y;
  f.x[v] = pv.x;
  f.y[v] = pv.y;
}

// The four other films at the two ends of film e, counter-clockwise around its midpoint:
// [a2, a1] at its tail, [b2, b1] at its head (the order the resolution uses).
std::vector<int32_t> four_spokes(const Froth& f, int32_t e) {
  std::vector<int32_t> out;
  for (int32_t h : {2 * e, 2 * e + 1}) {
    const int32_t v = f.he_origin[h];
    int j = 0;
    while (f.vertex_he[3 * v + j] != h) ++j;
    out.push_back(f.vertex_he[3 * v + (j + 2) % 3]);
    out.push_back(f.vertex_he[3 * v + (j + 1) % 3]);
  }
  return out;
}

// Curves the film of spoke s so that its tangent at the spoke's origin is turned by beta
// (counter-clockwise positive) from its chord.
void turn_spoke(Froth& f, int32_t s, double beta_degrees) {
  const double k = -2.0 * std::sin(beta_degrees * std::numbers::pi / 180.0) / norm(f.chord(s));
  f.kappa[s >> 1] = (s & 1) ? -k : k;
}

// A hexagonal froth with film 40 squeezed below rc and its four neighbouring films curved so
// that each tail film's tangent comes toward the neighbouring head film's (the shape a film
// has as it shrinks in a coarsening froth): the forces favour a T1.
Froth prepared_t1(int32_t e) {
  Froth f = hex(48);
  shrink_film(f, e, 0.005);
  const std::vector<int32_t> S = four_spokes(f, e);
  turn_spoke(f, S[0], -35);
  turn_spoke(f, S[1], 35);
  turn_spoke(f, S[2], -35);
  turn_spoke(f, S[3], 35);
  fill_gas(f, 1.0);
  return f;
}

}  // namespace

TEST(Topology, T1BetweenFourHexagons) {
  // Squeezing the film alone leaves the hexagons pulling it back open (a T1 that reverts);
  // with the neighbouring films curved the forces favour the new topology.
  const int32_t e = 40;
  Froth f = prepared_t1(e);
  ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
  const int32_t A = f.he_bubble[2 * e], B = f.he_bubble[2 * e + 1];
  const Vec2 old_chord = f.chord(2 * e);
  const int64_t idA = f.bubble_id[A], idB = f.bubble_id[B];
  std::vector<TopoEvent> ev;
  ASSERT_NO_FATAL_FAILURE(process(f, Process::T1, e, ev));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::T1);
  EXPECT_TRUE(ev[0].macroscopic);  // four hexagons of area 1000 >> ell^2 = 0.1
  EXPECT_EQ(f.num_bubbles(), 48);
  EXPECT_EQ(f.num_vertices(), 96);
  EXPECT_EQ(f.num_films(), 144);
  // The film's two bubbles lose a side, the two at its ends gain one: 5, 5, 7, 7.
  const auto sides = sides_by_id(f);
  EXPECT_EQ(sides.at(idA), 5);
  EXPECT_EQ(sides.at(idB), 5);
  std::multiset<int> all;
  for (const auto& [id, n] : sides) all.insert(n);
  EXPECT_EQ(all.count(7), 2u);
  EXPECT_EQ(all.count(6), 44u);
  // The new film: straight, length rc (to round-off of coordinates ~1e-13), perpendicular
  // to the old one, and A and B no longer touch.
  const Vec2 c = f.chord(2 * e);
  EXPECT_EQ(f.kappa[e], 0.0);
  EXPECT_NEAR(norm(c), 0.01, 1e-9);
  EXPECT_NEAR(dot(c, old_chord) / (norm(c) * norm(old_chord)), 0.0, 1e-9);
  EXPECT_EQ(adjacency(f).count({std::min(idA, idB), std::max(idA, idB)}), 0u);
}

TEST(Topology, AMacroscopicT1IsBlockedUnderTheMicroscopicRuleAndAMicroscopicOneIsNot) {
  // model.t1 = microscopic (MODEL.md §9): the film whose forces favour a T1 (as in
  // T1BetweenFourHexagons), between four hexagons of area 1000 above ell^2, is resolved back
  // to the old network, logged as T1_blocked, with a new film a hair longer than rc
  // (processes/hold.hpp) exempt from the trigger for fresh_time. With ell^2 above the
  // hexagons' area the same T1 is microscopic and goes on.
  const int32_t e = 40;
  ModelParams m;
  m.t1 = T1Rule::Microscopic;
  {
    Froth f = prepared_t1(e);
    const auto before = adjacency(f);
    const auto sides = sides_by_id(f);
    TopologyEngine topo(m);
    EXPECT_TRUE(topo.t1_blocked(f, e, 0.1));
    std::vector<TopoEvent> ev;
    std::string why;
    ASSERT_TRUE(topo.t1(f, e, 0.1, ev, why)) << why;
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].kind, EventKind::T1Blocked);
    EXPECT_STREQ(event_kind_name(ev[0].kind), "T1_blocked");
    EXPECT_TRUE(ev[0].macroscopic);
    ASSERT_EQ(ev[0].bubbles.size(), 4u);
    for (double a : ev[0].areas) EXPECT_GT(a, 0.1);
    EXPECT_EQ(adjacency(f), before);
    EXPECT_EQ(sides_by_id(f), sides);  // no side number changes
    // A hair over rc (held there), to the round-off of vertex positions of order 100 (1e-12).
    EXPECT_NEAR(norm(f.chord(2 * e)), kBlockedLength * 0.01, 1e-12);
    EXPECT_EQ(f.film_fresh_until[e], f.time + m.fresh_time);
  }
  {
    Froth f = prepared_t1(e);
    TopologyEngine topo(m);
    const double ell2 = 2000.0;  // every bubble below ell^2: the T1 is microscopic
    EXPECT_FALSE(topo.t1_blocked(f, e, ell2));
    std::vector<TopoEvent> ev;
    std::string why;
    ASSERT_TRUE(topo.t1(f, e, ell2, ev, why)) << why;
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].kind, EventKind::T1);
    EXPECT_FALSE(ev[0].macroscopic);
  }
  EXPECT_FALSE(TopologyEngine(ModelParams{}).t1_blocked(prepared_t1(e), e, 0.1)) << "the rule all blocks nothing";
}

TEST(Topology, T1RevertsWhenTheForcesFavourTheOldTopology) {
  // A film squeezed below rc with the two other films at its tail curved toward each other
  // (tangents at the merged vertex ~12 degrees apart): that pair has by far the largest
  // centre-of-force |F|, so the four-fold vertex splits back into the old topology.
  Froth f = hex(48);
  const int32_t e = 40, u = f.he_origin[2 * e];
  shrink_film(f, e, 0.005);
  (void)u;
  const std::vector<int32_t> S = four_spokes(f, e);
  turn_spoke(f, S[0], 35);  // the two tail films toward each other
  turn_spoke(f, S[1], -35);
  fill_gas(f, 1.0);
  ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
  const auto before = adjacency(f);
  std::vector<TopoEvent> ev;
  ASSERT_NO_FATAL_FAILURE(process(f, Process::T1, e, ev));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::T1Reverted);
  EXPECT_EQ(adjacency(f), before);  // the same network, the film now of length rc
  EXPECT_NEAR(norm(f.chord(2 * e)), 0.01, 1e-9);
}

TEST(Topology, ShortFilmOnATriangleIsAT2Of3) {
  Froth f = test::random_froth(300, 4);
  const int32_t tri = bubble_with_sides(f, 3);
  ASSERT_GE(tri, 0);
  const int64_t id = f.bubble_id[tri];
  const int32_t e = f.bubble_he[tri] >> 1;
  std::vector<TopoEvent> ev;
  ASSERT_NO_FATAL_FAILURE(process(f, Process::T1, e, ev));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::T2);
  EXPECT_EQ(ev[0].sides, 3);
  EXPECT_EQ(ev[0].bubbles[0], id);
  EXPECT_EQ(f.num_bubbles(), 299);
  EXPECT_EQ(sides_by_id(f).count(id), 0u);
}

TEST(Topology, T2OfThreeFourAndFiveSidedBubbles) {
  for (int n : {3, 4, 5}) {
    Froth f = test::random_froth(400, 7);
    const int32_t b = bubble_with_sides(f, n);
    ASSERT_GE(b, 0) << n;
    const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
    std::set<int64_t> neighbours;
    int before = 0;
    {
      int32_t h = f.bubble_he[b];
      do {
        neighbours.insert(f.bubble_id[f.he_bubble[h ^ 1]]);
        h = f.he_next[h];
      } while (h != f.bubble_he[b]);
      for (int32_t k = 0; k < F; ++k)
        if (neighbours.count(f.bubble_id[k])) before += f.sides(k);
    }
    const double gas_before = [&] { double g = 0; for (double x : f.gas) g += x; return g; }();
    const double lost = f.gas[b];
    std::vector<TopoEvent> ev;
    ASSERT_NO_FATAL_FAILURE(process(f, Process::T2, b, ev));
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].sides, n);
    // One bubble, two vertices and three films fewer; the neighbours' sides change by n - 6
    // in total (they lose the n shared films and gain two sides per new film, n - 3 of them).
    EXPECT_EQ(f.num_bubbles(), F - 1);
    EXPECT_EQ(f.num_vertices(), V - 2);
    EXPECT_EQ(f.num_films(), E - 3);
    int after = 0;
    for (int32_t k = 0; k < f.num_bubbles(); ++k)
      if (neighbours.count(f.bubble_id[k])) after += f.sides(k);
    EXPECT_EQ(after - before, n - 6) << n;
    // Bubble by bubble (events.csv's sides_before and sides_after): every neighbour loses its
    // film with the bubble, and the bubbles beside two of the n - 3 new films gain one, so
    // that a T2 of 5 sides raises one neighbour (MODEL.md §9 says none).
    ASSERT_EQ(ev[0].sides_after.size(), ev[0].bubbles.size());
    EXPECT_EQ(ev[0].sides_before[0], n);
    EXPECT_EQ(ev[0].sides_after[0], 0);
    int raised = 0;
    for (size_t i = 1; i < ev[0].bubbles.size(); ++i) {
      EXPECT_EQ(ev[0].sides_after[i], sides_by_id(f).at(ev[0].bubbles[i]));
      EXPECT_GE(ev[0].sides_after[i] - ev[0].sides_before[i], -1);
      raised += ev[0].sides_after[i] > ev[0].sides_before[i];
    }
    EXPECT_EQ(raised, n == 5 ? 1 : 0) << n;
    const double gas_after = [&] { double g = 0; for (double x : f.gas) g += x; return g; }();
    EXPECT_NEAR(gas_after, gas_before - lost, 1e-9 * gas_before);  // its gas goes with it
  }
}

TEST(Topology, T2ResolutionFollowsTheLargerForceInBothMirrorImages) {
  for (int n : {4, 5}) {
    const Froth base = test::random_froth(400, 11);
    const int32_t b = bubble_with_sides(base, n);
    ASSERT_GE(b, 0);
    // The first split predicted from the tangents at the centroid: the neighbours on either
    // side of the pair with the largest |F| come to share the new film.
    const Vec2 m = bubble_centroid(base, b);
    std::vector<int32_t> outer, face;
    {
      int32_t h = base.bubble_he[b];
      for (int k = 0; k < n; ++k, h = base.he_next[h]) {
        const int32_t v = base.he_origin[h];
        const int32_t prev_twin = base.he_next[h] ^ 1;
        (void)prev_twin;
        for (int j = 0; j < 3; ++j) {
          const int32_t s = base.vertex_he[3 * v + j];
          if (base.he_bubble[s] != b && base.he_bubble[s ^ 1] != b) outer.push_back(s);
        }
        face.push_back(base.he_bubble[h ^ 1]);
      }
    }
    ASSERT_EQ(static_cast<int>(outer.size()), n);
    std::vector<Vec2> t(n);
    Vec2 mean{0, 0};
    for (int k = 0; k < n; ++k) {
      t[k] = arc_geometry(base.box.min_image(base.pos(base.head(outer[k])) - m), base.kappa_of(outer[k])).ta;
      mean = mean + (1.0 / n) * t[k];
    }
    int best = 0;
    for (int k = 1; k < n; ++k)
      if (norm(t[k] + t[(k + 1) % n] - 2.0 * mean) > norm(t[best] + t[(best + 1) % n] - 2.0 * mean)) best = k;
    const int64_t p = base.bubble_id[face[(best + n - 1) % n]], q = base.bubble_id[face[(best + 1) % n]];
    std::set<std::set<std::pair<int64_t, int64_t>>> results;
    for (bool mirrored : {false, true}) {
      Froth f = mirrored ? mirror(base) : base;
      fill_gas(f, 1.0);
      std::vector<TopoEvent> ev;
      ASSERT_NO_FATAL_FAILURE(process(f, Process::T2, b, ev));
      const auto adj = adjacency(f);
      EXPECT_EQ(adj.count({std::min(p, q), std::max(p, q)}), 1u) << "n " << n << " mirrored " << mirrored;
      results.insert(adj);
    }
    EXPECT_EQ(results.size(), 1u) << "the two mirror images resolved differently, n " << n;
  }
}

namespace {

// Collects events and validates the froth after every step with a process (the driver's
// validate_processes), for driver-level tests.
class Recorder : public RunObserver {
 public:
  std::vector<TopoEvent> events;
  void row(const SeriesRow&) override {}
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void failure(const Froth&, const std::string& m) override { message = m; }
  void event(const TopoEvent& e, const SeriesRow&) override { events.push_back(e); }
  std::string message;
};

}  // namespace

TEST(Topology, TwoTriggersSharingAVertexInOneStep) {
  Froth f = test::random_froth(200, 5, 6);
  // The vertex whose two shortest films are shortest; rc just above the longer of the two.
  double best = 1e300;
  int32_t at = -1;
  for (int32_t v = 0; v < f.num_vertices(); ++v) {
    double l[3];
    for (int j = 0; j < 3; ++j) l[j] = norm(f.chord(f.vertex_he[3 * v + j]));
    std::sort(l, l + 3);
    if (l[1] < best) {
      best = l[1];
      at = v;
    }
  }
  ASSERT_GE(at, 0);
  ModelParams m;
  m.rc = 1.001 * best;
  RunParams p;
  p.max_steps = 1;
  p.t_tilde_end = 0;
  p.stop_bubbles = 0;
  p.validate_processes = true;
  RunState s;
  Recorder rec;
  const RunResult r = run(f, m, p, s, rec);
  ASSERT_NE(r.end, RunEnd::Failed) << rec.message;
  EXPECT_GE(rec.events.size(), 2u);  // both films (and any other below rc), one after another
  EXPECT_TRUE(validate(f).valid());
}

TEST(Topology, NewFilmDoesNotFlipBackAndForth) {
  // After a T1 the new film has length rc: exactly at the trigger, and below it by round-off
  // half of the time. It is exempt while fresh, so the next steps do not undo the T1 (which
  // without the exemption would re-trigger at once); pulled apart by the tension, it grows.
  for (double shrink : {1.0, 0.9}) {
    const int32_t e = 40;
    Froth f = prepared_t1(e);
    std::vector<TopoEvent> ev;
    ASSERT_NO_FATAL_FAILURE(process(f, Process::T1, e, ev));
    ASSERT_EQ(ev[0].kind, EventKind::T1);
    // Optionally below rc outright (as a shrinking neighbour could leave it).
    const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
    const Vec2 mid = f.pos(u) + 0.5 * f.chord(2 * e), half = (0.5 * shrink) * f.chord(2 * e);
    const Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
    f.x[u] = pu.x;
    f.y[u] = pu.y;
    f.x[v] = pv.x;
    f.y[v] = pv.y;
    RunParams p;
    p.max_steps = 100;
    p.t_tilde_end = 0;
    p.stop_bubbles = 0;
    p.validate_processes = true;
    RunState s;
    Recorder rec;
    const RunResult r = run(f, ModelParams{}, p, s, rec);
    ASSERT_NE(r.end, RunEnd::Failed) << rec.message;
    EXPECT_TRUE(rec.events.empty()) << rec.events.size() << " processes, first " << event_kind_name(rec.events[0].kind);
    EXPECT_GT(norm(f.chord(2 * e)), 0.01 * 5);  // grown well past rc
  }
}

TEST(Topology, ABlockedFilmIsHeldAtRcByEveryIntegrator) {
  // model.t1 = microscopic: the film of T1BetweenFourHexagons, whose curved neighbours keep
  // pulling it shut, is blocked once and then held a hair over rc (processes/hold.hpp) for
  // t~ = 1 (t = 5, the spokes relax over L / (gamma sigma) ~ 30). Without the hold its own
  // tension closes it below rc / 4 in about 3 rc / (4 gamma sigma) = 0.0075 and it is blocked
  // again every ~0.1 (fresh_time): dozens of blocks.
  const int32_t e = 40;
  ModelParams m;
  m.t1 = T1Rule::Microscopic;
  for (const char* method : {"euler", "heun", "adaptive", "multirate"}) {
    Froth f = prepared_t1(e);
    RunParams p;
    p.integrator = method;
    p.dt = std::string(method) == "multirate" ? 0.2 : 0.01;
    p.t_tilde_end = 1.0;
    p.stop_bubbles = 0;
    p.validate_processes = true;
    RunState s;
    Recorder rec;
    const RunResult r = run(f, m, p, s, rec);
    ASSERT_NE(r.end, RunEnd::Failed) << method << ": " << rec.message;
    int blocked = 0;
    for (const TopoEvent& ev : rec.events) blocked += ev.kind == EventKind::T1Blocked;
    EXPECT_EQ(blocked, 1) << method << ": " << rec.events.size() << " processes";
    EXPECT_EQ(rec.events.size(), 1u) << method;
    EXPECT_GE(norm(f.chord(2 * e)), 0.01) << method;
    EXPECT_TRUE(validate(f).valid()) << method << ": " << problems(validate(f));
  }
}

TEST(Topology, FreshTimeIsTheModelsAndSwitchesTheExemption) {
  // model.fresh_time (triggers.hpp) sets how long a new film is exempt: the film made at
  // t = 2 is marked fresh until 2 + fresh_time, exactly (one addition).
  const int32_t e = 40;
  ModelParams m;
  m.fresh_time = 0.37;
  {
    Froth f = prepared_t1(e);
    f.time = 2.0;
    TopologyEngine topo(m);
    std::vector<TopoEvent> ev;
    std::string why;
    ASSERT_TRUE(topo.t1(f, e, 0.1, ev, why)) << why;
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    EXPECT_EQ(f.film_fresh_until[e], 2.0 + 0.37);
  }
  // A new film squeezed to 0.3 rc (above the floor rc/4, so exempt while fresh), stepped with
  // dt = 1e-4: with the default exemption (0.1, a thousand steps) no process happens in 20
  // steps; with fresh_time = 1e-3 the film is due again after 10 steps, still below rc (it
  // grows by about 2 gamma sigma dt a step), and a process happens on it.
  for (double fresh : {0.1, 1e-3}) {
    m.fresh_time = fresh;
    Froth f = prepared_t1(e);
    std::vector<TopoEvent> ev;
    TopologyEngine topo(m);
    std::string why;
    ASSERT_TRUE(topo.t1(f, e, 0.1, ev, why)) << why;
    const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
    const Vec2 mid = f.pos(u) + 0.5 * f.chord(2 * e), half = 0.15 * f.chord(2 * e);
    const Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
    f.x[u] = pu.x;
    f.y[u] = pu.y;
    f.x[v] = pv.x;
    f.y[v] = pv.y;
    RunParams p;
    p.dt = 1e-4;
    p.max_steps = 20;
    p.t_tilde_end = 0;
    p.stop_bubbles = 0;
    p.validate_processes = true;
    RunState s;
    Recorder rec;
    const RunResult r = run(f, m, p, s, rec);
    ASSERT_NE(r.end, RunEnd::Failed) << rec.message;
    EXPECT_EQ(rec.events.empty(), fresh == 0.1) << "fresh_time " << fresh;
  }
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    m.fresh_time = bad;
    EXPECT_THROW(check_model_params(m), InputError) << bad;
  }
}

TEST(Topology, EventKindsAndRepairsAreWrittenAsTheLogNamesThem) {
  // The kind and repair columns of events.csv (docs/outputs.md; scripts/studies/campaign_report.py
  // reads them).
  EXPECT_STREQ(event_kind_name(EventKind::T1), "T1");
  EXPECT_STREQ(event_kind_name(EventKind::T1Reverted), "T1_reverted");
  EXPECT_STREQ(event_kind_name(EventKind::Contact), "contact");
  EXPECT_STREQ(event_kind_name(EventKind::Flatten), "flatten");
  EXPECT_STREQ(event_kind_name(EventKind::T2), "T2");
  Repair r;
  EXPECT_FALSE(r.any());
  EXPECT_EQ(repair_text(EventKind::T1, r), "");
  r.other_split = true;
  EXPECT_EQ(repair_text(EventKind::T2, r), "other_split");
  r.short_film = true;
  EXPECT_EQ(repair_text(EventKind::T1, r), "short_film+other_split");
  r.scale = 0.125;
  EXPECT_EQ(repair_text(EventKind::T1Reverted, r), "short_film+other_split+walls_x0.125");
  r.triangle_first = 2;
  EXPECT_EQ(repair_text(EventKind::T2, r), "short_film+other_split+walls_x0.125+triangle_first+triangle_first");
  Repair w;
  w.scale = 0.0;
  EXPECT_EQ(repair_text(EventKind::Contact, w), "walls_x0");
  w.triangle_first = 1;
  EXPECT_EQ(repair_text(EventKind::T2, w), "walls_x0+triangle_first");
  for (double s : {0.5, 0.25, 0.125, 0.0625, 0.0}) {
    Repair f;
    f.scale = s;
    EXPECT_TRUE(f.any() || s == 1.0);
    EXPECT_EQ(repair_text(EventKind::Flatten, f), "x" + std::string(s == 0.5 ? "0.5" : s == 0.25 ? "0.25" : s == 0.125 ? "0.125" : s == 0.0625 ? "0.0625" : "0"));
  }
}

namespace {

// Every byte of a froth's state (arrays, time, box, ids, meta), to compare before and after.
std::string image(const Froth& f) {
  std::string s;
  auto put = [&s](const void* p, size_t n) { s.append(static_cast<const char*>(p), n); };
  auto vec = [&](const auto& v) {
    const size_t n = v.size();
    put(&n, sizeof n);
    put(v.data(), n * sizeof v[0]);
  };
  put(&f.box, sizeof f.box);
  put(&f.time, sizeof f.time);
  put(&f.next_bubble_id, sizeof f.next_bubble_id);
  vec(f.x), vec(f.y), vec(f.vertex_he), vec(f.he_origin), vec(f.he_next), vec(f.he_bubble);
  vec(f.kappa), vec(f.gas), vec(f.bubble_he), vec(f.bubble_id), vec(f.bubble_sides_at_ell);
  vec(f.film_fresh_until), vec(f.bubble_row_area);
  put(&f.row_time, sizeof f.row_time);
  for (const auto& [k, v] : f.meta) s += k + "=" + v + ";";
  return s;
}

// A bubble with n sides that borders a three-sided one (-1 if none); its triangle in tri.
int32_t next_to_triangle(const Froth& f, int n, int32_t& tri) {
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    if (f.sides(b) != n) continue;
    int32_t h = f.bubble_he[b];
    do {
      if (f.sides(f.he_bubble[h ^ 1]) == 3) {
        tri = f.he_bubble[h ^ 1];
        return b;
      }
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
  }
  return -1;
}

}  // namespace

TEST(Topology, AShortFilmOfATriangleIsNeverHeldButIsItsT2) {
  // model.t1 = microscopic blocks T1s, not T2s: a film shorter than rc on a triangle is its
  // T2 (MODEL.md §4) under every rule, so it is never held, even with all four bubbles above
  // ell^2. (Held, it would keep the triangle's base at rc while the triangle shrinks to a
  // sliver, instead of its T2.) The film of another bubble in the same place is held, as
  // hold.hpp says.
  ModelParams m;
  m.t1 = T1Rule::Microscopic;
  Froth f = test::random_froth(300, 4, 1);
  const double ell2 = m.rc * std::sqrt(1e3);  // rc L at the start, mean area 1000
  // A triangle (its area well above ell^2) and a bubble of four or more sides beside it.
  int32_t tri = -1, six = -1;
  for (int32_t t = 0; t < f.num_bubbles() && six < 0; ++t) {
    if (f.sides(t) != 3 || !(bubble_area(f, t) > 30.0 * ell2)) continue;
    tri = t;
    six = f.he_bubble[f.bubble_he[t] ^ 1];
  }
  ASSERT_GE(six, 0);
  ASSERT_GT(f.sides(six), 3);
  const int64_t tri_id = f.bubble_id[tri];
  const int32_t e = f.bubble_he[tri] >> 1;  // a film of the triangle
  int32_t other = -1;                       // a film of that bubble's away from the triangle
  for (int32_t h = f.bubble_he[six];; h = f.he_next[h]) {
    const int32_t o = h >> 1, u = f.he_origin[2 * o], v = f.he_origin[2 * o + 1];
    bool clear = true;
    for (int32_t g = f.bubble_he[tri];;) {
      clear = clear && f.he_origin[g] != u && f.he_origin[g] != v;
      if ((g = f.he_next[g]) == f.bubble_he[tri]) break;
    }
    if (clear && f.sides(f.he_bubble[h ^ 1]) > 3) {
      other = o;
      break;
    }
    ASSERT_NE(f.he_next[h], f.bubble_he[six]) << "no film of bubble " << six << " away from its triangle";
  }
  shrink_film(f, e, 1.0005 * m.rc);
  shrink_film(f, other, 1.0005 * m.rc);
  // A triangle whose film is at rc is a sliver of area about rc h / 2 below ell^2 = rc L; its
  // two other films bulged out (sagitta a tenth of the chord, as a triangle's pressure does)
  // give it an area well above ell^2.
  for (int32_t h = f.bubble_he[tri];;) {
    const int32_t g = h >> 1;
    if (g != e) {
      const double a0 = bubble_area(f, tri), k = 0.8 / norm(f.chord(2 * g));
      f.kappa[g] = k;
      if (bubble_area(f, tri) < a0) f.kappa[g] = -k;
    }
    if ((h = f.he_next[h]) == f.bubble_he[tri]) break;
  }
  ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
  {  // the triangle film's four bubbles are all above ell^2: only its triangle spares it
    int32_t a2, a1, b2, b1;
    others_ccw(f, 2 * e, a2, a1);
    others_ccw(f, 2 * e + 1, b2, b1);
    for (int32_t b : {f.he_bubble[2 * e], f.he_bubble[2 * e + 1], f.he_bubble[a2], f.he_bubble[b2]})
      ASSERT_GT(bubble_area(f, b), ell2) << "bubble " << b;
  }
  TopologyEngine topo(m);
  EXPECT_FALSE(topo.t1_blocked(f, e, ell2));
  EXPECT_TRUE(topo.t1_blocked(f, other, ell2));
  RateEvaluator eval(m);
  eval.set_ell2(ell2);
  Rates r;
  eval.evaluate(f, r);
  EXPECT_EQ(r.held, std::vector<int32_t>{other});
  // Its trigger is the triangle's T2 under the microscopic rule too, bookkept.
  std::vector<TopoEvent> ev;
  std::string why;
  ASSERT_TRUE(topo.t1(f, e, ell2, ev, why)) << why;
  ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::T2);
  EXPECT_EQ(ev[0].sides, 3);
  EXPECT_EQ(ev[0].bubbles[0], tri_id);
  ASSERT_NO_FATAL_FAILURE(expect_side_bookkeeping(ev));
}

TEST(Topology, EveryKindOfFailedProcessLeavesTheFrothByteForByte) {
  // The undo log (undo.hpp) takes back every edit of a failed try; a veto on the local check
  // makes every try fail after its edits are made.
  const auto always = [](EventKind, int64_t) { return true; };
  std::vector<TopoEvent> ev;
  std::string why;
  {  // T1, through all four splits and the four flattenings of the walls.
    Froth f = prepared_t1(40);
    const std::string before = image(f);
    TopologyEngine topo(ModelParams{});
    topo.set_veto_for_tests(always);
    EXPECT_FALSE(topo.t1(f, 40, 0.1, ev, why));
    EXPECT_TRUE(ev.empty());
    EXPECT_EQ(image(f), before);
    EXPECT_NE(why.find("vetoed"), std::string::npos) << why;
  }
  {  // A contact T1 with its two walls.
    Froth f = prepared_t1(40);
    const std::vector<int32_t> S = four_spokes(f, 40);
    const std::array<int32_t, 2> walls = {S[0] >> 1, S[2] >> 1};
    const std::string before = image(f);
    TopologyEngine topo(ModelParams{});
    topo.set_veto_for_tests(always);
    EXPECT_FALSE(topo.t1(f, 40, 0.1, ev, why, &walls));
    EXPECT_EQ(image(f), before);
  }
  for (int n : {3, 4, 5}) {  // T2 with its compaction (vertices, films and the bubble moved).
    Froth f = test::random_froth(400, 7);
    const int32_t b = bubble_with_sides(f, n);
    ASSERT_GE(b, 0);
    const std::string before = image(f);
    TopologyEngine topo(ModelParams{});
    topo.set_veto_for_tests(always);
    EXPECT_FALSE(topo.t2(f, b, 0.1, ev, why)) << n;
    EXPECT_TRUE(ev.empty());
    EXPECT_EQ(image(f), before) << n;
  }
}

TEST(Topology, ForcedProcessesOnALargeFrothWithTheIndexEqualTheScan) {
  // 10^5 bubbles with K films squeezed below rc, spread over the froth (as froth_bench_process
  // does), then K forced T1s through one engine as one step's processes: with the spatial
  // index (begin_processes) and without it (every check scans the froth), the froths must be
  // the same byte for byte, and valid. Then 1000 such processes with the index, validated.
  Froth base = test::random_froth(100000, 3);
  auto squeeze = [](Froth& f, int32_t K) {
    std::vector<int32_t> films;
    const int32_t E = f.num_films();
    for (int32_t k = 0; k < K; ++k) {
      const int32_t e = static_cast<int32_t>(static_cast<int64_t>(k) * E / K);
      const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
      const Vec2 c = f.chord(2 * e), mid = f.pos(u) + 0.5 * c, half = (0.0025 / norm(c)) * c;
      const Vec2 pu = f.box.wrap(mid - half), pv = f.box.wrap(mid + half);
      f.x[u] = pu.x, f.y[u] = pu.y, f.x[v] = pv.x, f.y[v] = pv.y;
      films.push_back(e);
    }
    return films;
  };
  auto run_all = [](Froth& f, const std::vector<int32_t>& films, bool indexed) {
    TopologyEngine topo(ModelParams{});
    std::vector<TopoEvent> ev;
    std::string why;
    int64_t done = 0;
    if (indexed) topo.begin_processes();
    for (int32_t e : films) {
      if (e >= f.num_films() || norm(f.chord(2 * e)) >= 0.01) continue;  // gone in a T2
      done += topo.t1(f, e, 0.1, ev, why);
      topo.changes().clear();
    }
    if (indexed) topo.end_processes();
    return done;
  };
  {
    Froth a = base;
    const std::vector<int32_t> films = squeeze(a, 100);
    Froth b = a;
    const int64_t na = run_all(a, films, true), nb = run_all(b, films, false);
    EXPECT_EQ(na, nb);
    EXPECT_GT(na, 90);
    EXPECT_EQ(image(a), image(b));
    ASSERT_TRUE(validate(a).valid()) << problems(validate(a));
  }
  Froth f = base;
  const std::vector<int32_t> films = squeeze(f, 1000);
  EXPECT_GT(run_all(f, films, true), 950);
  EXPECT_TRUE(validate(f).valid()) << problems(validate(f));
}

TEST(Topology, AFailedRetryAfterItsTriangleBringsTheTriangleBack) {
  // A T2 that fails makes a neighbouring triangle vanish first and retries. If the retry
  // fails as well, the froth must be as it was: the triangle back (before the undo log, one
  // shared backup was overwritten by the retry and the triangle stayed gone).
  for (int n : {4, 5}) {
    Froth f;
    int32_t tri = -1, b = -1;
    for (uint64_t seed = 1; seed <= 40 && b < 0; ++seed) {  // triangles are rare: look for one
      f = test::random_froth(400, seed);
      b = next_to_triangle(f, n, tri);
    }
    ASSERT_GE(b, 0) << n;
    const int64_t id = f.bubble_id[b], tri_id = f.bubble_id[tri];
    const std::string before = image(f);
    std::vector<TopoEvent> ev;
    std::string why;
    {
      TopologyEngine topo(ModelParams{});
      topo.set_veto_for_tests([id](EventKind k, int64_t bubble) { return k == EventKind::T2 && bubble == id; });
      EXPECT_FALSE(topo.t2(f, b, 0.1, ev, why));
      EXPECT_TRUE(ev.empty());
      EXPECT_EQ(image(f), before) << n;
    }
    // With only the first tries failing, the retry succeeds: the triangle first, then b.
    int tries = 0;
    TopologyEngine topo(ModelParams{});
    topo.set_veto_for_tests([&](EventKind k, int64_t bubble) {
      return k == EventKind::T2 && bubble == id && tries++ < 4;
    });
    ASSERT_TRUE(topo.t2(f, b, 0.1, ev, why)) << why;
    ASSERT_EQ(ev.size(), 2u);
    EXPECT_EQ(ev[0].bubbles[0], tri_id);
    EXPECT_EQ(ev[0].repair.triangle_first, 1);
    EXPECT_EQ(ev[1].bubbles[0], id);
    EXPECT_EQ(f.num_bubbles(), 398);
    EXPECT_TRUE(validate(f).valid()) << problems(validate(f));
    expect_side_bookkeeping(ev);
  }
}

namespace {

// Bubbles i and j of f trade places in the arrays (nothing else changes).
void swap_bubbles(Froth& f, int32_t i, int32_t j) {
  for (int32_t& b : f.he_bubble) b = b == i ? j : b == j ? i : b;
  std::swap(f.gas[i], f.gas[j]);
  std::swap(f.bubble_he[i], f.bubble_he[j]);
  std::swap(f.bubble_id[i], f.bubble_id[j]);
  std::swap(f.bubble_sides_at_ell[i], f.bubble_sides_at_ell[j]);
  std::swap(f.bubble_row_area[i], f.bubble_row_area[j]);
}

}  // namespace

TEST(Topology, ARetriedT2CountsTheNeighbourThatTookItsTrianglesPlace) {
  // The retry of AFailedRetryAfterItsTriangleBringsTheTriangleBack, with one of b's other
  // neighbours made the last bubble: the triangle's removal moves it into the triangle's slot,
  // and b's event, taken after that removal, names it there. The sides after the process were
  // read through every compaction move since the first event, the triangle's too, so that
  // neighbour read as vanished (0 sides) and the side bookkeeping failed the process.
  for (int n : {4, 5}) {
    Froth f;
    int32_t tri = -1, b = -1;
    for (uint64_t seed = 1; seed <= 40 && b < 0; ++seed) {
      f = test::random_froth(400, seed);
      b = next_to_triangle(f, n, tri);
    }
    ASSERT_GE(b, 0) << n;
    int32_t other = -1;
    for (int32_t h = f.bubble_he[b], k = 0; k < f.sides(b) && other < 0; ++k, h = f.he_next[h])
      if (f.he_bubble[h ^ 1] != tri) other = f.he_bubble[h ^ 1];
    const int32_t last = f.num_bubbles() - 1;
    ASSERT_NE(tri, last);
    for (int32_t* x : {&b, &tri})
      if (*x == last) *x = other;
    swap_bubbles(f, other, last);
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    const int64_t id = f.bubble_id[b];
    int tries = 0;
    TopologyEngine topo(ModelParams{});
    topo.set_veto_for_tests([&](EventKind k, int64_t bubble) {
      return k == EventKind::T2 && bubble == id && tries++ < 4;
    });
    std::vector<TopoEvent> ev;
    std::string why;
    ASSERT_TRUE(topo.t2(f, b, 0.1, ev, why)) << why;
    ASSERT_EQ(ev.size(), 2u);
    for (size_t k = 1; k < ev[1].bubbles.size(); ++k) EXPECT_GT(ev[1].sides_after[k], 0) << n << " neighbour " << k;
    expect_side_bookkeeping(ev);
    EXPECT_TRUE(validate(f).valid()) << problems(validate(f));
  }
}

namespace {

// Film e of f (P on the left of its half-edge 2e, from X to Y; Q on the right) with a lens of
// two triangles inserted at its midpoint: T = a, w, u and S = u, w, b, where a lies `lt`
// before the midpoint along the film, b `ls` after it, u and w `h` to P's and Q's side. The
// films X - a and b - Y stay on the old film's line; T and S are the last two bubbles. Gas at
// P = 1. (Hexagonal froths of mean area 1e3 have films about 20 long. The lens of the Pe = 10 study's failure: triangle areas 0.0037 and 74, between
// bubbles of 11 and 9 sides.)
Froth with_triangle_pair(const Froth& f, int32_t e, double lt, double ls, double h) {
  const int32_t X = f.he_origin[2 * e], Y = f.he_origin[2 * e + 1];
  const int32_t P = f.he_bubble[2 * e], Q = f.he_bubble[2 * e + 1];
  const Vec2 c = f.chord(2 * e), t = (1.0 / norm(c)) * c, n{-t.y, t.x}, mid = f.pos(X) + 0.5 * c;
  std::vector<double> x = f.x, y = f.y;
  const int32_t a = f.num_vertices(), u = a + 1, w = a + 2, b = a + 3;
  for (Vec2 p : {mid - lt * t, mid + h * n, mid - h * n, mid + ls * t}) {
    const Vec2 q = f.box.wrap(p);
    x.push_back(q.x);
    y.push_back(q.y);
  }
  std::vector<int32_t> offsets, cycles;
  test::bubble_cycles(f, offsets, cycles);
  std::vector<std::vector<int32_t>> cyc;
  for (size_t k = 0; k + 1 < offsets.size(); ++k)
    cyc.emplace_back(cycles.begin() + offsets[k], cycles.begin() + offsets[k + 1]);
  auto insert = [&](std::vector<int32_t>& cy, int32_t from, int32_t to, std::vector<int32_t> in) {
    for (size_t i = 0; i < cy.size(); ++i)
      if (cy[i] == from && cy[(i + 1) % cy.size()] == to) {
        cy.insert(cy.begin() + static_cast<std::ptrdiff_t>(i + 1), in.begin(), in.end());
        return;
      }
    FAIL() << "no edge " << from << " -> " << to;
  };
  insert(cyc[P], X, Y, {a, u, b});
  insert(cyc[Q], Y, X, {b, w, a});
  cyc.push_back({a, w, u});
  cyc.push_back({u, w, b});
  offsets.assign(1, 0);
  cycles.clear();
  for (const auto& cy : cyc) {
    cycles.insert(cycles.end(), cy.begin(), cy.end());
    offsets.push_back(static_cast<int32_t>(cycles.size()));
  }
  Froth g = build_froth(f.box, x, y, offsets, cycles);
  fill_gas(g, 1.0);
  return g;
}

// The film with ends v0 and v1 (-1 if none).
int32_t film_between(const Froth& f, int32_t v0, int32_t v1) {
  for (int32_t e = 0; e < f.num_films(); ++e) {
    const int32_t p = f.he_origin[2 * e], q = f.he_origin[2 * e + 1];
    if ((p == v0 && q == v1) || (p == v1 && q == v0)) return e;
  }
  return -1;
}

}  // namespace

TEST(Topology, TwoAdjacentTrianglesVanishTogether) {
  // A triangle beside another triangle: the T2 of either would leave the other two-sided
  // (between the same two bubbles P and Q), and vanishing the other first leaves the first
  // two-sided in turn, so the process used to fail ("bubble S would have 2 sides") and stop
  // the run (a Pe = 10 sheared run of the study, t~ = 1621). Both now vanish at once: the
  // froth is the hexagonal one it was made from (the same ids, sides and neighbours), with
  // the two films at the lens's ends joined into one of their mean curvature.
  const Froth base = hex(64);
  const int32_t e = 10, X = base.he_origin[2 * e], Y = base.he_origin[2 * e + 1];
  for (bool small_first : {true, false}) {
    Froth f = with_triangle_pair(base, e, 0.3, 4.0, 0.5);
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    const int32_t T = f.num_bubbles() - 2, S = T + 1;
    ASSERT_EQ(f.sides(T), 3);
    ASSERT_EQ(f.sides(S), 3);
    ASSERT_EQ(f.sides(f.he_bubble[2 * e]), 9);  // P and Q: three films more each
    const int64_t tid = f.bubble_id[T], sid = f.bubble_id[S];
    // Curved end films (kappa seen from X towards Y: 0.015 and 0.005, films about 10 long):
    // the joined film has their mean.
    const int32_t a = base.num_vertices(), b = a + 3;
    for (auto [v0, v1, k] : {std::tuple{X, a, 0.015}, std::tuple{b, Y, 0.005}}) {
      const int32_t film = film_between(f, v0, v1);
      ASSERT_GE(film, 0);
      f.kappa[film] = f.he_origin[2 * film] == v0 ? k : -k;
    }
    fill_gas(f, 1.0);
    ASSERT_TRUE(validate(f).valid()) << problems(validate(f));
    std::vector<TopoEvent> ev;
    ASSERT_NO_FATAL_FAILURE(process(f, Process::T2, small_first ? T : S, ev));
    ASSERT_EQ(ev.size(), 2u);
    EXPECT_EQ(ev[0].bubbles[0], small_first ? tid : sid);
    EXPECT_EQ(ev[1].bubbles[0], small_first ? sid : tid);
    for (const TopoEvent& x : ev) {
      EXPECT_EQ(x.kind, EventKind::T2);
      EXPECT_EQ(x.sides, 3);
      // P and Q lose three sides each (9 -> 6), the other triangle vanishes with it.
      std::vector<int32_t> before = x.sides_before, after = x.sides_after;
      std::sort(before.begin(), before.end());
      std::sort(after.begin(), after.end());
      EXPECT_EQ(before, (std::vector<int32_t>{3, 3, 9, 9}));
      EXPECT_EQ(after, (std::vector<int32_t>{0, 0, 6, 6}));
      EXPECT_TRUE(x.repair.triangle_pair);
      EXPECT_EQ(repair_text(x.kind, x.repair), "triangle_pair");
      ASSERT_EQ(x.bubbles.size(), 4u);  // itself, then its three neighbours
    }
    EXPECT_NEAR(ev[0].areas[0], small_first ? 0.3 * 0.5 : 4.0 * 0.5, 1e-9);
    EXPECT_EQ(f.num_bubbles(), base.num_bubbles());
    EXPECT_EQ(f.num_vertices(), base.num_vertices());
    EXPECT_EQ(f.num_films(), base.num_films());
    EXPECT_EQ(sides_by_id(f), sides_by_id(base));
    EXPECT_EQ(adjacency(f), adjacency(base));
    const int32_t joined = film_between(f, X, Y);
    ASSERT_GE(joined, 0);
    EXPECT_DOUBLE_EQ(f.he_origin[2 * joined] == X ? f.kappa[joined] : -f.kappa[joined], 0.01);
    for (int32_t v : {X, Y}) {  // the ends of the joined film do not move
      EXPECT_EQ(f.x[v], base.x[v]);
      EXPECT_EQ(f.y[v], base.y[v]);
    }
  }
  // Neither curvature of the joined film valid (a veto on the local check): the lens is left
  // exactly as it was, and the T2 reports why.
  Froth f = with_triangle_pair(base, e, 0.3, 4.0, 0.5);
  const std::string before = image(f);
  const int32_t T = f.num_bubbles() - 2;
  TopologyEngine topo(ModelParams{});
  topo.set_veto_for_tests([](EventKind, int64_t) { return true; });
  std::vector<TopoEvent> ev;
  std::string why;
  EXPECT_FALSE(topo.t2(f, T, 0.1, ev, why));
  EXPECT_TRUE(ev.empty());
  EXPECT_NE(why.find("vanishing together"), std::string::npos) << why;
  EXPECT_EQ(image(f), before);
}

TEST(Topology, ManySmallRandomFrothsStayValidThroughEveryProcess) {
  // 200 random froths of 24-36 bubbles (mean area 10, so that they coarsen in a few thousand
  // steps at D = 1), each run until 16 bubbles remain, with the full validate after every
  // step that had a process. Any invalid froth or failed process fails the test.
  int64_t processes = 0, t1 = 0, t2 = 0;
  int froths = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    GenerateParams g;
    g.bubbles = 24 + static_cast<int64_t>(seed % 13);
    g.seed = seed;
    g.mean_area = 10.0;
    g.lloyd = static_cast<int>(seed % 3);
    Froth f;
    try {
      f = generate_froth(g);
    } catch (const InputError&) {
      continue;
    }
    ModelParams m;
    m.D = 1.0;
    RunParams p;
    p.t_tilde_end = 0;
    p.stop_bubbles = 16;
    p.max_steps = 200000;
    p.validate_processes = true;
    p.validate_steps = 0;
    RunState s;
    Recorder rec;
    const RunResult r = run(f, m, p, s, rec);
    ASSERT_NE(r.end, RunEnd::Failed) << "seed " << seed << ": " << r.reason;
    ASSERT_TRUE(validate(f).valid()) << "seed " << seed;
    ++froths;
    processes += static_cast<int64_t>(rec.events.size());
    for (const TopoEvent& e : rec.events) (e.kind == EventKind::T2 ? t2 : t1) += 1;
  }
  std::printf("%lld processes: %lld T1 (incl. reverted), %lld T2\n", static_cast<long long>(processes),
              static_cast<long long>(t1), static_cast<long long>(t2));
  EXPECT_GE(froths, 190);  // a few seeds may be too small for a periodic Voronoi froth
  EXPECT_GT(t2, froths * 8);
  EXPECT_GT(t1, froths * 5);
}

TEST(Topology, CrossingFilmsStopTheRun) {
  // A film bent to 0.999 of a semicircle into its neighbours: no NaN, no area below zero, no
  // arc beyond a semicircle, only films crossing. The contact screen stops the run on it at
  // once with the films named (there is no step to take back); with the screen off, the
  // scheduled full validation does, before any step uses the corrupt froth.
  const Froth base = test::random_froth(24, 3, 3);
  bool found = false;
  for (int32_t e = 0; e < base.num_films() && !found; ++e) {
    for (double side : {1.0, -1.0}) {
      Froth f = base;
      f.kappa[e] = side * 0.999 * 2.0 / norm(f.chord(2 * e));
      ValidationReport v;
      check_crossings_exact(f, v);
      bool positive = true;
      for (int32_t b = 0; b < f.num_bubbles(); ++b) positive = positive && bubble_area(f, b) > 0.0;
      if (v.valid() || !positive) continue;
      fill_gas(f, 1.0);
      RunParams p;
      p.max_steps = 3;
      p.t_tilde_end = 0;
      p.stop_bubbles = 0;
      p.validate_steps = 1;
      ModelParams m;
      m.rc = 1e-6;  // no topological process gets in the way
      for (bool screen : {true, false}) {
        p.contacts = screen;
        RunState s;
        Recorder rec;
        Froth g = f;
        const RunResult r = run(g, m, p, s, rec);
        EXPECT_EQ(r.end, RunEnd::Failed);
        EXPECT_NE(r.reason.find(screen ? "touch away from a shared vertex" : "cross"), std::string::npos)
            << r.reason;
        const std::string id = std::to_string(e);
        EXPECT_TRUE(r.reason.find(" " + id + " and") != std::string::npos ||
                    r.reason.find("and " + id + " ") != std::string::npos)
            << "film " << e << ": " << r.reason;
        EXPECT_EQ(r.step, 0);  // the schedule includes the first step
      }
      found = true;
      break;
    }
  }
  EXPECT_TRUE(found) << "no crossing configuration found";
}

namespace {

// Says "interrupted" from its k-th question on; counts checkpoints.
class InterruptAfter : public Recorder {
 public:
  explicit InterruptAfter(int k) : k_(k) {}
  bool interrupted() override { return ++asked_ >= k_; }
  void checkpoint(const Froth&, const RunState&) override { ++checkpoints; }
  int checkpoints = 0;

 private:
  int k_, asked_ = 0;
};

}  // namespace

// Issue 12, case 12b: a signal is seen between the topological processes of one long step,
// not only between steps. A random froth with rc = 4 has hundreds of films below rc at step 0;
// interrupted after its 5th process, the run stops there, writes no checkpoint of the half-done
// step, and says so; the same froth uninterrupted does them all in step 0.
TEST(Topology, InterruptionIsSeenBetweenTheProcessesOfOneStep) {
  ModelParams m;
  m.rc = 4.0;
  RunParams p;
  p.t_tilde_end = 0;
  p.max_steps = 1;
  p.validate_steps = 0;
  p.interrupt_processes_after_s = 0.0;
  {
    Froth f = test::random_froth(400, 5);
    RunState s;
    Recorder all;
    ASSERT_EQ(run(f, m, p, s, all).end, RunEnd::Finished);
    ASSERT_GT(all.events.size(), 50u) << "too few processes in step 0 for the test to mean much";
  }
  Froth f = test::random_froth(400, 5);
  RunState s;
  InterruptAfter rec(5);
  const RunResult r = run(f, m, p, s, rec);
  EXPECT_EQ(r.end, RunEnd::Interrupted) << r.reason;
  EXPECT_TRUE(r.interrupted_mid_step);
  EXPECT_EQ(r.step, 0);
  EXPECT_EQ(rec.events.size(), 5u);
  EXPECT_EQ(rec.checkpoints, 0);
  EXPECT_NE(r.reason.find("topological processes of step 0"), std::string::npos) << r.reason;
  EXPECT_TRUE(validate(f).valid());  // every process is whole
}

TEST(Topology, ATriangleBesideStronglyCurvedFilmsVanishesMergedAtOneOfItsVertices) {
  // tests/data/t2_triangle_beside_curved_films.h5: a froth of 1000 bubbles at t~ 555 (multirate
  // at a slow step of 2, seed 60 of N0 = 1000), where triangle 577 (sides 0.175, 0.169 and
  // 0.0098, below rc: its T2_3) sits beside a bubble whose films of 37 and 29 are curved to
  // 0.94 and 0.78 of a semicircle. Merged at its centroid, one of them (1278, from the
  // triangle's vertex 466) moves its end by 0.06 and crosses the other (42, from a vertex 0.05
  // from the triangle): the run stopped there under every method. Merged at one of its
  // vertices instead it vanishes (repair at_vertex), and the froth is valid.
  Froth f = read_snapshot(std::string(FROTH_SOURCE_DIR) + "/tests/data/t2_triangle_beside_curved_films.h5");
  ASSERT_TRUE(validate(f).valid());
  ASSERT_EQ(f.sides(577), 3);
  const int64_t id = f.bubble_id[577];
  std::vector<TopoEvent> ev;
  ASSERT_NO_FATAL_FAILURE(process(f, Process::T2, 577, ev));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::T2);
  EXPECT_EQ(ev[0].bubbles[0], id);
  EXPECT_TRUE(ev[0].repair.at_vertex);
  EXPECT_EQ(repair_text(ev[0].kind, ev[0].repair), "at_vertex");
  for (int32_t b = 0; b < f.num_bubbles(); ++b) EXPECT_NE(f.bubble_id[b], id);
}
