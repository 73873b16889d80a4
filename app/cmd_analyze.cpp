// froth analyze: the scaling values of one run, many runs or ensembles (analysis/scaling.hpp)
// over a window of t~, and the ensemble's time series in log-spaced bins.
//   OUT/analysis.json   window, samples, every scaling value as {value, error, samples}
//   OUT/bins.csv        per bin of t~: samples, mean and standard error of N, <A>, E/E_hex,
//                       mu2 and |<Delta_theta_5>|
//   OUT/classes.csv     per side number in the window: p(n), <Delta_theta_n>, the scaled
//                       deviation and the T2 fraction, each with its error
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/scaling.hpp"
#include "app/cli.hpp"
#include "geometry/version.hpp"
#include "app/json.hpp"
#include "app/run_dir.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"
#include "geometry/shear.hpp"

namespace froth::cli {

namespace fs = std::filesystem;

Sample read_sample(const fs::path& dir, bool events) {
  Sample s;
  s.name = dir.string();
  {
    using C = SeriesCsv;
    const CsvSchema& k = C::schema();
    const CsvTable t = CsvTable::read(dir / run_file::kSeries, true);
    const size_t ct = t.find(k, C::t_tilde), cb = t.find(k, C::bubbles), ca = t.find(k, C::mean_area),
                 ce = t.find(k, C::energy_ratio), cm = t.find(k, C::mu2);
    // The shear columns, where the run wrote them (0 otherwise: an unsheared run's values).
    const size_t shear[] = {t.find_if_there(k, C::strain), t.find_if_there(k, C::stress_xy),
                            t.find_if_there(k, C::n1), t.find_if_there(k, C::texture_xx),
                            t.find_if_there(k, C::texture_xy), t.find_if_there(k, C::texture_yy)};
    const size_t ch = t.find_if_there(k, C::held_films);
    for (size_t r = 0; r < t.rows.size(); ++r) {
      double x[6];
      for (int i = 0; i < 6; ++i) x[i] = shear[i] == CsvTable::kNone ? 0.0 : t.number(r, shear[i]);
      s.rows.push_back({t.number(r, ct), t.number(r, cb), t.number(r, ca), t.number(r, ce), t.number(r, cm), x[0],
                        x[1], x[2], Texture::anisotropy_of(x[3], x[4], x[5]),
                        ch == CsvTable::kNone ? std::nan("") : t.number(r, ch)});
    }
  }
  {
    using C = StructureCsv;
    const CsvSchema& k = C::schema();
    const CsvTable t = CsvTable::read(dir / run_file::kStructure, false);
    if (!t.header.empty()) {
      const size_t ct = t.find(k, C::t_tilde), cn = t.find(k, C::n), cp = t.find(k, C::p),
                   ca = t.find(k, C::area_ratio), cm = t.find(k, C::aboav_m), cd = t.find(k, C::dtheta),
                   cA = t.find(k, C::dadt), cN = t.find(k, C::dndt), cv = t.find(k, C::dndt_von_neumann),
                   cg = t.find(k, C::dndt_angle), cvr = t.find_if_there(k, C::dndt_von_neumann_rms),
                   cgr = t.find_if_there(k, C::dndt_angle_rms), ctr = t.find_if_there(k, C::dadt_track);
      const auto maybe = [&](size_t r, size_t at) { return at == CsvTable::kNone ? std::nan("") : t.number(r, at); };
      for (size_t r = 0; r < t.rows.size(); ++r)
        s.classes.push_back({t.number(r, ct), static_cast<int>(t.number(r, cn)), t.number(r, cp),
                             t.number(r, ca), t.number(r, cm), t.number(r, cd), t.number(r, cA),
                             t.number(r, cN), t.number(r, cv), t.number(r, cg), maybe(r, cvr), maybe(r, cgr),
                             maybe(r, ctr)});
    }
  }
  if (events) {
    using C = EventsCsv;
    const CsvSchema& k = C::schema();
    const CsvTable t = CsvTable::read(dir / run_file::kEvents, false);
    if (!t.header.empty()) {
      const size_t ct = t.find(k, C::t_tilde), ck = t.find(k, C::kind), cs = t.find(k, C::sides_at_ell),
                   cm = t.find(k, C::macroscopic), cb = t.find(k, C::bubbles), cr = t.find(k, C::repair),
                   cbefore = t.find_if_there(k, C::sides_before), cafter = t.find_if_there(k, C::sides_after);
      const bool sides = cbefore != CsvTable::kNone && cafter != CsvTable::kNone;
      // A ;-separated list of whole numbers (the bubbles' ids and side numbers).
      const auto whole = [&](size_t r, size_t at, auto& out) {
        out.clear();
        for (const std::string& x : split(t.rows[r][at], ';')) {
          size_t used = 0;
          long long v = 0;
          try {
            v = std::stoll(x, &used);
          } catch (const std::exception&) {
            used = 0;
          }
          if (x.empty() || used != x.size())
            throw InputError((dir / run_file::kEvents).string() + ": '" + x + "' is not a whole number");
          out.push_back(static_cast<typename std::decay_t<decltype(out)>::value_type>(v));
        }
      };
      for (size_t r = 0; r < t.rows.size(); ++r) {
        const double when = t.number(r, ct);  // checks the row's length before its cells are read
        SampleEvent ev{when, t.rows[r][ck], static_cast<int>(t.number(r, cs)), t.rows[r][cm] == "1"};
        if (sides) {
          ev.has_sides = true;
          ev.triangle_pair = t.rows[r][cr].find("triangle_pair") != std::string::npos;
          whole(r, cb, ev.bubbles);
          whole(r, cbefore, ev.sides_before);
          whole(r, cafter, ev.sides_after);
        }
        s.events.push_back(std::move(ev));
      }
    }
  }
  return s;
}

namespace {

// The run directories a path stands for: an ensemble's samples, or one run.
std::vector<fs::path> run_dirs(const fs::path& p) {
  if (fs::exists(p / kEnsembleRecord)) {
    std::vector<fs::path> out;
    for (const auto& entry : fs::directory_iterator(p))
      if (entry.is_directory() && entry.path().filename().string().rfind(kSamplePrefix, 0) == 0 &&
          run_status(entry.path()) == kFinished)
        out.push_back(entry.path());
    std::sort(out.begin(), out.end());
    if (out.empty()) throw InputError(p.string() + ": an ensemble with no finished sample yet");
    return out;
  }
  if (fs::exists(p / run_file::kSeries)) return {p};
  throw InputError(p.string() + ": neither a run directory (" + run_file::kSeries + ") nor an ensemble (" +
                   kEnsembleRecord + ")");
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Json estimate_json(const Estimate& e) { return {{"value", e.value}, {"error", e.error}, {"samples", e.samples}}; }

Json estimate_json(const std::map<int, Estimate>& m) {
  Json j = Json::object();
  for (const auto& [n, e] : m) j[std::to_string(n)] = estimate_json(e);
  return j;
}

Json estimate_json(const std::map<std::string, Estimate>& m) {
  Json j = Json::object();
  for (const auto& [k, e] : m) j[k] = estimate_json(e);
  return j;
}

// OUT/analysis.json: the window, the samples, the model of the first sample (null where it has
// no scene) and every scaling value as {value, error, samples}; null for what is not finite.
Json analysis_json(const ScalingValues& v, double from, double to, const std::optional<ModelParams>& model) {
  auto param = [&](double ModelParams::*m) { return model ? (*model).*m : NAN; };
  return {{"froth", version_text()},
          {"window", {{"from", from}, {"to", to}}},
          {"samples", v.samples},
          {"model", {{"sigma", param(&ModelParams::sigma)}, {"gamma", param(&ModelParams::gamma)},
                     {"D", param(&ModelParams::D)}, {"rc", param(&ModelParams::rc)}}},
          {"growth_amplitude", estimate_json(v.growth_amplitude)},
          {"energy_ratio", estimate_json(v.energy_ratio)},
          {"mu2", estimate_json(v.mu2)},
          {"p", estimate_json(v.p)},
          {"dtheta", estimate_json(v.dtheta)},
          {"dtheta_scaled", estimate_json(v.dtheta_scaled)},
          {"dtheta5_exponent", estimate_json(v.dtheta5_exponent)},
          {"aboav_a", estimate_json(v.aboav_a)},
          {"lewis_slope", estimate_json(v.lewis_slope)},
          {"t2_fraction", estimate_json(v.t2_fraction)},
          {"t1_t2_ratio", estimate_json(v.t1_t2_ratio)},
          {"events", {{"t1_macro", v.t1_macro}, {"t2", v.t2}}},
          {"t1_rate", {{"macroscopic", estimate_json(v.t1_macro_rate)}, {"microscopic", estimate_json(v.t1_micro_rate)},
                       {"blocked", estimate_json(v.t1_blocked_rate)}, {"blocks_per_film", estimate_json(v.blocks_per_film)},
                       {"held_per_bubble", estimate_json(v.held_per_bubble)}}},
          {"sides_gained", estimate_json(v.sides_gained)},
          {"sides_lost", estimate_json(v.sides_lost)},
          {"side_bookkeeping", {{"checked", v.bookkeeping.checked}, {"broken", v.bookkeeping.broken},
                                {"unchecked_samples", v.bookkeeping.unchecked_samples},
                                {"first_problem", v.bookkeeping.problem.empty() ? Json(nullptr) : Json(v.bookkeeping.problem)}}},
          {"shear", v.sheared ? Json{{"stress_xy", estimate_json(v.stress_xy)},
                                     {"stress_xy_fluctuation", estimate_json(v.stress_xy_fluctuation)},
                                     {"n1", estimate_json(v.n1)},
                                     {"n1_fluctuation", estimate_json(v.n1_fluctuation)},
                                     {"t1_per_bubble_strain", estimate_json(v.t1_per_bubble_strain)},
                                     {"texture_anisotropy", estimate_json(v.texture_anisotropy)}}
                              : Json(nullptr)},
          {"notes", v.notes}};
}

std::string csv_pair(const Estimate& e) { return num(e.value) + "," + num(e.error); }

// What froth analyze writes into its output folder.
constexpr const char* kAnalysisJson = "analysis.json";
constexpr const char* kBinsCsv = "bins.csv";
constexpr const char* kClassesCsv = "classes.csv";

// The samples the paths stand for (each run once, however often it is named).
std::vector<Sample> read_samples(const std::vector<std::string>& inputs) {
  std::vector<Sample> samples;
  std::set<fs::path> seen;
  for (const std::string& in : inputs)
    for (const fs::path& d : run_dirs(in))
      if (seen.insert(fs::weakly_canonical(d)).second) samples.push_back(read_sample(d));
  return samples;
}

// The earliest end in t~ of a sample: where the window ends unless --to says otherwise.
double earliest_end(const std::vector<Sample>& samples) {
  double end = std::numeric_limits<double>::infinity();
  for (const Sample& s : samples)
    if (!s.rows.empty()) end = std::min(end, s.rows.back().t_tilde);
  if (!std::isfinite(end) || !(end > 0)) throw InputError("the runs have no rows after t~ = 0");
  return end;
}

// OUT/bins.csv: per bin of t~, the samples in it and each binned quantity with its error, and
// how many samples dtheta5 and the event columns come from (those with n = 5 rows, with T2s).
void write_bins(const fs::path& file, const std::vector<Bin>& bins) {
  std::ostringstream b;
  b << "t_lo,t_hi,samples,bubbles,bubbles_err,mean_area,mean_area_err,energy_ratio,energy_ratio_err,"
       "mu2,mu2_err,dtheta5,dtheta5_err,t2_3,t2_3_err,t2_4,t2_4_err,t2_5,t2_5_err,t1_t2_ratio,"
       "t1_t2_ratio_err,dtheta5_samples,t2_samples\n";
  for (const Bin& x : bins)
    b << num(x.lo) << ',' << num(x.hi) << ',' << x.bubbles.samples << ',' << csv_pair(x.bubbles) << ','
      << csv_pair(x.mean_area) << ',' << csv_pair(x.energy_ratio) << ',' << csv_pair(x.mu2) << ','
      << csv_pair(x.dtheta5) << ',' << csv_pair(x.t2_3) << ',' << csv_pair(x.t2_4) << ','
      << csv_pair(x.t2_5) << ',' << csv_pair(x.t1_t2_ratio) << ',' << x.dtheta5.samples << ','
      << x.t2_3.samples << '\n';
  write_text_atomically(file.string(), b.str());
}

// OUT/classes.csv: per side number with a p(n) or a T2 fraction, every per-class value with its
// error (NaN where the class has none), and the samples in which n occurs (those the values but
// p and t2_fraction are means over).
void write_classes(const fs::path& file, const ScalingValues& v) {
  std::ostringstream c;
  c << "n,p,p_err,dtheta,dtheta_err,dtheta_scaled,dtheta_scaled_err,t2_fraction,t2_fraction_err,"
       "area_ratio,area_ratio_err,aboav_m,aboav_m_err,dadt,dadt_err,dndt,dndt_err,"
       "dndt_von_neumann,dndt_von_neumann_err,dndt_angle,dndt_angle_err,"
       "dndt_von_neumann_rms,dndt_von_neumann_rms_err,dndt_angle_rms,dndt_angle_rms_err,dadt_track,dadt_track_err,"
       "samples\n";
  std::set<int> ns;
  for (const auto& [n, e] : v.p) ns.insert(n);
  for (const auto& [n, e] : v.t2_fraction) ns.insert(n);
  auto get = [](const std::map<int, Estimate>& m, int n) {
    const auto it = m.find(n);
    return it == m.end() ? Estimate{std::nan(""), std::nan(""), 0} : it->second;
  };
  for (int n : ns)
    c << n << ',' << csv_pair(get(v.p, n)) << ',' << csv_pair(get(v.dtheta, n)) << ','
      << csv_pair(get(v.dtheta_scaled, n)) << ',' << csv_pair(get(v.t2_fraction, n)) << ','
      << csv_pair(get(v.area_ratio, n)) << ',' << csv_pair(get(v.aboav_m, n)) << ','
      << csv_pair(get(v.dadt, n)) << ',' << csv_pair(get(v.dndt, n)) << ','
      << csv_pair(get(v.dndt_von_neumann, n)) << ',' << csv_pair(get(v.dndt_angle, n)) << ','
      << csv_pair(get(v.dndt_von_neumann_rms, n)) << ',' << csv_pair(get(v.dndt_angle_rms, n)) << ','
      << csv_pair(get(v.dadt_track, n)) << ',' << get(v.area_ratio, n).samples << '\n';
  write_text_atomically(file.string(), c.str());
}

// The main values with their errors, for a person: the scaling values, the T2 fractions, and
// under shear the shear values.
void print_values(const ScalingValues& v, double from, double to) {
  using V = ScalingValues;
  static constexpr std::pair<const char*, Estimate V::*> kScaling[] = {
      {"growth amplitude", &V::growth_amplitude}, {"E/E_hex", &V::energy_ratio}, {"mu2", &V::mu2},
      {"R_T1/R_T2", &V::t1_t2_ratio}, {"Aboav-Weaire a", &V::aboav_a}, {"dtheta5 exponent", &V::dtheta5_exponent}};
  static constexpr std::pair<const char*, Estimate V::*> kShear[] = {
      {"stress_xy", &V::stress_xy}, {"  its fluctuation", &V::stress_xy_fluctuation}, {"N1", &V::n1},
      {"  its fluctuation", &V::n1_fluctuation}, {"T1/bubble/strain", &V::t1_per_bubble_strain},
      {"texture anisotropy", &V::texture_anisotropy}};
  auto line = [](const char* name, const Estimate& e) {
    std::printf("  %-18s %12.6g +- %-10.3g (%lld samples)\n", name, e.value, e.error,
                static_cast<long long>(e.samples));
  };
  std::printf("%lld samples, window t~ in [%g, %g]; %lld macroscopic T1s and %lld T2s in it\n",
              static_cast<long long>(v.samples), from, to, static_cast<long long>(v.t1_macro),
              static_cast<long long>(v.t2));
  for (const auto& [name, member] : kScaling) line(name, v.*member);
  for (const auto& [n, e] : v.t2_fraction) {
    const std::string name = "T2_" + std::to_string(n) + " fraction";
    line(name.c_str(), e);
  }
  line("T1 macro/bubble/t~", v.t1_macro_rate);
  line("T1 micro/bubble/t~", v.t1_micro_rate);
  if (v.t1_blocked_rate.value > 0.0) {
    line("T1 blocked/bub/t~", v.t1_blocked_rate);
    line("blocks per film", v.blocks_per_film);
  }
  if (v.held_per_bubble.value > 0.0) {
    line("held films/bubble", v.held_per_bubble);
  }
  for (const auto& [k, e] : v.sides_gained) {
    const std::string name = "sides +" + k;
    line(name.c_str(), e);
  }
  for (const auto& [k, e] : v.sides_lost) {
    const std::string name = "sides -" + k;
    line(name.c_str(), e);
  }
  std::printf("  side bookkeeping: %lld events checked, %lld broken%s\n", static_cast<long long>(v.bookkeeping.checked),
              static_cast<long long>(v.bookkeeping.broken),
              v.bookkeeping.unchecked_samples ? " (some logs have no side numbers)" : "");
  if (v.sheared)
    for (const auto& [name, member] : kShear) line(name, v.*member);
  for (const std::string& note : v.notes) std::printf("  note: %s\n", note.c_str());
}

}  // namespace

void parse_window(const std::string& text, std::string& by, double& lo, double& hi) {
  const std::string form = "--window " + text + ": give t=T1:T2 (t~), area=R1:R2 (<A>/A0) or bubbles=N1:N2";
  const size_t eq = text.find('='), colon = text.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq) throw InputError(form);
  by = text.substr(0, eq);
  if (by != "t" && by != "area" && by != "bubbles") throw InputError(form);
  auto number = [&](const std::string& v) {
    size_t used = 0;
    double x = NAN;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != v.size() || !std::isfinite(x)) throw InputError(form + " ('" + v + "' is not a number)");
    return x;
  };
  lo = number(text.substr(eq + 1, colon - eq - 1));
  hi = number(text.substr(colon + 1));
  if (by == "t" && !(lo >= 0.0 && hi > lo)) throw InputError("--window " + text + ": t~ from T1 >= 0 to a later T2");
  if (by == "area" && !(lo >= 1.0 && hi > lo))
    throw InputError("--window " + text + ": <A>/A0 grows from 1: give 1 <= R1 < R2");
  if (by == "bubbles" && !(hi >= 1.0 && lo > hi))
    throw InputError("--window " + text + ": N falls: give N1 > N2 >= 1 (from N1 bubbles down to N2)");
}

int cmd_analyze(const std::vector<std::string>& args) {
  std::vector<std::string> inputs;
  std::string out;
  double from = -1, to = -1;
  std::string window;
  int per_decade = 5;
  po::options_description o("analyze options");
  o.add_options()
      ("dirs", po::value<std::vector<std::string>>(&inputs), "run or ensemble directories")
      ("from", po::value<double>(&from), "start of the window in t~ (default: a tenth of its end)")
      ("to", po::value<double>(&to), "end of the window in t~ (default: the earliest end of a sample)")
      ("window", po::value<std::string>(&window),
       "the window instead by t~ (t=T1:T2), by the growth of the mean area (area=R1:R2, <A>/A0 from R1 "
       "to R2) or by the bubble count (bubbles=N1:N2, from N1 down to N2); in t~ from each sample's "
       "crossing times, averaged")
      ("bins-per-decade", po::value<int>(&per_decade), "bins of the time series per decade of t~ (default 5)")
      ("output,o", po::value<std::string>(&out), "output directory (default: analysis)")
      ("no-figures", "write the tables only")
      ("force", "write over an earlier analysis in OUT")
      ("help,h", "this help");
  po::variables_map vm;
  const std::string usage =
      "usage: froth analyze DIR... [--from T1] [--to T2 | --window t=T1:T2|area=R1:R2|bubbles=N1:N2]\n"
      "                     [-o OUT] [--force]\n"
      "Reads runs or ensembles (their finished samples) and writes the scaling values over the\n"
      "window [T1, T2] of t~ with errors from the spread over samples (OUT/analysis.json,\n"
      "OUT/classes.csv) and the time series in log-spaced bins of t~ (OUT/bins.csv). It checks\n"
      "the side bookkeeping of every logged process and exits 1 if one breaks it.\n";
  if (!parse(args, o, {{"dirs", -1}}, vm, usage)) return kOk;
  if (inputs.empty()) throw InputError("no run or ensemble directory given (see --help)");
  if (per_decade < 1 || per_decade > 100) throw InputError("--bins-per-decade must be between 1 and 100");
  if (vm.count("from") && !(from >= 0.0 && std::isfinite(from))) throw InputError("--from must be a time >= 0");
  if (vm.count("to") && !(to > 0.0 && std::isfinite(to))) throw InputError("--to must be a time > 0");
  std::string by = "t";
  double lo = NAN, hi = NAN;
  if (!window.empty()) {
    if (vm.count("from") || vm.count("to")) throw InputError("--window and --from/--to: give the window one way");
    parse_window(window, by, lo, hi);
  }
  const std::vector<Sample> samples = read_samples(inputs);
  const double end = earliest_end(samples);
  if (by == "t" && !window.empty()) {
    from = lo;
    to = hi;
  } else if (by != "t") {
    std::tie(from, to) = window_in_time(samples, by == "area" ? WindowBy::AreaRatio : WindowBy::Bubbles, lo, hi);
  } else {
    if (!vm.count("to")) to = end;
    if (!vm.count("from")) from = to / 10.0;
  }
  if (!(to > from)) throw InputError("the window is empty: --to must be after --from");
  // A window with no row of any sample in it has nothing to estimate: say where the rows are.
  {
    int64_t in_window = 0;
    double last = 0.0;
    for (const Sample& s : samples)
      for (const SampleRow& r : s.rows) {
        in_window += r.t_tilde >= from && r.t_tilde <= to;
        last = std::max(last, r.t_tilde);
      }
    if (in_window == 0) {
      char msg[256];
      std::snprintf(msg, sizeof msg,
                    "no row of any sample lies in the window t~ in [%g, %g]: the rows span t~ 0 to %g "
                    "(the earliest sample ends at %g)",
                    from, to, last, end);
      throw InputError(msg);
    }
  }
  const fs::path dir = out.empty() ? fs::path("analysis") : fs::path(out);
  if (!vm.count("force") && fs::exists(dir / kAnalysisJson))
    throw InputError((dir / kAnalysisJson).string() + " exists: an earlier analysis; --force writes over it");
  const ScalingValues v = scaling_values(samples, from, to);
  // The model of the first sample (the figures scale the angle deviations by gamma / D); null
  // where it has no scene.
  const fs::path scene_file = fs::path(samples.front().name) / run_file::kScene;
  std::optional<ModelParams> model;
  if (fs::exists(scene_file)) model = load_scene(scene_file.string(), {}, /*check_input=*/false).model;
  const std::vector<Bin> bins = binned_series(samples, per_decade);

  fs::create_directories(dir);
  Json json = analysis_json(v, from, to, model);
  if (!window.empty()) json["window"].update({{"by", by}, {"lo", lo}, {"hi", hi}});
  write_json(dir / kAnalysisJson, json);
  write_bins(dir / kBinsCsv, bins);
  write_classes(dir / kClassesCsv, v);
  print_values(v, from, to);
  std::printf("tables: %s, %s, %s\n", (dir / kAnalysisJson).c_str(), (dir / kBinsCsv).c_str(),
              (dir / kClassesCsv).c_str());
  std::fflush(stdout);
  // A sample run under model.t1 = microscopic whose log holds a macroscopic T1 (its four
  // bubbles above ell^2) broke its own rule: checked here from the log, not from the switch.
  int64_t against_rule = 0;
  for (const Sample& s : samples) {
    const fs::path sf = fs::path(s.name) / run_file::kScene;
    if (!fs::exists(sf) || load_scene(sf.string(), {}, /*check_input=*/false).model.t1 != T1Rule::Microscopic) continue;
    for (const SampleEvent& ev : s.events)
      if ((ev.kind == "T1" || ev.kind == "contact") && ev.macroscopic) {
        if (against_rule++ == 0)
          std::fprintf(stderr, "froth analyze: %s runs with model.t1 = microscopic and its log has a macroscopic T1 at t~ = %g\n",
                       s.name.c_str(), ev.t_tilde);
      }
  }
  if (against_rule > 0) {
    std::fprintf(stderr, "froth analyze: %lld macroscopic T1s in runs that block them\n", static_cast<long long>(against_rule));
    return kInvalid;
  }
  // A log whose processes broke the side bookkeeping is a froth that went wrong: the tables
  // are written, the exit status says so.
  if (v.bookkeeping.broken > 0) {
    std::fprintf(stderr, "froth analyze: %lld events break the side bookkeeping (MODEL.md §9); the first: %s\n",
                 static_cast<long long>(v.bookkeeping.broken), v.bookkeeping.problem.c_str());
    return kInvalid;
  }
  if (vm.count("no-figures")) return kOk;
  // Figures by scripts/plots/figures.py (matplotlib), which lists them; without it the tables stand alone.
  draw_with_script("figures", "plots/figures.py", {dir.string()}, "");
  return kOk;
}

}  // namespace froth::cli
