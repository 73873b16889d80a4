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
#include <map>
#include <optional>
#include <string>
#include <tuple>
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

// --window bubbles=N1:N2 or area=R1:R2: the state observables as each sample's means over
// its own rows from N1 bubbles down to N2 (<A>/A0 from R1 to R2), as froth analyze takes them,
// where the samples' end is too few bubbles to measure a state (a full run to 50 bubbles).
struct BenchWindow {
  std::string by, text;  // by empty: none, the samples' end
  double lo = NAN, hi = NAN;
};

// The end of a sample: its summary.json, and from the last row of its structure.csv p(n) and
// |<Delta_theta_5>| (NaN where the table or the class is missing). With a window, the state's
// values over it instead (E/E_hex, mu2, p(n), |<Delta_theta_5>|) and the t~ at which the sample
// entered and left it.
struct SampleEnd {
  RunSummary s;
  std::map<int, double> p;
  double dtheta5 = NAN;
  bool windowed = false;
  double from = NAN, to = NAN, energy_ratio = NAN, mu2 = NAN;
};
SampleEnd read_window(const fs::path& dir, const RunSummary& s, const BenchWindow& w) {
  SampleEnd end{s, {}, NAN};
  end.windowed = true;
  const Sample sample = read_sample(dir, /*events=*/false);
  try {
    std::tie(end.from, end.to) =
        window_in_time({sample}, w.by == "area" ? WindowBy::AreaRatio : WindowBy::Bubbles, w.lo, w.hi);
  } catch (const InputError& e) {  // it ended before the window did: its state values are left out
    std::fprintf(stderr, "bench ensemble: %s\n", e.what());
    return end;
  }
  const ScalingValues v = scaling_values({sample}, end.from, end.to);
  end.energy_ratio = v.energy_ratio.value;
  end.mu2 = v.mu2.value;
  for (const auto& [n, e] : v.p) end.p[n] = e.value;
  if (const auto it = v.dtheta.find(5); it != v.dtheta.end()) end.dtheta5 = std::fabs(it->second.value);
  return end;
}
SampleEnd read_end(const fs::path& dir, const RunSummary& s, const BenchWindow& w) {
  if (!w.by.empty()) return read_window(dir, s, w);
  SampleEnd end{s, {}, NAN};
  using C = StructureCsv;
  const CsvTable t = CsvTable::read(dir / run_file::kStructure, false);
  if (t.header.empty() || t.rows.empty()) return end;
  const size_t cr = t.find(C::schema(), C::row), cn = t.find(C::schema(), C::n), cp = t.find(C::schema(), C::p),
               cd = t.find(C::schema(), C::dtheta);
  const double last = t.number(t.rows.size() - 1, cr);
  for (size_t r = t.rows.size(); r-- > 0 && t.number(r, cr) == last;) {
    const int n = static_cast<int>(t.number(r, cn));
    end.p[n] = t.number(r, cp);
    if (n == 5) end.dtheta5 = std::fabs(t.number(r, cd));
  }
  return end;
}

// What is compared at the end of each sample: the four observables of the issue, p(n) for
// n = 4-8, the share of T2s of each class (the side number at ell^2), the macroscopic T1s (all
// four bubbles above ell^2: the paper's R_T1), all T1s (with those on bubbles below ell^2, a
// count that depends on the resolution rc) and |<Delta_theta_5>|. With a window, N and the
// mean area are fixed by it: their place is taken by the t~ at which the sample entered and
// left it (N(t~) at those two N), and E/E_hex, mu2, p(n) and |<Delta_theta_5>| are its means
// over the window; the counts of processes stay the whole run's.
struct Observable {
  const char* name;
  double (*of)(const SampleEnd&);
};
double t2_share(const RunSummary& s, Counter c) {
  const double t2 = static_cast<double>(s.counts[Counter::T2_3] + s.counts[Counter::T2_4] +
                                        s.counts[Counter::T2_5] + s.counts[Counter::T2Other]);
  return t2 > 0.0 ? static_cast<double>(s.counts[c]) / t2 : NAN;
}
template <int n>
double p_of(const SampleEnd& e) {
  if (e.p.empty()) return NAN;
  const auto it = e.p.find(n);
  return it == e.p.end() ? 0.0 : it->second;
}
const Observable kObservables[] = {
    {"bubbles", [](const SampleEnd& e) { return static_cast<double>(e.s.bubbles); }},
    {"mean_area", [](const SampleEnd& e) { return e.s.mean_area; }},
    {"energy_ratio", [](const SampleEnd& e) { return e.windowed ? e.energy_ratio : e.s.energy_ratio; }},
    {"mu2", [](const SampleEnd& e) { return e.windowed ? e.mu2 : e.s.mu2; }},
    {"p4", p_of<4>},
    {"p5", p_of<5>},
    {"p6", p_of<6>},
    {"p7", p_of<7>},
    {"p8", p_of<8>},
    {"t2_triangle_share", [](const SampleEnd& e) { return t2_share(e.s, Counter::T2_3); }},
    {"t2_4_share", [](const SampleEnd& e) { return t2_share(e.s, Counter::T2_4); }},
    {"t2_5_share", [](const SampleEnd& e) { return t2_share(e.s, Counter::T2_5); }},
    {"t1_macro", [](const SampleEnd& e) { return static_cast<double>(e.s.counts[Counter::T1Macro]); }},
    {"t1_total", [](const SampleEnd& e) { return static_cast<double>(e.s.counts[Counter::T1Total]); }},
    {"dtheta5", [](const SampleEnd& e) { return e.dtheta5; }},
};
constexpr size_t kObservableCount = std::size(kObservables);
// The first two, bubbles and mean_area, under a window.
const Observable kWindowTimes[] = {
    {"t_window_start", [](const SampleEnd& e) { return e.from; }},
    {"t_window_end", [](const SampleEnd& e) { return e.to; }},
};
const Observable& observable(size_t i, bool windowed) { return windowed && i < 2 ? kWindowTimes[i] : kObservables[i]; }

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
// its chart. With a converged limit (`half`: the index of the case that is the reference at
// half its step), also per seed the first-order extrapolation of the reference to a vanishing
// step, 2 x(dt / 2) - x(dt), and every case's paired error against it beside the reference's
// own: a case is as accurate as the reference method where on every observable its |error| is
// within the larger of the noise floor and the reference's |error|.
void tabulate(const fs::path& dir, const std::vector<EnsembleCase>& cases, int64_t samples, int half,
              const BenchWindow& window) {
  const bool windowed = !window.by.empty();
  const fs::path csv = dir / "ensemble.csv";
  std::ofstream table(csv.string() + ".tmp");
  table << "case,method,level,setting,samples,finished,cpu_s,cpu_se,observable,mean,se,error,error_se,floor,ratio,"
           "limit_error,limit_error_se,reference_limit_error,as_accurate,window\n";
  const size_t S = static_cast<size_t>(samples);
  std::vector<std::vector<std::vector<double>>> x(cases.size(), std::vector<std::vector<double>>(
                                                                     kObservableCount, std::vector<double>(S, NAN)));
  std::vector<std::vector<double>> cpu(cases.size());
  std::vector<int> finished(cases.size(), 0);
  for (size_t ci = 0; ci < cases.size(); ++ci)
    for (int64_t k = 0; k < samples; ++k) {
      const fs::path sample = dir / cases[ci].dir() / sample_name(k);
      const std::optional<RunSummary> sum = read_summary(sample);
      if (!sum || sum->status != kFinished) continue;
      ++finished[ci];
      cpu[ci].push_back(sum->cpu_s);
      const SampleEnd end = read_end(sample, *sum, window);
      for (size_t i = 0; i < kObservableCount; ++i) x[ci][i][static_cast<size_t>(k)] = observable(i, windowed).of(end);
    }
  // The limit per observable and seed (NaN without one).
  std::vector<std::vector<double>> limit(kObservableCount, std::vector<double>(S, NAN));
  if (half > 0)
    for (size_t i = 0; i < kObservableCount; ++i)
      for (size_t k = 0; k < S; ++k) limit[i][k] = 2.0 * x[static_cast<size_t>(half)][i][k] - x[0][i][k];
  const auto paired = [&](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> d(S);
    for (size_t k = 0; k < S; ++k) d[k] = a[k] - b[k];
    return mean_error_of_finite(d);  // a seed missing in either is NaN here and left out
  };
  std::printf("\n%-28s %8s %9s %7s", "case", "finished", "cpu_s", "speedup");
  for (size_t i = 0; i < kObservableCount; ++i) std::printf(" %9.9s", observable(i, windowed).name);
  std::printf(half > 0 ? "  (error against the limit / max(noise floor, the reference's own))\n"
                       : "  (error / noise floor)\n");
  const double ref_cpu = mean_error_of_finite(cpu[0]).value;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const EnsembleCase& c = cases[ci];
    const Estimate cs = mean_error_of_finite(cpu[ci]);
    std::printf("%-28s %5d/%-2lld %9.1f %7.2f", c.label().c_str(), finished[ci], static_cast<long long>(samples),
                cs.value, ref_cpu / cs.value);
    std::string outside;
    for (size_t i = 0; i < kObservableCount; ++i) {
      const Estimate m = mean_error_of_finite(x[ci][i]);
      const Estimate e = paired(x[ci][i], x[0][i]);
      const double floor = mean_error_of_finite(x[0][i]).error;
      const double ratio = std::fabs(e.value) / floor;
      Estimate le{NAN, NAN, 0}, re{NAN, NAN, 0};
      double shown = ratio;
      bool accurate = ratio <= 1.0;
      if (half > 0) {
        le = paired(x[ci][i], limit[i]);
        re = paired(x[0][i], limit[i]);
        const double bound = std::max(floor, std::fabs(re.value));
        shown = std::fabs(le.value) / bound;
        accurate = shown <= 1.0 || (le.value == 0.0 && bound == 0.0);  // the same on every seed
      }
      // The reference and its half step make the limit: they are not judged by it (the
      // reference's error is the bound itself, the half step's half of it).
      const bool judged = ci > 0 && static_cast<int>(ci) != half;
      if (!accurate && judged && finished[ci] == samples)
        outside += std::string(outside.empty() ? "" : ", ") + observable(i, windowed).name;
      char line[640];
      std::snprintf(line, sizeof line,
                    "%s,%s,%s,%s,%lld,%d,%.6g,%.6g,%s,%.10g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%s\n",
                    c.label().c_str(), c.method.c_str(), c.level.c_str(), c.setting.c_str(),
                    static_cast<long long>(samples), finished[ci], cs.value, cs.error, observable(i, windowed).name,
                    m.value, m.error, e.value, e.error, floor, ratio, le.value, le.error, re.value,
                    half > 0 && judged ? (accurate ? "1" : "0") : "", windowed ? window.text.c_str() : "end");
      table << line;
      std::printf(" %9.2f", shown);
    }
    std::printf("  %s\n", ci == 0                      ? "reference"
                           : static_cast<int>(ci) == half ? "the reference at half its step (the limit's)"
                           : finished[ci] < samples       ? "failed samples"
                           : outside.empty()        ? (half > 0 ? "as accurate" : "within the floor")
                                                    : ("outside: " + outside).c_str());
  }
  if (windowed)
    std::printf("(E/E_hex, mu2, p(n), dtheta5: each sample's means over its window %s; t_window_start, "
                "t_window_end: the t~ at which it entered and left it; the T1 and T2 counts: the whole run)\n",
                window.text.c_str());
  std::printf(half > 0 ? "(error: the mean over seeds of case - limit, the limit 2 x(dt/2) - x(dt) of the reference "
                         "per seed; noise floor: the standard error of the reference's mean)\n"
                       : "(error: the mean over seeds of case - reference; noise floor: the standard error of the "
                         "reference's mean)\n");
  finish(table, csv, "plots/plot_ensemble.py", dir / "ensemble.png");
}

int ensemble_bench(const std::string& scene_path, const std::string& out, const std::vector<std::string>& sets,
                   int64_t samples, int jobs, const std::string& reference, std::vector<std::string> specs,
                   bool converged, bool force, const std::string& window_text) {
  BenchWindow window;
  if (!window_text.empty()) {
    parse_window(window_text, window.by, window.lo, window.hi);
    if (window.by == "t")
      throw InputError("--window " + window_text + ": the ensemble bench's window is by the froth's state (bubbles=N1:N2 "
                       "or area=R1:R2); for a time, end the samples there (stop.t_tilde)");
    window.text = window_text;
  }
  if (scene_path.empty()) throw InputError("bench ensemble: a scene file is required");
  if (out.empty()) throw InputError("bench ensemble: -o DIR is required");
  if (samples < 2 || samples > 10000) throw InputError("--samples must be between 2 and 10000 (a noise floor needs two)");
  if (jobs < 1 || jobs > 1024) throw InputError("--jobs must be between 1 and 1024");
  if (specs.empty()) specs = {"multirate:0.1", "multirate:0.2", "multirate:0.4", "multirate:0.2:equilibrated"};
  std::vector<EnsembleCase> cases = {parse_case(reference, "--reference")};
  for (const std::string& sp : specs) cases.push_back(parse_case(sp, "--case"));
  // --converged: the reference at half its step too (a case of its own if not given), for the
  // limit of a vanishing step.
  int half = 0;
  if (converged) {
    const EnsembleCase& r = cases[0];
    const MethodInfo* info = find_method(r.method);
    if (info->adaptive || info->order != 1)
      throw InputError("--converged extrapolates a first-order method's fixed step to 0 (2 x(dt/2) - x(dt)); "
                       "the reference '" + reference + "' is not one (euler is)");
    for (size_t i = 1; i < cases.size() && !half; ++i)
      if (cases[i].method == r.method && cases[i].level == r.level &&
          std::fabs(cases[i].value - 0.5 * r.value) <= 1e-12 * r.value)
        half = static_cast<int>(i);
    if (!half) {
      // The shortest form that reads back as the half (0.005, not 0.0050000000000000001): the
      // case's directory is named by it, and a bench that ran it as --case finds it again.
      char buf[64];
      for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, 0.5 * r.value);
        if (std::strtod(buf, nullptr) == 0.5 * r.value) break;
      }
      cases.push_back(parse_case(r.method + ":" + buf + ":" + r.level, "--converged"));
      half = static_cast<int>(cases.size()) - 1;
    }
  }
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

  tabulate(dir, cases, samples, half, window);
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
  bool converged = false;
  std::vector<std::string> specs;
  std::string window;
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
      ("converged", po::bool_switch(&converged),
       "ensemble: also the reference at half its step, and every case against their limit 2 x(dt/2) - x(dt)")
      ("window", po::value<std::string>(&window),
       "ensemble: the state observables over each sample's window bubbles=N1:N2 (N from N1 down to N2) or "
       "area=R1:R2 (<A>/A0), not at its end; N and the mean area give way to the t~ of its two ends")
      ("set", po::value<std::vector<std::string>>(&sets), "override a scene key: section.key=value")
      ("force", po::bool_switch(&force), "replace an existing output directory");
  po::variables_map vm;
  if (!parse(args, o, {{"what", 1}, {"scene", 1}}, vm,
             "usage: froth bench precision SCENE -o DIR [--t-tilde T] [--set key=value ...]\n"
             "       froth bench stability [SCENE] -o DIR [--set key=value ...]\n"
             "       froth bench ensemble SCENE -o DIR [--samples K] [--jobs J] [--reference M:STEP]\n"
             "                            [--case METHOD:STEP[:LEVEL] ...] [--converged] [--window bubbles=N1:N2]\n"
             "                            [--set key=value ...]\n"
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
             "mu2, p(4)-p(8), the shares of T2_3, T2_4 and T2_5, the macroscopic and all T1s,\n"
             "|<Delta_theta_5>|. A case's error is its mean difference from the reference over the\n"
             "seeds, the noise floor the standard error of the reference ensemble's mean; CPU seconds\n"
             "per sample. --converged: the reference at half its step too, the limit 2 x(dt/2) - x(dt)\n"
             "per seed, and each case's error against it beside the reference's own (as accurate:\n"
             "within the larger of the floor and that on every observable). --window bubbles=N1:N2\n"
             "(or area=R1:R2): E/E_hex, mu2, p(n) and |<Delta_theta_5>| as each sample's means over its\n"
             "rows from N1 bubbles down to N2, and in place of N and the mean area the t~ at which it\n"
             "reached N1 and N2 (for full runs, whose end is too few bubbles). DIR/ensemble.csv and\n"
"DIR/ensemble.png (scripts/plots/plot_ensemble.py). The same command again continues.\n"))
    return kOk;
  if (!window.empty() && what != "ensemble") throw InputError("--window is the ensemble bench's (bench ensemble)");
  if (what == "stability") return stability(scene_path, out, sets, force);
  if (what == "ensemble")
    return ensemble_bench(scene_path, out, sets, samples, jobs, reference, specs, converged, force, window);
  if (what != "precision")
    throw InputError("bench: the benchmarks are 'precision', 'stability' and 'ensemble' (got '" + what + "')");
  return precision(scene_path, out, sets, t_tilde, force);
}

}  // namespace froth::cli
