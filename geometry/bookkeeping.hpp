// The side bookkeeping of topological processes (MODEL.md §9), checked exactly on every event
// of a log (the run checks each process it logs, froth analyze each log it reads): a T1 changes the sides of its four bubbles by (-1, -1, +1, +1) (the film's two
// bubbles lose one, the two at its ends gain one); a reverted or blocked T1 and a flatten
// change none; a T2 of an n-sided bubble removes it and changes its neighbours' sides by
// n - 6 in total (each neighbour counted once). Two adjacent triangles that vanish together
// (repair triangle_pair, two consecutive events) are one process on their union, a lens of
// 3 + 3 - 2 = 4 sides whose only films away from it are at its two far corners: the two
// bubbles round it each lose 3 (the lens's end films join into one). (Where MODEL.md §9 says
// a T2 raises no neighbour, one of n >= 5 sides does: its n-fold vertex resolves into n - 3
// films, and a bubble beside two of them gains a side, one bubble for n = 5. T1s are not the
// only way a bubble gains sides.)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace froth {

struct EventSides {
  std::string kind;            // events.csv's kind: T1, T1_reverted, T1_blocked, contact, flatten, T2
  bool triangle_pair = false;  // T2: vanished together with the adjacent triangle (the next event)
  std::vector<int64_t> bubbles;
  std::vector<int32_t> before, after;  // side numbers; after 0: the bubble vanished
};

// Side gained and lost by bubbles that stay, in one event (a vanishing bubble's own sides
// are not counted).
struct SideFlux {
  int64_t gained = 0, lost = 0;
};
SideFlux side_flux(const EventSides& ev);

// Checks the events of one log in order. add() returns empty or what broke, naming the event;
// a triangle_pair event is checked with the next one (finish() reports one left without it).
class SideBookkeeping {
 public:
  std::string add(const EventSides& ev);
  std::string finish();
  int64_t checked() const { return checked_; }

 private:
  std::vector<EventSides> pending_;
  int64_t checked_ = 0;
};

}  // namespace froth
