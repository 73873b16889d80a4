#include "dynamics/run/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace froth {

double row_time(const RunParams& p, int64_t k) {
  if (p.series_interval > 0.0) return p.series_interval * static_cast<double>(k);
  return p.series_first * std::pow(10.0, static_cast<double>(k - 1) / p.series_per_decade);
}

bool row_due(const RunParams& p, const RunState& s, double clock) {
  return s.next_row == 0 || clock >= row_time(p, s.next_row);
}

void schedule_next_row(const RunParams& p, RunState& s, double clock) {
  if (s.next_row == 0) s.next_row = 1;
  if (p.series_interval > 0.0) {
    // Directly, not one row time at a time: an interval far below the step would take
    // forever (and a row is written at most once a step anyway).
    const double k = std::floor(clock / p.series_interval) + 1.0;
    s.next_row = k < 9e18 ? std::max(s.next_row, static_cast<int64_t>(k))
                          : std::numeric_limits<int64_t>::max();
  }
  while (s.next_row < std::numeric_limits<int64_t>::max() && clock >= row_time(p, s.next_row))
    ++s.next_row;
}

bool snapshot_due(const RunParams& p, const RunState& s, double clock) {
  return s.next_snapshot < static_cast<int64_t>(p.snapshot_times.size()) &&
         clock >= p.snapshot_times[s.next_snapshot];
}

void schedule_next_snapshot(const RunParams& p, RunState& s, double clock) {
  while (snapshot_due(p, s, clock)) ++s.next_snapshot;
}

double landing(const RunParams& p, const ModelParams& m, const RunState& s, double dt) {
  double clock = std::numeric_limits<double>::infinity();
  if (s.next_row > 0 && s.next_row < std::numeric_limits<int64_t>::max()) clock = row_time(p, s.next_row);
  if (s.next_snapshot < static_cast<int64_t>(p.snapshot_times.size()))
    clock = std::min(clock, p.snapshot_times[s.next_snapshot]);
  if (p.t_tilde_end > 0.0) clock = std::min(clock, p.t_tilde_end);
  if (!std::isfinite(clock)) return clock;
  const double scale = run_clock(m, 1.0);
  double t = clock / scale;
  while (run_clock(m, t) < clock) t = std::nextafter(t, std::numeric_limits<double>::infinity());
  // (Within a hair of dt it lands too: a step of dt would stop short of t by round-off, and
  // the next step would be of 1e-13 or so, shorter than any method takes.)
  return t > s.t && t - s.t <= dt * (1.0 + 1e-9) ? t : std::numeric_limits<double>::infinity();
}

}  // namespace froth
