// The event counters of a run, in one table: the run state, the series row, the checkpoint
// (run.NAME), the time-series CSV columns and summary.json all go through kCounterNames, in
// this order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "dynamics/processes/events.hpp"

namespace froth {

enum class Counter : uint8_t {
  T1Total,     // T1s that changed the topology (contact T1s included)
  T1Macro,     // of those, T1s with all four bubbles above ell^2
  T1Reverted,  // T1s the forces swapped back
  T2_3,        // T2s by the side number the bubble had when its area fell below ell^2
  T2_4,
  T2_5,
  T2Other,
  T1Contact,   // T1s done on a contact (also counted in T1Total and T1Macro)
  Flatten,     // contacts of two films at one vertex, cleared by flattening them
  T1Blocked,   // model.t1 = microscopic: macroscopic T1s resolved back to the old topology
};

inline constexpr size_t kCounters = 10;
inline constexpr const char* kCounterNames[kCounters] = {
    "t1_total", "t1_macro", "t1_reverted", "t2_3", "t2_4", "t2_5", "t2_other", "t1_contact",
    "flatten", "t1_blocked"};
// Counters from this one on may be missing from a checkpoint of an older froth (they count 0
// there: those runs could not block a T1).
inline constexpr size_t kCountersSince = 9;

struct EventCounts {
  std::array<int64_t, kCounters> n{};
  int64_t& operator[](Counter c) { return n[static_cast<size_t>(c)]; }
  int64_t operator[](Counter c) const { return n[static_cast<size_t>(c)]; }
};

// Which counters an event of each kind adds one to, in one table: every T1 that changed the
// topology counts in T1Total, and in T1Macro too when all four bubbles were above ell^2; a
// contact T1 also in T1Contact; a T2 in the class of the side number its bubble had at ell^2
// (t2_class).
struct EventCounting {
  EventKind kind;
  Counter first;
  bool contact;  // T1Contact as well
  bool t1;       // T1Total (first) plus T1Macro when macroscopic
};
inline constexpr EventCounting kEventCounting[] = {
    {EventKind::T1, Counter::T1Total, false, true},
    {EventKind::Contact, Counter::T1Total, true, true},
    {EventKind::T1Reverted, Counter::T1Reverted, false, false},
    {EventKind::Flatten, Counter::Flatten, false, false},
    {EventKind::T2, Counter::T2Other, false, false},  // by side number: t2_class
    {EventKind::T1Blocked, Counter::T1Blocked, false, false},
};

// The T2 counter of a bubble with n sides at ell^2.
inline Counter t2_class(int n) {
  return n == 3 ? Counter::T2_3 : n == 4 ? Counter::T2_4 : n == 5 ? Counter::T2_5 : Counter::T2Other;
}

// Adds an event of this kind to the counters (macroscopic: a T1's four bubbles all above
// ell^2; sides_at_ell: a T2's side number at ell^2).
inline void count_event(EventCounts& c, EventKind kind, bool macroscopic, int sides_at_ell) {
  for (const EventCounting& k : kEventCounting) {
    if (k.kind != kind) continue;
    ++c[kind == EventKind::T2 ? t2_class(sides_at_ell) : k.first];
    if (k.t1) c[Counter::T1Macro] += macroscopic;
    if (k.contact) ++c[Counter::T1Contact];
  }
}

}  // namespace froth
