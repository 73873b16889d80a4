#include "app/scene.hpp"

#include <boost/program_options.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/errors.hpp"

namespace froth {

namespace po = boost::program_options;

const std::vector<SceneKey>& scene_keys() {
  static const std::vector<SceneKey> keys = {
      {"froth.input", "", "snapshot (HDF5) to start from, relative to the scene file; empty: "
                          "generate with the keys below"},
      {"froth.bubbles", "1000", "generate: number of bubbles N0"},
      {"froth.mean-area", "1000", "generate: mean bubble area A0"},
      {"froth.seed", "1", "generate: random seed"},
      {"froth.pressure", "1", "generate: initial pressure P0"},
      {"froth.lloyd", "0", "generate: Lloyd iterations"},
      {"froth.lattice", "random", "generate: random or hex"},
      {"model.sigma", "1", "film tension"},
      {"model.gamma", "1", "vertex mobility (0 holds vertices fixed)"},
      {"model.Gamma", "0.5", "curvature mobility"},
      {"model.D", "0.2", "gas diffusion constant"},
      {"model.rc", "0.01", "microscopic length: T1 below rc, T2 below 10 rc^2"},
      {"model.curvature", "dynamic",
       "films: dynamic (curvature relaxes toward the Laplace value at rate Gamma sigma), "
       "straight (kappa = 0, no curvature computed) or equilibrated (Gamma -> infinity: curvatures "
       "at the Laplace values of the pressures they make, solved with them each step; euler and "
       "multirate only)"},
      {"model.fresh_time", "0.1",
       "films made by a topological process are exempt from the T1 trigger this long (model "
       "time) unless shorter than rc/4"},
      {"integrator.method", "euler", "time integrator: euler (first order, the paper's), heun (second order, two rate evaluations a step), adaptive (Heun with its Euler step as error estimate: steps chosen to meet the tolerances below), multirate (Euler at dt, with substeps only for the vertices of short films; at dt = 0.2 about 5x cheaper than euler at 0.01 for the same ensemble N, areas, energy and mu2 at N0 = 1e4, but more of the vanishing bubbles are triangles: README)"},
      {"integrator.dt", "0.01", "time step (adaptive: the first step; multirate: the slow step)"},
      {"integrator.rtol", "1e-3", "adaptive: relative tolerance of each step's error on curvatures and gas"},
      {"integrator.atol", "1e-3", "adaptive: absolute tolerance on vertex positions (length)"},
      {"integrator.atol_kappa", "1e-5", "adaptive: absolute tolerance on curvatures (1/length)"},
      {"integrator.atol_gas", "1e-3", "adaptive: absolute tolerance on gas"},
      {"integrator.max_shrink", "0.25", "adaptive: no film shortens, no bubble loses gas, by more than this fraction in one step (so that no T1 or T2 trigger is stepped over)"},
      {"integrator.dt_max", "10", "adaptive: largest step"},
      {"integrator.fast_factor", "3", "multirate: films shorter than this times gamma sigma dt (now or by the step's end) are fast: their vertices take substeps"},
      {"integrator.substep", "0.5", "multirate: the fast vertices' substep is at most this times the shortest fast film / (gamma sigma)"},
      {"integrator.threads", "0", "OpenMP threads (0: all)"},
      {"integrator.contacts", "1", "1: screen every step for films touching away from a vertex and do the contact T1 (0: off, to study what it prevents)"},
      {"stop.t_tilde", "10000", "end at this t~ = t D sigma (t if D = 0); 0: no time limit"},
      {"stop.bubbles", "16", "end when this few bubbles remain (small periodic froths have their own hazards); 0: off"},
      {"stop.wall_seconds", "0", "checkpoint and stop after this much wall time; 0: off"},
      {"stop.steps", "0", "end after this many steps; 0: off"},
      {"output.series_per_decade", "10", "time-series rows per decade of t~ (log-spaced)"},
      {"output.series_first", "0.01", "t~ of the first log-spaced row after t~ = 0"},
      {"output.series_interval", "0", "if > 0: a row every this much t~ instead"},
      {"output.snapshot_t_tilde", "", "comma-separated t~ values at which to write snapshots"},
      {"output.checkpoint_steps", "100000", "checkpoint every this many steps; 0: off"},
      {"output.checkpoint_seconds", "300", "checkpoint every this many wall seconds; 0: off"},
      {"output.validate_processes", "0", "1: full validation after every step with a topological process (slow; for testing)"},
      {"output.validate_steps", "1000", "full validation (exact crossing test) every this many steps; 0: only at snapshots, checkpoints and the end"},
  };
  return keys;
}

namespace {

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

int64_t to_int(const std::string& key, const std::string& v) {
  const double d = to_double(key, v);
  if (d != std::floor(d) || std::fabs(d) > 9e15) throw InputError(key + ": '" + v + "' is not a whole number");
  return static_cast<int64_t>(d);
}

// A whole number in [lo, hi], refused with the key and the range otherwise (no value wraps
// around: 2^32 threads is not "all threads").
int64_t to_int_in(const std::string& key, const std::string& v, int64_t lo, int64_t hi) {
  const int64_t n = to_int(key, v);
  if (n < lo || n > hi)
    throw InputError(key + ": " + v + " is out of range (" + std::to_string(lo) + " to " +
                     std::to_string(hi) + ")");
  return n;
}

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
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

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides,
                 bool check_input) {
  po::options_description desc;
  for (const SceneKey& k : scene_keys())
    desc.add_options()(k.name, po::value<std::string>()->default_value(k.value), k.help);
  po::variables_map vm;
  try {
    // Overrides first: the first value stored for a key wins.
    for (const std::string& o : overrides) {
      const auto eq = o.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--set takes section.key=value (got '" + o + "')");
      const std::string text = trim(o.substr(0, eq)) + "=" + o.substr(eq + 1) + "\n";
      check_ini_text(text, "--set " + o.substr(0, 60));
      std::istringstream line(text);
      po::store(po::parse_config_file(line, desc), vm);
    }
    if (!path.empty()) {
      std::error_code ec;
      if (std::filesystem::is_directory(path, ec))
        throw InputError(path + ": is a directory, not a scene file");
      std::ifstream file(path, std::ios::binary);
      if (!file) throw InputError(path + ": cannot read the scene file");
      std::ostringstream text;
      text << file.rdbuf();
      if (file.bad()) throw InputError(path + ": cannot read the scene file");
      check_ini_text(text.str(), path);
      std::istringstream in(text.str());
      po::store(po::parse_config_file(in, desc), vm);
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(path + ": " + e.what());
  }
  Scene s;
  auto get = [&](const std::string& key) {
    const std::string v = trim(vm[key].as<std::string>());
    s.values.emplace_back(key, v);
    return v;
  };
  const std::string input = get("froth.input");
  if (!input.empty()) {
    std::filesystem::path p(input);
    if (p.is_relative()) p = std::filesystem::absolute(std::filesystem::path(path).parent_path() / p);
    s.input = p.lexically_normal().string();
    s.values.back().second = s.input;
    if (check_input && !std::filesystem::exists(s.input))
      throw InputError("froth.input: " + s.input + ": no such file");
  }
  s.generate.bubbles = to_int("froth.bubbles", get("froth.bubbles"));
  s.generate.mean_area = to_double("froth.mean-area", get("froth.mean-area"));
  const int64_t seed = to_int("froth.seed", get("froth.seed"));
  if (seed < 0) throw InputError("froth.seed must be >= 0");
  s.generate.seed = static_cast<uint64_t>(seed);
  s.generate.pressure = to_double("froth.pressure", get("froth.pressure"));
  s.generate.lloyd = static_cast<int>(to_int_in("froth.lloyd", get("froth.lloyd"), 0, 100000));
  const std::string lattice = get("froth.lattice");
  if (lattice == "random") s.generate.lattice = Lattice::Random;
  else if (lattice == "hex") s.generate.lattice = Lattice::Hex;
  else throw InputError("froth.lattice must be random or hex (got '" + lattice + "')");
  s.model.sigma = to_double("model.sigma", get("model.sigma"));
  s.model.gamma = to_double("model.gamma", get("model.gamma"));
  s.model.Gamma = to_double("model.Gamma", get("model.Gamma"));
  s.model.D = to_double("model.D", get("model.D"));
  s.model.rc = to_double("model.rc", get("model.rc"));
  s.model.fresh_time = to_double("model.fresh_time", get("model.fresh_time"));
  s.model.curvature = parse_curvature_level(get("model.curvature"));
  s.run.integrator = get("integrator.method");
  s.run.dt = to_double("integrator.dt", get("integrator.dt"));
  s.run.adaptive.rtol = to_double("integrator.rtol", get("integrator.rtol"));
  s.run.adaptive.atol = to_double("integrator.atol", get("integrator.atol"));
  s.run.adaptive.atol_kappa = to_double("integrator.atol_kappa", get("integrator.atol_kappa"));
  s.run.adaptive.atol_gas = to_double("integrator.atol_gas", get("integrator.atol_gas"));
  s.run.adaptive.max_shrink = to_double("integrator.max_shrink", get("integrator.max_shrink"));
  s.run.adaptive.dt_max = to_double("integrator.dt_max", get("integrator.dt_max"));
  s.run.adaptive.fast_factor = to_double("integrator.fast_factor", get("integrator.fast_factor"));
  s.run.adaptive.substep = to_double("integrator.substep", get("integrator.substep"));
  // More threads than this are a typing error (libgomp crashes or runs out of memory on them).
  s.run.threads = static_cast<int>(to_int_in("integrator.threads", get("integrator.threads"), 0, 1024));
  s.run.t_tilde_end = to_double("stop.t_tilde", get("stop.t_tilde"));
  s.run.stop_bubbles = to_int("stop.bubbles", get("stop.bubbles"));
  s.run.wall_seconds = to_double("stop.wall_seconds", get("stop.wall_seconds"));
  s.run.max_steps = to_int("stop.steps", get("stop.steps"));
  s.run.series_per_decade = static_cast<int>(
      to_int_in("output.series_per_decade", get("output.series_per_decade"), 1, 1000000));
  s.run.series_first = to_double("output.series_first", get("output.series_first"));
  s.run.series_interval = to_double("output.series_interval", get("output.series_interval"));
  {
    std::istringstream list(get("output.snapshot_t_tilde"));
    std::string item;
    while (std::getline(list, item, ',')) {
      item = trim(item);
      if (!item.empty()) s.run.snapshot_times.push_back(to_double("output.snapshot_t_tilde", item));
    }
  }
  s.run.checkpoint_steps = to_int("output.checkpoint_steps", get("output.checkpoint_steps"));
  s.run.checkpoint_seconds = to_double("output.checkpoint_seconds", get("output.checkpoint_seconds"));
  s.run.validate_steps = to_int("output.validate_steps", get("output.validate_steps"));
  s.run.contacts = to_int_in("integrator.contacts", get("integrator.contacts"), 0, 1) != 0;
  s.run.validate_processes =
      to_int_in("output.validate_processes", get("output.validate_processes"), 0, 1) != 0;
  check_model_params(s.model);
  check_run_params(s.run);
  make_integrator(s.run.integrator, s.run.adaptive, s.model, s.run.dt);  // the method fits the level
  if (s.input.empty()) {
    if (s.generate.bubbles < 1) throw InputError("froth.bubbles must be at least 1");
    if (!(s.generate.mean_area > 0.0)) throw InputError("froth.mean-area must be positive");
    if (!(s.generate.pressure > 0.0)) throw InputError("froth.pressure must be positive");
    if (s.generate.lloyd < 0) throw InputError("froth.lloyd must be >= 0");
  }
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
