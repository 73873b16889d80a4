// The scene table (app/scene.hpp): every key's default passes its own check and is the
// engine's own default, --set of every key reaches its member and no other, values outside a
// key's range are refused naming the key, and `froth run --help` lists every key.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/snapshot.hpp"
#include "support.hpp"

using froth::Scene;
using froth::SceneKey;
using froth::scene_keys;

namespace {

// The text of a key's member, for comparing scenes key by key.
struct MemberText {
  std::string operator()(double& v) const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  std::string operator()(froth::Lattice& v) const { return std::to_string(static_cast<int>(v)); }
  std::string operator()(froth::CurvatureLevel& v) const { return froth::curvature_level_name(v); }
  std::string operator()(froth::T1Rule& v) const { return froth::t1_rule_name(v); }
  std::string operator()(std::string& v) const { return v; }
  std::string operator()(std::vector<double>& v) const {
    std::string t;
    for (double d : v) t += (*this)(d) + ";";
    return t;
  }
  std::string operator()(auto& v) const { return std::to_string(v); }  // whole numbers, flags
};

std::string member_text(const SceneKey& k, Scene& s) {
  return std::visit([&](auto at) { return MemberText{}(at(s)); }, k.member);
}

// A value for key k other than its default, that a scene takes.
struct OtherValue {
  const SceneKey& k;
  std::string operator()(double& (*)(Scene&)) const {
    const double d = std::stod(k.value);
    return std::to_string(d == 0.0 ? 1.5 : d * 1.5);
  }
  std::string operator()(bool& (*)(Scene&)) const { return std::string(k.value) == "0" ? "1" : "0"; }
  std::string operator()(froth::Lattice& (*)(Scene&)) const { return "hex"; }
  std::string operator()(froth::CurvatureLevel& (*)(Scene&)) const { return "straight"; }
  std::string operator()(froth::T1Rule& (*)(Scene&)) const { return "microscopic"; }
  std::string operator()(std::string& (*)(Scene&)) const {
    return k.name == std::string("froth.input") ? "start.h5" : "heun";
  }
  std::string operator()(std::vector<double>& (*)(Scene&)) const { return "1, 2.5"; }
  std::string operator()(auto) const {
    const int64_t d = std::stoll(k.value);
    return std::to_string(d < k.range.hi ? d + 1 : d - 1);
  }
};

std::string other_value(const SceneKey& k) { return std::visit(OtherValue{k}, k.member); }

std::string error_of(const std::vector<std::string>& sets) {
  try {
    froth::load_scene("", sets, /*check_input=*/false);
  } catch (const froth::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Scene, AnUnknownKeySuggestsTheKeyMeant) {
  // The same name in another section, else the nearest key within two edits.
  EXPECT_NE(error_of({"model.dt=0.1"}).find("did you mean 'integrator.dt'?"), std::string::npos)
      << error_of({"model.dt=0.1"});
  EXPECT_NE(error_of({"model.gama=2"}).find("did you mean 'model.gamma'?"), std::string::npos)
      << error_of({"model.gama=2"});
  EXPECT_EQ(error_of({"model.zzzzzz=1"}).find("did you mean"), std::string::npos) << error_of({"model.zzzzzz=1"});
}

TEST(Scene, ARelativeInputIsTakenFromWhereItWasWritten) {
  // In the scene file: from the scene file's folder. With --set: from the current directory
  // (it was taken from the scene file's folder too, so --set froth.input=runs/a/final.h5 typed
  // in the project found nothing next to data/scenes/x.ini).
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "froth_scene_input";
  fs::create_directories(dir / "scenes");
  std::ofstream(dir / "scenes" / "x.ini") << "[froth]\ninput = start.h5\n";
  const Scene in_file = froth::load_scene((dir / "scenes" / "x.ini").string(), {}, /*check_input=*/false);
  EXPECT_EQ(in_file.input, (dir / "scenes" / "start.h5").lexically_normal().string());
  const Scene by_set = froth::load_scene((dir / "scenes" / "x.ini").string(), {"froth.input=runs/a/final.h5"},
                                         /*check_input=*/false);
  EXPECT_EQ(by_set.input, (fs::current_path() / "runs/a/final.h5").lexically_normal().string());
  const Scene spaced = froth::load_scene((dir / "scenes" / "x.ini").string(), {" froth.input = b.h5"},
                                         /*check_input=*/false);
  EXPECT_EQ(spaced.input, (fs::current_path() / "b.h5").lexically_normal().string());
  fs::remove_all(dir);
}

TEST(Scene, ASnapshotGivenAsTheSceneSaysHowToStartFromIt) {
  const std::string path = ::testing::TempDir() + "/froth_scene_snapshot.h5";
  froth::write_snapshot(froth::test::random_froth(30, 1), path);
  try {
    froth::load_scene(path, {});
    ADD_FAILURE() << "a snapshot was read as a scene";
  } catch (const froth::InputError& e) {
    const std::string absolute = std::filesystem::absolute(path).lexically_normal().string();
    EXPECT_NE(std::string(e.what()).find("--set froth.input=" + absolute), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Scene, EveryKeysDefaultPassesItsOwnCheck) {
  const Scene defaults = froth::load_scene("", {});
  ASSERT_EQ(defaults.values.size(), scene_keys().size());
  for (size_t i = 0; i < scene_keys().size(); ++i) {
    const SceneKey& k = scene_keys()[i];
    EXPECT_EQ(defaults.values[i].first, k.name);
    EXPECT_EQ(defaults.values[i].second, k.value) << k.name;
    // Given explicitly, the default is taken as it is.
    EXPECT_EQ(error_of({std::string(k.name) + "=" + k.value}), "no error") << k.name;
    Scene s;
    EXPECT_NO_THROW(k.assign(s, k.value)) << k.name;
  }
}

TEST(Scene, TheDefaultsAreTheEnginesDefaults) {
  Scene table = froth::load_scene("", {});
  Scene engine;  // the parameter structs as the engine defines them
  for (const SceneKey& k : scene_keys()) {
    if (k.name == std::string("froth.bubbles")) continue;  // the engine's has none: required
    EXPECT_EQ(member_text(k, table), member_text(k, engine)) << k.name;
  }
}

TEST(Scene, EveryKeyReachesItsMemberAndNoOther) {
  for (const SceneKey& k : scene_keys()) {
    // A key that is only physical with another set too (an oscillation's amplitude needs its
    // period) is changed on top of that one.
    std::vector<std::string> with;
    if (k.name == std::string("shear.amplitude")) with.push_back("shear.period=1");
    Scene defaults = froth::load_scene("", with);
    const std::string v = other_value(k);
    with.push_back(std::string(k.name) + "=" + v);
    Scene s = froth::load_scene("", with, /*check_input=*/false);
    Scene direct = defaults;
    k.assign(direct, v);
    for (const SceneKey& other : scene_keys()) {
      // The interval and log-spaced snapshot schedules reach the run's snapshot times too:
      // the list's member is the merged schedule (snapshot_schedule).
      const bool schedule = other.name == std::string("output.snapshot_t_tilde") &&
                            (k.name == std::string("output.snapshot_every") ||
                             k.name == std::string("output.snapshots_per_decade"));
      if (&other == &k || schedule) {
        EXPECT_NE(member_text(other, s), member_text(other, defaults)) << k.name << " = " << v << " changed nothing";
      } else {
        EXPECT_EQ(member_text(other, s), member_text(other, defaults)) << k.name << " = " << v << " changed " << other.name;
      }
    }
    if (k.name != std::string("froth.input")) {
      EXPECT_EQ(member_text(k, s), member_text(k, direct)) << k.name;
    }
  }
  // The members by name, for the physics (a table entry pointing at the wrong member of the
  // right type would pass the checks above).
  const Scene s = froth::load_scene("", {"model.sigma=2", "model.gamma=3", "model.Gamma=4", "model.D=5",
                                         "model.rc=0.02", "integrator.dt=0.005", "stop.t_tilde=7",
                                         "froth.mean-area=11", "froth.pressure=1.5", "integrator.rtol=1e-4",
                                         "integrator.atol=2e-4", "integrator.atol_kappa=3e-6",
                                         "integrator.atol_gas=4e-4", "stop.steps=9", "stop.bubbles=8"});
  EXPECT_EQ(s.model.sigma, 2.0);
  EXPECT_EQ(s.model.gamma, 3.0);
  EXPECT_EQ(s.model.Gamma, 4.0);
  EXPECT_EQ(s.model.D, 5.0);
  EXPECT_EQ(s.model.rc, 0.02);
  EXPECT_EQ(s.run.dt, 0.005);
  EXPECT_EQ(s.run.t_tilde_end, 7.0);
  EXPECT_EQ(s.generate.mean_area, 11.0);
  EXPECT_EQ(s.generate.pressure, 1.5);
  EXPECT_EQ(s.run.adaptive.rtol, 1e-4);
  EXPECT_EQ(s.run.adaptive.atol, 2e-4);
  EXPECT_EQ(s.run.adaptive.atol_kappa, 3e-6);
  EXPECT_EQ(s.run.adaptive.atol_gas, 4e-4);
  EXPECT_EQ(s.run.max_steps, 9);
  EXPECT_EQ(s.run.stop_bubbles, 8);
}

TEST(Scene, ValuesOutsideAKeysRangeAreRefusedNamingIt) {
  for (const SceneKey& k : scene_keys()) {
    const bool whole = !std::holds_alternative<double& (*)(Scene&)>(k.member) &&
                       !std::holds_alternative<std::string& (*)(Scene&)>(k.member) &&
                       !std::holds_alternative<std::vector<double>& (*)(Scene&)>(k.member) &&
                       !std::holds_alternative<froth::Lattice& (*)(Scene&)>(k.member) &&
                       !std::holds_alternative<froth::CurvatureLevel& (*)(Scene&)>(k.member) &&
                       !std::holds_alternative<froth::T1Rule& (*)(Scene&)>(k.member);
    if (std::holds_alternative<double& (*)(Scene&)>(k.member) || whole) {
      const std::string e = error_of({std::string(k.name) + "=abc"});
      EXPECT_NE(e.find(k.name), std::string::npos) << e;
      EXPECT_NE(e.find("not a number"), std::string::npos) << e;
    }
    if (!whole) continue;
    EXPECT_NE(error_of({std::string(k.name) + "=1.5"}).find("not a whole number"), std::string::npos) << k.name;
    const froth::WholeRange r = std::holds_alternative<bool& (*)(Scene&)>(k.member) ? froth::WholeRange{0, 1} : k.range;
    for (int64_t bad : {r.lo - 1, r.hi + 1}) {
      if (std::fabs(static_cast<double>(bad)) > 9e15) continue;
      const std::string e = error_of({std::string(k.name) + "=" + std::to_string(bad)});
      EXPECT_NE(e.find(std::string(k.name) + ": " + std::to_string(bad) + " is out of range"), std::string::npos) << e;
    }
    // The range fits the member: no value it admits wraps around.
    if (std::holds_alternative<int& (*)(Scene&)>(k.member)) {
      EXPECT_GE(k.range.lo, std::numeric_limits<int>::min()) << k.name;
      EXPECT_LE(k.range.hi, std::numeric_limits<int>::max()) << k.name;
    }
    if (std::holds_alternative<uint64_t& (*)(Scene&)>(k.member)) {
      EXPECT_GE(k.range.lo, 0) << k.name;
    }
  }
  EXPECT_NE(error_of({"froth.lattice=square"}).find("froth.lattice must be random or hex"), std::string::npos);
  EXPECT_NE(error_of({"model.curvature=bent"}).find("model.curvature"), std::string::npos);
  EXPECT_NE(error_of({"output.snapshot_t_tilde=1, x"}).find("output.snapshot_t_tilde: 'x'"), std::string::npos);
  EXPECT_NE(error_of({"output.snapshot_t_tilde=3, 1"}).find("output.snapshot_t_tilde must be increasing"),
            std::string::npos);
  EXPECT_NE(error_of({"output.snapshots_per_decade=-1"}).find("output.snapshots_per_decade"), std::string::npos);
}

TEST(Scene, ASnapshotListTakesCommasOrSpaces) {
  const std::vector<double> want = {1.0, 2.5, 4.0};
  for (const char* list : {"1,2.5,4", "1, 2.5, 4", "1 2.5 4", "1  2.5\t4", " 1, 2.5 4 "})
    EXPECT_EQ(froth::load_scene("", {std::string("output.snapshot_t_tilde=") + list}).run.snapshot_times, want) << list;
}

TEST(Scene, TheResolvedSceneReadsBackToItself) {
  froth::test::ScratchDir dir("scene_resolved");
  const Scene s = froth::load_scene("", {"model.D=1", "output.snapshot_t_tilde=1, 2", "integrator.method=heun"});
  const std::string text = froth::resolved_ini(s);
  std::ofstream(dir.file("scene.ini")) << text;
  const Scene back = froth::load_scene(dir.file("scene.ini"), {});
  EXPECT_EQ(back.values, s.values);
  EXPECT_EQ(froth::resolved_ini(back), text);
}

TEST(Scene, RunHelpListsEveryKeyWithItsDefault) {
  froth::test::ScratchDir dir("scene_help");
  const std::string out = dir.file("help.txt");
  const int raw = std::system((std::string(FROTH_EXE) + " run --help > " + out).c_str());
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);
  std::ifstream in(out);
  const std::string help{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (const SceneKey& k : scene_keys()) {
    EXPECT_NE(help.find(std::string("  ") + k.name + " = " + k.value), std::string::npos) << k.name;
    EXPECT_NE(help.find(k.help), std::string::npos) << k.name;
  }
  EXPECT_NE(help.find("integrator.threads = 0  (a whole number from 0 to 1024)"), std::string::npos) << help;
}
