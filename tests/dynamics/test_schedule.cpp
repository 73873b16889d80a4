// The run's output schedule (dynamics/run/schedule.hpp) and its event counters
// (dynamics/run/counters.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dynamics/run/counters.hpp"
#include "dynamics/run/schedule.hpp"
#include "geometry/errors.hpp"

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

TEST(Schedule, TheListTheIntervalAndTheDecadesMergeIntoOneSchedule) {
  RunParams p;
  p.t_tilde_end = 100.0;
  // A list alone is the schedule (200, past the end, is kept: the run ends first), times
  // closer than kSnapshotSpacing taken as one, the first of them.
  p.snapshot_times = {0.5, 20.0, 20.000001, 200.0};
  EXPECT_EQ(snapshot_schedule(p), (std::vector<double>{0.5, 20.0, 200.0}));
  p.snapshot_times = {0.5, 20.0};
  p.snapshot_every = 40.0;
  p.snapshots_per_decade = 1;
  p.series_first = 0.1;
  // every: 40, 80; decades: 0.1, 1, 10, 100; the list: 0.5, 20
  EXPECT_EQ(snapshot_schedule(p), (std::vector<double>{0.1, 0.5, 1.0, 10.0, 20.0, 40.0, 80.0, 100.0}));
  // Across the schedules too.
  p.snapshot_times = {10.0 + 0.5 * kSnapshotSpacing};
  EXPECT_EQ(snapshot_schedule(p), (std::vector<double>{0.1, 1.0, 10.0, 40.0, 80.0, 100.0}));
  RunParams q = p;
  q.snapshot_times = snapshot_schedule(p);
  EXPECT_EQ(first_snapshot_after(q, 0.0), 0);
  EXPECT_EQ(first_snapshot_after(q, 10.0), 3);  // a snapshot at the clock itself is behind
  EXPECT_EQ(first_snapshot_after(q, 1e9), 6);
  // The end is in a schedule that reaches it to round-off (3 x 0.1 > 0.3 in doubles).
  RunParams r;
  r.t_tilde_end = 0.3;
  r.snapshot_every = 0.1;
  EXPECT_EQ(snapshot_schedule(r).size(), 3u);
}

TEST(Schedule, ASnapshotScheduleWithoutAnEndOrOfTooManyIsRefused) {
  auto message = [](const RunParams& p) {
    try {
      snapshot_schedule(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  RunParams p;
  p.t_tilde_end = 0.0;
  p.snapshot_every = 1.0;
  EXPECT_NE(message(p).find("output.snapshot_every needs stop.t_tilde > 0"), std::string::npos) << message(p);
  p.t_tilde_end = 1e6;
  EXPECT_NE(message(p).find("more than 100000 snapshots"), std::string::npos) << message(p);
  p.snapshot_every = 0.0;
  p.snapshots_per_decade = 1000;
  p.series_first = 1e-200;
  EXPECT_NE(message(p).find("output.snapshots_per_decade: more than"), std::string::npos) << message(p);
  p.series_first = 0.0;
  EXPECT_NE(message(p).find("output.series_first must be > 0"), std::string::npos) << message(p);
  p.snapshots_per_decade = 0;
  p.snapshot_times = {2.0, 1.0};
  EXPECT_NE(message(p).find("output.snapshot_t_tilde must be increasing"), std::string::npos) << message(p);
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
