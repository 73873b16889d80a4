// froth run: a scene into a run directory (DESIGN.md "Outputs"):
//   scene.ini        the scene as resolved (every key written out)
//   initial.h5       the froth the run started from
//   timeseries.csv   one row per output time
//   structure.csv    at every output time, one row per side number (analysis/structure.hpp)
//   events.csv       one row per topological process
//   snapshots/       tTTTTTTT.TTTTT.h5 (named by t~) at the output.snapshot* schedule (validated)
//   checkpoint.h5    the latest checkpoint: the froth and, in its parameters, the run state
//   final.h5         the froth at the end; failure.h5 the froth a failure happened on
//   summary.json     how the run ended
//   .lock            held (flock) by the one froth process working on the directory
// Every snapshot carries the resolved scene in its parameters (scene.KEY). Every file but the
// event log is written to NAME.tmp and renamed (the two tables whole at every row); the event
// log is appended to, synced before each checkpoint that counts its rows, and cut back to that
// count when the run resumes (--resume).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/cli.hpp"
#include "analysis/structure.hpp"
#include "app/run_dir.hpp"
#include "app/run_lock.hpp"
#include "app/scene.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/rates.hpp"
#include "dynamics/run/schedule.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/version.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {
namespace {

namespace fs = std::filesystem;

// A row of timeseries.csv.
std::string series_row(const SeriesRow& r) {
  using C = SeriesCsv;
  using R = SeriesRow;
  static constexpr std::pair<C::Column, double R::*> kNumbers[] = {
      {C::t, &R::t}, {C::t_tilde, &R::t_tilde}, {C::mean_area, &R::mean_area}, {C::energy_ratio, &R::energy_ratio},
      {C::mu2, &R::mu2}, {C::gas_total, &R::gas_total}, {C::area_error, &R::area_error},
      {C::max_speed, &R::max_speed}, {C::wall_s, &R::wall_s}, {C::strain, &R::strain},
      {C::stress_xy, &R::stress_xy}, {C::n1, &R::n1}, {C::stress_film_trace, &R::stress_film_trace},
      {C::pressure_part, &R::pressure_part}, {C::texture_xx, &R::texture_xx},
      {C::texture_xy, &R::texture_xy}, {C::texture_yy, &R::texture_yy}};
  CsvRow row(C::schema());
  row[C::step] = std::to_string(r.step);
  row[C::bubbles] = std::to_string(r.bubbles);
  row[C::held_films] = std::to_string(r.held_films);
  for (const auto& [column, member] : kNumbers) row[column] = csv_number(r.*member);
  for (size_t i = 0; i < kCounters; ++i) row[C::kCounters + i] = std::to_string(r.counts.n[i]);
  return row.text();
}

// Values joined by ';' (the bubbles of a process and their areas share one cell each).
template <class T, class F>
std::string joined(const std::vector<T>& v, F&& text) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ';';
    s += text(v[i]);
  }
  return s;
}

std::string event_row(const TopoEvent& e, const SeriesRow& w) {
  using C = EventsCsv;
  CsvRow row(C::schema());
  row[C::step] = std::to_string(w.step);
  row[C::t] = csv_number(w.t);
  row[C::t_tilde] = csv_number(w.t_tilde);
  row[C::kind] = event_kind_name(e.kind);
  row[C::sides] = std::to_string(e.sides);
  row[C::sides_at_ell] = std::to_string(e.sides_at_ell);
  row[C::bubbles] = joined(e.bubbles, [](int64_t id) { return std::to_string(id); });
  row[C::areas] = joined(e.areas, csv_number);
  const bool t1 = e.kind != EventKind::T2 && e.kind != EventKind::Flatten;
  row[C::macroscopic] = t1 ? (e.macroscopic ? "1" : "0") : "";
  row[C::repair] = repair_text(e.kind, e.repair);
  const auto whole = [](int32_t n) { return std::to_string(n); };
  row[C::sides_before] = joined(e.sides_before, whole);
  row[C::sides_after] = joined(e.sides_after, whole);
  return row.text();
}

// The rows of structure.csv for row `index` of the time series, at `when`: one per side number.
void append_structure_rows(std::vector<std::string>& out, const Structure& s, size_t index,
                           const SeriesRow& when) {
  using C = StructureCsv;
  using K = SideClass;
  static constexpr std::pair<C::Column, double K::*> kNumbers[] = {
      {C::p, &K::p}, {C::area_ratio, &K::area_ratio}, {C::aboav_m, &K::aboav_m}, {C::dtheta, &K::dtheta},
      {C::dadt, &K::dadt}, {C::dndt, &K::dndt}, {C::dndt_von_neumann, &K::dndt_von_neumann},
      {C::dndt_angle, &K::dndt_angle}, {C::dndt_von_neumann_rms, &K::dndt_von_neumann_rms},
      {C::dndt_angle_rms, &K::dndt_angle_rms}, {C::dadt_track, &K::dadt_track}};
  for (const SideClass& c : s.classes) {
    CsvRow row(C::schema());
    row[C::row] = std::to_string(index);
    row[C::step] = std::to_string(when.step);
    row[C::t_tilde] = csv_number(when.t_tilde);
    row[C::n] = std::to_string(c.n);
    row[C::count] = std::to_string(c.count);
    for (const auto& [column, member] : kNumbers) row[column] = csv_number(c.*member);
    row[C::below_ell] = std::to_string(c.below_ell);
    row[C::untouched] = std::to_string(c.untouched);
    row[C::ell2] = csv_number(s.ell2);
    out.push_back(row.text());
  }
}

// A table of a run directory, written whole: the header and every line.
void write_table(const fs::path& file, const CsvSchema& schema, const std::vector<std::string>& lines) {
  std::string text = schema.header() + "\n";
  for (const std::string& line : lines) text += line + "\n";
  write_text_atomically(file.string(), text);
}

// Run state in a checkpoint's parameters (exact: integers, and %.17g for the wall time).
// One table of the integer fields serves writing and reading, so they cannot drift apart.
constexpr std::pair<const char*, int64_t RunState::*> kStateFields[] = {
    {"run.step", &RunState::step},
    {"run.next_row", &RunState::next_row},
    {"run.next_snapshot", &RunState::next_snapshot},
    {"run.rows", &RunState::rows},
    {"run.last_checkpoint_step", &RunState::last_checkpoint_step},
    {"run.last_row_step", &RunState::last_row_step},
    {"run.events", &RunState::events},
};

// Every integer of the run state with its checkpoint key: the fields above, then the event
// counters as run.NAME.
template <class State, class F>
void for_each_state_field(State& s, F&& f) {
  for (const auto& [key, field] : kStateFields) f(std::string(key), s.*field);
  for (size_t i = 0; i < kCounters; ++i) f(std::string("run.") + kCounterNames[i], s.counts.n[i]);
}

void put_state(std::map<std::string, std::string>& m, const RunState& s, bool finished) {
  for_each_state_field(s, [&](const std::string& key, int64_t v) { m[key] = std::to_string(v); });
  m["run.wall_s"] = csv_number(s.wall_s);
  m["run.cpu_s"] = csv_number(s.cpu_s);
  m["run.t"] = csv_number(s.t);
  m["run.dt"] = csv_number(s.dt);
  m["run.dt_min"] = csv_number(s.dt_min);
  m["run.dt_max"] = csv_number(s.dt_max);
  m["run.finished"] = finished ? "1" : "0";
}

RunState get_state(const std::map<std::string, std::string>& m, const std::string& file,
                   bool& finished) {
  auto need = [&](const std::string& k) -> const std::string& {
    auto it = m.find(k);
    if (it == m.end()) throw InputError(file + ": not a froth checkpoint (no " + k + ")");
    return it->second;
  };
  RunState s;
  // The counters an older froth did not have count 0 in its checkpoints.
  auto newer = [](const std::string& key) {
    for (size_t i = kCountersSince; i < kCounters; ++i)
      if (key == std::string("run.") + kCounterNames[i]) return true;
    return false;
  };
  for_each_state_field(s, [&](const std::string& key, int64_t& field) {
    if (newer(key) && m.find(key) == m.end()) return;
    const std::string& text = need(key);
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    // Counts and indices are never negative (last_row_step is -1 before the first row).
    const int64_t lowest = key == "run.last_row_step" ? -1 : 0;
    if (ec != std::errc() || end != text.data() + text.size() || v < lowest)
      throw InputError(file + ": damaged checkpoint: " + key + " = '" + text +
                       "' is not a whole number >= " + std::to_string(lowest));
    field = v;
  });
  {
    const std::string& text = need("run.wall_s");
    char* end = nullptr;
    s.wall_s = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(s.wall_s) || s.wall_s < 0.0)
      throw InputError(file + ": damaged checkpoint: run.wall_s = '" + text + "' is not a time");
  }
  // Model time and step size (absent from checkpoints of froth before they were recorded:
  // then the froth's time and the scene's dt, which is what those runs used), and the CPU time
  // so far and the steps' range (absent before they were recorded: counted from the resume).
  for (auto [key, field] : {std::pair{"run.t", &RunState::t}, std::pair{"run.dt", &RunState::dt},
                            std::pair{"run.cpu_s", &RunState::cpu_s}, std::pair{"run.dt_min", &RunState::dt_min},
                            std::pair{"run.dt_max", &RunState::dt_max}}) {
    const auto it = m.find(key);
    if (it == m.end()) continue;
    const std::string& text = it->second;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    const bool ok = !text.empty() && *end == '\0' && std::isfinite(v) &&
                    (std::string(key) == "run.dt" ? v > 0.0 : v >= 0.0);
    if (!ok) throw InputError(file + ": damaged checkpoint: " + key + " = '" + text + "' is not a " +
                              (std::string(key) == "run.dt" ? "step size > 0" : "time >= 0"));
    s.*field = v;
  }
  finished = need("run.finished") == "1";
  return s;
}

class DirectoryObserver : public RunObserver {
 public:
  DirectoryObserver(fs::path dir, std::map<std::string, std::string> meta,
                    std::vector<std::string> rows, std::vector<std::string> structure,
                    const ModelParams& model, bool show_progress)
      : dir_(std::move(dir)), meta_(std::move(meta)), rows_(std::move(rows)),
        structure_(std::move(structure)), model_(model), progress_(show_progress) {
    // The event log is appended to (it can hold ~1e5 rows); a resumed run first cut it back
    // to the rows its checkpoint counted (done by the caller), a new run starts it.
    const fs::path log = dir_ / run_file::kEvents;
    if (!fs::exists(log)) write_table(log, EventsCsv::schema(), {});
    errno = 0;
    events_.open(log, std::ios::app);
    if (!events_) throw_write_error(log.string(), errno, "open");
  }
  void event(const TopoEvent& e, const SeriesRow& when) override {
    events_ << event_row(e, when) << '\n';  // one row per write; flushed at rows/checkpoints
  }

  void row(const SeriesRow& r) override {
    flush_events();
    rows_.push_back(series_row(r));
    write_table(dir_ / run_file::kSeries, SeriesCsv::schema(), rows_);
    last_row_ = r;
  }
  void row_state(const Froth& f, const Rates& rates) override {
    const RateView view{rates.vx.data(), rates.vy.data(), rates.dkappa.data(), rates.dgas.data()};
    const Structure s = measure_structure(f, view, model_.sigma, model_.D, model_.rc);
    append_structure_rows(structure_, s, rows_.size() - 1, last_row_);
    write_table(dir_ / run_file::kStructure, StructureCsv::schema(), structure_);
  }
  void snapshot(const Froth& f, int64_t index) override {
    Froth g = stamped(f);
    if (index < 0) {
      write_snapshot(g, (dir_ / run_file::kFinal).string());
      return;
    }
    // Named by t~; two snapshots whose t~ agree to the name's 5 decimals (steps below 1e-5
    // t~) keep apart by their place in the schedule.
    std::string name = snapshot_name(run_clock(model_, f.time));
    if (name == last_snapshot_) name = name.substr(0, name.size() - 3) + "_" + std::to_string(index) + ".h5";
    last_snapshot_ = name;
    write_snapshot(g, (dir_ / run_file::kSnapshots / name).string());
  }
  void checkpoint(const Froth& f, const RunState& s) override {
    // The log holds at least the events the checkpoint counts, on disk, before the checkpoint
    // says so (a resume cuts the log back to that count, and refuses a shorter one).
    flush_events();
    sync_file((dir_ / run_file::kEvents).string());
    Froth g = stamped(f);
    put_state(g.meta, s, finished_next_);
    write_snapshot(g, (dir_ / run_file::kCheckpoint).string(), /*verify=*/true);
  }
  void failure(const Froth& f, const std::string& message) override {
    Froth g = stamped(f);
    g.meta["failure"] = message;
    write_snapshot(g, (dir_ / run_file::kFailure).string());
  }
  void progress(const SeriesRow& r, double rate, double eta) override {
    if (!progress_) return;
    std::ostringstream o;
    o.precision(4);
    o << "\rt~ " << r.t_tilde << "  bubbles " << r.bubbles << "  " << std::lround(rate)
      << " steps/s";
    if (std::isfinite(eta)) {
      const long s = std::lround(eta);
      char buf[32];
      std::snprintf(buf, sizeof buf, "  ETA %ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
      o << buf;
    }
    o << "    ";
    std::cerr << o.str() << std::flush;
  }
  bool interrupted() override { return StopSignals::received() != 0; }
  void mark_finished_checkpoints() { finished_next_ = true; }
  void end_progress() {
    if (progress_) std::cerr << '\n';
  }

 private:
  void flush_events() {
    errno = 0;
    events_.flush();
    if (!events_) throw_write_error((dir_ / run_file::kEvents).string(), errno);
  }

  fs::path dir_;
  std::map<std::string, std::string> meta_;
  std::vector<std::string> rows_;
  std::vector<std::string> structure_;
  // The froth with the run's parameters and its t~ beside its t.
  Froth stamped(const Froth& f) const {
    Froth g = f;
    g.meta.insert(meta_.begin(), meta_.end());
    g.meta["t_tilde"] = csv_number(run_clock(model_, f.time));
    return g;
  }

  ModelParams model_;
  SeriesRow last_row_;
  std::string last_snapshot_;
  std::ofstream events_;
  bool progress_;
  bool finished_next_ = false;
};

// Finished-ness of the end checkpoint is known only at the end: an observer that marks the
// checkpoint written together with the final snapshot.
class RunningObserver : public DirectoryObserver {
 public:
  using DirectoryObserver::DirectoryObserver;
  void snapshot(const Froth& f, int64_t index) override {
    if (index < 0) mark_finished_checkpoints();
    DirectoryObserver::snapshot(f, index);
  }
};

RunSummary summary_of(const RunResult& r, const RunState& state, const Scene& scene, bool resumed) {
  RunSummary s;
  s.status = r.end == RunEnd::Finished      ? kFinished
             : r.end == RunEnd::Interrupted ? kInterrupted
             : r.end == RunEnd::WallBudget  ? kWallBudget
                                            : kFailed;
  s.reason = r.reason;
  s.resumed = resumed;
  s.step = r.step;
  s.t = r.last.t;
  s.t_tilde = r.last.t_tilde;
  s.bubbles = r.last.bubbles;
  s.mean_area = r.last.mean_area;
  s.energy_ratio = r.last.energy_ratio;
  s.mu2 = r.last.mu2;
  s.gas_total = r.last.gas_total;
  s.area_error = r.last.area_error;
  s.wall_s = r.last.wall_s;
  s.cpu_s = r.cpu_s;
  s.counts = r.last.counts;
  s.contact_full = r.contact_full_checks;
  s.contact_after_processes = r.contact_local_checks;
  s.contact_bubbles = r.contact_bubble_checks;
  s.contact_exact_pairs = r.contact_exact_tests;
  s.contact_steps_taken_back = r.contact_travel_taken_back;
  s.contact_retakes = r.contact_retakes;
  std::copy(std::begin(r.stage_seconds), std::end(r.stage_seconds), s.stage_seconds.begin());
  s.integrator = scene.run.integrator;
  s.dt = scene.run.dt;
  if (state.dt_max > 0.0) {
    s.dt_min = state.dt_min;
    s.dt_max = state.dt_max;
  }
  return s;
}

int status_of(RunEnd e) {
  switch (e) {
    case RunEnd::Finished: return kOk;
    case RunEnd::Failed: return kInvalid;
    default: return kResumable;
  }
}

// The first `keep` lines of a table of the run directory; InputError if it has fewer.
std::vector<std::string> first_lines(const fs::path& file, const CsvSchema& schema, const std::string& what,
                                     int64_t keep, const char* fewer) {
  std::vector<std::string> lines = read_lines(file, schema, what, /*required=*/true);
  if (static_cast<int64_t>(lines.size()) < keep) throw InputError(file.string() + ": " + fewer);
  lines.resize(static_cast<size_t>(keep));
  return lines;
}

std::vector<std::string> read_rows(const fs::path& csv, int64_t keep) {
  return first_lines(csv, SeriesCsv::schema(), "time series", keep, "has fewer rows than the checkpoint expects");
}

// The structure lines of the first `keep` rows of the time series. A run directory made
// before structure.csv existed has none: the file starts at the resumed rows.
std::vector<std::string> read_structure(const fs::path& csv, int64_t keep) {
  std::vector<std::string> lines;
  for (const std::string& line : read_lines(csv, StructureCsv::schema(), "structure table", false)) {
    int64_t row = -1;
    const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), row);
    if (ec != std::errc() || end == line.data() + line.size() || *end != ',' || row < 0)
      throw InputError(csv.string() + ": damaged line '" + line.substr(0, 60) + "'");
    if (row >= keep) break;
    lines.push_back(line);
  }
  return lines;
}

// Keeps the header and the first `keep` rows of the event log (atomically).
void truncate_events(const fs::path& log, int64_t keep) {
  write_table(log, EventsCsv::schema(),
              first_lines(log, EventsCsv::schema(), "event log", keep, "has fewer events than the checkpoint counts"));
}

// A resume may change what is recorded and when the run stops (stop.*, output.*) and the
// thread count (the same bits for any), nothing else: any other key would change the physics
// from the resume on while scene.ini claimed it for the whole run.
bool resume_may_change(const std::string& key) {
  return key.rfind("stop.", 0) == 0 || key.rfind("output.", 0) == 0 || key == "integrator.threads";
}

void refuse_physics_change(const Scene& before, const Scene& after, const std::string& dir) {
  for (size_t i = 0; i < before.values.size() && i < after.values.size(); ++i) {
    const auto& [key, value] = before.values[i];
    if (resume_may_change(key) || after.values[i].second == value) continue;
    throw InputError("--resume " + dir + " --set " + key + "=" + after.values[i].second + ": " + key +
                     " would change the run's physics from here on, while " + dir +
                     "/scene.ini says " + key + " = " + value +
                     " for the whole run; a resume takes only stop.*, output.* and integrator.threads. "
                     "To go on with other physics, start a new run from this one's last state: froth run " +
                     dir + "/scene.ini -o NEW --set froth.input=" + dir + "/checkpoint.h5 --set " + key + "=" +
                     after.values[i].second);
  }
}

int execute(const fs::path& dir, Scene& scene, Froth& f, RunState& state,
            std::vector<std::string> rows, std::vector<std::string> structure, bool resumed) {
#ifdef _OPENMP
  if (scene.run.threads > 0) omp_set_num_threads(scene.run.threads);
#endif
  std::map<std::string, std::string> meta;
  for (const auto& [k, v] : scene.values) meta["scene." + k] = v;
  f.meta["froth_version"] = version_text();  // which froth wrote the run's snapshots (a resume: this one)
  RunningObserver obs(dir, meta, std::move(rows), std::move(structure), scene.model,
                      isatty(STDERR_FILENO) != 0);
  const RunResult r = [&] {
    const StopSignals stop;
    return froth::run(f, scene.model, scene.run, state, obs);
  }();
  obs.end_progress();
  write_summary(dir, summary_of(r, state, scene, resumed));
  if (r.end == RunEnd::Failed) {
    std::cerr << "froth run: " << dir.string() << ": stopped at " << r.reason << '\n'
              << "  the froth it stopped on: " << (dir / run_file::kFailure).string() << '\n';
  } else {
    std::cout << dir.string() << ": " << r.reason << " at step " << r.step << " (t~ = "
              << r.last.t_tilde << ", " << r.last.bubbles << " bubbles, " << r.last.wall_s
              << " s wall)\n";
  }
  if ((r.end == RunEnd::Interrupted || r.end == RunEnd::WallBudget) && fs::exists(dir / run_file::kCheckpoint))
    std::cout << "  resume with: froth run --resume " << dir.string() << '\n';
  else if (r.end == RunEnd::Interrupted)
    std::cout << "  no checkpoint was written yet: start the run again\n";
  return status_of(r.end);
}

}  // namespace

int cmd_run(const std::vector<std::string>& args) {
  std::string scene_file, out, resume;
  std::vector<std::string> sets;
  po::options_description o("run options");
  o.add_options()
      ("scene", po::value<std::string>(&scene_file), "scene file (INI)")
      ("output,o", po::value<std::string>(&out), "run directory (default: runs/<scene name>)")
      ("set", po::value<std::vector<std::string>>(&sets)->composing(),
       "override a scene key: --set section.key=value (repeatable)")
      ("resume", po::value<std::string>(&resume), "continue the run in this directory from its "
       "last checkpoint (with --set: change keys, e.g. a later stop.t_tilde)")
      ("force", "replace an existing run directory")
      ("help,h", "this help");
  po::variables_map vm;
  std::string usage =
      "usage: froth run SCENE.ini [-o RUNDIR] [--set section.key=value ...] [--force]\n"
      "       froth run --resume RUNDIR [--set section.key=value ...]\n"
      "Runs the force-based vertex model. Exit status: 0 finished, 1 numerical failure or\n"
      "invalid froth (a diagnostic snapshot is written), 2 bad input (nothing is changed),\n"
      "3 interrupted or out of wall-clock budget, or the machine failed a write (a full disk, a\n"
      "file size limit) or memory: the last checkpoint is intact, resume it.\n\nscene keys "
      "(section.key = default):\n";
  for (const SceneKey& k : scene_keys()) {
    const std::string takes = k.takes();
    usage += std::string("  ") + k.name + " = " + k.value + (takes.empty() ? "" : "  (" + takes + ")") + "\n      " +
             k.help + "\n";
  }
  if (!parse(args, o, {{"scene", 1}}, vm, usage)) return kOk;

  if (!resume.empty()) {
    if (!scene_file.empty()) throw InputError("give either a scene or --resume RUNDIR, not both");
    const fs::path dir(resume);
    if (!fs::exists(dir / run_file::kCheckpoint) || !fs::exists(dir / run_file::kScene))
      throw InputError(resume + ": not a run directory with a checkpoint (checkpoint.h5, scene.ini)");
    const RunLock lock(dir);
    Scene scene = load_scene((dir / run_file::kScene).string(), sets, /*check_input=*/false);
    const Scene before = load_scene((dir / run_file::kScene).string(), {}, /*check_input=*/false);
    refuse_physics_change(before, scene, resume);
    Froth f = read_snapshot((dir / run_file::kCheckpoint).string());
    bool finished = false;
    RunState state = get_state(f.meta, (dir / run_file::kCheckpoint).string(), finished);
    // A new snapshot schedule goes on from the checkpoint's t~ (the index into the old one
    // would point anywhere in it).
    if (scene.run.snapshot_times != before.run.snapshot_times)
      state.next_snapshot = first_snapshot_after(scene.run, run_clock(scene.model, f.time));
    // The checkpoint is an input froth like any other: the run never goes on from a damaged
    // one (nothing in the directory has changed yet).
    {
      const ValidationReport v = validate(f);
      if (!v.valid())
        throw InputError((dir / run_file::kCheckpoint).string() + ": damaged checkpoint, the froth is not valid: " +
                         v.problems.front().message + " (run froth validate on it)");
    }
    if (finished && sets.empty()) {
      std::cout << resume << ": the run has finished already (use --set to extend it)\n";
      return kOk;
    }
    std::vector<std::string> rows = read_rows(dir / run_file::kSeries, state.rows);
    std::vector<std::string> structure = read_structure(dir / run_file::kStructure, state.rows);
    truncate_events(dir / run_file::kEvents, state.events);
    for (auto it = f.meta.begin(); it != f.meta.end();)
      it = (it->first.rfind("run.", 0) == 0 || it->first.rfind("scene.", 0) == 0) ? f.meta.erase(it) : std::next(it);
    if (!sets.empty()) write_text_atomically((dir / run_file::kScene).string(), resolved_ini(scene));
    return execute(dir, scene, f, state, std::move(rows), std::move(structure), true);
  }

  if (scene_file.empty()) throw InputError("no scene file given (see --help)");
  Scene scene = load_scene(scene_file, sets);
  const fs::path dir = out.empty() ? fs::path("runs") / fs::path(scene_file).stem() : fs::path(out);
  const bool force = vm.count("force") > 0;
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw InputError(dir.string() + " exists and is not a directory");
  if (fs::exists(dir) && !fs::is_empty(dir) && !force)
    throw InputError(dir.string() + " exists; use --force to replace that run, or -o another directory");
  // The initial froth, checked before any file is touched.
  Froth f = scene.input.empty() ? generate_froth(scene.generate) : read_snapshot(scene.input);
  const ValidationReport v = validate(f);
  if (!v.valid())
    throw InputError("the initial froth is not valid: " + v.problems.front().message +
                     " (run froth validate on it)");
  fs::create_directories(dir);
  const RunLock lock(dir);
  if (force && fs::exists(dir)) {
    for (const char* name : run_file::kAll) fs::remove(dir / name);
    fs::remove_all(dir / run_file::kSnapshots);
  }
  fs::create_directories(dir / run_file::kSnapshots);
  write_text_atomically((dir / run_file::kScene).string(), resolved_ini(scene));
  restart_clock(f);
  f.meta["t_tilde"] = "0";  // a snapshot started from keeps its own t~ no more
  write_snapshot(f, (dir / run_file::kInitial).string());
  RunState state;
  return execute(dir, scene, f, state, {}, {}, false);
}

}  // namespace froth::cli
