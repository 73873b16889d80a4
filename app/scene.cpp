#include "app/scene.hpp"

#include <boost/program_options.hpp>
#include <algorithm>
#include <cctype>
#include <concepts>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "dynamics/run/schedule.hpp"
#include "geometry/errors.hpp"

namespace froth {

namespace po = boost::program_options;

const std::vector<SceneKey>& scene_keys() {
  using S = Scene;
  using G = GenerateParams;
  using M = ModelParams;
  using R = RunParams;
  using A = AdaptiveParams;
  // In the order of the resolved scene.ini every run directory holds (keys that came later
  // stand at the end, even where that opens a section again), so that a run's scene.ini reads
  // the same from one froth to the next.
  static const std::vector<SceneKey> keys = {
      {"froth.input", "", scene_member<&S::input>(),
       "snapshot (HDF5) to start from, relative to the scene file; empty: generate with the keys below"},
      {"froth.bubbles", "1000", scene_member<&S::generate, &G::bubbles>(), "generate: number of bubbles N0"},
      {"froth.mean-area", "1000", scene_member<&S::generate, &G::mean_area>(), "generate: mean bubble area A0"},
      {"froth.seed", "1", scene_member<&S::generate, &G::seed>(), "generate: random seed", {0}},
      {"froth.pressure", "1", scene_member<&S::generate, &G::pressure>(), "generate: initial pressure P0"},
      {"froth.lloyd", "0", scene_member<&S::generate, &G::lloyd>(), "generate: Lloyd iterations", {0, 100000}},
      {"froth.lattice", "random", scene_member<&S::generate, &G::lattice>(), "generate: random or hex"},
      {"model.sigma", "1", scene_member<&S::model, &M::sigma>(), "film tension"},
      {"model.gamma", "1", scene_member<&S::model, &M::gamma>(), "vertex mobility (0 holds vertices fixed)"},
      {"model.Gamma", "0.5", scene_member<&S::model, &M::Gamma>(), "curvature mobility"},
      {"model.D", "0.2", scene_member<&S::model, &M::D>(), "gas diffusion constant"},
      {"model.rc", "0.01", scene_member<&S::model, &M::rc>(), "microscopic length: T1 below rc, T2 below 10 rc^2"},
      {"model.fresh_time", "0.1", scene_member<&S::model, &M::fresh_time>(),
       "films made by a topological process are exempt from the T1 trigger this long (model time) "
       "unless shorter than rc/4"},
      {"model.curvature", "dynamic", scene_member<&S::model, &M::curvature>(),
       "films: dynamic (curvature relaxes toward the Laplace value at rate Gamma sigma), straight "
       "(kappa = 0, no curvature computed) or equilibrated (Gamma -> infinity: curvatures at the "
       "Laplace values of the pressures they make, solved with them each step; euler and "
       "multirate only)"},
      {"integrator.method", "euler", scene_member<&S::run, &R::integrator>(),
       "time integrator: euler (first order, the paper's), heun (second order, two rate "
       "evaluations a step), adaptive (Heun with its Euler step as error estimate: steps chosen to "
       "meet the tolerances below), multirate (Euler at the slow step dt, with substeps only for the "
       "clusters of short films and small bubbles, and the stiff curvatures linearly implicit; its "
       "cost and its accuracy on ensemble observables against euler: docs/methods.md)"},
      {"integrator.dt", "0.01", scene_member<&S::run, &R::dt>(),
       "time step (adaptive: the first step; multirate: the slow step)"},
      {"integrator.rtol", "1e-3", scene_member<&S::run, &R::adaptive, &A::rtol>(),
       "adaptive: relative tolerance of each step's error on curvatures and gas"},
      {"integrator.atol", "1e-3", scene_member<&S::run, &R::adaptive, &A::atol>(),
       "adaptive: absolute tolerance on vertex positions (length)"},
      {"integrator.atol_kappa", "1e-5", scene_member<&S::run, &R::adaptive, &A::atol_kappa>(),
       "adaptive: absolute tolerance on curvatures (1/length)"},
      {"integrator.atol_gas", "1e-3", scene_member<&S::run, &R::adaptive, &A::atol_gas>(),
       "adaptive: absolute tolerance on gas"},
      {"integrator.max_shrink", "0.25", scene_member<&S::run, &R::adaptive, &A::max_shrink>(),
       "adaptive: no film shortens, no bubble loses gas, by more than this fraction in one step (so "
       "that no T1 or T2 trigger is stepped over)"},
      {"integrator.dt_max", "10", scene_member<&S::run, &R::adaptive, &A::dt_max>(),
       "adaptive: largest step; multirate with integrator.dt_area: largest slow step"},
      {"integrator.fast_factor", "3", scene_member<&S::run, &R::adaptive, &A::fast_factor>(),
       "multirate: films shorter than this times gamma sigma dt (now or by the step's end) are "
       "fast: their vertices take substeps"},
      {"integrator.substep", "0.5", scene_member<&S::run, &R::adaptive, &A::substep>(),
       "multirate: the fast vertices' substep is at most this times the shortest fast film / "
       "(gamma sigma)"},
      {"integrator.drift", "1", scene_member<&S::run, &R::adaptive, &A::drift>(),
       "multirate: 1: the stiff curvatures' implicit step sees how the vertices and the gas move "
       "their Laplace values over the step (so that they stay where the model's relaxation keeps "
       "them); 0: it does not (froth before this key)"},
      {"integrator.stiff_threshold", "0.75", scene_member<&S::run, &R::adaptive, &A::stiff_threshold>(),
       "multirate: once one bubble's breathing mode has dt Gamma (P / A) sum dS/dkappa above this, "
       "every film takes the linearly implicit curvature step (0.75: where forward Euler would be "
       "near its limit; below it on every bubble, the curvatures take forward Euler's step; 0: the "
       "implicit step always, at about 1.8x the cost of a step where no bubble is stiff)"},
      {"integrator.dt_area", "0", scene_member<&S::run, &R::adaptive, &A::dt_area>(),
       "multirate: the mean bubble area at which the slow step is integrator.dt; at the froth's "
       "mean area <A> the slow step is dt sqrt(<A> / dt_area) (above dt_area at most integrator.dt_max, "
       "below it shorter), so that it follows the froth's lengths as it coarsens; 0: the slow step "
       "is always dt"},
      {"integrator.trigger_wait", "0", scene_member<&S::run, &R::adaptive, &A::trigger_wait>(),
       "multirate: 0: a step ends at the first substep where a film falls below rc or a bubble below "
       "10 rc^2 (the process at once, the step cut short); 1: the fast vertices and watched small "
       "bubbles of its cluster wait there, their slow neighbours and the rest go on to the step's end, "
       "where the process comes (at most one slow step late), so that a large froth's many triggers "
       "do not cut its steps"},
      // More threads than this are a typing error (libgomp crashes or runs out of memory on them).
      {"integrator.threads", "0", scene_member<&S::run, &R::threads>(), "OpenMP threads (0: all)", {0, 1024}},
      {"stop.t_tilde", "10000", scene_member<&S::run, &R::t_tilde_end>(),
       "end at this t~ = t D sigma (t if D = 0); 0: no time limit"},
      {"stop.bubbles", "16", scene_member<&S::run, &R::stop_bubbles>(),
       "end when this few bubbles remain (small periodic froths have their own hazards); 0: off"},
      {"stop.wall_seconds", "0", scene_member<&S::run, &R::wall_seconds>(),
       "checkpoint and stop after this much wall time; 0: off"},
      {"stop.steps", "0", scene_member<&S::run, &R::max_steps>(), "end after this many steps; 0: off"},
      {"stop.strain", "0", scene_member<&S::run, &R::strain_end>(),
       "a sheared run: end at the first step where |strain| reaches this; 0: off"},
      {"output.series_per_decade", "10", scene_member<&S::run, &R::series_per_decade>(),
       "time-series rows per decade of t~ (log-spaced)", {1, 1000000}},
      {"output.series_first", "0.01", scene_member<&S::run, &R::series_first>(),
       "t~ of the first log-spaced row after t~ = 0"},
      {"output.series_interval", "0", scene_member<&S::run, &R::series_interval>(),
       "if > 0: a row every this much t~ instead"},
      {"output.snapshot_t_tilde", "", scene_member<&S::run, &R::snapshot_times>(),
       "t~ values (separated by commas or spaces) at which to write snapshots"},
      {"output.checkpoint_steps", "100000", scene_member<&S::run, &R::checkpoint_steps>(),
       "checkpoint every this many steps; 0: off"},
      {"output.checkpoint_seconds", "300", scene_member<&S::run, &R::checkpoint_seconds>(),
       "checkpoint every this many wall seconds; 0: off"},
      {"output.validate_steps", "1000", scene_member<&S::run, &R::validate_steps>(),
       "full validation (exact crossing test) every this many steps; 0: only at snapshots, "
       "checkpoints and the end"},
      {"integrator.contacts", "1", scene_member<&S::run, &R::contacts>(),
       "1: screen every step for films touching away from a vertex and do the contact T1 (0: off, "
       "to study what it prevents)"},
      {"output.validate_processes", "0", scene_member<&S::run, &R::validate_processes>(),
       "1: full validation after every step with a topological process (slow; for testing)"},
      {"shear.rate", "0", scene_member<&S::model, &M::shear, &ShearFlow::rate>(),
       "simple shear rate (1/time, MODEL.md §8): the strain grows by rate t, the box tilts with it "
       "and the vertices move with the affine flow rate y along x; 0: none"},
      {"shear.amplitude", "0", scene_member<&S::model, &M::shear, &ShearFlow::amplitude>(),
       "oscillatory shear: the strain's amplitude (added to rate t: amplitude sin(2 pi t / period)); 0: none"},
      {"shear.period", "0", scene_member<&S::model, &M::shear, &ShearFlow::period>(),
       "oscillatory shear: the period (model time; needed with an amplitude)"},
      {"shear.pe", "0", scene_member<&S::model, &M::shear, &ShearFlow::pe>(),
       "shear at a fixed Peclet number Pe = rate <A> / (D sigma): the rate follows the coarsening "
       "(rate = Pe D sigma / <A> each step; needs model.D > 0 and shear.rate = 0); 0: off"},
      {"shear.max_strain_step", "0.001", scene_member<&S::model, &M::shear, &ShearFlow::max_strain_step>(),
       "adaptive: the largest strain the affine flow adds in one step (the flow is applied after "
       "each step; the method's error control does not see that splitting)"},
      {"model.t1", "all", scene_member<&S::model, &M::t1>(),
       "all: every T1 the triggers call for; microscopic: a T1 whose four bubbles all have areas above "
       "ell^2 = rc L is blocked (resolved back to the topology it came from, logged as T1_blocked; "
       "MODEL.md §9), microscopic T1s and T2s go on"},
      {"output.snapshot_every", "0", scene_member<&S::run, &R::snapshot_every>(),
       "if > 0: a snapshot every this much t~ too, up to stop.t_tilde"},
      {"output.snapshots_per_decade", "0", scene_member<&S::run, &R::snapshots_per_decade>(),
       "if > 0: this many snapshots per decade of t~ too, log-spaced from output.series_first up to "
       "stop.t_tilde", {0, 1000}},
  };
  return keys;
}

namespace {

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

double to_double(const std::string& key, const std::string& v) {
  size_t used = 0;
  double d = 0.0;
  try {
    d = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size() || !std::isfinite(d))
    throw InputError(key + ": '" + v + "' is not a number");
  return d;
}

// A whole number in the key's range, refused with the key and the range otherwise (no value
// wraps around: 2^32 threads is not "all threads").
int64_t to_whole(const SceneKey& k, const std::string& v, WholeRange r) {
  const double d = to_double(k.name, v);
  if (d != std::floor(d) || std::fabs(d) > 9e15) throw InputError(std::string(k.name) + ": '" + v + "' is not a whole number");
  const auto n = static_cast<int64_t>(d);
  if (n < r.lo || n > r.hi)
    throw InputError(std::string(k.name) + ": " + v + " is out of range (" + std::to_string(r.lo) + " to " +
                     std::to_string(r.hi) + ")");
  return n;
}

// One overload per type of SceneMember: the text of a value into the member.
void store(double& m, const SceneKey& k, const std::string& v) { m = to_double(k.name, v); }
template <std::integral Int>
void store(Int& m, const SceneKey& k, const std::string& v) { m = static_cast<Int>(to_whole(k, v, k.range)); }
void store(bool& m, const SceneKey& k, const std::string& v) { m = to_whole(k, v, {0, 1}) != 0; }
void store(Lattice& m, const SceneKey& k, const std::string& v) { m = parse_lattice(v, k.name); }
void store(CurvatureLevel& m, const SceneKey&, const std::string& v) { m = parse_curvature_level(v); }
void store(T1Rule& m, const SceneKey&, const std::string& v) { m = parse_t1_rule(v); }
void store(std::string& m, const SceneKey&, const std::string& v) { m = v; }
void store(std::vector<double>& m, const SceneKey& k, const std::string& v) {
  m.clear();
  std::string text = v;  // commas or spaces between the numbers
  std::replace(text.begin(), text.end(), ',', ' ');
  std::istringstream list(text);
  for (std::string item; list >> item;) m.push_back(to_double(k.name, item));
}

// Checks the lines of an INI text before Boost.Program_options sees them: a section header or
// a key may only use letters, digits and "_.-". (Boost formats its error messages by replacing
// placeholders such as %canonical_option% with the option's name, again and again while one
// is left: a key containing the placeholder made it loop for ever.)
void check_ini_text(const std::string& text, const std::string& where) {
  auto name_ok = [](const std::string& n) {
    if (n.empty()) return false;
    for (char c : n)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return false;
    return true;
  };
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');  // a comment runs to the end of the line
    std::string u = hash == std::string::npos ? line : line.substr(0, hash);
    if (!u.empty() && u.back() == '\r') u.pop_back();
    u = trim(u);
    if (u.empty()) continue;
    const std::string at = where + ": line " + std::to_string(n) + ": ";
    if (u.front() == '[') {
      if (u.back() != ']' || !name_ok(trim(u.substr(1, u.size() - 2))))
        throw InputError(at + "a section header is [name], the name of letters, digits and _.-");
      continue;
    }
    const auto eq = u.find('=');
    if (eq == std::string::npos) throw InputError(at + "expected key = value");
    if (!name_ok(trim(u.substr(0, eq))))
      throw InputError(at + "a key is made of letters, digits and _.- (got '" +
                       trim(u.substr(0, eq)).substr(0, 60) + "')");
  }
}

// INI text into vm (the first value stored for a key wins), its lines checked first.
void store_ini(const std::string& text, const std::string& where, const po::options_description& desc,
               po::variables_map& vm) {
  check_ini_text(text, where);
  std::istringstream in(text);
  po::store(po::parse_config_file(in, desc), vm);
}

std::string read_scene_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a scene file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot read the scene file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path + ": cannot read the scene file");
  // A snapshot given where a scene goes: say how a run starts from one.
  if (text.str().rfind("\x89HDF\r\n\x1a\n", 0) == 0)
    throw InputError(path + ": is a froth snapshot (HDF5), not a scene; a run starts from a snapshot with "
                     "froth.input, e.g. froth run data/scenes/demo.ini --set froth.input=" +
                     std::filesystem::absolute(path).lexically_normal().string() + " -o DIR");
  return text.str();
}

// Levenshtein distance of two short strings.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'KEY'?)" for an unknown key: the key of that name in another section, else
// the nearest key within two edits; "" if none.
std::string did_you_mean(const std::string& unknown) {
  const auto dot = unknown.rfind('.');
  const std::string name = dot == std::string::npos ? unknown : unknown.substr(dot + 1);
  for (const SceneKey& k : scene_keys()) {
    const std::string key = k.name;
    if (key.substr(key.rfind('.') + 1) == name) return " (did you mean '" + key + "'?)";
  }
  std::string best;
  size_t best_d = 3;
  for (const SceneKey& k : scene_keys()) {
    const size_t d = edit_distance(unknown, k.name);
    if (d < best_d) {
      best_d = d;
      best = k.name;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// The text of every key: the overrides, then the scene file, then the defaults.
po::variables_map scene_text(const std::string& path, const std::vector<std::string>& overrides) {
  po::options_description desc;
  for (const SceneKey& k : scene_keys())
    desc.add_options()(k.name, po::value<std::string>()->default_value(k.value), k.help);
  po::variables_map vm;
  try {
    for (const std::string& o : overrides) {
      const auto eq = o.find('=');
      if (eq == std::string::npos || eq == 0) throw InputError("--set takes section.key=value (got '" + o + "')");
      store_ini(trim(o.substr(0, eq)) + "=" + o.substr(eq + 1) + "\n", "--set " + o.substr(0, 60), desc, vm);
    }
    if (!path.empty()) store_ini(read_scene_file(path), path, desc, vm);
    po::store(po::parsed_options(&desc), vm);  // the defaults, also with no file and no override
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    throw InputError(path + ": " + e.what() + did_you_mean(e.get_option_name()));
  } catch (const po::error& e) {
    throw InputError(path + ": " + e.what());
  }
  return vm;
}

// froth.input as an absolute path: a relative one given with --set taken from the current
// directory (where the user typed it), the scene file's own from the scene file's folder.
void resolve_input(Scene& s, const std::string& path, const std::vector<std::string>& overrides,
                   bool check_input) {
  if (s.input.empty()) return;
  bool from_set = false;
  for (const std::string& o : overrides) from_set = from_set || trim(o.substr(0, o.find('='))) == "froth.input";
  std::filesystem::path p(s.input);
  if (p.is_relative())
    p = std::filesystem::absolute(from_set ? p : std::filesystem::path(path).parent_path() / p);
  s.input = p.lexically_normal().string();
  for (auto& [key, value] : s.values)
    if (key == "froth.input") value = s.input;
  if (check_input && !std::filesystem::exists(s.input))
    throw InputError("froth.input: " + s.input + ": no such file");
}

// What the keys must satisfy together: the model's and the run's own checks, the method fitting
// the model level, and what generating a froth needs when there is no input.
void check_scene(const Scene& s) {
  check_model_params(s.model);
  check_run_params(s.run);
  make_integrator(s.run.integrator, s.run.adaptive, s.model, s.run.dt);
  if (s.input.empty()) {
    if (s.generate.bubbles < 1) throw InputError("froth.bubbles must be at least 1");
    if (!(s.generate.mean_area > 0.0)) throw InputError("froth.mean-area must be positive");
    if (!(s.generate.pressure > 0.0)) throw InputError("froth.pressure must be positive");
  }
}

// What values a key takes, by the type of its member.
struct Takes {
  const SceneKey& k;
  std::string operator()(double& (*)(Scene&)) const { return "a number"; }
  std::string operator()(bool& (*)(Scene&)) const { return "0 or 1"; }
  std::string operator()(Lattice& (*)(Scene&)) const { return "random or hex"; }
  std::string operator()(CurvatureLevel& (*)(Scene&)) const { return "dynamic, straight or equilibrated"; }
  std::string operator()(T1Rule& (*)(Scene&)) const { return "all or microscopic"; }
  std::string operator()(std::string& (*)(Scene&)) const { return ""; }  // a name: the help says which
  std::string operator()(std::vector<double>& (*)(Scene&)) const { return "numbers, separated by commas or spaces"; }
  std::string operator()(auto) const {  // the whole numbers
    const WholeRange any;
    if (k.range.lo == any.lo && k.range.hi == any.hi) return "a whole number";
    if (k.range.hi == any.hi) return "a whole number >= " + std::to_string(k.range.lo);
    return "a whole number from " + std::to_string(k.range.lo) + " to " + std::to_string(k.range.hi);
  }
};

}  // namespace

std::string SceneKey::takes() const { return std::visit(Takes{*this}, member); }

void SceneKey::assign(Scene& s, const std::string& text) const {
  std::visit([&](auto at) { store(at(s), *this, text); }, member);
}

Lattice parse_lattice(const std::string& text, const std::string& what) {
  if (text == "random") return Lattice::Random;
  if (text == "hex") return Lattice::Hex;
  throw InputError(what + " must be random or hex (got '" + text + "')");
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, bool check_input) {
  const po::variables_map vm = scene_text(path, overrides);
  Scene s;
  for (const SceneKey& k : scene_keys()) {
    const std::string v = trim(vm[k.name].as<std::string>());
    s.values.emplace_back(k.name, v);
    k.assign(s, v);
  }
  s.run.snapshot_times = snapshot_schedule(s.run);  // the list with the other two schedules
  resolve_input(s, path, overrides, check_input);
  check_scene(s);
  return s;
}

std::string resolved_ini(const Scene& s) {
  std::ostringstream o;
  o << "# froth scene, resolved: every key with the value this run used.\n";
  std::string section;
  for (const auto& [key, value] : s.values) {
    const auto dot = key.find('.');
    const std::string sec = key.substr(0, dot);
    if (sec != section) {
      o << (section.empty() ? "" : "\n") << '[' << sec << "]\n";
      section = sec;
    }
    o << key.substr(dot + 1) << " = " << value << '\n';
  }
  return o.str();
}

}  // namespace froth
