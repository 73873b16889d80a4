#include "app/run_dir.hpp"

#include "geometry/version.hpp"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <utility>
#include <variant>

#include "app/json.hpp"
#include "app/scene.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

namespace {

std::string numbered(const char* format, int64_t k) {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, static_cast<long long>(k));
  return buf;
}

// The first line of file (empty for an empty file) and the lines after it; false if the file
// cannot be opened.
bool read_file_lines(const fs::path& file, std::string& header, std::vector<std::string>& lines) {
  std::ifstream in(file);
  if (!in) return false;
  std::getline(in, header);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return true;
}

}  // namespace

std::string snapshot_name(double t_tilde) {
  char text[64];
  std::snprintf(text, sizeof text, "t%013.5f.h5", t_tilde);
  return text;
}
std::string sample_name(int64_t k) { return numbered("sample_%03lld", k); }
std::string sample_log(int64_t k) { return sample_name(k) + ".log"; }

std::string CsvSchema::header() const {
  std::string h;
  for (size_t i = 0; i < columns.size(); ++i) h += (i ? "," : "") + columns[i];
  return h;
}

const CsvSchema& SeriesCsv::schema() {
  static const CsvSchema s = [] {
    CsvSchema c{{"step", "t", "t_tilde", "bubbles", "mean_area", "energy_ratio", "mu2", "gas_total",
                 "area_error", "max_speed", "wall_s", "strain", "stress_xy", "n1",
                 "stress_film_trace", "pressure_part", "texture_xx", "texture_xy", "texture_yy",
                 "held_films"}};
    for (const char* name : kCounterNames) c.columns.emplace_back(name);
    return c;
  }();
  return s;
}

const CsvSchema& ShearCsv::schema() {
  static const CsvSchema s{{"strain", "energy", "energy_ratio", "stress_xy", "n1", "t1", "relax_steps"}};
  return s;
}

const CsvSchema& EventsCsv::schema() {
  static const CsvSchema s{{"step", "t", "t_tilde", "kind", "sides", "sides_at_ell", "bubbles",
                            "areas", "macroscopic", "repair", "sides_before", "sides_after"}};
  return s;
}

const CsvSchema& StructureCsv::schema() {
  static const CsvSchema s{{"row", "step", "t_tilde", "n", "count", "p", "area_ratio", "aboav_m",
                            "dtheta", "dadt", "dndt", "dndt_von_neumann", "dndt_angle", "below_ell",
                            "ell2", "dndt_von_neumann_rms", "dndt_angle_rms", "untouched", "dadt_track"}};
  return s;
}

std::string csv_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string CsvRow::text() const {
  std::string t;
  for (size_t i = 0; i < cells_.size(); ++i) {
    if (i) t += ',';
    t += cells_[i];
  }
  return t;
}

CsvTable CsvTable::read(const fs::path& file, bool required) {
  CsvTable t;
  t.file = file;
  std::string header;
  std::vector<std::string> lines;
  if (!read_file_lines(file, header, lines)) {
    if (required) throw InputError(file.string() + ": cannot read it");
    return t;
  }
  if (header.empty()) throw InputError(file.string() + ": empty");
  t.header = split(header, ',');
  for (const std::string& line : lines)
    if (!line.empty()) t.rows.push_back(split(line, ','));
  return t;
}

size_t CsvTable::find_if_there(const CsvSchema& schema, size_t column) const {
  const std::string& name = schema.columns.at(column);
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return kNone;
}

size_t CsvTable::find(const CsvSchema& schema, size_t column) const {
  const std::string& name = schema.columns.at(column);
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(file.string() + ": no column '" + name + "'");
}

double CsvTable::number(size_t r, size_t at) const {
  const std::vector<std::string>& row = rows.at(r);
  if (row.size() < header.size()) throw InputError(file.string() + ": a short row");
  const std::string& s = row[at];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw InputError(file.string() + ": '" + s + "' is not a number");
  return v;
}

std::vector<std::string> read_lines(const fs::path& file, const CsvSchema& schema, const std::string& what,
                                    bool required) {
  std::string header;
  std::vector<std::string> lines;
  if (!read_file_lines(file, header, lines)) {
    if (required) throw InputError(file.string() + ": cannot read the " + what);
    return lines;
  }
  if (header != schema.header()) {
    // Another froth's columns (a version before or after this one: its first three columns
    // are this one's) or not froth's at all.
    const std::vector<std::string> theirs = split(header, ','), ours = split(schema.header(), ',');
    size_t same = 0;
    while (same < theirs.size() && same < ours.size() && theirs[same] == ours[same]) ++same;
    if (same >= std::min<size_t>(3, ours.size()))
      throw InputError(file.string() + ": a " + what + " with other columns than this froth writes (written by "
                       "another version of froth): resume the run with that version, or start a new run from its "
                       "checkpoint (--set froth.input=DIR/checkpoint.h5)");
    throw InputError(file.string() + ": not a froth " + what);
  }
  return lines;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

namespace {

// The keys of summary.json, in the order it lists them, each with its member: the top-level
// values before the event counters, the contact screen's counts (an object of their own), and
// the top-level values after the stage times.
using SummaryMember = std::variant<std::string RunSummary::*, bool RunSummary::*, int64_t RunSummary::*,
                                   double RunSummary::*>;
const std::pair<const char*, SummaryMember> kSummaryHead[] = {
    {"status", &RunSummary::status},         {"reason", &RunSummary::reason},
    {"resumed", &RunSummary::resumed},       {"step", &RunSummary::step},
    {"t", &RunSummary::t},                   {"t_tilde", &RunSummary::t_tilde},
    {"bubbles", &RunSummary::bubbles},       {"mean_area", &RunSummary::mean_area},
    {"energy_ratio", &RunSummary::energy_ratio}, {"mu2", &RunSummary::mu2},
    {"gas_total", &RunSummary::gas_total},   {"area_error", &RunSummary::area_error},
    {"wall_s", &RunSummary::wall_s},         {"cpu_s", &RunSummary::cpu_s}};
const std::pair<const char*, int64_t RunSummary::*> kContactChecks[] = {
    {"full", &RunSummary::contact_full},
    {"after_processes", &RunSummary::contact_after_processes},
    {"bubbles", &RunSummary::contact_bubbles},
    {"exact_pairs", &RunSummary::contact_exact_pairs},
    {"steps_taken_back", &RunSummary::contact_steps_taken_back},
    {"retakes", &RunSummary::contact_retakes}};
const std::pair<const char*, SummaryMember> kSummaryTail[] = {{"integrator", &RunSummary::integrator},
                                                              {"dt", &RunSummary::dt},
                                                              {"dt_min", &RunSummary::dt_min},
                                                              {"dt_max", &RunSummary::dt_max}};
constexpr const char* kContactKey = "contact_checks";
constexpr const char* kStageKey = "stage_seconds";

// A value of summary.json into its member; a key that is not there leaves the member as it is.
struct ReadValue {
  const Json& obj;
  const char* key;
  const fs::path& file;

  const Json* value() const {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  void check(bool ok, const char* what) const {
    if (!ok) throw InputError(file.string() + ": not a froth run summary (" + key + " is not " + what + ")");
  }
  void operator()(std::string& m) const {
    if (const Json* v = value()) {
      check(v->is_string(), "text");
      m = v->get<std::string>();
    }
  }
  void operator()(bool& m) const {
    if (const Json* v = value()) {
      check(v->is_boolean(), "true or false");
      m = v->get<bool>();
    }
  }
  void operator()(int64_t& m) const {
    if (const Json* v = value()) {
      check(v->is_number_integer(), "a whole number");
      m = v->get<int64_t>();
    }
  }
  // A number, or null: what a number that is not finite is written as.
  void operator()(double& m) const {
    if (const Json* v = value()) {
      check(v->is_null() || v->is_number(), "a number");
      m = v->is_null() ? NAN : v->get<double>();
    }
  }
};

const Json& object_at(const Json& parent, const char* key, const fs::path& file) {
  static const Json empty = Json::object();
  const auto it = parent.find(key);
  if (it == parent.end()) return empty;
  if (!it->is_object()) throw InputError(file.string() + ": not a froth run summary (" + key + " is not an object)");
  return *it;
}

}  // namespace

void write_summary(const fs::path& dir, const RunSummary& s) {
  Json j = Json::object();
  for (const auto& [key, member] : kSummaryHead) std::visit([&, k = key](auto m) { j[k] = s.*m; }, member);
  for (size_t i = 0; i < kCounters; ++i) j[kCounterNames[i]] = s.counts.n[i];
  Json contacts = Json::object(), stages = Json::object();
  for (const auto& [key, member] : kContactChecks) contacts[key] = s.*member;
  for (int i = 0; i < RunResult::kStages; ++i) stages[kStageNames[i]] = s.stage_seconds[static_cast<size_t>(i)];
  j[kContactKey] = contacts;
  j[kStageKey] = stages;
  for (const auto& [key, member] : kSummaryTail) std::visit([&, k = key](auto m) { j[k] = s.*m; }, member);
  j["froth"] = version_text();  // which froth wrote it
  write_json(dir / run_file::kSummary, j);
}

std::optional<RunSummary> read_summary(const fs::path& dir) {
  const fs::path file = dir / run_file::kSummary;
  if (!fs::exists(file)) return std::nullopt;
  const Json j = read_json(file);
  if (!j.is_object() || !j.contains("status"))
    throw InputError(file.string() + ": not a froth run summary (no status)");
  RunSummary s;
  for (const auto& [key, member] : kSummaryHead) std::visit([&, k = key](auto m) { ReadValue{j, k, file}(s.*m); }, member);
  for (size_t i = 0; i < kCounters; ++i) ReadValue{j, kCounterNames[i], file}(s.counts.n[i]);
  const Json& contacts = object_at(j, kContactKey, file);
  for (const auto& [key, member] : kContactChecks) ReadValue{contacts, key, file}(s.*member);
  const Json& stages = object_at(j, kStageKey, file);
  for (int i = 0; i < RunResult::kStages; ++i) ReadValue{stages, kStageNames[i], file}(s.stage_seconds[static_cast<size_t>(i)]);
  for (const auto& [key, member] : kSummaryTail) std::visit([&, k = key](auto m) { ReadValue{j, k, file}(s.*m); }, member);
  return s;
}

std::string run_status(const fs::path& dir) {
  const std::optional<RunSummary> s = read_summary(dir);
  return s ? s->status : "";
}

std::vector<fs::path> run_snapshot_files(const fs::path& run) {
  std::vector<fs::path> files;
  if (fs::exists(run / run_file::kInitial)) files.push_back(run / run_file::kInitial);
  if (fs::is_directory(run / run_file::kSnapshots)) {
    std::vector<fs::path> snaps;
    for (const auto& e : fs::directory_iterator(run / run_file::kSnapshots))
      if (e.path().extension() == ".h5") snaps.push_back(e.path());
    std::sort(snaps.begin(), snaps.end());
    files.insert(files.end(), snaps.begin(), snaps.end());
  }
  if (fs::exists(run / run_file::kFinal)) files.push_back(run / run_file::kFinal);
  return files;
}

std::vector<RunFrame> run_frames(const fs::path& run, bool& scaled) {
  const std::vector<fs::path> files = run_snapshot_files(run);
  if (files.empty()) throw InputError(run.string() + ": no snapshots (initial.h5, snapshots/*.h5, final.h5): not a run directory?");
  // t~ = t D sigma, or t where D = 0 (run_clock, as the run's own files count it).
  std::optional<ModelParams> model;
  if (fs::exists(run / run_file::kScene))
    model = load_scene((run / run_file::kScene).string(), {}, /*check_input=*/false).model;
  scaled = model && model->D > 0.0;
  std::vector<RunFrame> frames;
  for (const fs::path& p : files) {
    const Froth f = read_snapshot(p.string());
    const ValidationReport r = validate(f);
    if (!r.valid()) throw InputError(p.string() + " is not a valid froth: " + r.problems.front().message);
    frames.push_back({model ? run_clock(*model, f.time) : f.time, p});
  }
  std::stable_sort(frames.begin(), frames.end(), [](const RunFrame& a, const RunFrame& b) { return a.time < b.time; });
  frames.erase(std::unique(frames.begin(), frames.end(), [](const RunFrame& a, const RunFrame& b) { return a.time == b.time; }),
               frames.end());
  return frames;
}

}  // namespace froth::cli
