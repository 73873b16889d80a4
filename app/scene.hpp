// Scene files: INI files read with Boost.Program_options' config-file parser. A key
// `section.key` is the same name `--set section.key=value` uses; keys of [froth] are the flags
// of `froth generate`. Every key and its default is in scene_keys(); a resolved scene (every
// key written out) is what a run directory keeps as scene.ini.
#pragma once

#include <string>
#include <vector>

#include "dynamics/model_params.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/generate.hpp"

namespace froth {

struct SceneKey {
  const char* name;       // section.key
  const char* value;      // default
  const char* help;
};

const std::vector<SceneKey>& scene_keys();

struct Scene {
  std::string input;  // snapshot to start from (absolute path), empty: generate
  GenerateParams generate;
  ModelParams model;
  RunParams run;
  std::vector<std::pair<std::string, std::string>> values;  // every key, in scene_keys() order
};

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
