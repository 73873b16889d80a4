// froth bench precision: the work-precision chart of issue "speed against accuracy"
// (docs/methods.md). Every method over a range of steps (or tolerances), and every model level,
// from the same initial froth over an interval of the scene, each run's CPU time against its
// error at the end of the interval, measured against a converged reference (Heun at a small
// step): the largest vertex position error and the largest relative bubble area error. The
// interval must hold no topological process (the comparison is of one trajectory); a run
// that has one, or fails, is kept in the table and marked. Writes DIR/precision.csv and, with
// scripts/plots/plot_precision.py (Debian's matplotlib), DIR/precision.png.
//
// froth bench stability: each method's largest step against rc on fresh random froths.
// froth bench ensemble: the error of ensemble observables over a long interval with many
// processes, against Euler at the paper's step and its noise floor (below).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "app/run_dir.hpp"
#include "analysis/estimators.hpp"
#include "app/scene.hpp"
#include "dynamics/integrate/integrator.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/errors.hpp"
#include "geometry/generate.hpp"
#include "geometry/io/snapshot.hpp"

namespace froth::cli {
namespace {

namespace fs = std::filesystem;

// A run with no outputs.
class Quiet final : public RunObserver {
 public:
  void row(const SeriesRow&) override {}
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void event(const TopoEvent&, const SeriesRow&) override { ++events; }
  void failure(const Froth&, const std::string& m) override { message = m; }
  int64_t events = 0;
  std::string message;
};

struct Case {
  std::string method, level;
  double setting;  // dt, or the tolerance of adaptive
};

struct Outcome {
  Froth f;
  double cpu_s = 0.0;
  int64_t steps = 0, events = 0;
  bool failed = false, finished = false;
};

// (wall_seconds > 0: a budget, past which the run counts as not finished.)
Outcome run_case(const Froth& start, const Scene& scene, const Case& c, double t_tilde, double wall_seconds = 0.0) {
  Outcome o;
  o.f = start;
  ModelParams model = scene.model;
  model.curvature = parse_curvature_level(c.level);
  RunParams p = scene.run;
  p.integrator = c.method;
  p.threads = 1;
  p.t_tilde_end = t_tilde;
  p.stop_bubbles = 0;
  p.max_steps = 0;
  p.wall_seconds = wall_seconds;
  p.series_per_decade = 1;
  p.series_first = t_tilde;
  p.series_interval = 0.0;
  p.snapshot_times.clear();
  p.checkpoint_steps = 0;
  p.checkpoint_seconds = 0.0;
  p.validate_steps = 0;
  if (c.method == "adaptive") {
    p.dt = 0.01;
    p.adaptive.rtol = p.adaptive.atol = p.adaptive.atol_gas = c.setting;
    p.adaptive.atol_kappa = 1e-2 * c.setting;
  } else {
    p.dt = c.setting;
  }
  RunState state;
  Quiet quiet;
  const std::clock_t c0 = std::clock();
  const RunResult r = run(o.f, model, p, state, quiet);
  o.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  o.steps = r.step;
  o.events = quiet.events;
  o.failed = r.end == RunEnd::Failed;
  o.finished = r.end == RunEnd::Finished;
  return o;
}

// Closes the table (written to csv.tmp), renames it into place, and draws its chart with
// scripts/NAME (Debian's matplotlib); a missing script or matplotlib leaves the table alone.
void finish(std::ofstream& table, const fs::path& csv, const char* name, const fs::path& png) {
  table.close();
  fs::rename(csv.string() + ".tmp", csv);
  std::printf("table: %s\n", csv.c_str());
  draw_with_script("chart", name, {csv.string(), png.string()}, png.string());
}

// Runs `method` at `setting` on each froth to t~ = t_tilde; false at the first that fails or
// does not finish within a minute.
bool survives(const std::vector<Froth>& froths, const Scene& scene, const std::string& method, double setting,
              double t_tilde, int64_t& steps) {
  steps = 0;
  for (const Froth& f : froths) {
    const Outcome o = run_case(f, scene, {method, curvature_level_name(scene.model.curvature), setting}, t_tilde, 60.0);
    steps += o.steps;
    if (!o.finished) return false;
  }
  return true;
}

// The stability map: per method and rc the largest step (adaptive: loosest tolerance) on a
// grid of factors of 2 below which every step of the grid ran the hard froths through.
int stability(const std::string& scene_path, const std::string& out, const std::vector<std::string>& sets,
              bool force) {
  if (out.empty()) throw InputError("bench stability: -o DIR is required");
  // Without a scene, fresh random froths (no Lloyd relaxation) of mean area 10: films far
  // from 120 degrees, a mean film length of about 2 so that rc is 0.25-2% of it and many films
  // are within a few rc, T1s at once, and at D = 1 small bubbles collapsing within the
  // interval. (The user's --set come first: the first value given for a key wins.)
  std::vector<std::string> all = sets;
  if (scene_path.empty())
    for (const char* d : {"froth.bubbles=200", "froth.lloyd=0", "froth.mean-area=10", "model.D=1"}) all.push_back(d);
  const Scene scene = load_scene(scene_path, all);
  refuse_overwrite(out, force);
  const double t_tilde = 20.0;
  std::vector<Froth> froths;
  for (uint64_t seed : {1, 2}) {
    GenerateParams g = scene.generate;
    g.seed = seed;
    froths.push_back(generate_froth(g));
  }
  fs::create_directories(out);
  const fs::path csv = fs::path(out) / "stability.csv";
  std::ofstream table(csv.string() + ".tmp");
  table << "method,rc,edge,first_failure,steps_at_edge\n";
  std::printf("%-10s %7s %12s %14s\n", "method", "rc", "edge", "first failure");
  for (const MethodInfo& info : methods()) {
    const char* method = info.name;
    const bool adaptive = std::string(method) == "adaptive";
    for (double rc : {0.04, 0.02, 0.01, 0.005}) {
      Scene sc = scene;
      sc.model.rc = rc;
      double edge = NAN, fail = NAN;
      int64_t edge_steps = 0;
      // Fixed steps from 0.0025 up by factors of 2 (multirate from 0.04: it is meant for large
      // steps), tolerances from 1e-3 up by factors of 4, to the first that fails.
      const bool mr = std::string(method) == "multirate";
      for (int k = 0; k <= (adaptive ? 10 : mr ? 6 : 12); ++k) {
        const double setting = adaptive ? 1e-3 * std::pow(4.0, k) : (mr ? 0.04 : 0.0025) * std::pow(2.0, k);
        int64_t steps = 0;
        if (!survives(froths, sc, method, setting, t_tilde, steps)) {
          fail = setting;
          break;
        }
        edge = setting;
        edge_steps = steps;
      }
      char line[160];
      std::snprintf(line, sizeof line, "%s,%g,%g,%g,%lld\n", method, rc, edge, fail,
                    static_cast<long long>(edge_steps));
      table << line;
      std::printf("%-10s %7g %12g %14g\n", method, rc, edge, fail);
      std::fflush(stdout);
    }
  }
  finish(table, csv, "plots/plot_stability.py", fs::path(out) / "stability.png");
  return kOk;
}

// --- froth bench ensemble: the error of ensemble observables (issue "speed against
// accuracy", 4(b)). Over a long interval with many processes trajectories diverge, so what a
// method must get right is the ensemble: K samples of the scene (froth ensemble, the same K
// seeds for every case) run by the reference (Euler at the paper's step) and by each case; the
// error of a case is the mean over samples of its difference from the reference on the same
// seed, and the noise floor is the standard error of the reference ensemble's mean, the
// statistical uncertainty the reference itself has. The summary names, per case, the
// observables whose error is past the floor.

struct EnsembleCase {
  std::string method, level, setting;  // setting as given: a step, or adaptive's tolerance
  double value = 0.0;
  std::string dir() const {
    return method + "_" + setting + (level == "dynamic" ? std::string() : "_" + level);
  }
  std::string label() const { return method + " " + setting + (level == "dynamic" ? std::string() : " " + level); }
  // The scene keys of the case (they come before the user's --set: the first value wins).
  std::vector<std::string> sets() const {
    std::vector<std::string> v = {"integrator.method=" + method, "model.curvature=" + level, "integrator.threads=1"};
    if (method == "adaptive") {
      for (const char* k : {"rtol", "atol", "atol_gas"}) v.push_back(std::string("integrator.") + k + "=" + setting);
      char buf[64];
      std::snprintf(buf, sizeof buf, "integrator.atol_kappa=%.17g", 1e-2 * value);
      v.push_back(buf);
    } else {
      v.push_back("integrator.dt=" + setting);
    }
    return v;
  }
};

// METHOD:STEP[:LEVEL] (adaptive: METHOD:TOLERANCE[:LEVEL]).
EnsembleCase parse_case(const std::string& spec, const char* option) {
  std::vector<std::string> f;
  size_t a = 0;
  for (;;) {
    const size_t b = spec.find(':', a);
    f.push_back(spec.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  const std::string what = std::string(option) + " '" + spec + "'";
  if (f.size() < 2 || f.size() > 3)
    throw InputError(what + ": expected METHOD:STEP or METHOD:STEP:LEVEL (e.g. multirate:0.2)");
  EnsembleCase c{f[0], f.size() == 3 ? f[2] : "dynamic", f[1]};
  if (!find_method(c.method))
    throw InputError(what + ": unknown method '" + c.method + "' (" + integrator_names() + ")");
  char* end = nullptr;
  c.value = std::strtod(c.setting.c_str(), &end);
  if (c.setting.empty() || *end != '\0' || !std::isfinite(c.value) || !(c.value > 0.0))
    throw InputError(what + ": the step (adaptive: the tolerance) must be a positive number");
  parse_curvature_level(c.level);  // throws naming model.curvature
  return c;
}

// What is compared at the end of each sample (its summary.json): the four observables of the
// issue, then the share of T2s that were three-sided bubbles, the macroscopic T1s (all four
// bubbles above ell^2: the paper's R_T1) and all T1s (with those on bubbles below ell^2, a count
// that depends on the resolution rc).
struct Observable {
  const char* name;
  double (*of)(const RunSummary&);
};
double t2_triangle_share(const RunSummary& s) {
  const double t2 = static_cast<double>(s.counts[Counter::T2_3] + s.counts[Counter::T2_4] +
                                        s.counts[Counter::T2_5] + s.counts[Counter::T2Other]);
  return t2 > 0.0 ? static_cast<double>(s.counts[Counter::T2_3]) / t2 : NAN;
}
const Observable kObservables[] = {
    {"bubbles", [](const RunSummary& s) { return static_cast<double>(s.bubbles); }},
    {"mean_area", [](const RunSummary& s) { return s.mean_area; }},
    {"energy_ratio", [](const RunSummary& s) { return s.energy_ratio; }},
    {"mu2", [](const RunSummary& s) { return s.mu2; }},
    {"t2_triangle_share", t2_triangle_share},
    {"t1_macro", [](const RunSummary& s) { return static_cast<double>(s.counts[Counter::T1Macro]); }},
    {"t1_total", [](const RunSummary& s) { return static_cast<double>(s.counts[Counter::T1Total]); }},
};
constexpr size_t kObservableCount = std::size(kObservables);

// The ensemble mean and its standard error (analysis/estimators.hpp) of the values that are
// there: a sample that did not finish, or a share with no T2 in it, is NaN and left out.
Estimate mean_error_of_finite(const std::vector<double>& x) {
  std::vector<double> v;
  for (double d : x)
    if (std::isfinite(d)) v.push_back(d);
  return mean_error(v);
}

// The table: per case and observable the ensemble mean and its standard error, the paired
// error against the reference (cases[0]) and the reference's noise floor; DIR/ensemble.csv and
// its chart.
void tabulate(const fs::path& dir, const std::vector<EnsembleCase>& cases, int64_t samples) {
  const fs::path csv = dir / "ensemble.csv";
  std::ofstream table(csv.string() + ".tmp");
  table << "case,method,level,setting,samples,finished,cpu_s,cpu_se,observable,mean,se,error,error_se,floor,ratio\n";
  std::vector<std::vector<double>> ref(kObservableCount);
  std::printf("\n%-28s %8s %9s %7s", "case", "finished", "cpu_s", "speedup");
  for (const Observable& ob : kObservables) std::printf(" %9.9s", ob.name);
  std::printf("  (error / noise floor)\n");
  double ref_cpu = NAN;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const EnsembleCase& c = cases[ci];
    std::vector<std::vector<double>> x(kObservableCount, std::vector<double>(static_cast<size_t>(samples), NAN));
    std::vector<double> cpu;
    int finished = 0;
    for (int64_t k = 0; k < samples; ++k) {
      const std::optional<RunSummary> sum = read_summary(dir / c.dir() / sample_name(k));
      if (!sum || sum->status != kFinished) continue;
      ++finished;
      cpu.push_back(sum->cpu_s);
      for (size_t i = 0; i < kObservableCount; ++i) x[i][static_cast<size_t>(k)] = kObservables[i].of(*sum);
    }
    if (ci == 0) ref = x;
    const Estimate cs = mean_error_of_finite(cpu);
    if (ci == 0) ref_cpu = cs.value;
    std::printf("%-28s %5d/%-2lld %9.1f %7.2f", c.label().c_str(), finished, static_cast<long long>(samples), cs.value,
                ref_cpu / cs.value);
    std::string outside;
    for (size_t i = 0; i < kObservableCount; ++i) {
      const Estimate m = mean_error_of_finite(x[i]);
      // Paired by seed: a seed that did not finish in either is NaN here and left out.
      std::vector<double> d(static_cast<size_t>(samples));
      for (size_t k = 0; k < d.size(); ++k) d[k] = x[i][k] - ref[i][k];
      const Estimate e = mean_error_of_finite(d);
      const double floor = mean_error_of_finite(ref[i]).error;
      const double ratio = std::fabs(e.value) / floor;
      if (!(ratio <= 1.0) && ci > 0 && finished == samples) outside += std::string(outside.empty() ? "" : ", ") + kObservables[i].name;
      char line[512];
      std::snprintf(line, sizeof line, "%s,%s,%s,%s,%lld,%d,%.6g,%.6g,%s,%.10g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                    c.label().c_str(), c.method.c_str(), c.level.c_str(), c.setting.c_str(),
                    static_cast<long long>(samples), finished, cs.value, cs.error, kObservables[i].name, m.value, m.error,
                    e.value, e.error, floor, ratio);
      table << line;
      std::printf(" %9.2f", ratio);
    }
    std::printf("  %s\n", ci == 0                ? "reference"
                           : finished < samples ? "failed samples"
                           : outside.empty()    ? "within the floor"
                                                : ("outside: " + outside).c_str());
  }
  std::printf("(error: the mean over seeds of case - reference; noise floor: the standard error of the reference's mean)\n");
  finish(table, csv, "plots/plot_ensemble.py", dir / "ensemble.png");
}

int ensemble_bench(const std::string& scene_path, const std::string& out, const std::vector<std::string>& sets,
                   int64_t samples, int jobs, const std::string& reference, std::vector<std::string> specs,
                   bool force) {
  if (scene_path.empty()) throw InputError("bench ensemble: a scene file is required");
  if (out.empty()) throw InputError("bench ensemble: -o DIR is required");
  if (samples < 2 || samples > 10000) throw InputError("--samples must be between 2 and 10000 (a noise floor needs two)");
  if (jobs < 1 || jobs > 1024) throw InputError("--jobs must be between 1 and 1024");
  if (specs.empty()) specs = {"multirate:0.1", "multirate:0.2", "multirate:0.4", "multirate:0.2:equilibrated"};
  std::vector<EnsembleCase> cases = {parse_case(reference, "--reference")};
  for (const std::string& sp : specs) cases.push_back(parse_case(sp, "--case"));
  // Every case's scene is read before any sample runs: a bad case fails now, not in an hour.
  for (const EnsembleCase& c : cases) {
    std::vector<std::string> all = c.sets();
    all.insert(all.end(), sets.begin(), sets.end());
    const Scene sc = load_scene(scene_path, all);
    if (!sc.input.empty())
      throw InputError("bench ensemble: froth.input is set; an ensemble generates its samples (leave it empty)");
  }
  const fs::path dir(out);
  const fs::path marker = dir / "bench_ensemble.txt";
  // --force replaces a bench directory only: never a folder of something else.
  if (fs::exists(dir) && (!fs::is_directory(dir) || (!fs::is_empty(dir) && !fs::exists(marker))))
    throw InputError(out + " exists and is not a froth bench ensemble directory; use another -o");
  if (force && fs::exists(marker)) fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream m(marker);
    m << "froth bench ensemble: one froth ensemble directory per case, the table and the chart.\n"
      << "The same command again continues an interrupted bench.\n";
  }
  int failed_cases = 0;
  for (const EnsembleCase& c : cases) {
    std::vector<std::string> a = {scene_path, "--samples", std::to_string(samples), "--jobs", std::to_string(jobs),
                                  "-o", (dir / c.dir()).string()};
    std::vector<std::string> all = c.sets();
    all.insert(all.end(), sets.begin(), sets.end());
    for (const std::string& s : all) a.insert(a.end(), {"--set", s});
    std::printf("%s: %lld samples in %s\n", c.label().c_str(), static_cast<long long>(samples),
                (dir / c.dir()).c_str());
    std::fflush(stdout);
    const int code = cmd_ensemble(a);
    if (code == kResumable) {
      std::printf("interrupted: the same command again continues\n");
      return kResumable;
    }
    if (code != kOk) ++failed_cases;
  }

  tabulate(dir, cases, samples);
  return failed_cases ? kInvalid : kOk;
}

// The work-precision table (the file's header comment): every case from the scene's froth to
// t~ = t_tilde against the reference, Heun at a small step.
int precision(const std::string& scene_path, const std::string& out, const std::vector<std::string>& sets,
              double t_tilde, bool force) {
  if (scene_path.empty()) throw InputError("bench precision: a scene file is required");
  if (out.empty()) throw InputError("bench precision: -o DIR is required");
  if (!(t_tilde > 0.0) || !std::isfinite(t_tilde)) throw InputError("--t-tilde must be a positive number");
  const Scene scene = load_scene(scene_path, sets);
  refuse_overwrite(out, force);
  const Froth start = scene.input.empty() ? generate_froth(scene.generate) : read_snapshot(scene.input);

  // The reference: Heun (second order) at a small step.
  const Case ref_case{"heun", "dynamic", 0.00125};
  std::printf("reference: heun at dt = %g to t~ = %g ...\n", ref_case.setting, t_tilde);
  std::fflush(stdout);
  const Outcome ref = run_case(start, scene, ref_case, t_tilde);
  if (ref.failed) throw InputError("bench precision: the reference run failed; choose a shorter --t-tilde");
  if (ref.events > 0)
    throw InputError("bench precision: the interval to t~ = " + std::to_string(t_tilde) + " holds " +
                     std::to_string(ref.events) + " topological processes; choose a shorter --t-tilde");

  std::vector<Case> cases;
  for (double dt : {0.04, 0.02, 0.01, 0.005}) cases.push_back({"euler", "dynamic", dt});
  for (double dt : {0.04, 0.02, 0.01, 0.005}) cases.push_back({"heun", "dynamic", dt});
  for (double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) cases.push_back({"adaptive", "dynamic", tol});
  for (double dt : {1.0, 0.5, 0.2, 0.1, 0.05, 0.02}) cases.push_back({"multirate", "dynamic", dt});
  for (double dt : {0.5, 0.2, 0.1, 0.05}) cases.push_back({"multirate", "equilibrated", dt});
  for (double dt : {0.04, 0.02, 0.01}) cases.push_back({"euler", "straight", dt});

  fs::create_directories(out);
  const fs::path csv = fs::path(out) / "precision.csv";
  std::ofstream table(csv.string() + ".tmp");
  table << "method,level,setting,cpu_s,steps,position_error,area_error,events,status\n";
  table << "heun,dynamic," << ref_case.setting << ',' << ref.cpu_s << ',' << ref.steps << ",0,0,0,reference\n";
  std::printf("%-10s %-13s %9s %9s %9s %12s %12s  %s\n", "method", "level", "setting", "cpu_s", "steps",
              "position", "area", "status");
  for (const Case& c : cases) {
    const Outcome r = run_case(start, scene, c, t_tilde);
    double pos_err = NAN, area_err = NAN;
    std::string status = "ok";
    if (r.failed) status = "failed";
    else if (r.events > 0) status = "processes";
    else if (r.f.num_vertices() != ref.f.num_vertices()) status = "topology";
    else {
      pos_err = area_err = 0.0;
      for (int32_t v = 0; v < r.f.num_vertices(); ++v)
        pos_err = std::max(pos_err, norm(r.f.box.min_image(r.f.pos(v) - ref.f.pos(v))));
      for (int32_t b = 0; b < r.f.num_bubbles(); ++b) {
        const double a = bubble_area(ref.f, b);
        area_err = std::max(area_err, std::fabs(bubble_area(r.f, b) - a) / a);
      }
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s,%s,%g,%.6g,%lld,%.6g,%.6g,%lld,%s\n", c.method.c_str(), c.level.c_str(),
                  c.setting, r.cpu_s, static_cast<long long>(r.steps), pos_err, area_err,
                  static_cast<long long>(r.events), status.c_str());
    table << line;
    std::printf("%-10s %-13s %9g %9.3f %9lld %12.4g %12.4g  %s\n", c.method.c_str(), c.level.c_str(), c.setting,
                r.cpu_s, static_cast<long long>(r.steps), pos_err, area_err, status.c_str());
    std::fflush(stdout);
  }
  finish(table, csv, "plots/plot_precision.py", fs::path(out) / "precision.png");
  return kOk;
}

}  // namespace

int cmd_bench(const std::vector<std::string>& args) {
  std::string what, scene_path, out;
  std::vector<std::string> sets;
  double t_tilde = 20.0;
  bool force = false;
  int64_t samples = 4;
  int jobs = 2;
  std::string reference = "euler:0.01";
  std::vector<std::string> specs;
  po::options_description o("bench options");
  o.add_options()
      ("what", po::value<std::string>(&what), "precision, stability or ensemble")
      ("scene", po::value<std::string>(&scene_path), "scene file (its froth, model and settings)")
      ("output,o", po::value<std::string>(&out), "output directory")
      ("t-tilde", po::value<double>(&t_tilde), "end of the interval, in t~ (default 20); it must hold no topological process")
      ("samples", po::value<int64_t>(&samples), "ensemble: samples per case (default 4)")
      ("jobs,j", po::value<int>(&jobs), "ensemble: samples run at a time, one thread each (default 2)")
      ("reference", po::value<std::string>(&reference), "ensemble: the reference case (default euler:0.01)")
      ("case", po::value<std::vector<std::string>>(&specs), "ensemble: a case METHOD:STEP[:LEVEL] (repeatable)")
      ("set", po::value<std::vector<std::string>>(&sets), "override a scene key: section.key=value")
      ("force", po::bool_switch(&force), "replace an existing output directory");
  po::variables_map vm;
  if (!parse(args, o, {{"what", 1}, {"scene", 1}}, vm,
             "usage: froth bench precision SCENE -o DIR [--t-tilde T] [--set key=value ...]\n"
             "       froth bench stability [SCENE] -o DIR [--set key=value ...]\n"
             "       froth bench ensemble SCENE -o DIR [--samples K] [--jobs J] [--reference M:STEP]\n"
             "                            [--case METHOD:STEP[:LEVEL] ...] [--set key=value ...]\n"
             "precision: euler, heun, adaptive and multirate over a range of steps (tolerances), and\n"
             "the straight and equilibrated levels, from the scene's froth to t~ = T on one thread;\n"
             "DIR/precision.csv (CPU seconds and the errors at T against Heun at dt = 0.00125) and\n"
             "DIR/precision.png (scripts/plots/plot_precision.py, Debian's python3-matplotlib).\n"
             "stability: for rc = 0.04, 0.02, 0.01, 0.005, the largest step (adaptive: the loosest\n"
             "tolerance) of each method that runs two fresh random froths (SCENE's, default 200\n"
             "bubbles of mean area 10 at D = 1) to t~ = 20 without failure; DIR/stability.csv and\n"
             "DIR/stability.png.\n"
             "ensemble: K samples of the scene (froth ensemble, the same seeds for every case, one\n"
             "thread each, J at a time) run by the reference (default euler:0.01) and by each case\n"
             "(default multirate:0.1, multirate:0.2, multirate:0.4, multirate:0.2:equilibrated;\n"
             "adaptive:TOL sets its tolerances). At the end of each sample: N, mean area, E/E_hex,\n"
             "mu2, the share of T2s that were triangles, the macroscopic and all T1s. A case's error\n"
             "is its mean difference from the reference over the seeds, the noise floor the standard\n"
             "error of the reference ensemble's mean; CPU seconds per sample. DIR/ensemble.csv and\n"
"DIR/ensemble.png (scripts/plots/plot_ensemble.py). The same command again continues.\n"))
    return kOk;
  if (what == "stability") return stability(scene_path, out, sets, force);
  if (what == "ensemble") return ensemble_bench(scene_path, out, sets, samples, jobs, reference, specs, force);
  if (what != "precision")
    throw InputError("bench: the benchmarks are 'precision', 'stability' and 'ensemble' (got '" + what + "')");
  return precision(scene_path, out, sets, t_tilde, force);
}

}  // namespace froth::cli
