// The output schedule of a run (RunParams): time-series rows log-spaced in the run's clock
// (or evenly), snapshots at listed, evenly and log-spaced clock values, and where an adaptive step must land so
// that it meets the next of them (or the end) exactly. Row k = 0 is the row at step 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dynamics/model_params.hpp"
#include "dynamics/run/run.hpp"

namespace froth {

// Clock value of scheduled row k >= 1.
double row_time(const RunParams& p, int64_t k);
// Whether the next row is due at `clock`.
bool row_due(const RunParams& p, const RunState& s, double clock);
// After a row written at `clock`: the index of the next one past it.
void schedule_next_row(const RunParams& p, RunState& s, double clock);
// The snapshot times of a run: p.snapshot_times (the scene's list, checked: >= 0, increasing)
// merged with the interval and log-spaced schedules up to p.t_tilde_end, sorted, times closer
// than kSnapshotSpacing taken as one. Throws InputError naming the key at fault (a schedule
// without an end, more than kMaxSnapshots snapshots).
inline constexpr double kSnapshotSpacing = 1e-5;
inline constexpr size_t kMaxSnapshots = 100000;
std::vector<double> snapshot_schedule(const RunParams& p);
// Throws InputError unless the list is of finite values >= 0, increasing.
void check_snapshot_list(const std::vector<double>& list);
// The index of the first snapshot time past `clock` (where a resumed run whose schedule was
// changed goes on).
int64_t first_snapshot_after(const RunParams& p, double clock);
// Whether the next snapshot is due at `clock`; after it, the next one past it.
bool snapshot_due(const RunParams& p, const RunState& s, double clock);
void schedule_next_snapshot(const RunParams& p, RunState& s, double clock);
// An adaptive method's next output or end (a row, a snapshot, stop.t_tilde) as model time,
// if it comes within dt of the run's time s.t: the step is cut to land on it exactly.
// Infinite if none.
double landing(const RunParams& p, const ModelParams& m, const RunState& s, double dt);

}  // namespace froth
