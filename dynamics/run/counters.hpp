// The event counters of a run, in one table: the run state, the series row, the checkpoint
// (run.NAME), the time-series CSV columns and summary.json all go through kCounterNames, in
// this order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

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
};

inline constexpr size_t kCounters = 9;
inline constexpr const char* kCounterNames[kCounters] = {
    "t1_total", "t1_macro", "t1_reverted", "t2_3", "t2_4", "t2_5", "t2_other", "t1_contact",
    "flatten"};

struct EventCounts {
  std::array<int64_t, kCounters> n{};
  int64_t& operator[](Counter c) { return n[static_cast<size_t>(c)]; }
  int64_t operator[](Counter c) const { return n[static_cast<size_t>(c)]; }
};

}  // namespace froth
