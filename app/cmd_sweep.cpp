// froth sweep: an ensemble per point of a grid of scene values (MODEL.md §9's universality
// sweep), the same seeds at every point, each analysed over one window, one table of them all.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "app/json.hpp"
#include "app/run_dir.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"

namespace froth::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSweepRecord = "sweep.json";
constexpr const char* kSweepCsv = "sweep.csv";

// One axis of the sweep: a scene key and its values, or keys that change together
// ("model.D+integrator.dt=0.2:0.2,1:0.1": a step that follows the parameter); values[j][c] is
// the j-th value of keys[c].
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;
  std::vector<std::string> column(size_t c) const {
    std::vector<std::string> v;
    for (const auto& t : values) v.push_back(t[c]);
    return v;
  }
};

// KEY=V1,V2,... or KEY1+KEY2=V1:W1,V2:W2,...: scene keys and at least one value of each, every
// value one its key takes (checked on the scene with the other --set), no key twice, not
// froth.seed (the seeds are the ensemble's) nor froth.input.
Axis parse_axis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("--vary " + text + ": give KEY=V1,V2,... (e.g. --vary model.gamma=0.25,1,4) or "
                     "KEY1+KEY2=V1:W1,V2:W2,...");
  Axis a;
  a.keys = split(text.substr(0, eq), '+');
  for (const std::string& v : split(text.substr(eq + 1), ',')) {
    // One key: the value as it is (it may hold a ':'); linked keys: their values by ':'.
    std::vector<std::string> t = a.keys.size() == 1 ? std::vector<std::string>{v} : split(v, ':');
    if (t.size() != a.keys.size())
      throw InputError("--vary " + text + ": '" + v + "' gives " + std::to_string(t.size()) + " values for " +
                       std::to_string(a.keys.size()) + " keys (V1:W1 for KEY1+KEY2)");
    for (const std::string& x : t)
      if (x.empty()) throw InputError("--vary " + text + ": an empty value");
    a.values.push_back(t);
  }
  for (const std::string& k : a.keys) {
    if (k.empty()) throw InputError("--vary " + text + ": an empty key");
    if (k == "froth.seed")
      throw InputError("--vary froth.seed: every point runs the same seeds (the ensemble's, from froth.seed); "
                       "vary --samples instead");
    if (k == "froth.input") throw InputError("--vary froth.input: an ensemble generates its samples");
  }
  return a;
}

// The --set values of tuple j of axis a.
std::vector<std::string> settings(const Axis& a, size_t j) {
  std::vector<std::string> s;
  for (size_t c = 0; c < a.keys.size(); ++c) s.push_back(a.keys[c] + "=" + a.values[j][c]);
  return s;
}

// The grid's points in order, the last axis fastest: each the --set values of every key of
// every axis, in axis order.
std::vector<std::vector<std::string>> grid(const std::vector<Axis>& axes) {
  std::vector<std::vector<std::string>> points = {{}};
  for (const Axis& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (size_t j = 0; j < a.values.size(); ++j) {
        auto q = p;
        for (const std::string& kv : settings(a, j)) q.push_back(kv);
        next.push_back(q);
      }
    points = next;
  }
  return points;
}

// The same value of a scene key: numerically where both are numbers ("1" and "1.0"), else as text.
bool same_value(const std::string& a, const std::string& b) {
  size_t ua = 0, ub = 0;
  try {
    const double x = std::stod(a, &ua), y = std::stod(b, &ub);
    if (ua == a.size() && ub == b.size()) return x == y;
  } catch (const std::exception&) {
  }
  return a == b;
}

// One axis at a time from the reference (every key at the scene's own value: base[c] for
// keys[c], the varied keys, each once): the reference first, then each axis's other values
// with the other axes at the reference's. Every point sets every varied key, as a grid's does.
// A key may change with several axes here (the step with each parameter that needs its own).
std::vector<std::vector<std::string>> one_at_a_time(const std::vector<Axis>& axes, const std::vector<std::string>& keys,
                                                    const std::vector<std::string>& base) {
  auto column = [&](const std::string& k) {
    return static_cast<size_t>(std::find(keys.begin(), keys.end(), k) - keys.begin());
  };
  std::vector<std::vector<std::string>> points;
  std::vector<std::string> ref;
  for (size_t c = 0; c < keys.size(); ++c) ref.push_back(keys[c] + "=" + base[c]);
  points.push_back(ref);
  for (const Axis& a : axes)
    for (size_t j = 0; j < a.values.size(); ++j) {
      bool at_base = true;
      for (size_t c = 0; c < a.keys.size(); ++c) at_base = at_base && same_value(a.values[j][c], base[column(a.keys[c])]);
      if (at_base) continue;
      auto q = ref;
      for (size_t c = 0; c < a.keys.size(); ++c) q[column(a.keys[c])] = a.keys[c] + "=" + a.values[j][c];
      points.push_back(q);
    }
  return points;
}

std::string point_name(size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "point_%03zu", k);
  return buf;
}

// The flat columns of one analysis.json: every estimate as NAME, NAME_err, NAME_samples
// (objects of estimates by n or class as NAME_K...), in the file's order.
void flatten(const Json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  auto number = [](const Json& x) {
    if (!x.is_number()) return std::string("null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", x.get<double>());
    return std::string(buf);
  };
  if (j.is_object() && j.contains("value") && j.contains("error") && j.contains("samples")) {
    out.emplace_back(prefix, number(j["value"]));
    out.emplace_back(prefix + "_err", number(j["error"]));
    out.emplace_back(prefix + "_samples", number(j["samples"]));
    return;
  }
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), prefix + "_" + it.key(), out);
}

std::vector<std::pair<std::string, std::string>> analysis_columns(const Json& a) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* key : {"growth_amplitude", "energy_ratio", "mu2", "p", "dtheta", "dtheta_scaled", "dtheta5_exponent",
                          "aboav_a", "lewis_slope", "t2_fraction", "t1_t2_ratio", "t1_rate"})
    if (a.contains(key)) flatten(a[key], key, out);
  return out;
}

// --emit slurm: every point's ensemble directory prepared (froth ensemble --emit slurm, which
// checks the Slurm options), then one job array over the unfinished samples of every point:
// task t runs sample t mod K of point t / K.
int emit_sweep(const fs::path& dir, const std::string& scene_file, const std::vector<std::string>& sets,
               const std::vector<std::vector<std::string>>& points, int64_t samples, const std::string& time,
               const std::string& partition, const std::string& mem) {
  // One CPU count for every task: the scene's integrator.threads (not varied, or the first point's).
  std::vector<std::string> first = sets;
  first.insert(first.end(), points.front().begin(), points.front().end());
  const int threads = load_scene(scene_file, first).run.threads;
  std::vector<int64_t> left;
  for (size_t k = 0; k < points.size(); ++k) {
    const fs::path pd = dir / point_name(k);
    std::vector<std::string> e = {scene_file, "--samples", std::to_string(samples), "-o", pd.string(), "--emit", "slurm"};
    if (!time.empty()) e.insert(e.end(), {"--time", time});
    if (!partition.empty()) e.insert(e.end(), {"--partition", partition});
    if (!mem.empty()) e.insert(e.end(), {"--mem", mem});
    for (const std::string& s : sets) e.insert(e.end(), {"--set", s});
    for (const std::string& s : points[k]) e.insert(e.end(), {"--set", s});
    if (const int r = cmd_ensemble(e); r != kOk) return r;
    for (int64_t s = 0; s < samples; ++s) {
      const std::string st = run_status(pd / sample_name(s));
      if (st != kFinished && st != kFailed) left.push_back(static_cast<int64_t>(k) * samples + s);
    }
  }
  const fs::path abs = fs::absolute(dir).lexically_normal(), script = abs / "sweep.sbatch";
  if (left.empty()) {
    std::cout << dir.string() << ": every sample of every point has finished or failed; nothing to submit\n";
    std::error_code ec;
    fs::remove(script, ec);
    return kOk;
  }
  fs::create_directories(abs / "slurm");
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  std::ostringstream b;
  b << "#!/bin/bash\n"
    << "# froth sweep " << abs.string() << " as one Slurm job array over every sample of every point\n"
    << "# not yet finished (task t: sample t % " << samples << " of point t / " << samples << "), written by\n"
    << "# froth sweep --emit slurm. Submit: sbatch " << script.string() << "\n"
    << "# Each task is a sample of its point's ensemble (froth ensemble --sample), which checkpoints at\n"
    << "# SIGTERM and resumes when requeued. When the array is done, the sweep's command without\n"
    << "# --emit analyses every point and writes sweep.csv.\n"
    << sbatch_directives("froth-sweep-" + abs.filename().string(), array_spec(left), abs / "slurm" / "task_%4a.out",
                         threads, mem.empty() ? "1G" : mem, time, partition)
    << "points=(";
  for (size_t k = 0; k < points.size(); ++k) b << (k ? " " : "") << shell_quote((abs / point_name(k)).string());
  b << ")\n"
    << "point=${points[$((SLURM_ARRAY_TASK_ID / " << samples << "))]}\n"
    << "sample=$((SLURM_ARRAY_TASK_ID % " << samples << "))\n"
    << "echo \"froth: $point sample $sample, attempt $((${SLURM_RESTART_COUNT:-0} + 1)), on $(hostname), "
       "$(date -u +%FT%TZ)\"\n"
    << "exec " << shell_quote(exe) << " ensemble \"$point/scene.ini\" --samples " << samples
    << " -o \"$point\" --sample \"$sample\"\n";
  write_text_atomically(script.string(), b.str());
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  std::cout << script.string() << ": a job array of " << left.size() << " samples over " << points.size()
            << " points; submit it with\n  sbatch " << script.string() << "\n";
  return kOk;
}

}  // namespace

int cmd_sweep(const std::vector<std::string>& args) {
  std::string scene_file, out;
  std::vector<std::string> varies, sets;
  int64_t samples = 0;
  int jobs = 1;
  std::string emit, slurm_time, partition, mem;
  double from = -1, to = -1;
  std::string window, design = "grid";
  po::options_description o("sweep options");
  o.add_options()
      ("scene", po::value<std::string>(&scene_file), "scene file (INI)")
      ("vary", po::value<std::vector<std::string>>(&varies)->composing(),
       "a scene key and its values: --vary section.key=V1,V2,... (repeatable: the grid of all); keys "
       "that change together: --vary model.D+integrator.dt=0.2:0.2,1:0.1")
      ("samples", po::value<int64_t>(&samples), "samples per point K (>= 1)")
      ("jobs,j", po::value<int>(&jobs), "samples run at a time (default 1)")
      ("output,o", po::value<std::string>(&out), "sweep directory")
      ("set", po::value<std::vector<std::string>>(&sets)->composing(),
       "override a scene key at every point: --set section.key=value (repeatable)")
      ("from", po::value<double>(&from), "start of the analysis window in t~ (default: a tenth of its end)")
      ("to", po::value<double>(&to), "end of the window in t~ (default: each point's earliest end of a sample)")
      ("window", po::value<std::string>(&window),
       "the window as froth analyze takes it: t=T1:T2, area=R1:R2 (<A>/A0) or bubbles=N1:N2")
      ("design", po::value<std::string>(&design),
       "grid (every combination of the values, default) or one-at-a-time (the reference, every key "
       "at the scene's value, then each key's other values with the rest at the reference's)")
      ("no-figures", "write the table only")
      ("emit", po::value<std::string>(&emit), "write a batch script instead of running: slurm")
      ("time", po::value<std::string>(&slurm_time), "with --emit slurm: time limit of each task (sbatch --time)")
      ("partition", po::value<std::string>(&partition), "with --emit slurm: partition (sbatch --partition)")
      ("mem", po::value<std::string>(&mem), "with --emit slurm: memory of each task (sbatch --mem; default 1G)")
      ("help,h", "this help");
  po::variables_map vm;
  const std::string usage =
      "usage: froth sweep SCENE.ini --vary section.key=V1,V2,... [--vary ...] --samples K [--jobs J]\n"
      "                  -o DIR [--design grid|one-at-a-time] [--set section.key=value ...]\n"
      "                  [--from T1] [--to T2 | --window t=T1:T2|area=R1:R2|bubbles=N1:N2]\n"
      "Runs an ensemble of K samples (froth ensemble) at every point of the grid of the --vary\n"
      "values (or one key at a time from the scene's values), in DIR/point_NNN, every point with\n"
      "the same seeds (from the scene's froth.seed), analyses each (froth analyze over the window,\n"
      "in DIR/point_NNN/analysis) and writes DIR/sweep.csv: one row per point, its values, then\n"
      "every analysis value with its error and sample count, and the figures DIR/sweep_KEY.png\n"
      "(each value against each key, the reference point's as a band) and DIR/sweep_dtheta5.png.\n"
      "The same command again continues an interrupted sweep.\n"
      "Exit status: 0 every point finished, 1 a sample failed, 2 bad input, 3 interrupted.\n"
      "On a cluster: --emit slurm [--time T] [--partition P] [--mem M] writes DIR/sweep.sbatch,\n"
      "one Slurm job array over every unfinished sample of every point; when it is done, the\n"
      "same command without --emit analyses the points and writes the table.\n";
  if (!parse(args, o, {{"scene", 1}}, vm, usage)) return kOk;
  if (scene_file.empty()) throw InputError("no scene file given (see --help)");
  if (varies.empty()) throw InputError("no --vary given: a sweep varies at least one scene key");
  if (samples < 1) throw InputError("--samples must be at least 1");
  if (jobs < 1) throw InputError("--jobs must be at least 1");
  if (out.empty()) throw InputError("no sweep directory given (-o DIR)");
  if (!emit.empty() && emit != "slurm") throw InputError("--emit " + emit + ": the one batch system is slurm");
  if (emit.empty() && (vm.count("time") || vm.count("partition") || vm.count("mem")))
    throw InputError("--time, --partition and --mem go with --emit slurm");
  if (vm.count("from") && !(from >= 0.0 && std::isfinite(from))) throw InputError("--from must be a time >= 0");
  if (vm.count("to") && !(to > 0.0 && std::isfinite(to))) throw InputError("--to must be a time > 0");
  if (!window.empty()) {
    if (vm.count("from") || vm.count("to")) throw InputError("--window and --from/--to: give the window one way");
    std::string by;
    double lo = 0, hi = 0;
    parse_window(window, by, lo, hi);
  }
  if (design != "grid" && design != "one-at-a-time")
    throw InputError("--design " + design + ": grid or one-at-a-time");
  std::vector<Axis> axes;
  std::vector<std::string> keys;  // every varied key once, axis by axis: the columns of a point
  for (const std::string& v : varies) {
    axes.push_back(parse_axis(v));
    const Axis& a = axes.back();
    for (size_t c = 0; c < a.keys.size(); ++c) {
      const bool again = std::find(keys.begin(), keys.end(), a.keys[c]) != keys.end();
      // A key that changes with another axis (c > 0) may be in several under one-at-a-time.
      if (again && (c == 0 || design != "one-at-a-time" ||
                    std::find(a.keys.begin(), a.keys.begin() + static_cast<std::ptrdiff_t>(c), a.keys[c]) !=
                        a.keys.begin() + static_cast<std::ptrdiff_t>(c)))
        throw InputError("--vary " + a.keys[c] + " given twice" +
                         (c > 0 && design != "one-at-a-time" ? std::string(" (a key may follow several axes only "
                                                                           "with --design one-at-a-time)")
                                                             : std::string()));
      if (!again) keys.push_back(a.keys[c]);
    }
  }
  for (const Axis& a : axes)  // an axis's own key is in no other axis
    for (const Axis& b : axes)
      if (&a != &b && std::find(b.keys.begin(), b.keys.end(), a.keys[0]) != b.keys.end())
        throw InputError("--vary " + a.keys[0] + " given twice");
  // The reference: every varied key at the scene's own value (with the --set).
  std::vector<std::string> base;
  {
    const Scene scene = load_scene(scene_file, sets);
    for (const std::string& k : keys) {
      const auto it = std::find_if(scene.values.begin(), scene.values.end(), [&](const auto& kv) { return kv.first == k; });
      base.push_back(it == scene.values.end() ? std::string() : it->second);
    }
  }
  const std::vector<std::vector<std::string>> points = design == "grid" ? grid(axes) : one_at_a_time(axes, keys, base);
  if (design == "one-at-a-time" && points.size() == 1)
    throw InputError("--design one-at-a-time: every --vary value is the scene's own; nothing to vary");
  // Every point's scene loads (a bad key or value is refused here, before anything runs).
  for (const auto& p : points) {
    std::vector<std::string> all = sets;
    all.insert(all.end(), p.begin(), p.end());
    for (const std::string& kv : p)
      for (const std::string& s : sets)
        if (s.substr(0, s.find('=')) == kv.substr(0, kv.find('=')))
          throw InputError("--set " + s + " and --vary " + kv.substr(0, kv.find('=')) + ": one key, two settings");
    (void)load_scene(scene_file, all);
  }
  // The sweep's record: what it is, so that the same command continues it and another is refused.
  const fs::path dir(out);
  Json record = {{"scene", fs::absolute(scene_file).lexically_normal().string()}, {"samples", samples},
                 {"set", sets}, {"design", design}, {"vary", Json::array()}, {"points", Json::array()},
                 {"reference", nullptr}};
  auto base_of = [&](const std::string& k) { return base[static_cast<size_t>(std::find(keys.begin(), keys.end(), k) - keys.begin())]; };
  for (const Axis& a : axes) {
    // The axis by its first key; the keys that change with it, if any, under "with".
    Json axis = {{"key", a.keys[0]}, {"values", a.column(0)}, {"reference", base_of(a.keys[0])}};
    for (size_t c = 1; c < a.keys.size(); ++c)
      axis["with"].push_back({{"key", a.keys[c]}, {"values", a.column(c)}, {"reference", base_of(a.keys[c])}});
    record["vary"].push_back(axis);
  }
  for (size_t k = 0; k < points.size(); ++k) {
    record["points"].push_back({{"dir", point_name(k)}, {"set", points[k]}});
    bool ref = true;  // the point with every key at the reference's value
    for (size_t c = 0; c < keys.size(); ++c)
      ref = ref && same_value(points[k][c].substr(points[k][c].find('=') + 1), base[c]);
    if (ref && record["reference"].is_null()) record["reference"] = point_name(k);
  }
  if (fs::exists(dir / kSweepRecord)) {
    Json before = read_json(dir / kSweepRecord);
    Json mine = record;
    before.erase("samples");
    mine.erase("samples");
    if (!before.contains("design") && design == "grid") {
      // A grid sweep recorded before froth wrote the design and the reference: the same sweep
      // if all else agrees (its record is then written anew).
      mine.erase("design");
      mine.erase("reference");
      for (Json& v : mine["vary"]) v.erase("reference");
    }
    if (before != mine)
      throw InputError((dir / kSweepRecord).string() + " is another sweep (another scene, --set or --vary): "
                       "give a new -o DIR");
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw InputError(dir.string() + " exists and is not a sweep: give a new -o DIR");
  }
  fs::create_directories(dir);
  write_json(dir / kSweepRecord, record);

  if (!emit.empty()) return emit_sweep(dir, scene_file, sets, points, samples, slurm_time, partition, mem);

  // Each point's ensemble, in order; an interrupted one stops the sweep (run it again).
  int status = kOk;
  for (size_t k = 0; k < points.size(); ++k) {
    std::vector<std::string> e = {scene_file, "--samples", std::to_string(samples), "--jobs", std::to_string(jobs),
                                  "-o", (dir / point_name(k)).string()};
    for (const std::string& s : sets) e.insert(e.end(), {"--set", s});
    for (const std::string& s : points[k]) e.insert(e.end(), {"--set", s});
    std::cout << "sweep: " << point_name(k);
    for (const std::string& s : points[k]) std::cout << " " << s;
    std::cout << std::endl;
    const int r = cmd_ensemble(e);
    if (r == kResumable) return kResumable;
    if (r != kOk) status = kInvalid;
  }
  // Each finished point analysed, and the table.
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  for (size_t k = 0; k < points.size(); ++k) {
    const fs::path pd = dir / point_name(k), an = pd / "analysis";
    std::vector<std::string> a = {pd.string(), "-o", an.string(), "--no-figures", "--force"};
    if (vm.count("from")) a.insert(a.end(), {"--from", std::to_string(from)});
    if (vm.count("to")) a.insert(a.end(), {"--to", std::to_string(to)});
    if (!window.empty()) a.insert(a.end(), {"--window", window});
    std::cout << "sweep: analysing " << point_name(k) << std::endl;
    if (cmd_analyze(a) != kOk) status = kInvalid;
    if (!fs::exists(an / "analysis.json")) continue;
    const Json j = read_json(an / "analysis.json");
    std::vector<std::string> row = {point_name(k)};
    std::vector<std::string> names = {"point"};
    for (size_t c = 0; c < keys.size(); ++c) {
      names.push_back(keys[c]);
      row.push_back(points[k][c].substr(points[k][c].find('=') + 1));
    }
    names.insert(names.end(), {"window_from", "window_to", "samples"});
    row.insert(row.end(), {std::to_string(j["window"]["from"].get<double>()), std::to_string(j["window"]["to"].get<double>()),
                           std::to_string(j["samples"].get<int64_t>())});
    for (const auto& [name, value] : analysis_columns(j)) {
      names.push_back(name);
      row.push_back(value);
    }
    // Columns of every point: a value one point has and another lacks (a side number) is null there.
    for (const std::string& n : names)
      if (std::find(header.begin(), header.end(), n) == header.end()) header.push_back(n);
    std::map<std::string, std::string> cells;
    for (size_t i = 0; i < names.size(); ++i) cells[names[i]] = row[i];
    std::vector<std::string> ordered;
    for (const std::string& n : header) ordered.push_back(cells.count(n) ? cells[n] : "null");
    rows.push_back(ordered);
  }
  std::string text;
  for (size_t i = 0; i < header.size(); ++i) text += (i ? "," : "") + header[i];
  text += "\n";
  for (auto& r : rows) {
    r.resize(header.size(), "null");
    for (size_t i = 0; i < r.size(); ++i) text += (i ? "," : "") + r[i];
    text += "\n";
  }
  write_text_atomically((dir / kSweepCsv).string(), text);
  std::cout << "sweep: " << (dir / kSweepCsv).string() << " (" << rows.size() << " of " << points.size()
            << " points)" << std::endl;
  // Figures by scripts/plots/sweep.py (matplotlib); without it the table stands alone.
  if (!vm.count("no-figures") && !rows.empty()) draw_with_script("sweep figures", "plots/sweep.py", {dir.string()}, "");
  return status;
}

}  // namespace froth::cli
