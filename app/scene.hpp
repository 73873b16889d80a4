// Scene files: INI files read with Boost.Program_options' config-file parser. A key
// `section.key` is the same name `--set section.key=value` uses; keys of [froth] are the flags
// of `froth generate`. Every key is declared once, in scene_keys(): its name, its default, the
// member of Scene it sets (whose type says what values it takes), the range of a whole number,
// and its help. Reading a scene, the defaults, `froth run --help` and the resolved scene a run
// directory keeps (scene.ini) all come from that table.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "dynamics/model_params.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/generate.hpp"

namespace froth {

struct Scene {
  std::string input;  // snapshot to start from (absolute path), empty: generate
  GenerateParams generate;
  ModelParams model;
  RunParams run;
  std::vector<std::pair<std::string, std::string>> values;  // every key, in scene_keys() order
};

// The member a key sets, by its type: a number (double), a whole number (int64_t, int,
// uint64_t) in the key's range, a flag (bool: 0 or 1), a lattice or a model level by its name,
// a name (std::string), or numbers separated by commas.
using SceneMember =
    std::variant<double& (*)(Scene&), int64_t& (*)(Scene&), int& (*)(Scene&), uint64_t& (*)(Scene&),
                 bool& (*)(Scene&), Lattice& (*)(Scene&), CurvatureLevel& (*)(Scene&), T1Rule& (*)(Scene&),
                 std::string& (*)(Scene&), std::vector<double>& (*)(Scene&)>;

// The member of a Scene that a path of member pointers leads to (&Scene::model,
// &ModelParams::sigma: s.model.sigma), as a SceneMember.
template <auto... Path>
SceneMember scene_member() {
  using T = std::remove_reference_t<decltype((std::declval<Scene&>() .* ... .* Path))>;
  T& (*at)(Scene&) = [](Scene& s) -> T& { return (s .* ... .* Path); };
  return at;
}

// The whole numbers a key takes (|n| <= 9e15: exact in a double).
struct WholeRange {
  int64_t lo = -9'000'000'000'000'000;
  int64_t hi = 9'000'000'000'000'000;
};

struct SceneKey {
  const char* name;   // section.key
  const char* value;  // default
  SceneMember member;
  const char* help;
  WholeRange range = {};  // a whole number's

  // What values the key takes, for help: "a number", "a whole number from 0 to 1024", ...
  std::string takes() const;
  // Parses text (trimmed), checks it and stores it in s; InputError naming the key otherwise.
  void assign(Scene& s, const std::string& text) const;
};

// Every key, in the order of the resolved scene (scene.ini).
const std::vector<SceneKey>& scene_keys();

// random or hex; InputError naming `what` (the key or flag) otherwise.
Lattice parse_lattice(const std::string& text, const std::string& what);

// Reads a scene file (an empty path: none, every key at its default), then applies
// `section.key=value` overrides. Relative input paths are
// taken from the scene file's folder. Throws InputError for an unreadable file, an unknown
// key, a malformed value or an unphysical parameter.
// check_input = false skips the check that froth.input exists (a resumed run does not need it).
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides,
                 bool check_input = true);

// The scene with every key written out (scene.ini of a run directory).
std::string resolved_ini(const Scene& s);

}  // namespace froth
