// The run's output schedule (dynamics/run/schedule.hpp) and its event counters
// (dynamics/run/counters.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dynamics/run/counters.hpp"
#include "dynamics/run/schedule.hpp"

namespace froth {
namespace {

TEST(Schedule, RowsAreLogSpacedFromTheFirstOrEvenlySpaced) {
  RunParams p;
  p.series_first = 0.01;
  p.series_per_decade = 10;
  EXPECT_EQ(row_time(p, 1), 0.01);
  EXPECT_NEAR(row_time(p, 11), 0.1, 1e-15);   // one decade later
  EXPECT_NEAR(row_time(p, 21) / row_time(p, 20), std::pow(10.0, 0.1), 1e-14);
  RunState s;
  EXPECT_TRUE(row_due(p, s, 0.0));  // the row at step 0
  schedule_next_row(p, s, 0.0);
  EXPECT_EQ(s.next_row, 1);
  EXPECT_FALSE(row_due(p, s, 0.009));
  EXPECT_TRUE(row_due(p, s, 0.01));
  // A row written late skips every row time it has passed: at most one row a step.
  schedule_next_row(p, s, 0.25);
  EXPECT_GT(row_time(p, s.next_row), 0.25);
  EXPECT_LE(row_time(p, s.next_row - 1), 0.25);
  p.series_interval = 0.5;
  RunState e;
  schedule_next_row(p, e, 0.0);
  schedule_next_row(p, e, 7.3);
  EXPECT_EQ(e.next_row, 15);  // the next multiple of 0.5 after 7.3
}

TEST(Schedule, SnapshotsAreTakenOnceEachInOrder) {
  RunParams p;
  p.snapshot_times = {1.0, 2.0, 3.0};
  RunState s;
  EXPECT_FALSE(snapshot_due(p, s, 0.5));
  EXPECT_TRUE(snapshot_due(p, s, 2.5));
  schedule_next_snapshot(p, s, 2.5);  // 1 and 2 are both behind: one snapshot for both
  EXPECT_EQ(s.next_snapshot, 2);
  schedule_next_snapshot(p, s, 9.0);
  EXPECT_EQ(s.next_snapshot, 3);
  EXPECT_FALSE(snapshot_due(p, s, 9.0));
}

TEST(Schedule, AnAdaptiveStepLandsExactlyOnTheNextOutput) {
  // The clock is t~ = t D sigma: the landing time t is the first double whose clock reaches the
  // output, and only within one step of the present time.
  ModelParams m;
  m.D = 0.2;
  RunParams p;
  p.series_first = 0.01;
  p.t_tilde_end = 100.0;
  RunState s;
  s.next_row = 1;  // next row at t~ = 0.01, t = 0.05
  s.t = 0.04;
  const double t = landing(p, m, s, 0.02);
  EXPECT_GE(run_clock(m, t), 0.01);
  EXPECT_LT(run_clock(m, std::nextafter(t, 0.0)), 0.01);
  EXPECT_TRUE(std::isinf(landing(p, m, s, 0.001)));  // beyond this step
}

TEST(Counters, EveryEventKindAddsToItsCounters) {
  auto counted = [](EventKind kind, bool macro, int sides) {
    EventCounts c;
    count_event(c, kind, macro, sides);
    return c;
  };
  EventCounts c = counted(EventKind::T1, true, 0);
  EXPECT_EQ(c[Counter::T1Total], 1);
  EXPECT_EQ(c[Counter::T1Macro], 1);
  EXPECT_EQ(c[Counter::T1Contact], 0);
  c = counted(EventKind::Contact, false, 0);
  EXPECT_EQ(c[Counter::T1Total], 1);
  EXPECT_EQ(c[Counter::T1Macro], 0);
  EXPECT_EQ(c[Counter::T1Contact], 1);
  EXPECT_EQ(counted(EventKind::T1Reverted, true, 0)[Counter::T1Reverted], 1);
  EXPECT_EQ(counted(EventKind::T1Reverted, true, 0)[Counter::T1Macro], 0);
  EXPECT_EQ(counted(EventKind::Flatten, false, 0)[Counter::Flatten], 1);
  EXPECT_EQ(counted(EventKind::T2, false, 3)[Counter::T2_3], 1);
  EXPECT_EQ(counted(EventKind::T2, false, 4)[Counter::T2_4], 1);
  EXPECT_EQ(counted(EventKind::T2, false, 5)[Counter::T2_5], 1);
  EXPECT_EQ(counted(EventKind::T2, false, 7)[Counter::T2Other], 1);
  // Each event adds to one, two or three counters, never to another kind's.
  for (EventKind k : {EventKind::T1, EventKind::T1Reverted, EventKind::Contact, EventKind::Flatten, EventKind::T2}) {
    const EventCounts e = counted(k, true, 4);
    int64_t total = 0;
    for (int64_t n : e.n) total += n;
    EXPECT_GE(total, 1);
    EXPECT_LE(total, 3);
  }
}

}  // namespace
}  // namespace froth
