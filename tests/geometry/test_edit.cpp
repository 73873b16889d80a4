// The froth's edits (geometry/edit.hpp) and their undo log (geometry/undo.hpp): a rollback
// gives back the very bytes, marks nest, a process that commits tells its compaction moves to
// the listeners (typed, in order, each from the last slot), and a rolled-back one tells no one.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dynamics/processes/topology.hpp"
#include "geometry/edit.hpp"
#include "geometry/undo.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

namespace froth {
namespace {

// Every byte of every array of the froth.
std::string image(const Froth& f) {
  std::string s;
  auto add = [&](const auto& v) {
    s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    s += '|';
  };
  add(f.x), add(f.y), add(f.vertex_he), add(f.he_origin), add(f.he_next), add(f.he_bubble);
  add(f.kappa), add(f.gas), add(f.bubble_he), add(f.bubble_id), add(f.bubble_sides_at_ell);
  add(f.film_fresh_until), add(f.bubble_row_area);
  return s;
}

int32_t bubble_with_sides(const Froth& f, int n) {
  for (int32_t b = 0; b < f.num_bubbles(); ++b)
    if (f.sides(b) == n) return b;
  return -1;
}

TEST(UndoLog, NestedMarksRollBackToTheVeryBytes) {
  Froth f = test::random_froth(60, 3);
  const std::string start = image(f);
  UndoLog u;
  u.set(f.x, 3, -1.5);
  u.set(f.he_next, 7, 0);
  const size_t inner = u.mark();
  const std::string middle = image(f);
  u.set(f.bubble_id, 2, int64_t{99});
  u.pop(f.gas);
  const size_t films = f.kappa.size();
  u.shrink(f.kappa, films - 4);
  EXPECT_EQ(f.kappa.size(), films - 4);
  u.rollback(f, inner);
  EXPECT_EQ(image(f), middle);
  u.rollback(f, 0);
  EXPECT_EQ(image(f), start);
  EXPECT_EQ(u.size(), 0u);
}

TEST(FrothEditor, SlotsAndTheSpokesCounterClockwiseAfterAHalfEdge) {
  const Froth f = test::hex_froth_of(16);
  for (int32_t h = 0; h < f.num_halfedges(); ++h) {
    const int j = slot_of(f, h);
    ASSERT_GE(j, 0);
    EXPECT_EQ(f.vertex_he[3 * f.he_origin[h] + j], h);
    int32_t a, b;
    others_ccw(f, h, a, b);
    // Counter-clockwise after h comes the spoke whose twin's next is h (froth.hpp: slots
    // clockwise, next(twin(slot j)) = slot j+1).
    EXPECT_EQ(f.he_next[a ^ 1], h);
    EXPECT_EQ(f.he_next[h ^ 1], b);
  }
}

// Records what it is told.
struct Recorder final : CompactionListener {
  std::vector<EditLog::Move> moves;
  void compacted(const Froth&, Element kind, int32_t from, int32_t to) override { moves.push_back({kind, from, to}); }
};

TEST(FrothEditor, ACommittedT2TellsItsListenersEveryMoveInOrder) {
  for (int n : {3, 4, 5}) {
    Froth f = test::random_froth(400, 7);
    const int32_t b = bubble_with_sides(f, n);
    ASSERT_GE(b, 0);
    const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
    std::vector<int64_t> ids = f.bubble_id;  // the bubbles' stable ids, slot by slot
    TopologyEngine topo(ModelParams{});
    Recorder rec;
    topo.listen(&rec);
    std::vector<TopoEvent> ev;
    std::string why;
    ASSERT_TRUE(topo.t2(f, b, 0.1, ev, why)) << why;
    ASSERT_TRUE(validate(f).valid());
    // Two vertices, three films, the bubble: in that order, each from the last slot there was.
    ASSERT_EQ(rec.moves.size(), 6u);
    const Element kinds[6] = {Element::Vertex, Element::Vertex, Element::Film, Element::Film, Element::Film, Element::Bubble};
    const int32_t last[6] = {V - 1, V - 2, E - 1, E - 2, E - 3, F - 1};
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(rec.moves[i].kind, kinds[i]) << i;
      EXPECT_EQ(rec.moves[i].from, last[i]) << i;
    }
    // The moves are the engine's log, and replayed on the ids they give the froth's order.
    ASSERT_EQ(topo.changes().moves.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(topo.changes().moves[i].to, rec.moves[i].to);
      EXPECT_STREQ(element_name(rec.moves[i].kind), element_name(kinds[i]));
    }
    const EditLog::Move& mb = rec.moves[5];
    ids[mb.to] = ids[mb.from];
    ids.pop_back();
    EXPECT_EQ(ids, f.bubble_id);
  }
}

TEST(FrothEditor, ARolledBackProcessTellsNoOneAndLeavesTheFrothAsItWas) {
  Froth f = test::random_froth(400, 7);
  const int32_t b = bubble_with_sides(f, 4);
  ASSERT_GE(b, 0);
  const std::string before = image(f);
  TopologyEngine topo(ModelParams{});
  Recorder rec;
  topo.listen(&rec);
  topo.set_veto_for_tests([](EventKind, int64_t) { return true; });
  std::vector<TopoEvent> ev;
  std::string why;
  EXPECT_FALSE(topo.t2(f, b, 0.1, ev, why));
  EXPECT_TRUE(rec.moves.empty());
  EXPECT_TRUE(topo.changes().moves.empty());
  EXPECT_TRUE(topo.changes().vertices.empty());
  EXPECT_EQ(image(f), before);
  // A listener that leaves is told nothing more.
  topo.set_veto_for_tests(nullptr);
  topo.unlisten(&rec);
  EXPECT_TRUE(topo.t2(f, b, 0.1, ev, why)) << why;
  EXPECT_TRUE(rec.moves.empty());
  EXPECT_EQ(topo.changes().moves.size(), 6u);
}

}  // namespace
}  // namespace froth
