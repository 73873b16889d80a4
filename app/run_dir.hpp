// What a run directory (froth run) and an ensemble directory (froth ensemble) hold: the file
// names, the columns of the CSV tables and the keys of summary.json, declared once for the
// commands that write them and the commands that read them back (run --resume, ensemble,
// analyze, bench).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/run/counters.hpp"
#include "dynamics/run/run.hpp"

namespace froth::cli {

// The files of a run directory (DESIGN.md "Outputs"; app/cmd_run.cpp says what each holds).
namespace run_file {
inline constexpr const char* kScene = "scene.ini";
inline constexpr const char* kInitial = "initial.h5";
inline constexpr const char* kSeries = "timeseries.csv";
inline constexpr const char* kStructure = "structure.csv";
inline constexpr const char* kEvents = "events.csv";
inline constexpr const char* kSnapshots = "snapshots";
inline constexpr const char* kCheckpoint = "checkpoint.h5";
inline constexpr const char* kFinal = "final.h5";
inline constexpr const char* kFailure = "failure.h5";
inline constexpr const char* kSummary = "summary.json";
inline constexpr const char* kShear = "shear.csv";  // of a froth shear directory (ShearCsv)
inline constexpr const char* kLock = ".lock";  // also of an ensemble directory (run_lock.hpp)
// Every file froth run writes at the top of a run directory (what --force replaces).
inline constexpr const char* kAll[] = {kScene,      kInitial, kSeries,   kEvents, kStructure,
                                       kCheckpoint, kFinal,   kFailure, kSummary};
}  // namespace run_file

// A run's snapshot at t~ (or t where D = 0), named by it so that the names sort in time:
// snapshots/t0000012.50000.h5 (7 digits before the point, 5 after).
std::string snapshot_name(double t_tilde);

// The froths a run directory holds over time: initial.h5, snapshots/*.h5 (by name) and
// final.h5, those that exist, in that order (froth export --format pvd, froth movie).
std::vector<std::filesystem::path> run_snapshot_files(const std::filesystem::path& run);

// Those froths as frames of a time series: each read and validated (InputError naming a
// missing, damaged or invalid one, or a run without snapshots), in time order, one per time
// (the final froth is often the last snapshot again). Times in t~ = t D sigma with the run's
// scene.ini (scaled), else (no scene.ini, or D = 0) in model time t.
struct RunFrame {
  double time = 0.0;
  std::filesystem::path file;
};
std::vector<RunFrame> run_frames(const std::filesystem::path& run, bool& scaled);

// An ensemble directory: its record, the scene of every sample (run_file::kScene) and one run
// directory per sample, sample_NNN, with the sample's output in sample_NNN.log.
inline constexpr const char* kEnsembleRecord = "ensemble.json";
inline constexpr const char* kSamplePrefix = "sample_";
std::string sample_name(int64_t k);
std::string sample_log(int64_t k);

// The columns of a CSV table, in the order its writer writes them; a reader finds a column by
// its name (older files may lack later columns) or checks the whole header (a resumed run
// appends to its own tables).
struct CsvSchema {
  std::vector<std::string> columns;
  std::string header() const;  // the first line of the file, without its newline
};

// timeseries.csv: one row per output time, the state of the froth, then the event counters
// (counters.hpp), one column each from SeriesCsv::kCounters on.
struct SeriesCsv {
  enum Column : size_t { step, t, t_tilde, bubbles, mean_area, energy_ratio, mu2, gas_total,
                         area_error, max_speed, wall_s, strain, stress_xy, n1,
                         stress_film_trace, pressure_part, texture_xx, texture_xy, texture_yy,
                         held_films, kCounters };
  static const CsvSchema& schema();
};

// events.csv: one row per topological process, in the order they happened.
struct EventsCsv {
  enum Column : size_t { step, t, t_tilde, kind, sides, sides_at_ell, bubbles, areas,
                         macroscopic, repair, sides_before, sides_after, kColumns };
  static const CsvSchema& schema();
};

// structure.csv: at every row of the time series (its index `row`), one row per side number
// (analysis/structure.hpp).
struct StructureCsv {
  enum Column : size_t { row, step, t_tilde, n, count, p, area_ratio, aboav_m, dtheta, dadt,
                         dndt, dndt_von_neumann, dndt_angle, below_ell, ell2, dndt_von_neumann_rms,
                         dndt_angle_rms, untouched, dadt_track, kColumns };
  static const CsvSchema& schema();
};

// A number in a table of a run directory: %.17g, exact.
std::string csv_number(double v);

// shear.csv of froth shear: one row per increment, the froth at mechanical equilibrium
// (dynamics/run/quasistatic.hpp: strain, film energy, E/E_0, sigma_xy, N1, T1s so far, the
// steps its relaxation took).
struct ShearCsv {
  enum Column : size_t { strain, energy, energy_ratio, stress_xy, n1, t1, relax_steps, kColumns };
  static const CsvSchema& schema();
};

// One row of a table being written: cell c set by name, the cells joined in schema order.
class CsvRow {
 public:
  explicit CsvRow(const CsvSchema& schema) : cells_(schema.columns.size()) {}
  std::string& operator[](size_t column) { return cells_.at(column); }
  std::string text() const;

 private:
  std::vector<std::string> cells_;
};

// The cells of a line between the separators (an empty line: none).
std::vector<std::string> split(const std::string& line, char sep);

// A table read back whole: its header and its rows, split into cells.
struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> header;  // empty: the file does not exist
  std::vector<std::vector<std::string>> rows;

  // Reads file; a missing file is an InputError if required, else an empty table.
  static CsvTable read(const std::filesystem::path& file, bool required);
  // Where column `column` of `schema` is in this file; InputError if it is not.
  size_t find(const CsvSchema& schema, size_t column) const;
  // The same, or kNone for a column the file does not have (one added after it was written).
  static constexpr size_t kNone = static_cast<size_t>(-1);
  size_t find_if_there(const CsvSchema& schema, size_t column) const;
  // Cell `at` (from find) of row r as a number; InputError for a short row or text.
  double number(size_t r, size_t at) const;
};

// The lines of a table after its header, the header checked against `schema`: InputError
// "FILE: not a froth WHAT" ("time series", ...) if it differs, "FILE: cannot read the WHAT" if
// the file cannot be read and is required (else no lines).
std::vector<std::string> read_lines(const std::filesystem::path& file, const CsvSchema& schema,
                                    const std::string& what, bool required);

// The whole file (empty if it cannot be read).
std::string read_text(const std::filesystem::path& p);

// summary.json: how a run ended, written by froth run at the end of every invocation and read
// back by ensemble, analyze and bench. A summary of an older froth may lack the keys that came
// later: its numbers read as NaN, its counts as 0 (processes it did not know it did not do).
struct RunSummary {
  std::string status;  // kFinished, kInterrupted, kWallBudget or kFailed
  std::string reason;  // what ended the run, for a person
  bool resumed = false;  // this invocation went on from a checkpoint
  int64_t step = 0;
  double t = NAN, t_tilde = NAN;  // the state at the end (SeriesRow's)
  int64_t bubbles = 0;
  double mean_area = NAN, energy_ratio = NAN, mu2 = NAN, gas_total = NAN, area_error = NAN;
  double wall_s = NAN, cpu_s = NAN;  // of the whole run: every invocation (cpu_s: every thread)
  EventCounts counts;
  // The contact screen's work in this invocation (RunResult::contact_*).
  int64_t contact_full = 0, contact_after_processes = 0, contact_bubbles = 0, contact_exact_pairs = 0,
          contact_steps_taken_back = 0, contact_retakes = 0;
  std::array<double, RunResult::kStages> stage_seconds = nan_stages();  // by kStageNames
  std::string integrator;
  double dt = NAN;  // the scene's integrator.dt
  double dt_min = NAN, dt_max = NAN;  // the shortest and longest step of the whole run (model time)

  static constexpr std::array<double, RunResult::kStages> nan_stages() {
    std::array<double, RunResult::kStages> a{};
    for (double& x : a) x = NAN;
    return a;
  }
};

inline constexpr const char* kFinished = "finished";
inline constexpr const char* kInterrupted = "interrupted";
inline constexpr const char* kWallBudget = "wall_budget";
inline constexpr const char* kFailed = "failed";

// Writes DIR/summary.json atomically.
void write_summary(const std::filesystem::path& dir, const RunSummary& s);

// The summary of the run in dir; none if it has no summary.json (not begun, or not ended
// yet). InputError naming the file if it is not a summary froth wrote: not JSON, no status, a
// value of the wrong type.
std::optional<RunSummary> read_summary(const std::filesystem::path& dir);

// The status of the run in dir (read_summary), "" if it has no summary.
std::string run_status(const std::filesystem::path& dir);

}  // namespace froth::cli
