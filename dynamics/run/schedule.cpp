#include "dynamics/run/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geometry/errors.hpp"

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

void check_snapshot_list(const std::vector<double>& list) {
  for (size_t i = 0; i < list.size(); ++i) {
    if (!(list[i] >= 0.0 && std::isfinite(list[i]))) throw InputError("output.snapshot_t_tilde values must be >= 0");
    if (i > 0 && !(list[i] > list[i - 1])) throw InputError("output.snapshot_t_tilde must be increasing");
  }
}

std::vector<double> snapshot_schedule(const RunParams& p) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError(what);
  };
  const std::vector<double>& list = p.snapshot_times;
  check_snapshot_list(list);
  need(p.snapshot_every >= 0.0 && std::isfinite(p.snapshot_every), "output.snapshot_every must be >= 0");
  need(p.snapshots_per_decade >= 0, "output.snapshots_per_decade must be >= 0");
  const bool every = p.snapshot_every > 0.0, decades = p.snapshots_per_decade > 0;
  need((!every && !decades) || p.t_tilde_end > 0.0, std::string(every ? "output.snapshot_every" : "output.snapshots_per_decade") +
                                " needs stop.t_tilde > 0: the schedule runs up to it");
  std::vector<double> times(list.begin(), list.end());
  auto add = [&](double t, const char* key) {
    times.push_back(t);
    need(times.size() <= kMaxSnapshots, std::string(key) + ": more than " + std::to_string(kMaxSnapshots) +
                                            " snapshots up to stop.t_tilde; take fewer");
  };
  need(!decades || (p.series_first > 0.0 && std::isfinite(p.series_first)),
       "output.series_first must be > 0 (output.snapshots_per_decade starts there)");
  // (The end itself is in a schedule that reaches it to round-off: 3 x 0.1 is 0.30000000000000004.)
  const double end = p.t_tilde_end * (1.0 + 1e-12);
  if (every)
    for (double k = 1.0; k * p.snapshot_every <= end; k += 1.0) add(k * p.snapshot_every, "output.snapshot_every");
  if (decades)
    for (int64_t k = 0;; ++k) {
      const double t = p.series_first * std::pow(10.0, static_cast<double>(k) / p.snapshots_per_decade);
      if (t > end) break;
      add(t, "output.snapshots_per_decade");
    }
  std::sort(times.begin(), times.end());
  std::vector<double> merged;
  for (double t : times)
    if (merged.empty() || t - merged.back() >= kSnapshotSpacing) merged.push_back(t);
  return merged;
}

int64_t first_snapshot_after(const RunParams& p, double clock) {
  return std::upper_bound(p.snapshot_times.begin(), p.snapshot_times.end(), clock) - p.snapshot_times.begin();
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
