// The side bookkeeping of topological processes (MODEL.md §9; geometry/bookkeeping.hpp) on
// constructed events: each rule holds, and each way of breaking it is named.
#include <gtest/gtest.h>

#include "geometry/bookkeeping.hpp"

using namespace froth;

namespace {

EventSides event(const std::string& kind, std::vector<int64_t> ids, std::vector<int32_t> before,
                 std::vector<int32_t> after, bool pair = false) {
  return {kind, pair, std::move(ids), std::move(before), std::move(after)};
}

}  // namespace

TEST(SideBookkeeping, EachProcessKeepsItsRuleAndABrokenOneIsNamed) {
  SideBookkeeping k;
  // A T1 (and a contact T1): the film's two bubbles lose one, the two at its ends gain one.
  EXPECT_EQ(k.add(event("T1", {1, 2, 3, 4}, {6, 7, 5, 6}, {5, 6, 6, 7})), "");
  EXPECT_EQ(k.add(event("contact", {1, 2, 3, 4}, {6, 7, 5, 6}, {5, 6, 6, 7})), "");
  // Reverted, blocked and flattened: no side changes.
  for (const char* kind : {"T1_reverted", "T1_blocked", "flatten"})
    EXPECT_EQ(k.add(event(kind, {1, 2, 3}, {6, 7, 5}, {6, 7, 5})), "") << kind;
  // A T2 of 3, 4 and 5 sides: the neighbours' total changes by n - 6; a T2 of 5 raises one.
  EXPECT_EQ(k.add(event("T2", {9, 1, 2, 3}, {3, 6, 7, 5}, {0, 5, 6, 4})), "");
  EXPECT_EQ(k.add(event("T2", {9, 1, 2, 3, 4}, {4, 6, 7, 5, 6}, {0, 5, 7, 4, 6})), "");
  EXPECT_EQ(k.add(event("T2", {9, 1, 2, 3, 4, 5}, {5, 6, 7, 5, 6, 6}, {0, 5, 7, 4, 6, 7})), "");
  // A neighbour met twice round the bubble counts once.
  EXPECT_EQ(k.add(event("T2", {9, 1, 2, 1}, {3, 8, 7, 8}, {0, 6, 6, 6})), "");
  // Two triangles vanishing together (a lens between two bubbles P = 1 and Q = 2): each of
  // P and Q loses 3.
  EXPECT_EQ(k.add(event("T2", {7, 8, 1, 2}, {3, 3, 9, 9}, {0, 0, 6, 6}, true)), "");
  EXPECT_EQ(k.add(event("T2", {8, 1, 7, 2}, {3, 9, 3, 9}, {0, 6, 0, 6}, true)), "");
  EXPECT_EQ(k.finish(), "");
  EXPECT_EQ(k.checked(), 10);

  auto broken = [](const EventSides& e) {
    SideBookkeeping c;
    const std::string a = c.add(e), b = c.finish();
    return a + b;
  };
  // A T1 that changed the wrong bubbles, a blocked T1 that changed any, a T2 whose total is
  // off, a T2 that left its bubble, an unknown kind, a pair without its second triangle.
  EXPECT_NE(broken(event("T1", {1, 2, 3, 4}, {6, 7, 5, 6}, {7, 8, 4, 5})).find("(a T1: -1, -1, +1, +1)"),
            std::string::npos);
  EXPECT_NE(broken(event("T1_blocked", {1, 2, 3, 4}, {6, 7, 5, 6}, {5, 6, 6, 7})).find("(none change)"),
            std::string::npos);
  EXPECT_NE(broken(event("T2", {9, 1, 2, 3, 4}, {4, 6, 7, 5, 6}, {0, 5, 6, 4, 6})).find("change by -2 in total, here -3"),
            std::string::npos);
  EXPECT_NE(broken(event("T2", {9, 1, 2, 3}, {3, 6, 7, 5}, {3, 5, 6, 4})).find("stays"), std::string::npos);
  EXPECT_NE(broken(event("T3", {1}, {6}, {6})).find("not a kind"), std::string::npos);
  EXPECT_NE(broken(event("T1", {1, 2, 3, 4}, {6, 7, 5}, {5, 6, 6})).find("not one per bubble"), std::string::npos);
  EXPECT_NE(broken(event("T2", {7, 8, 1, 2}, {3, 3, 9, 9}, {0, 0, 6, 6}, true)).find("without the triangle"),
            std::string::npos);
  // A pair followed by another event: the pair is reported, and the event is still checked.
  SideBookkeeping c;
  EXPECT_EQ(c.add(event("T2", {7, 8, 1, 2}, {3, 3, 9, 9}, {0, 0, 6, 6}, true)), "");
  EXPECT_NE(c.add(event("T1", {1, 2, 3, 4}, {6, 7, 5, 6}, {5, 6, 6, 7})).find("without the triangle"), std::string::npos);
  EXPECT_EQ(c.checked(), 1);
}

TEST(SideBookkeeping, SideFluxCountsTheBubblesThatStay) {
  const SideFlux t1 = side_flux(event("T1", {1, 2, 3, 4}, {6, 7, 5, 6}, {5, 6, 6, 7}));
  EXPECT_EQ(t1.gained, 2);
  EXPECT_EQ(t1.lost, 2);
  const SideFlux t2 = side_flux(event("T2", {9, 1, 2, 3, 4, 5}, {5, 6, 7, 5, 6, 6}, {0, 5, 7, 4, 6, 7}));
  EXPECT_EQ(t2.gained, 1);  // the raised neighbour; the vanishing bubble's own 5 not counted
  EXPECT_EQ(t2.lost, 2);
}
