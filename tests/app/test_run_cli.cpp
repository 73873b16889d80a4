// froth run as a user meets it: run directories, bit-identical resume after SIGINT and after
// a hard kill, loud failures, and bad scenes that change no file.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "app/run_dir.hpp"
#include "dynamics/processes/triggers.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"
#include "support.hpp"

extern char** environ;

namespace fs = std::filesystem;
using froth::test::ScratchDir;

namespace {

using Result = froth::test::CommandResult;
using froth::test::slurp;

// `froth SUB ARGS` with its exit status and output.
Result command(const char* sub, const std::string& args, const ScratchDir& dir) {
  return froth::test::froth_command(std::string(sub) + " " + args, dir);
}

Result run(const std::string& args, const ScratchDir& dir) { return command("run", args, dir); }

// The number after "key": in a summary.json (NaN if there is none).
double summary_value(const std::string& json, const std::string& key) {
  const size_t a = json.find("\"" + key + "\": ");
  if (a == std::string::npos) return NAN;
  return std::strtod(json.c_str() + a + key.size() + 4, nullptr);
}

// Starts froth in the background; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {FROTH_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid = -1;
  posix_spawn(&pid, FROTH_EXE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Waits until path exists (or the process ends); true if it exists.
bool wait_for(const std::string& path, pid_t pid) {
  for (int i = 0; i < 3000; ++i) {
    if (fs::exists(path)) return true;
    int st;
    if (waitpid(pid, &st, WNOHANG) == pid) return fs::exists(path);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// The time series without its wall-clock column (the one column that differs between runs).
std::vector<std::string> series_without_wall(const std::string& csv) {
  std::istringstream in(slurp(csv));
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    // wall_s is the 11th column.
    size_t a = 0;
    for (int i = 0; i < 10; ++i) a = line.find(',', a) + 1;
    const size_t b = line.find(',', a);
    rows.push_back(line.substr(0, a) + line.substr(b + 1));
  }
  return rows;
}

// The names of a run's snapshots (snapshots/*.h5), sorted.
std::vector<std::string> snapshot_names(const std::string& run) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(run + "/snapshots")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

const char* kScene =
    "# restart test: 300 bubbles, no topological process within t~ = 16\n"
    "[froth]\nbubbles = 300\nseed = 2\nlloyd = 8\n"
    "[stop]\nt_tilde = 16\n"
    "[output]\nseries_per_decade = 20\nsnapshot_t_tilde = 4, 12\n"
    "checkpoint_steps = 400\ncheckpoint_seconds = 0\n";

}  // namespace

TEST(RunCli, WritesARunDirectory) {
  ScratchDir dir("run_dir");
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\n" << "threads = 1\n";
  const Result r = run(dir.file("s.ini") + " --set stop.t_tilde=2 -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"scene.ini", "initial.h5", "timeseries.csv", "structure.csv", "checkpoint.h5", "final.h5",
                           "summary.json", "snapshots"})
    EXPECT_TRUE(fs::exists(dir.file("out/") + name)) << name;
  // The resolved scene lists every key, with the override applied.
  const std::string scene = slurp(dir.file("out/scene.ini"));
  for (const char* key : {"sigma = 1", "gamma = 1", "Gamma = 0.5", "D = 0.2", "rc = 0.01",
                          "dt = 0.01", "t_tilde = 2", "method = euler", "bubbles = 300"})
    EXPECT_NE(scene.find(key), std::string::npos) << key;
  const std::string csv = slurp(dir.file("out/timeseries.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "step,t,t_tilde,bubbles,mean_area,energy_ratio,mu2,gas_total,area_error,max_speed,wall_s,"
            "strain,stress_xy,n1,stress_film_trace,pressure_part,texture_xx,texture_xy,texture_yy,held_films,"
            "t1_total,t1_macro,t1_reverted,t2_3,t2_4,t2_5,t2_other,t1_contact,flatten,t1_blocked");
  EXPECT_NE(slurp(dir.file("out/summary.json")).find("\"status\": \"finished\""), std::string::npos);
  // The run directory is not overwritten without --force, and nothing in it changes.
  const std::string before = slurp(dir.file("out/timeseries.csv"));
  const Result again = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos);
  EXPECT_EQ(slurp(dir.file("out/timeseries.csv")), before);
}

TEST(RunCli, AStartFromASnapshotRestartsTheClockAndKeepsTheFilmsExemptions) {
  // A run from a snapshot (froth.input) starts at t = 0. The films' T1 exemptions are absolute
  // times: kept as they were, every film a resolution had made would stay exempt for as long
  // as the snapshot's run had lasted (before, a continuation from t = 8107 ran its first 8107
  // time units with those films out of the T1 trigger).
  ScratchDir dir("run_from_snapshot");
  froth::Froth f = froth::test::random_froth(300, 3);
  froth::fill_gas(f, 1.0);
  f.time = 500.0;
  f.film_fresh_until[0] = 500.0625;  // 0.0625 of exemption left
  f.film_fresh_until[1] = 499.0;     // over
  f.film_fresh_until[2] = 0.0;       // never made by a resolution
  froth::write_snapshot(f, dir.file("start.h5"));
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\nthreads = 1\n";
  const Result r = run(dir.file("s.ini") + " --set froth.input=" + dir.file("start.h5") +
                           " --set stop.steps=1 -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const froth::Froth g = froth::read_snapshot(dir.file("out/initial.h5"));
  EXPECT_EQ(g.time, 0.0);
  EXPECT_EQ(g.film_fresh_until[0], 0.0625);
  EXPECT_EQ(g.film_fresh_until[1], 0.0);
  EXPECT_EQ(g.film_fresh_until[2], 0.0);
  for (int32_t e = 3; e < g.num_films(); ++e) EXPECT_EQ(g.film_fresh_until[e], 0.0) << e;
  EXPECT_EQ(g.x, f.x);
}

TEST(RunCli, AResumeRefusesKeysThatChangeThePhysics) {
  // --resume DIR --set model.D=1 changed the physics mid-run (t~ jumped, rows repeated a
  // step, scene.ini claimed the new D for the whole run). A resume takes stop.*, output.* and
  // integrator.threads; any other changed key is refused, nothing in DIR changes, and the
  // message gives the command that branches a new run from the checkpoint.
  ScratchDir dir("resume_physics");
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\nthreads = 1\n";
  ASSERT_EQ(run(dir.file("s.ini") + " --set stop.t_tilde=2 -o " + dir.file("out"), dir).status, 0);
  const std::string scene = slurp(dir.file("out/scene.ini")), series = slurp(dir.file("out/timeseries.csv"));
  for (const char* key : {"model.D=1", "integrator.dt=0.005", "integrator.method=heun", "shear.rate=0.01",
                          "froth.bubbles=50", "model.curvature=equilibrated"}) {
    const Result r = run("--resume " + dir.file("out") + " --set stop.t_tilde=3 --set " + key, dir);
    EXPECT_EQ(r.status, 2) << key;
    const std::string name = std::string(key).substr(0, std::string(key).find('='));
    EXPECT_NE(r.err.find(name + " would change the run's physics"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--set froth.input=" + dir.file("out") + "/checkpoint.h5 --set " + key), std::string::npos)
        << r.err;
    EXPECT_EQ(slurp(dir.file("out/scene.ini")), scene) << key;
    EXPECT_EQ(slurp(dir.file("out/timeseries.csv")), series) << key;
  }
  // The same value again is no change; stop.*, output.* and the thread count go through.
  const Result ok = run("--resume " + dir.file("out") + " --set model.D=0.2 --set stop.t_tilde=3 --set "
                        "output.validate_steps=10 --set integrator.threads=2", dir);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(slurp(dir.file("out/scene.ini")).find("validate_steps = 10"), std::string::npos);
}

TEST(RunCli, EveryOutputSaysWhichFrothWroteIt) {
  // froth --version; the same text in summary.json, in the run's snapshots and checkpoint,
  // in a generated froth and in analysis.json.
  ScratchDir dir("version");
  const Result v = froth::test::froth_command("--version", dir);
  ASSERT_EQ(v.status, 0);
  const std::string text = v.out.substr(0, v.out.find('\n'));
  EXPECT_EQ(text.rfind("froth 0.", 0), 0u) << text;
  EXPECT_NE(text.find("(commit "), std::string::npos) << text;
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\nthreads = 1\n";
  ASSERT_EQ(run(dir.file("s.ini") + " --set stop.t_tilde=2 -o " + dir.file("out"), dir).status, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("out/summary.json"))).at("froth"), text);
  for (const char* snap : {"out/final.h5", "out/checkpoint.h5", "out/initial.h5"})
    EXPECT_EQ(froth::read_snapshot(dir.file(snap)).meta.at("froth_version"), text) << snap;
  ASSERT_EQ(command("analyze", dir.file("out") + " --from 0.5 --to 2 -o " + dir.file("an"), dir).status, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("an/analysis.json"))).at("froth"), text);
}

TEST(MovieCli, AVideoOfARunHasOneFramePerSnapshot) {
  // A coarsening run with five snapshots: froth movie makes an mp4 (H.264) and a gif of seven
  // frames (initial, five snapshots, final), of even size, that ffprobe reads; bad outputs are
  // refused with exit 2 and nothing written.
  ScratchDir dir("movie");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nmean-area = 10\nseed = 2\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\ndt = 0.2\n"
                                      "[stop]\nt_tilde = 20\nbubbles = 0\n"
                                      "[output]\nsnapshot_t_tilde = 2, 4, 8, 12, 16\n";
  ASSERT_EQ(run(dir.file("s.ini") + " -o " + dir.file("run"), dir).status, 0);
  for (const char* name : {"m.mp4", "m.gif"}) {
    const Result r = command("movie", dir.file("run") + " -o " + dir.file(name), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("7 frames, t~ 0 to 20"), std::string::npos) << r.out;
    const std::string probe = dir.file(std::string(name) + ".txt");
    ASSERT_EQ(std::system(("/usr/bin/ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=nb_read_frames,width,height,codec_name -of csv=p=0 " + dir.file(name) + " > " + probe)
                              .c_str()),
              0);
    const std::string info = slurp(probe);
    EXPECT_NE(info.find(std::string(name) == "m.mp4" ? "h264" : "gif"), std::string::npos) << info;
    EXPECT_NE(info.find(",7"), std::string::npos) << info;  // nb_read_frames
    int w = 0, h = 0;
    ASSERT_EQ(std::sscanf(info.substr(info.find(',') + 1).c_str(), "%d,%d", &w, &h), 2) << info;
    EXPECT_GT(w, 900);
    EXPECT_EQ(w % 2, 0);
    EXPECT_EQ(h % 2, 0);
    for (const auto& e : fs::directory_iterator(fs::path(dir.file("."))))  // the frames are cleaned up
      EXPECT_EQ(e.path().filename().string().find(".frames"), std::string::npos) << e.path();
  }
  const std::string before = slurp(dir.file("m.mp4"));
  for (const std::string& bad : {dir.file("run") + " -o " + dir.file("m.mp4"),  // exists
                                 dir.file("run") + " -o " + dir.file("m.avi"),
                                 dir.file("run") + " -o " + dir.file("n.mp4") + " --fps 0",
                                 dir.file("nothing") + " -o " + dir.file("n.mp4")}) {
    const Result r = command("movie", bad, dir);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.file("n.mp4")));
  }
  EXPECT_EQ(slurp(dir.file("m.mp4")), before);
  // Without coarsening (D = 0) the frames are in model time t, one per snapshot (t~ = t D
  // sigma would put them all at 0).
  ASSERT_EQ(run(dir.file("s.ini") + " --set model.D=0 --set stop.t_tilde=2 --set output.snapshot_t_tilde=0.5,1,1.5 -o " +
                    dir.file("still"), dir).status, 0);
  const Result still = command("movie", dir.file("still") + " -o " + dir.file("still.gif"), dir);
  ASSERT_EQ(still.status, 0) << still.err;
  EXPECT_NE(still.out.find("5 frames, t 0 to 2"), std::string::npos) << still.out;
}

TEST(RunCli, ResumeAfterInterruptOrKillIsBitIdentical) {
  ScratchDir dir("run_resume");
  std::ofstream(dir.file("s.ini")) << kScene;
  ASSERT_EQ(run(dir.file("s.ini") + " -o " + dir.file("whole"), dir).status, 0);
  const auto whole = series_without_wall(dir.file("whole/timeseries.csv"));
  const std::string final_whole = slurp(dir.file("whole/final.h5"));
  ASSERT_GT(whole.size(), 20u);
  for (int sig : {SIGINT, SIGKILL}) {
    const std::string out = dir.file(sig == SIGINT ? "int" : "kill");
    const pid_t pid = spawn({"run", dir.file("s.ini"), "-o", out}, dir.file("log.txt"));
    ASSERT_TRUE(wait_for(out + "/checkpoint.h5", pid));
    kill(pid, sig);
    int st = 0;
    waitpid(pid, &st, 0);
    if (sig == SIGINT) {
      ASSERT_TRUE(WIFEXITED(st)) << slurp(dir.file("log.txt"));
      ASSERT_EQ(WEXITSTATUS(st), 3) << "interrupted runs exit 3 after a checkpoint";
      EXPECT_NE(slurp(out + "/summary.json").find("interrupted"), std::string::npos);
    } else {
      ASSERT_TRUE(WIFSIGNALED(st)) << "the run ended before it could be killed";
      EXPECT_FALSE(fs::exists(out + "/final.h5"));
    }
    const Result r = run("--resume " + out, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(series_without_wall(out + "/timeseries.csv"), whole) << "signal " << sig;
    EXPECT_EQ(slurp(out + "/structure.csv"), slurp(dir.file("whole/structure.csv"))) << "signal " << sig;
    EXPECT_EQ(slurp(out + "/final.h5"), final_whole) << "signal " << sig;
    const std::vector<std::string> snaps = snapshot_names(out);
    EXPECT_EQ(snaps, snapshot_names(dir.file("whole")));
    EXPECT_EQ(snaps.size(), 2u);
    for (const std::string& s : snaps)
      EXPECT_EQ(slurp(out + "/snapshots/" + s), slurp(dir.file("whole") + "/snapshots/" + s)) << s;
    // A finished run resumed again does nothing.
    EXPECT_EQ(run("--resume " + out, dir).status, 0);
    EXPECT_EQ(series_without_wall(out + "/timeseries.csv"), whole);
  }
}

namespace {

// Runs scene s.ini in dir whole, then again killed (SIGKILL) once it has written a checkpoint
// and resumed, and expects the same series, event log, structure and final froth. Returns
// the event log.
std::string kill_resume_and_compare(ScratchDir& dir) {
  EXPECT_EQ(run(dir.file("s.ini") + " -o " + dir.file("whole"), dir).status, 0);
  const std::string out = dir.file("kill");
  const pid_t pid = spawn({"run", dir.file("s.ini"), "-o", out}, dir.file("log.txt"));
  EXPECT_TRUE(wait_for(out + "/checkpoint.h5", pid));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  EXPECT_TRUE(WIFSIGNALED(st)) << "the run ended before it could be killed";
  const Result r = run("--resume " + out, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(series_without_wall(out + "/timeseries.csv"), series_without_wall(dir.file("whole/timeseries.csv")));
  EXPECT_EQ(slurp(out + "/events.csv"), slurp(dir.file("whole/events.csv")));
  EXPECT_EQ(slurp(out + "/structure.csv"), slurp(dir.file("whole/structure.csv")));
  EXPECT_EQ(slurp(out + "/final.h5"), slurp(dir.file("whole/final.h5")));
  return slurp(out + "/events.csv");
}

}  // namespace

TEST(RunCli, ResumeWithTopologicalProcessesIsBitIdentical) {
  // A run full of T1s and T2s (100 bubbles down to 60 at D = 1), killed after its first
  // checkpoint and resumed: the same time series, the same event log, the same final froth.
  ScratchDir dir("run_resume_topo");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 3\n[model]\nD = 1\n"
                                      "[integrator]\nthreads = 1\n[stop]\nt_tilde = 0\nbubbles = 60\n"
                                      "[output]\ncheckpoint_steps = 5000\ncheckpoint_seconds = 0\n";
  const std::string log = kill_resume_and_compare(dir);
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 60);
}

TEST(RunCli, AMultirateRunWithAGrowingStepAndWaitingTriggersResumesBitIdentically) {
  // The same, under multirate with the slow step growing as sqrt(<A>) from dt = 0.2 at the
  // initial mean area (integrator.dt_area) and the triggers waiting in their clusters for the
  // step's end (integrator.trigger_wait): the step of a resumed run is the one the whole run
  // takes (the checkpoint keeps it), so the series, the log and the froth are the same.
  ScratchDir dir("run_resume_multirate_growing");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 3\n[model]\nD = 1\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\ndt = 0.2\ndt_area = 1000\n"
                                      "trigger_wait = 1\n[stop]\nt_tilde = 0\nbubbles = 60\n"
                                      "[output]\ncheckpoint_steps = 100\ncheckpoint_seconds = 0\n";
  const std::string log = kill_resume_and_compare(dir);
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 60);
}

TEST(RunCli, NumericalFailureStopsLoudlyWithADiagnosticSnapshot) {
  ScratchDir dir("run_fail");
  // A step far beyond the stability limit l_min / (gamma sigma) makes the vertex update blow up.
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\ndt = 40\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("step "), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir.file("out/failure.h5")));
  EXPECT_NE(slurp(dir.file("out/summary.json")).find("\"status\": \"failed\""), std::string::npos);
}

TEST(RunCli, TopologicalProcessesAreLogged) {
  ScratchDir dir("run_events");
  // An unrelaxed random froth has films shorter than rc at once and coarsens quickly at D = 1.
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\n[model]\nD = 1\n[stop]\nt_tilde = 0\nbubbles = 60\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream log(slurp(dir.file("out/events.csv")));
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, "step,t,t_tilde,kind,sides,sides_at_ell,bubbles,areas,macroscopic,repair,sides_before,sides_after");
  int t1 = 0, t2 = 0;
  while (std::getline(log, line)) {
    t1 += line.find(",T1") != std::string::npos || line.find(",contact,") != std::string::npos;
    t2 += line.find(",T2,") != std::string::npos;
  }
  EXPECT_EQ(t2, 40);  // 100 bubbles down to 60: every vanished bubble is one T2
  EXPECT_GT(t1, 0);
  // The last row's counters agree with the log.
  const std::string csv = slurp(dir.file("out/timeseries.csv"));
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  std::vector<std::string> cols;
  std::istringstream row(last);
  for (std::string c; std::getline(row, c, ',');) cols.push_back(c);
  ASSERT_EQ(cols.size(), 30u);
  EXPECT_EQ(cols[19], "0");  // held_films: none under model.t1 = all
  // The counters from column 20 on: t1_total, t1_macro, t1_reverted, t2_3 .. t2_other, ...
  EXPECT_EQ(std::stoi(cols[23]) + std::stoi(cols[24]) + std::stoi(cols[25]) + std::stoi(cols[26]), 40);
  EXPECT_EQ(std::stoi(cols[20]) + std::stoi(cols[22]), t1);

  // froth analyze checks the side bookkeeping of every logged process (MODEL.md §9: the run
  // checks each one too) and gives the T1 rates and side fluxes per bubble per unit t~: the
  // window's T1s over the integral of N dt~ (trapezoids over the rows), to round-off.
  const double end = std::stod(cols[2]);
  const std::string window = " --from 0 --to " + cols[2] + " --no-figures";
  ASSERT_EQ(command("analyze", dir.file("out") + window + " -o " + dir.file("an"), dir).status, 0);
  const nlohmann::json a = nlohmann::json::parse(slurp(dir.file("an/analysis.json")));
  const int64_t events = t1 + t2;  // no flatten in this run: every row is a T1 kind or a T2
  EXPECT_EQ(a.at("side_bookkeeping").at("checked"), events);
  EXPECT_EQ(a.at("side_bookkeeping").at("broken"), 0);
  EXPECT_TRUE(a.at("side_bookkeeping").at("first_problem").is_null());
  double exposure = 0.0, t_prev = 0.0, n_prev = 0.0;
  {
    std::istringstream rows(csv);
    std::string text;
    std::getline(rows, text);
    for (bool first = true; std::getline(rows, text); first = false) {
      std::istringstream cells(text);
      std::vector<std::string> c;
      for (std::string x; std::getline(cells, x, ',');) c.push_back(x);
      const double tt = std::stod(c[2]), n = std::stod(c[3]);
      if (!first) exposure += 0.5 * (n + n_prev) * (tt - t_prev);
      t_prev = tt;
      n_prev = n;
    }
  }
  ASSERT_GT(exposure, 0.0);
  int64_t t1_window = 0;
  {
    std::istringstream rows(slurp(dir.file("out/events.csv")));
    std::string text;
    std::getline(rows, text);
    while (std::getline(rows, text)) {
      std::istringstream cells(text);
      std::vector<std::string> c;
      for (std::string x; std::getline(cells, x, ',');) c.push_back(x);
      t1_window += (c[3] == "T1" || c[3] == "contact") && std::stod(c[2]) <= end;
    }
  }
  const double rate = a.at("t1_rate").at("macroscopic").at("value").get<double>() +
                      a.at("t1_rate").at("microscopic").at("value").get<double>();
  EXPECT_NEAR(rate * exposure, static_cast<double>(t1_window), 1e-9 * static_cast<double>(t1_window));
  // A T1 gains its two bubbles one side each and loses one each of the other two.
  for (const char* k : {"T1_macroscopic", "T1_microscopic"})
    EXPECT_NEAR(a.at("sides_gained").at(k).at("value").get<double>(), a.at("sides_lost").at(k).at("value").get<double>(),
                1e-15) << k;
  EXPECT_GT(a.at("sides_lost").at("T2_3").at("value").get<double>(), 0.0);

  // A log whose sides do not add up is a froth gone wrong: analyze writes its tables, says
  // which event, and exits 1; a log from before froth wrote side numbers is not checked.
  std::string logged = slurp(dir.file("out/events.csv"));
  const size_t at_row = logged.find(",T1,");
  ASSERT_NE(at_row, std::string::npos);
  const size_t end_of_row = logged.find('\n', at_row);
  const size_t last_cell = logged.rfind(',', end_of_row);
  logged.replace(last_cell + 1, end_of_row - last_cell - 1, "9;9;9;9");
  std::ofstream(dir.file("out/events.csv")) << logged;
  const Result broken = command("analyze", dir.file("out") + window + " -o " + dir.file("an2"), dir);
  EXPECT_EQ(broken.status, 1);
  EXPECT_NE(broken.err.find("break the side bookkeeping"), std::string::npos) << broken.err;
  EXPECT_NE(broken.err.find("(a T1: -1, -1, +1, +1)"), std::string::npos) << broken.err;
  EXPECT_TRUE(fs::exists(dir.file("an2/analysis.json")));
  std::string old_log;
  {
    std::istringstream rows(logged);
    for (std::string text; std::getline(rows, text);) old_log += text.substr(0, text.rfind(',', text.rfind(',') - 1)) + "\n";
  }
  std::ofstream(dir.file("out/events.csv")) << old_log;
  ASSERT_EQ(command("analyze", dir.file("out") + window + " -o " + dir.file("an3"), dir).status, 0);
  const nlohmann::json old = nlohmann::json::parse(slurp(dir.file("an3/analysis.json")));
  EXPECT_EQ(old.at("side_bookkeeping").at("unchecked_samples"), 1);
  EXPECT_EQ(old.at("side_bookkeeping").at("checked"), 0);
  EXPECT_TRUE(old.at("sides_gained").empty());
}

TEST(RunCli, BadScenesChangeNoFile) {
  ScratchDir dir("run_bad");
  std::ofstream(dir.file("ok.ini")) << kScene;
  std::ofstream(dir.file("unknown.ini")) << kScene << "[model]\nsgima = 1\n";
  std::ofstream(dir.file("missing.ini")) << "[froth]\ninput = nothere.h5\n";
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {dir.file("unknown.ini") + " -o " + dir.file("o1"), "sgima"},
      {dir.file("ok.ini") + " --set integrator.dt=-0.01 -o " + dir.file("o2"), "integrator.dt"},
      {dir.file("ok.ini") + " --set model.D=abc -o " + dir.file("o3"), "model.D"},
      {dir.file("ok.ini") + " --set integrator.method=rk9 -o " + dir.file("o4"), "rk9"},
      {dir.file("missing.ini") + " -o " + dir.file("o5"), "no such file"},
      {dir.file("nothere.ini") + " -o " + dir.file("o6"), "cannot read"},
      {"--resume " + dir.file("o7"), "not a run directory"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args, dir);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  for (const char* o : {"o1", "o2", "o3", "o4", "o5", "o6", "o7"}) EXPECT_FALSE(fs::exists(dir.file(o))) << o;
  // An existing output directory is left as it was.
  fs::create_directories(dir.file("taken"));
  std::ofstream(dir.file("taken/notes.txt")) << "keep me";
  const Result r = run(dir.file("ok.ini") + " -o " + dir.file("taken"), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("exists"), std::string::npos);
  EXPECT_EQ(slurp(dir.file("taken/notes.txt")), "keep me");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.file("taken")), fs::directory_iterator{}), 1);
}

TEST(RunCli, OneProcessPerRunDirectory) {
  // While another process holds a run directory (here: this test, through the same flock on
  // RUNDIR/.lock), neither --resume nor --force may touch it; once it is free, both work.
  ScratchDir dir("run_lock");
  std::ofstream(dir.file("ok.ini")) << kScene;
  const std::string out = dir.file("run");
  ASSERT_EQ(run(dir.file("ok.ini") + " -o " + out + " --set stop.t_tilde=2", dir).status, 0);
  const std::string series = slurp(out + "/timeseries.csv"), events = slurp(out + "/events.csv");
  const std::string checkpoint = slurp(out + "/checkpoint.h5");
  const int fd = ::open((out + "/.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0) << "the finished run must have released its lock";
  for (const std::string& args : {"--resume " + out + " --set stop.t_tilde=4",
                                  dir.file("ok.ini") + " -o " + out + " --force"}) {
    const Result r = run(args, dir);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("in use by another froth run"), std::string::npos) << r.err;
  }
  EXPECT_EQ(slurp(out + "/timeseries.csv"), series);
  EXPECT_EQ(slurp(out + "/events.csv"), events);
  EXPECT_EQ(slurp(out + "/checkpoint.h5"), checkpoint);
  ::close(fd);
  EXPECT_EQ(run("--resume " + out + " --set stop.t_tilde=4", dir).status, 0);
  EXPECT_NE(slurp(out + "/timeseries.csv"), series);
}

// Issue 12, bad values: numbers that would wrap or crash libgomp, a directory as the scene,
// and a row interval far below the step (it used to hang, deaf to signals).
TEST(RunCli, HostileSceneValuesGetAClearRefusal) {
  ScratchDir dir("run_hostile");
  std::ofstream(dir.file("s.ini")) << kScene;
  for (const char* set : {"integrator.threads=100000", "integrator.threads=1e9",
                          "integrator.threads=4294967295", "integrator.threads=4294967296",
                          "froth.lloyd=3e9", "integrator.contacts=2"}) {
    const Result r = run(dir.file("s.ini") + " -o " + dir.file("out") + " --set " + set, dir);
    EXPECT_EQ(r.status, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find("out of range"), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.file("out"))) << set;
  }
  fs::create_directories(dir.file("scene_dir"));
  const Result d = run(dir.file("scene_dir") + " -o " + dir.file("out"), dir);
  EXPECT_EQ(d.status, 2) << d.err;
  EXPECT_NE(d.err.find("is a directory"), std::string::npos) << d.err;
  EXPECT_FALSE(fs::exists(dir.file("out")));
  // Rows every 1e-300 of t~: one row a step, and the run ends.
  const Result tiny = run(dir.file("s.ini") + " -o " + dir.file("tiny") +
                              " --set output.series_interval=1e-300 --set stop.steps=20 --set stop.t_tilde=0",
                          dir);
  ASSERT_EQ(tiny.status, 0) << tiny.err;
  std::istringstream rows(slurp(dir.file("tiny/timeseries.csv")));
  int lines = 0;
  for (std::string l; std::getline(rows, l);) ++lines;
  EXPECT_EQ(lines, 1 + 21);  // header, step 0, then every step
}

// Issue 12, damaged run directories: run-state fields that are not numbers, or negative counts
// that would cut the logs back, are refused on --resume and nothing changes.
TEST(RunCli, DamagedCheckpointStateIsRefusedAndChangesNothing) {
  ScratchDir dir("run_damaged_state");
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\nthreads = 1\n";
  ASSERT_EQ(run(dir.file("s.ini") + " -o " + dir.file("out") + " --set stop.t_tilde=2", dir).status, 0);
  const std::string ckpt = dir.file("out/checkpoint.h5");
  const froth::Froth good = froth::read_snapshot(ckpt);
  // The model time and step size are recorded exactly (%.17g of t = 2 / (D sigma) = 10).
  EXPECT_EQ(good.meta.at("run.dt"), "0.01");
  EXPECT_EQ(std::stod(good.meta.at("run.t")), good.time);
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"run.step", "abc"}, {"run.wall_s", "nan"}, {"run.wall_s", "x"}, {"run.events", "-1"},
           {"run.rows", "-3"}, {"run.step", "12abc"}, {"run.t", "-1"}, {"run.dt", "0"}, {"run.dt", "inf"},
           {"run.cpu_s", "-2"}, {"run.cpu_s", "nan"}}) {
    froth::Froth bad = good;
    bad.meta[key] = value;
    fs::remove(ckpt);
    froth::write_snapshot(bad, ckpt);
    const std::string series = slurp(dir.file("out/timeseries.csv")), events = slurp(dir.file("out/events.csv"));
    const std::string before = slurp(ckpt);
    const Result r = run("--resume " + dir.file("out") + " --set stop.t_tilde=4", dir);
    EXPECT_EQ(r.status, 2) << key << " = " << value << ": " << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_EQ(slurp(dir.file("out/timeseries.csv")), series);
    EXPECT_EQ(slurp(dir.file("out/events.csv")), events);
    EXPECT_EQ(slurp(ckpt), before);
  }
  // A damaged froth in the checkpoint: two next pointers swapped, a negative amount of gas.
  for (int which = 0; which < 2; ++which) {
    froth::Froth bad = good;
    if (which == 0) std::swap(bad.he_next[0], bad.he_next[5]);
    else bad.gas[0] = -1.0;
    fs::remove(ckpt);
    froth::write_snapshot(bad, ckpt);
    const std::string series = slurp(dir.file("out/timeseries.csv")), before = slurp(ckpt);
    const Result r = run("--resume " + dir.file("out") + " --set stop.t_tilde=4", dir);
    EXPECT_EQ(r.status, 2) << which << ": " << r.err;
    EXPECT_NE(r.err.find("damaged checkpoint"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(dir.file("out/timeseries.csv")), series);
    EXPECT_EQ(slurp(ckpt), before);
  }
  // The CPU time so far is in the checkpoint, and a resumed run's summary counts on from it.
  const double cpu_before = std::stod(good.meta.at("run.cpu_s"));
  EXPECT_GT(cpu_before, 0.0);
  {
    fs::remove(ckpt);
    froth::write_snapshot(good, ckpt);
    ASSERT_EQ(run("--resume " + dir.file("out") + " --set stop.t_tilde=4", dir).status, 0);
    EXPECT_GT(summary_value(slurp(dir.file("out/summary.json")), "cpu_s"), cpu_before);
  }
}

// Issue 12, case 11: a write that the machine refuses (here a file size limit, which fails
// writes with EFBIG exactly where a full disk fails them with ENOSPC; scripts/tests/root/full_disk.sh
// does the same on a real 600 KiB file system) stops the run with status 3 and a message,
// the last good checkpoint byte for byte as it was and no temporary left; the run then
// resumes to the trajectory of a run that never stopped.
TEST(RunCli, RefusedWritesStopTheRunWithTheLastCheckpointIntact) {
  ScratchDir dir("run_full_disk");
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\nthreads = 1\n";
  ASSERT_EQ(run(dir.file("s.ini") + " -o " + dir.file("whole"), dir).status, 0);
  const auto whole = series_without_wall(dir.file("whole/timeseries.csv"));
  const std::string out = dir.file("cut");
  {
    // Interrupted after its first checkpoint (as RunCli.ResumeAfterInterruptOrKillIsBitIdentical).
    const pid_t pid = spawn({"run", dir.file("s.ini"), "-o", out}, dir.file("log.txt"));
    ASSERT_TRUE(wait_for(out + "/checkpoint.h5", pid));
    kill(pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 3) << slurp(dir.file("log.txt"));
  }
  const std::string checkpoint = slurp(out + "/checkpoint.h5");
  ASSERT_GT(checkpoint.size(), 60'000u);
  // 100 blocks of 512 bytes: room for the time series, not for a snapshot or checkpoint.
  const std::string cmd = "ulimit -f 100; " + std::string(FROTH_EXE) + " run --resume " + out + " > " + dir.file("o.txt") + " 2> " + dir.file("e.txt");
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
  EXPECT_EQ(WEXITSTATUS(raw), 3) << slurp(dir.file("e.txt"));
  EXPECT_NE(slurp(dir.file("e.txt")).find("File too large"), std::string::npos) << slurp(dir.file("e.txt"));
  EXPECT_EQ(slurp(out + "/checkpoint.h5"), checkpoint);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  const Result r = run("--resume " + out, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(series_without_wall(out + "/timeseries.csv"), whole);
}

// Found by fuzzing the scene parser: a key holding Boost's placeholder %canonical_option%
// made Boost.Program_options loop for ever formatting its "unknown option" message. Keys are
// now checked first (letters, digits, _.-); the scene is refused at once with the line named.
TEST(RunCli, SceneKeysThatLookLikeBoostPlaceholdersAreRefused) {
  ScratchDir dir("run_placeholder_key");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbu'%canonical_option%'bbles = 100\n";
  const std::string cmd = "timeout 60 " + std::string(FROTH_EXE) + " run " + dir.file("s.ini") +
                          " -o " + dir.file("out") + " 2> " + dir.file("e.txt");
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 2) << "124: it hung";
  EXPECT_NE(slurp(dir.file("e.txt")).find("line 2"), std::string::npos) << slurp(dir.file("e.txt"));
  EXPECT_FALSE(fs::exists(dir.file("out")));
  const Result r = run(std::string(FROTH_SOURCE_DIR) + "/data/scenes/demo.ini -o " + dir.file("o2") +
                           " --set 'froth.%canonical_option%=1'", dir);
  EXPECT_EQ(r.status, 2) << r.err;
}

namespace {

// A small ensemble scene: 80 bubbles coarsening to 40 at D = 1, a fraction of a second each.
const char* kEnsembleScene =
    "[froth]\nbubbles = 80\nseed = 5\n[model]\nD = 1\n[integrator]\nthreads = 1\n"
    "[stop]\nt_tilde = 0\nbubbles = 40\n[output]\ncheckpoint_steps = 1000\ncheckpoint_seconds = 0\n";

Result ensemble(const std::string& args, const ScratchDir& dir) { return command("ensemble", args, dir); }

}  // namespace

TEST(Ensemble, RunsEverySampleWithItsOwnRecordedSeed) {
  ScratchDir dir("ensemble_seeds");
  std::ofstream(dir.file("e.ini")) << kEnsembleScene;
  const Result r = ensemble(dir.file("e.ini") + " --samples 3 --jobs 2 -o " + dir.file("ens"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string json = slurp(dir.file("ens/ensemble.json"));
  EXPECT_NE(json.find("\"samples\": 3"), std::string::npos) << json;
  std::set<std::string> seeds;
  for (const char* s : {"sample_000", "sample_001", "sample_002"}) {
    const std::string scene = slurp(dir.file("ens/") + s + "/scene.ini");
    const size_t a = scene.find("seed = ");
    ASSERT_NE(a, std::string::npos);
    const std::string seed = scene.substr(a + 7, scene.find('\n', a) - a - 7);
    EXPECT_NE(json.find(seed), std::string::npos) << "seed " << seed << " of " << s << " is recorded";
    seeds.insert(seed);
    EXPECT_NE(slurp(dir.file("ens/") + s + "/summary.json").find("\"status\": \"finished\""), std::string::npos);
  }
  EXPECT_EQ(seeds.size(), 3u);
  // The analysis of the ensemble: every key with value, error and samples.
  {
    const std::string cmd = std::string(FROTH_EXE) + " analyze --no-figures " + dir.file("ens") + " -o " +
                            dir.file("ana") + " > " + dir.file("a.txt") + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir.file("a.txt"));
    const nlohmann::json a = nlohmann::json::parse(slurp(dir.file("ana/analysis.json")));
    for (const char* key : {"growth_amplitude", "energy_ratio", "mu2", "dtheta5_exponent", "aboav_a"})
      for (const char* part : {"value", "error", "samples"}) EXPECT_TRUE(a.at(key).contains(part)) << key << " in " << a;
    for (const char* key : {"p", "t2_fraction", "dtheta_scaled", "window"}) EXPECT_TRUE(a.at(key).is_object()) << key;
    EXPECT_TRUE(a.contains("t1_t2_ratio"));
    EXPECT_EQ(a.at("samples"), 3);
    EXPECT_EQ(a.at("model").at("D"), 1.0);  // the scene's
    EXPECT_TRUE(fs::exists(dir.file("ana/bins.csv")));
    EXPECT_TRUE(fs::exists(dir.file("ana/classes.csv")));
    const std::string bad = std::string(FROTH_EXE) + " analyze " + dir.file("nothing") + " -o " +
                            dir.file("ana2") + " > /dev/null 2>&1";
    const int raw = std::system(bad.c_str());
    EXPECT_EQ(WEXITSTATUS(raw), 2);
    EXPECT_FALSE(fs::exists(dir.file("ana2")));
    // An earlier analysis is not written over without --force; with it, it is.
    const std::string first = slurp(dir.file("ana/analysis.json"));
    const std::string again = std::string(FROTH_EXE) + " analyze --no-figures " + dir.file("ens") + " -o " +
                              dir.file("ana") + " --from 0.5 > " + dir.file("b.txt") + " 2>&1";
    EXPECT_EQ(WEXITSTATUS(std::system(again.c_str())), 2);
    EXPECT_NE(slurp(dir.file("b.txt")).find("--force"), std::string::npos) << slurp(dir.file("b.txt"));
    EXPECT_EQ(slurp(dir.file("ana/analysis.json")), first);
    EXPECT_EQ(WEXITSTATUS(std::system((again + " --force").c_str())), 0) << slurp(dir.file("b.txt"));
    EXPECT_NE(slurp(dir.file("ana/analysis.json")), first);
    // A window outside the data is refused, saying where the rows are.
    const std::string outside = std::string(FROTH_EXE) + " analyze --no-figures " + dir.file("ens") + " -o " +
                                dir.file("ana3") + " --from 1e6 --to 1e7 > " + dir.file("c.txt") + " 2>&1";
    EXPECT_EQ(WEXITSTATUS(std::system(outside.c_str())), 2);
    EXPECT_NE(slurp(dir.file("c.txt")).find("the rows span t~ 0 to"), std::string::npos) << slurp(dir.file("c.txt"));
    EXPECT_FALSE(fs::exists(dir.file("ana3")));
  }
  // Bad requests change nothing.
  EXPECT_EQ(ensemble(dir.file("e.ini") + " --samples 0 -o " + dir.file("x"), dir).status, 2);
  EXPECT_FALSE(fs::exists(dir.file("x")));
  std::ofstream(dir.file("other.ini")) << kEnsembleScene << "[model]\nGamma = 0.7\n";
  const std::string before = slurp(dir.file("ens/ensemble.json"));
  const Result other = ensemble(dir.file("other.ini") + " --samples 3 -o " + dir.file("ens"), dir);
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("another scene"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("model.Gamma (0.5 there, 0.7 here)"), std::string::npos) << other.err;
  EXPECT_EQ(slurp(dir.file("ens/ensemble.json")), before);
}

TEST(Ensemble, AnInterruptedEnsembleContinuesWithoutRedoingFinishedSamples) {
  ScratchDir dir("ensemble_resume");
  std::ofstream(dir.file("e.ini")) << kEnsembleScene;
  ASSERT_EQ(ensemble(dir.file("e.ini") + " --samples 3 -o " + dir.file("whole"), dir).status, 0);
  // The same ensemble, one sample at a time, interrupted once its first sample has finished.
  const std::string out = dir.file("cut");
  const pid_t pid = spawn({"ensemble", dir.file("e.ini"), "--samples", "3", "-o", out}, dir.file("log.txt"));
  bool first_done = false;
  for (int i = 0; i < 3000 && !first_done; ++i) {
    first_done = slurp(out + "/sample_000/summary.json").find("finished") != std::string::npos &&
                 fs::exists(out + "/sample_001/checkpoint.h5");
    if (!first_done) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(first_done) << slurp(dir.file("log.txt"));
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st)) << slurp(dir.file("log.txt"));
  if (WEXITSTATUS(st) == 0) GTEST_SKIP() << "the ensemble finished before the signal arrived";
  ASSERT_EQ(WEXITSTATUS(st), 3) << slurp(dir.file("log.txt"));
  const std::string final0 = slurp(out + "/sample_000/final.h5");
  const auto mtime0 = fs::last_write_time(out + "/sample_000/final.h5");
  const std::string log0 = slurp(out + "/sample_000.log");
  const Result r = ensemble(dir.file("e.ini") + " --samples 3 -o " + out, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // The finished sample was not run again; the others equal the uninterrupted ensemble's.
  EXPECT_EQ(slurp(out + "/sample_000/final.h5"), final0);
  EXPECT_EQ(fs::last_write_time(out + "/sample_000/final.h5"), mtime0);
  EXPECT_EQ(slurp(out + "/sample_000.log"), log0);
  for (const char* s : {"sample_000", "sample_001", "sample_002"}) {
    EXPECT_EQ(slurp(out + "/" + s + "/final.h5"), slurp(dir.file("whole/") + s + "/final.h5")) << s;
    EXPECT_EQ(slurp(out + "/" + s + "/events.csv"), slurp(dir.file("whole/") + s + "/events.csv")) << s;
  }
}

// --emit slurm: the script is an array of the unfinished samples, each task running
// `--sample K`, which runs that one sample exactly as the local ensemble does. (The script on a
// real Slurm, with a requeued task: scripts/tests/root/test_slurm.sh.)
TEST(Ensemble, TheSlurmScriptRunsTheUnfinishedSamplesOneTaskEach) {
  ScratchDir dir("ensemble_slurm");
  std::ofstream(dir.file("e.ini")) << kEnsembleScene;
  const std::string ens = dir.file("ens");
  Result r = ensemble(dir.file("e.ini") + " --samples 4 -o " + ens +
                          " --emit slurm --time 1:00:00 --partition short --mem 2G", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::string script = slurp(ens + "/ensemble.sbatch");
  for (const char* line : {"#!/bin/bash\n", "#SBATCH --array=0-3\n", "#SBATCH --time=1:00:00\n",
                           "#SBATCH --partition=short\n", "#SBATCH --mem=2G\n", "#SBATCH --cpus-per-task=1\n",
                           "#SBATCH --requeue\n", "#SBATCH --signal=B:TERM@120\n", "/slurm/sample_%3a.out\n",
                           " --sample \"$SLURM_ARRAY_TASK_ID\"\n"})
    EXPECT_NE(script.find(line), std::string::npos) << line << " in\n" << script;
  EXPECT_TRUE(fs::is_directory(ens + "/slurm"));
  EXPECT_FALSE(fs::exists(ens + "/sample_000")) << "--emit runs nothing";

  // What a task runs: one sample, the others untouched.
  r = ensemble(ens + "/scene.ini --samples 4 -o " + ens + " --sample 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(ens + "/sample_002/summary.json").find("\"status\": \"finished\""), std::string::npos);
  EXPECT_FALSE(fs::exists(ens + "/sample_000"));
  r = ensemble(ens + "/scene.ini --samples 4 -o " + ens + " --sample 0", dir);
  ASSERT_EQ(r.status, 0) << r.err;

  // Emitted again, the array holds only what is left; the samples equal a local ensemble's.
  r = ensemble(dir.file("e.ini") + " --samples 4 -o " + ens + " --emit slurm", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  script = slurp(ens + "/ensemble.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=1,3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --mem=1G\n"), std::string::npos) << script;
  ASSERT_EQ(ensemble(dir.file("e.ini") + " --samples 4 --jobs 2 -o " + dir.file("local"), dir).status, 0);
  for (const char* s : {"sample_000", "sample_002"})
    EXPECT_EQ(slurp(ens + "/" + s + "/final.h5"), slurp(dir.file("local/") + s + "/final.h5")) << s;

  // Bad requests: exit 2, nothing changed.
  const std::string before = slurp(ens + "/ensemble.sbatch");
  for (const std::string bad : {" --emit pbs", " --emit slurm --time '1:00;rm -rf /'", " --time 1:00",
                                " --sample 4", " --sample -1", " --emit slurm --sample 1"})
    EXPECT_EQ(ensemble(dir.file("e.ini") + " --samples 4 -o " + ens + bad, dir).status, 2) << bad;
  EXPECT_EQ(ensemble(dir.file("e.ini") + " --samples 4 -o " + dir.file("none") + " --sample 1", dir).status, 2);
  EXPECT_FALSE(fs::exists(dir.file("none")));
  EXPECT_EQ(slurp(ens + "/ensemble.sbatch"), before);
}

namespace {

// The rows of a CSV table (events.csv, the bench tables), split into cells, header dropped.
std::vector<std::vector<std::string>> csv_rows(const std::string& csv) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    std::string c;
    while (std::getline(l, c, ',')) cells.push_back(c);
    out.push_back(cells);
  }
  return out;
}

// Expects two event logs to hold the same processes on the same bubbles, each within `dt`
// in time; returns the largest time difference.
double expect_same_events(const std::string& a_csv, const std::string& b_csv, double dt) {
  const auto a = csv_rows(a_csv), b = csv_rows(b_csv);
  EXPECT_GE(a.size(), 5u);
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_EQ(a[i][3], b[i][3]) << "event " << i << " kind";
    EXPECT_EQ(a[i][6], b[i][6]) << "event " << i << " bubbles";
    const double d = std::fabs(std::stod(a[i][1]) - std::stod(b[i][1]));
    EXPECT_LE(d, dt) << "event " << i << " time";
    worst = std::max(worst, d);
  }
  return worst;
}

// A run with topological processes for comparing integrators: 200 bubbles at D = 1 to t~ = 120.
constexpr const char* kEventScene =
    "[froth]\nbubbles = 200\nseed = 4\n[model]\nD = 1\n[integrator]\nthreads = 1\n"
    "[stop]\nt_tilde = 120\nbubbles = 0\n[output]\nvalidate_steps = 100\n";

}  // namespace

// Heun at the paper's step against forward Euler at a tenth of it, on a run with topological
// processes (200 bubbles, D = 1, to t~ = 120: two T2s and two T1s, then a T1 and a T2 at
// t~ = 118): the same processes on the same bubbles, each within two steps of dt = 0.01 of
// Euler's time (a trigger is seen at a step's end, so an event time is known to a step).
TEST(Integrators, HeunMatchesEulerAtSmallStepsThroughProcesses) {
  ScratchDir dir("heun_events");
  std::ofstream(dir.file("h.ini")) << kEventScene;
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("heun") + " --set integrator.method=heun", dir).status, 0);
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("euler") + " --set integrator.dt=0.001", dir).status, 0);
  expect_same_events(slurp(dir.file("heun/events.csv")), slurp(dir.file("euler/events.csv")), 0.02);
  EXPECT_NE(slurp(dir.file("heun/summary.json")).find("\"status\": \"finished\""), std::string::npos);
  // An unknown method names the key.
  const Result bad = run(dir.file("h.ini") + " -o " + dir.file("bad") + " --set integrator.method=rk9", dir);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("integrator.method"), std::string::npos) << bad.err;
  const Result level = run(dir.file("h.ini") + " -o " + dir.file("bad2") + " --set model.curvature=bent", dir);
  EXPECT_EQ(level.status, 2);
  EXPECT_NE(level.err.find("model.curvature"), std::string::npos) << level.err;
  // Straight films: a run whose snapshots hold only kappa = 0.
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("straight") +
                    " --set model.curvature=straight --set stop.t_tilde=20",
                dir).status, 0);
  for (double k : froth::read_snapshot(dir.file("straight/final.h5")).kappa) ASSERT_EQ(k, 0.0);
}

// The adaptive method at its default tolerances against forward Euler at a tenth of the
// paper's step, on the run of HeunMatchesEulerAtSmallStepsThroughProcesses: the same
// processes on the same bubbles, each within 0.5 of Euler's time (a trigger is seen at the
// end of the step that crosses it, and the adaptive steps there are up to about 0.3 long;
// measured: within 0.1), in far fewer steps.
TEST(Integrators, AdaptiveMatchesEulerAtSmallStepsThroughProcesses) {
  ScratchDir dir("adaptive_events");
  std::ofstream(dir.file("h.ini")) << kEventScene;
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("adaptive") + " --set integrator.method=adaptive", dir).status, 0);
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("euler") + " --set integrator.dt=0.001", dir).status, 0);
  const double worst =
      expect_same_events(slurp(dir.file("adaptive/events.csv")), slurp(dir.file("euler/events.csv")), 0.5);
  std::printf("largest event time difference %.3g\n", worst);
  const std::string summary = slurp(dir.file("adaptive/summary.json"));
  EXPECT_NE(summary.find("\"status\": \"finished\""), std::string::npos);
  EXPECT_EQ(summary_value(summary, "t_tilde"), 120.0) << "the last step lands on the end time";
  const auto steps = [](const std::string& s) {
    const size_t k = s.find("\"step\": ");
    return std::stoll(s.substr(k + 8));
  };
  EXPECT_LT(steps(summary), steps(slurp(dir.file("euler/summary.json"))) / 20);
  // Bad settings name their key and change nothing.
  for (const char* bad : {"integrator.rtol=-1", "integrator.atol=0", "integrator.max_shrink=1",
                          "integrator.atol_kappa=nan", "integrator.dt_max=-2"}) {
    const Result r = run(dir.file("h.ini") + " -o " + dir.file("bad") + " --set integrator.method=adaptive --set " + bad, dir);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find('='))), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("bad"))) << bad;
  }
}

// Multirate at five times the paper's step against forward Euler at a tenth of it, on the run
// of HeunMatchesEulerAtSmallStepsThroughProcesses: the same processes on the same bubbles,
// each within 0.5 of Euler's time (measured: within 0.39, the T2 at t~ = 101; forward Euler
// at the same step is within 0.05: the stiff parts' linearly implicit steps and the slow
// vertices' interpolation near a collapsing bubble cost accuracy that a step of 0.05 does
// not need), in a twentieth of the steps or fewer. Then the stability edge: forward Euler at
// 0.1 breaks down on this froth (a needle bubble's walls: curvature beyond a semicircle) and
// stops with failure.h5 and no final.h5; multirate runs it to the end at 0.5.
TEST(Integrators, MultirateMatchesEulerAtSmallStepsThroughProcesses) {
  ScratchDir dir("multirate_events");
  std::ofstream(dir.file("h.ini")) << kEventScene;
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("mr") + " --set integrator.method=multirate --set integrator.dt=0.05", dir).status, 0);
  ASSERT_EQ(run(dir.file("h.ini") + " -o " + dir.file("euler") + " --set integrator.dt=0.001", dir).status, 0);
  const double worst = expect_same_events(slurp(dir.file("mr/events.csv")), slurp(dir.file("euler/events.csv")), 0.5);
  std::printf("largest event time difference %.3g\n", worst);
  const std::string summary = slurp(dir.file("mr/summary.json"));
  EXPECT_NE(summary.find("\"status\": \"finished\""), std::string::npos);
  EXPECT_EQ(summary_value(summary, "t_tilde"), 120.0) << "the last step lands on the end time";
  const auto steps = [](const std::string& s) { return std::stoll(s.substr(s.find("\"step\": ") + 8)); };
  EXPECT_LT(steps(summary), steps(slurp(dir.file("euler/summary.json"))) / 20);
  // The edge.
  const Result euler = run(dir.file("h.ini") + " -o " + dir.file("e01") + " --set integrator.dt=0.1", dir);
  EXPECT_EQ(euler.status, 1);
  EXPECT_NE(euler.err.find("numerical failure"), std::string::npos) << euler.err;
  EXPECT_TRUE(fs::exists(dir.file("e01/failure.h5")));
  EXPECT_FALSE(fs::exists(dir.file("e01/final.h5")));
  const Result mr = run(dir.file("h.ini") + " -o " + dir.file("mr05") + " --set integrator.method=multirate --set integrator.dt=0.5", dir);
  EXPECT_EQ(mr.status, 0) << mr.err;
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("mr05/final.h5"))).valid());
  // The equilibrated level runs with multirate at 0.5 too; it contradicts Gamma = 0 and the
  // methods with stages.
  const Result eq = run(dir.file("h.ini") + " -o " + dir.file("eq") +
                            " --set integrator.method=multirate --set integrator.dt=0.5 --set model.curvature=equilibrated",
                        dir);
  EXPECT_EQ(eq.status, 0) << eq.err;
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("eq/final.h5"))).valid());
  for (const char* bad : {"model.Gamma=0", "integrator.method=heun", "integrator.method=adaptive"}) {
    const Result r = run(dir.file("h.ini") + " -o " + dir.file("bad") + " --set model.curvature=equilibrated --set " + bad, dir);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("model.curvature"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("bad"))) << bad;
  }
  // Bad settings name their key and change nothing.
  for (const char* bad : {"integrator.fast_factor=0", "integrator.substep=2", "integrator.substep=-1",
                          "integrator.fast_factor=inf"}) {
    const Result r = run(dir.file("h.ini") + " -o " + dir.file("bad") + " --set integrator.method=multirate --set " + bad, dir);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find('='))), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("bad"))) << bad;
  }
}

TEST(RunCli, AStepThatEndsARoundOffShortOfTheEndLandsOnIt) {
  // 100 steps of 0.1 add up to 9.99999999999998, not 10: the step before the end must land
  // on it (within a hair of dt), not leave a last step of 2e-14 that no method can take (it
  // was refused as a numerical failure).
  ScratchDir dir("land");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 2\nlloyd = 5\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\ndt = 0.1\n"
                                      "[stop]\nt_tilde = 2\n[output]\nseries_per_decade = 1\nseries_first = 2\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  EXPECT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
  EXPECT_EQ(summary.at("step"), 100) << summary;
  EXPECT_EQ(summary.at("t_tilde").get<double>(), 2.0) << summary;
}

TEST(RunCli, AMicroscopicRunCountsItsBlocksAndHeldFilmsAndAnalyzeChecksItsLog) {
  // demo_ensemble under model.t1 = microscopic (multirate at 0.2) to t~ = 1500: blocked T1s
  // are logged and counted, the films held at a row are in timeseries.csv (held_films), and
  // froth analyze gives the blocked rate, blocks per film and held films per bubble. It checks
  // the rule from the log: the same log with one T1 marked macroscopic fails (exit 1).
  ScratchDir dir("microscopic");
  const std::string scene = std::string(FROTH_SOURCE_DIR) + "/data/scenes/demo_ensemble.ini";
  const Result r = run(scene + " -o " + dir.file("out") + " --set model.t1=microscopic --set integrator.method=multirate"
                       " --set integrator.dt=0.2 --set stop.t_tilde=1500 --set stop.bubbles=0", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const froth::cli::CsvTable series = froth::cli::CsvTable::read(dir.file("out/timeseries.csv"), true);
  const size_t held = std::find(series.header.begin(), series.header.end(), "held_films") - series.header.begin();
  ASSERT_LT(held, series.header.size());
  int rows_held = 0;
  for (const auto& row : series.rows) rows_held += std::stoi(row[held]) > 0;
  EXPECT_GT(rows_held, 0);
  const std::string log = slurp(dir.file("out/events.csv"));
  EXPECT_NE(log.find(",T1_blocked,"), std::string::npos);
  ASSERT_EQ(command("analyze", dir.file("out") + " --from 0 --to 1500 --no-figures -o " + dir.file("an"), dir).status, 0);
  const nlohmann::json a = nlohmann::json::parse(slurp(dir.file("an/analysis.json")));
  const nlohmann::json& rate = a.at("t1_rate");
  EXPECT_EQ(rate.at("macroscopic").at("value").get<double>(), 0.0);
  EXPECT_GT(rate.at("blocked").at("value").get<double>(), 0.0);
  // Blocks per film: the blocked T1s over the films they blocked, each named by its two
  // bubbles (the first two of the row), as counted here from the log.
  int blocks = 0;
  std::set<std::pair<std::string, std::string>> films;
  for (const std::string& row : froth::cli::split(log, '\n')) {
    const std::vector<std::string> c = froth::cli::split(row, ',');
    if (c.size() < 7 || c[3] != "T1_blocked") continue;
    const std::vector<std::string> b = froth::cli::split(c[6], ';');
    ++blocks;
    films.insert({std::min(b[0], b[1], [](auto& x, auto& y) { return std::stoll(x) < std::stoll(y); }),
                  std::max(b[0], b[1], [](auto& x, auto& y) { return std::stoll(x) < std::stoll(y); })});
  }
  ASSERT_GT(films.size(), 0u);
  EXPECT_NEAR(rate.at("blocks_per_film").at("value").get<double>(), static_cast<double>(blocks) / static_cast<double>(films.size()), 1e-12);
  EXPECT_GT(rate.at("held_per_bubble").at("value").get<double>(), 0.0);
  // One microscopic T1 row marked macroscopic: the rule is broken in the log.
  std::string forged = log;
  size_t at = forged.find(",T1,");
  ASSERT_NE(at, std::string::npos);
  const size_t end_of_row = forged.find('\n', at);
  const size_t flag = forged.rfind(",0,,", end_of_row);
  ASSERT_TRUE(flag != std::string::npos && flag > at) << forged.substr(at, end_of_row - at);
  forged.replace(flag, 4, ",1,,");
  std::ofstream(dir.file("out/events.csv")) << forged;
  const Result bad = command("analyze", dir.file("out") + " --from 0 --to 1500 --no-figures -o " + dir.file("an2"), dir);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("runs with model.t1 = microscopic and its log has a macroscopic T1"), std::string::npos)
      << bad.err;
}

TEST(RunCli, ATriangleWhoseWallsTouchEveryTimeItsStepIsTakenAgainIsPinchedOff) {
  // 200 fresh random bubbles of mean area 10 at D = 1, rc = 0.005, dt = 0.01: at step 1933 a
  // triangle of area 0.002 (its pressure far above its neighbours') has two walls that touch
  // after the step; flattened and stepped again, they bulge back and touch again. The run
  // looped there for ever (the count of contacts without a step started again after every
  // clean screen of the state taken back), then stopped after 1000 contacts; now the
  // triangle is pinched off at the 24th contact in a row (kContactsBeforePinch), as its T2,
  // on the froth before the step, and the run goes on to its end.
  ScratchDir dir("contact_loop");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 200\nmean-area = 10\nseed = 2\n[model]\nD = 1\nrc = 0.005\n"
                                      "[integrator]\nthreads = 1\ndt = 0.01\n[stop]\nt_tilde = 20\nbubbles = 0\n"
                                      "[output]\nvalidate_steps = 1\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  int flattens = 0, pinched = 0;
  for (const std::string& row : froth::cli::split(slurp(dir.file("out/events.csv")), '\n')) {
    const std::vector<std::string> c = froth::cli::split(row, ',');
    if (c.size() < 7 || c[0] != "1932") continue;
    flattens += c[3] == "flatten";
    pinched += c[3] == "T2" && c[4] == "3";
  }
  EXPECT_EQ(flattens, froth::kContactsBeforePinch - 1);
  EXPECT_EQ(pinched, 1);
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("out/final.h5"))).valid());
}

TEST(RunCli, AMultirateSlowStepFollowsAFrothOfSmallBubbles) {
  // 200 fresh random bubbles of mean area 10 (the froth of the test above) coarsened to t~ =
  // 20 by multirate at dt = 1 and dt_area = 1000: the slow step is dt sqrt(<A> / dt_area),
  // 0.1 at the first step, growing with <A> as bubbles vanish. Measured on this seed: forward
  // Euler at 0.01 ends with 104 bubbles, multirate at a fixed 0.05 and 0.1 with 104, at 0.2
  // with 109, and at the fixed 1 the slow step was before (dt_area only raised it) with 187.
  // So no step is longer than the slow step at the end's <A> (to rounding), and N is within 3
  // of Euler's: nearer than the 5 that a step of 0.2 is off by.
  ScratchDir dir("small_bubbles");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 200\nmean-area = 10\nseed = 2\n[model]\nD = 1\nrc = 0.005\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\ndt = 1\ndt_area = 1000\n"
                                      "trigger_wait = 1\n[stop]\nt_tilde = 20\nbubbles = 0\n[output]\nvalidate_steps = 1\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const froth::cli::RunSummary s = *froth::cli::read_summary(dir.file("out"));
  EXPECT_EQ(s.reason, "reached the end time");
  EXPECT_LE(s.dt_max, std::sqrt(s.mean_area / 1000.0) * (1.0 + 1e-9));
  EXPECT_NEAR(static_cast<double>(s.bubbles), 104.0, 3.0);
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("out/final.h5"))).valid());
}

TEST(RunCli, AMultirateStepShrinksSmallBubblesAsForwardEulerDoes) {
  // tests/data/coarsened_1186.h5: 2500 random bubbles of mean area 1000 (seed 11) coarsened
  // by multirate (dt 1, dt_area 1000, trigger_wait) to t~ = 1500, 1186 bubbles of mean area
  // 2108, where the slow step is 1.45. From it, forward Euler at the paper's step and that
  // multirate run 100 t~; every 0.5 t~ the bubbles between 1 and 16 ell^2 are matched by id,
  // and the median of multirate's area over Euler's is taken per band of area / ell^2 (Euler
  // at 0.01 is within 0.02% of Euler at 0.002 in every band, measured on the ensemble bench's
  // froths at t~ = 2000). Before, a film between a stiff bubble and a small one left out of
  // the implicit curvature system relaxed toward a Laplace value that drifted with the small
  // bubble's pressure at fixed curvatures but did not answer the film's own change, and a
  // watched film's substeps were slowed by its large neighbour's breathing rate, though that
  // neighbour's pressure does not change in the substeps. The medians were -10.6%, -4.1%,
  // -3.2% and -1.6% in the bands 1-2, 2-4, 4-8 and 8-16 ell^2 (on the bench's froths of t~ =
  // 2000 the small bubbles were too large instead, and the share of triangles among the T2s
  // was 0.0032 above the model's limit: docs/methods.md). Now +3.9%, +0.46%, +0.16% and
  // 0.01%. The bounds, 6%, 1.5%, 1% and 0.5%, lie between: the old errors are 1.8-3.2 times
  // them, the new at most 0.65 times.
  ScratchDir dir("small_bubbles_shrink");
  const std::string start = std::string(FROTH_SOURCE_DIR) + "/tests/data/coarsened_1186.h5";
  auto scene = [&](const std::string& name, const std::string& integrator) {
    std::ofstream(dir.file(name + ".ini")) << "[froth]\ninput = " << start << "\n[integrator]\nthreads = 1\n" << integrator
                                           << "[stop]\nt_tilde = 100\nbubbles = 0\n[output]\nseries_interval = 1000\n"
                                           << "snapshot_every = 0.5\n";
    const Result r = run(dir.file(name + ".ini") + " -o " + dir.file(name), dir);
    ASSERT_EQ(r.status, 0) << r.err;
  };
  scene("euler", "method = euler\ndt = 0.01\n");
  scene("multirate", "method = multirate\ndt = 1\ndt_area = 1000\ntrigger_wait = 1\n");
  const std::vector<double> bands = {1, 2, 4, 8, 16};
  std::vector<std::vector<double>> ratio(bands.size() - 1);
  for (const auto& entry : std::filesystem::directory_iterator(dir.file("euler/snapshots"))) {
    const froth::Froth a = froth::read_snapshot(entry.path().string());
    const froth::Froth b = froth::read_snapshot(dir.file("multirate/snapshots/" + entry.path().filename().string()));
    const double ell2 = froth::vanishing_area(0.01, a.box.area(), a.num_bubbles());
    std::map<int64_t, double> area_b;
    for (int32_t k = 0; k < b.num_bubbles(); ++k) area_b[b.bubble_id[k]] = froth::bubble_area(b, k);
    for (int32_t k = 0; k < a.num_bubbles(); ++k) {
      const double A = froth::bubble_area(a, k), x = A / ell2;
      const auto it = area_b.find(a.bubble_id[k]);
      if (it == area_b.end() || x < bands.front() || x >= bands.back()) continue;
      const size_t i = static_cast<size_t>(std::upper_bound(bands.begin(), bands.end(), x) - bands.begin()) - 1;
      ratio[i].push_back(it->second / A);
    }
  }
  for (size_t i = 0; i + 1 < bands.size(); ++i) {
    std::vector<double>& r = ratio[i];
    ASSERT_GT(r.size(), 10u) << "band " << bands[i];
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    const double median = r[r.size() / 2];
    std::printf("%g-%g ell^2: %zu bubble-rows, multirate / euler median %.5f\n", bands[i], bands[i + 1], r.size(), median);
    const double bound[] = {0.06, 0.015, 0.01, 0.005};
    EXPECT_NEAR(median, 1.0, bound[i]) << "band " << bands[i] << "-" << bands[i + 1] << " ell^2";
  }
}

TEST(RunCli, AMultirateStepThatEndsOnABubbleOfNoAreaIsTakenAgainShorter) {
  // tests/data/needle_triangle_gamma_0625.h5: the universality sweep's gamma = 1/16 point
  // (data/scenes/universality_2000.ini, seed 1058491835432894) at t~ = 3907.2, 496 bubbles.
  // A needle triangle (two films of 21 between bubbles of 11000 and 15000, its area some 100)
  // at multirate's 0.2: one slow step bulged its long walls into it past its whole area (-18),
  // and the run stopped there with "bubbles with non-positive area" (13 steps from here). A
  // method that chooses its steps now takes such a step back and again at a quarter of its
  // length, as it does after contacts that keep coming back; the run goes on, valid.
  ScratchDir dir("needle_gamma");
  const std::string start = std::string(FROTH_SOURCE_DIR) + "/tests/data/needle_triangle_gamma_0625.h5";
  std::ofstream(dir.file("s.ini")) << "[froth]\ninput = " << start << "\n[model]\ngamma = 0.0625\n"
                                   << "[integrator]\nmethod = multirate\ndt = 0.2\nthreads = 1\n"
                                   << "[stop]\nt_tilde = 1\nbubbles = 0\n[output]\nvalidate_steps = 1\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
  EXPECT_EQ(summary.at("t_tilde").get<double>(), 1.0) << summary;
  // Some step was shorter than the others: the one taken again.
  EXPECT_LT(summary.at("dt_min").get<double>(), 0.2 * 0.26) << summary;
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("out/final.h5"))).valid());
}

TEST(RunCli, AContactThatComesBackUnderALongStepIsSteppedPastShorter) {
  // tests/data/contact_loop_pe10.h5: the froth a sheared run of the Pe = 10 study stopped on
  // (821 bubbles, multirate at 0.2, t~ = 1728): two long films at a 34-degree corner of a
  // stretched bubble, beside a film just made by a T1, leave their vertex out of order after
  // every slow step of 0.2, however often they are flattened (their curvatures are 1e-303 in
  // the file: 1000 flattenings). A method with variable steps now retakes such a step at a
  // quarter of its length after 8 contacts in a row (and a quarter again after 8 more);
  // forward Euler at 0.01 and multirate at 0.05 run through this state too. Before, the run
  // stopped there after 1000 contacts.
  ScratchDir dir("contact_loop_pe10");
  const std::string start = std::string(FROTH_SOURCE_DIR) + "/tests/data/contact_loop_pe10.h5";
  std::ofstream(dir.file("s.ini"))
      << "[froth]\ninput = " << start << "\n[model]\nD = 0.2\n"
      << "[integrator]\nthreads = 1\nmethod = multirate\ndt = 0.2\n"
      << "[shear]\npe = 10\n[stop]\nt_tilde = 4\nbubbles = 0\n"
      << "[output]\nseries_first = 100\nvalidate_steps = 1\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string events = slurp(dir.file("out/events.csv"));
  EXPECT_NE(events.find("flatten"), std::string::npos);  // the contact is met, and stepped past
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
  EXPECT_EQ(summary.at("t_tilde").get<double>(), 4.0) << summary;
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("out/final.h5"))).valid());
}

TEST(RunCli, ATriangleWhoseFilmsTouchAgainAndAgainIsPinchedOff) {
  // tests/data/needle_triangle_microscopic.h5: demo_ensemble under model.t1 = microscopic
  // (Euler at 0.01) at t~ = 1198, 174 bubbles. Bubble 123, four-sided, has shrunk between two
  // blocked junctions into a ribbon 3.97 long and rc wide. When its area falls below ell^2 the
  // contact T1 at one end leaves a triangle of area 0.018 whose two long films meet at a
  // hairline angle: they touch, are flattened and bulge back at every step. The run stopped
  // there after 1000 contacts; now the triangle is pinched off after kContactsBeforePinch (24)
  // contacts in a row, as its T2 (T2_3), and the run goes on, valid at every step.
  ScratchDir dir("needle_triangle");
  const std::string start = std::string(FROTH_SOURCE_DIR) + "/tests/data/needle_triangle_microscopic.h5";
  std::ofstream(dir.file("s.ini")) << "[froth]\ninput = " << start << "\n[model]\nt1 = microscopic\n"
                                   << "[integrator]\nthreads = 1\n[stop]\nt_tilde = 2\nbubbles = 0\n"
                                   << "[output]\nseries_first = 100\nvalidate_steps = 1\n";
  const Result r = run(dir.file("s.ini") + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> rows = froth::cli::split(slurp(dir.file("out/events.csv")), '\n');
  int flattens = 0;
  bool pinched = false;
  for (const std::string& row : rows) {
    const std::vector<std::string> c = froth::cli::split(row, ',');
    if (c.size() < 7 || c[0] != "226") continue;
    if (c[3] == "flatten") ++flattens;
    if (c[3] == "T2" && c[4] == "3" && c[6].rfind("123;", 0) == 0) pinched = true;
  }
  EXPECT_EQ(flattens, froth::kContactsBeforePinch - 1);  // the 24th contact of the triangle is its T2
  EXPECT_TRUE(pinched) << slurp(dir.file("out/events.csv"));
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
  EXPECT_EQ(summary.at("t_tilde").get<double>(), 2.0) << summary;
  EXPECT_TRUE(froth::validate(froth::read_snapshot(dir.file("out/final.h5"))).valid());
}

TEST(RunCli, AShearedRunResumesBitIdentically) {
  // Coarsening under steady shear (MODEL.md §8), with T1s and T2s and the contact screen: the
  // strain and the box's tilt are in the checkpoint, so a run killed after a checkpoint and
  // resumed gives the same series (strain and stress included), events and final froth.
  ScratchDir dir("shear_resume");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 3\n[model]\nD = 1\n"
                                      "[integrator]\nthreads = 1\n[shear]\nrate = 0.003\n"
                                      "[stop]\nt_tilde = 0\nbubbles = 60\n"
                                      "[output]\ncheckpoint_steps = 5000\ncheckpoint_seconds = 0\n";
  const std::string log = kill_resume_and_compare(dir);
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 40);
  const froth::Froth f = froth::read_snapshot(dir.file("whole/final.h5"));
  EXPECT_GT(f.strain, 0.0);
  EXPECT_NEAR(f.strain, 0.003 * f.time, 1e-9);
  EXPECT_TRUE(f.box.is_reduced());
}

TEST(RunCli, AMultirateRunResumesBitIdentically) {
  // Its time is in the checkpoint (run.t) and its step is the scene's: a run killed after a
  // checkpoint and resumed gives the same series, events and final froth.
  ScratchDir dir("multirate_resume");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 3\n[model]\nD = 1\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\n"
                                      "[stop]\nt_tilde = 0\nbubbles = 60\n"
                                      "[output]\ncheckpoint_steps = 5000\ncheckpoint_seconds = 0\n";
  const std::string log = kill_resume_and_compare(dir);
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 40);
}

TEST(RunCli, AnAdaptiveRunResumesBitIdentically) {
  // Its time and next step are in the checkpoint (run.t, run.dt): a run killed after a
  // checkpoint and resumed gives the same series, events and final froth.
  ScratchDir dir("adaptive_resume");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 3\n[model]\nD = 1\n"
                                      "[integrator]\nthreads = 1\nmethod = adaptive\nrtol = 1e-5\natol = 1e-5\n"
                                      "[stop]\nt_tilde = 0\nbubbles = 60\n"
                                      "[output]\ncheckpoint_steps = 1000\ncheckpoint_seconds = 0\n";
  const std::string log = kill_resume_and_compare(dir);
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 40);
  // The summary gives the steps' range over the whole run, the resumed one as the whole one
  // (the range is in the checkpoint), not only the scene's first step.
  const nlohmann::json whole = nlohmann::json::parse(slurp(dir.file("whole/summary.json")));
  const nlohmann::json resumed = nlohmann::json::parse(slurp(dir.file("kill/summary.json")));
  EXPECT_EQ(whole.at("dt"), 0.01);
  EXPECT_GT(whole.at("dt_min").get<double>(), 0.0) << whole;
  EXPECT_GT(whole.at("dt_max").get<double>(), 10.0 * whole.at("dt_min").get<double>()) << whole;
  EXPECT_EQ(resumed.at("dt_min"), whole.at("dt_min"));
  EXPECT_EQ(resumed.at("dt_max"), whole.at("dt_max"));
}

TEST(RunCli, AFixedStepRunsSummaryGivesItsStepAsTheRange) {
  ScratchDir dir("summary_dt");
  std::ofstream(dir.file("s.ini")) << kScene << "[integrator]\nthreads = 1\n";
  ASSERT_EQ(run(dir.file("s.ini") + " --set stop.t_tilde=0.1 -o " + dir.file("out"), dir).status, 0);
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("out/summary.json")));
  EXPECT_EQ(summary.at("dt_min"), 0.01) << summary;
  EXPECT_EQ(summary.at("dt_max"), 0.01) << summary;
}

TEST(RunCli, SnapshotsAreNamedByTheirTTildeOnAListAnIntervalAndALogSchedule) {
  // output.snapshot_t_tilde (commas or spaces), output.snapshot_every and
  // output.snapshots_per_decade together: one snapshot per scheduled t~ (coinciding times
  // once), each named by its t~ so that the names sort in time, each carrying t~ beside t.
  ScratchDir dir("snapshot_schedule");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 2\nlloyd = 5\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\ndt = 0.1\n"
                                      "[stop]\nt_tilde = 2\nbubbles = 0\n"
                                      "[output]\nsnapshot_t_tilde = 0.3 1.5\nsnapshot_every = 0.5\n"
                                      "snapshots_per_decade = 2\nseries_first = 0.1\n";
  ASSERT_EQ(run(dir.file("s.ini") + " -o " + dir.file("out"), dir).status, 0);
  // list 0.3, 1.5; every 0.5, 1, 1.5, 2; per decade from 0.1: 0.1, 0.316..., 1
  const std::vector<double> expected = {0.1, 0.3, std::sqrt(0.1), 0.5, 1.0, 1.5, 2.0};
  const std::vector<std::string> names = snapshot_names(dir.file("out"));
  ASSERT_EQ(names.size(), expected.size());
  EXPECT_EQ(names.front(), "t0000000.10000.h5");
  EXPECT_EQ(names[2], "t0000000.31623.h5");
  EXPECT_EQ(names.back(), "t0000002.00000.h5");
  for (size_t k = 0; k < names.size(); ++k) {
    const froth::Froth f = froth::read_snapshot(dir.file("out/snapshots/" + names[k]));
    const double t_tilde = std::stod(f.meta.at("t_tilde"));
    EXPECT_NEAR(t_tilde, expected[k], 1e-12) << names[k];  // multirate lands its steps on outputs
    EXPECT_NEAR(t_tilde, f.time * 0.2, 1e-15) << names[k];  // t~ = t D sigma, D = 0.2
  }
  EXPECT_EQ(std::stod(froth::read_snapshot(dir.file("out/final.h5")).meta.at("t_tilde")), 2.0);
  // A schedule with no end, or of more snapshots than a run should write, is refused.
  for (const std::string& bad : {std::string(" --set stop.t_tilde=0 --set stop.bubbles=50"),
                                 std::string(" --set output.snapshot_every=1e-5")}) {
    const Result r = run(dir.file("s.ini") + bad + " -o " + dir.file("bad"), dir);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("output.snapshot_every"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("bad")));
  }
}

TEST(RunCli, AResumeWithANewSnapshotScheduleGoesOnFromTheCheckpoint) {
  // A run to t~ = 2.2 with snapshots at 1 and 3, resumed to t~ = 4 with snapshots every 0.5
  // instead: it keeps the snapshot at 1 and writes those of the new schedule after t~ 2.2
  // (2.5, 3, 3.5, 4), none before (the old schedule's index would have pointed into the new
  // list anywhere).
  ScratchDir dir("snapshot_resume");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 100\nseed = 2\nlloyd = 5\n"
                                      "[integrator]\nthreads = 1\nmethod = multirate\ndt = 0.1\n"
                                      "[stop]\nt_tilde = 2.2\nbubbles = 0\n"
                                      "[output]\nsnapshot_t_tilde = 1, 3\n";
  ASSERT_EQ(run(dir.file("s.ini") + " -o " + dir.file("out"), dir).status, 0);
  EXPECT_EQ(snapshot_names(dir.file("out")), std::vector<std::string>{"t0000001.00000.h5"});
  const Result r = run("--resume " + dir.file("out") + " --set stop.t_tilde=4 --set output.snapshot_t_tilde= "
                       "--set output.snapshot_every=0.5", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(snapshot_names(dir.file("out")),
            (std::vector<std::string>{"t0000001.00000.h5", "t0000002.50000.h5", "t0000003.00000.h5",
                                      "t0000003.50000.h5", "t0000004.00000.h5"}));
}

namespace {

Result bench(const std::string& args, const ScratchDir& dir) { return command("bench", args, dir); }

}  // namespace

TEST(BenchCli, PrecisionTablesEveryMethodAndRefusesAnIntervalWithProcesses) {
  // A relaxed 40-bubble froth to t~ = 0.4 (t = 2, no process): a row for the reference and
  // each of the 26 cases; forward Euler's position errors halve with dt (first order: ratios
  // 2 +- 0.2), Heun's quarter (4 +- 0.8), and a run's errors are finite where it is "ok".
  ScratchDir dir("bench_precision");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 40\nseed = 3\nlloyd = 8\n";
  const Result r = bench("precision " + dir.file("s.ini") + " -o " + dir.file("out") + " --t-tilde 0.4", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string table = slurp(dir.file("out/precision.csv"));
  EXPECT_EQ(table.substr(0, table.find('\n')), "method,level,setting,cpu_s,steps,position_error,area_error,events,status");
  std::map<std::string, std::vector<double>> pos;
  const auto rows = csv_rows(table);
  for (const auto& c : rows) {
    ASSERT_EQ(c.size(), 9u);
    if (c[8] == "ok") {
      EXPECT_TRUE(std::isfinite(std::stod(c[5])) && std::isfinite(std::stod(c[6]))) << c[0] << " " << c[2];
      if (c[1] == "dynamic") pos[c[0]].push_back(std::stod(c[5]));
    }
  }
  EXPECT_EQ(rows.size(), 27u);
  ASSERT_EQ(pos["euler"].size(), 4u);
  ASSERT_EQ(pos["heun"].size(), 4u);
  for (size_t k = 0; k + 1 < 4; ++k) {
    EXPECT_NEAR(pos["euler"][k] / pos["euler"][k + 1], 2.0, 0.2) << k;
    EXPECT_NEAR(pos["heun"][k] / pos["heun"][k + 1], 4.0, 0.8) << k;
  }
  // The froth of kEventScene has its first T2 at t~ = 25.2: an interval to 30 is refused,
  // nothing written.
  std::ofstream(dir.file("raw.ini")) << kEventScene;
  const Result bad = bench("precision " + dir.file("raw.ini") + " -o " + dir.file("raw") + " --t-tilde 30", dir);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("topological processes"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir.file("raw/precision.csv")));
  EXPECT_EQ(bench("stable " + dir.file("s.ini") + " -o " + dir.file("x"), dir).status, 2);
  EXPECT_EQ(bench("precision " + dir.file("s.ini") + " -o " + dir.file("y") + " --t-tilde -1", dir).status, 2);
}

TEST(BenchCli, TheStabilityMapFollowsRcForEulerAndNotForMultirate) {
  // Two fresh random froths of 40 bubbles (mean area 10, D = 1) to t~ = 20: forward Euler's
  // largest step is stability-bound by the shortest films, which a froth keeps near rc, so it
  // halves with rc (measured 0.02, 0.01, 0.005 at rc = 0.02, 0.01, 0.005; the grid is in
  // factors of 2, so the edge must be rc within a factor 2 at each); multirate runs them at
  // steps at least 16 times Euler's at every rc.
  ScratchDir dir("bench_stability");
  const Result r = bench("stability -o " + dir.file("out") + " --set froth.bubbles=40", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string table = slurp(dir.file("out/stability.csv"));
  EXPECT_EQ(table.substr(0, table.find('\n')), "method,rc,edge,first_failure,steps_at_edge");
  std::map<std::string, std::map<double, double>> edge;
  for (const auto& c : csv_rows(table)) {
    ASSERT_EQ(c.size(), 5u);
    edge[c[0]][std::stod(c[1])] = std::stod(c[2]);
  }
  ASSERT_EQ(edge["euler"].size(), 4u);
  for (double rc : {0.02, 0.01, 0.005}) {
    EXPECT_GE(edge["euler"][rc], 0.5 * rc) << rc;
    EXPECT_LE(edge["euler"][rc], 2.0 * rc) << rc;
    EXPECT_GE(edge["multirate"][rc], 16.0 * edge["euler"][rc]) << rc;
  }
}

TEST(BenchCli, TheEnsembleBenchComparesEveryCaseWithTheReferenceOnTheSameSeeds) {
  // Three samples of 60 random bubbles of mean area 50 at D = 1 to t~ = 40 (over ten T2s
  // each) for the reference euler 0.01 and the cases euler 0.005, multirate 0.1 and euler 0.5
  // (past Euler's stability edge: every sample fails). The table's means, errors and floors
  // are recomputed here from the samples' own summary.json to the digits the table prints (six
  // significant: 5e-6 relative), the cases ran the same seeds, and a second invocation runs
  // nothing again.
  ScratchDir dir("bench_ensemble");
  std::ofstream(dir.file("s.ini")) << "[froth]\nbubbles = 60\nmean-area = 50\nseed = 5\n[model]\nD = 1\n"
                                      "[stop]\nt_tilde = 40\nbubbles = 0\n[output]\ncheckpoint_seconds = 0\n";
  const std::string args = "ensemble " + dir.file("s.ini") + " -o " + dir.file("out") +
                           " --samples 3 --case euler:0.005 --case multirate:0.1 --case euler:0.5";
  const Result r = bench(args, dir);
  EXPECT_EQ(r.status, 1) << r.err;  // the failed case
  const std::string table = slurp(dir.file("out/ensemble.csv"));
  EXPECT_EQ(table.substr(0, table.find('\n')),
            "case,method,level,setting,samples,finished,cpu_s,cpu_se,observable,mean,se,error,error_se,floor,ratio,"
            "limit_error,limit_error_se,reference_limit_error,as_accurate,window");
  const auto rows = csv_rows(table);
  ASSERT_EQ(rows.size(), 4u * 15u);
  EXPECT_EQ(slurp(dir.file("out/euler_0.01/ensemble.json")), slurp(dir.file("out/multirate_0.1/ensemble.json")));
  // Per case directory and observable, the values of the three samples.
  auto samples = [&](const std::string& d, const std::string& obs) {
    std::vector<double> v;
    for (int k = 0; k < 3; ++k) {
      const std::string j = slurp(dir.file("out/" + d + "/sample_00" + std::to_string(k) + "/summary.json"));
      EXPECT_GT(summary_value(j, "cpu_s"), 0.0);
      const std::map<std::string, std::string> share = {
          {"t2_triangle_share", "t2_3"}, {"t2_4_share", "t2_4"}, {"t2_5_share", "t2_5"}};
      if (share.count(obs)) {
        const double t2 = summary_value(j, "t2_3") + summary_value(j, "t2_4") + summary_value(j, "t2_5") +
                          summary_value(j, "t2_other");
        EXPECT_GT(t2, 5.0);
        v.push_back(summary_value(j, share.at(obs)) / t2);
      } else if (obs[0] == 'p' || obs == "dtheta5") {
        // From the last row of the sample's structure.csv: p(n), |<Delta_theta_5>|.
        const auto s = csv_rows(slurp(dir.file("out/" + d + "/sample_00" + std::to_string(k) + "/structure.csv")));
        const std::string last = s.back()[0];
        double x = 0.0;
        for (const auto& row : s)
          if (row[0] == last && row[3] == (obs == "dtheta5" ? "5" : obs.substr(1)))
            x = obs == "dtheta5" ? std::fabs(std::stod(row[8])) : std::stod(row[5]);
        v.push_back(x);
      } else {
        v.push_back(summary_value(j, obs));
      }
    }
    return v;
  };
  auto mean = [](const std::vector<double>& x) { return (x[0] + x[1] + x[2]) / 3.0; };
  auto se = [&](const std::vector<double>& x) {
    const double m = mean(x);
    double q = 0.0;
    for (double v : x) q += (v - m) * (v - m);
    return std::sqrt(q / 2.0 / 3.0);
  };
  auto close = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)) + 5e-6 * std::fabs(b); };
  for (const auto& c : rows) {
    ASSERT_EQ(c.size(), 20u);  // as_accurate is empty without --converged
    EXPECT_EQ(c[18], "");
    EXPECT_EQ(c[19], "end");  // no --window: the samples' ends
    const std::string d = c[1] + "_" + c[3], obs = c[8];
    SCOPED_TRACE(d + " " + obs);
    if (c[3] == "0.5") {
      EXPECT_EQ(c[5], "0");
      EXPECT_EQ(c[14], "nan");
      continue;
    }
    EXPECT_EQ(c[5], "3");
    const std::vector<double> x = samples(d, obs), ref = samples("euler_0.01", obs);
    EXPECT_TRUE(close(std::stod(c[9]), mean(x)));
    EXPECT_TRUE(close(std::stod(c[10]), se(x)));
    EXPECT_TRUE(close(std::stod(c[13]), se(ref)));
    const std::vector<double> diff = {x[0] - ref[0], x[1] - ref[1], x[2] - ref[2]};
    EXPECT_TRUE(std::fabs(std::stod(c[11]) - mean(diff)) <= 1e-5 * se(ref)) << c[11] << " " << mean(diff);
    if (d == "euler_0.01") {
      EXPECT_EQ(c[11], "0");
    }
  }
  // Again: every sample is kept (none runs twice), the same table.
  const std::string before = slurp(dir.file("out/multirate_0.1/sample_001/summary.json"));
  EXPECT_EQ(bench(args, dir).status, 1);
  EXPECT_EQ(slurp(dir.file("out/multirate_0.1/sample_001/summary.json")), before);
  EXPECT_EQ(slurp(dir.file("out/ensemble.csv")), table);
  // --converged: the limit 2 x(0.005) - x(0.01) per seed (euler:0.005 is already a case, so
  // nothing runs), every case's error against it beside the reference's own, and the verdict.
  EXPECT_EQ(bench(args + " --converged", dir).status, 1);
  EXPECT_EQ(slurp(dir.file("out/multirate_0.1/sample_001/summary.json")), before);
  const auto conv = csv_rows(slurp(dir.file("out/ensemble.csv")));
  ASSERT_EQ(conv.size(), 4u * 15u);
  int judged = 0;
  for (const auto& c : conv) {
    if (c[8] != "bubbles" || c[3] == "0.5") continue;
    const std::string d = c[1] + "_" + c[3];
    const std::vector<double> x = samples(d, "bubbles"), r0 = samples("euler_0.01", "bubbles"),
                              h = samples("euler_0.005", "bubbles");
    double le = 0.0, re = 0.0;
    for (int k = 0; k < 3; ++k) {
      le += (x[k] - (2.0 * h[k] - r0[k])) / 3.0;
      re += (r0[k] - (2.0 * h[k] - r0[k])) / 3.0;
    }
    EXPECT_NEAR(std::stod(c[15]), le, 1e-5 * std::max(1.0, std::fabs(le))) << d;
    EXPECT_NEAR(std::stod(c[17]), re, 1e-5 * std::max(1.0, std::fabs(re))) << d;
    const double floor = std::stod(c[13]);
    ASSERT_EQ(c.size(), 20u);
    if (d == "multirate_0.1") {  // the reference and its half step make the limit: not judged
      EXPECT_EQ(c[18], std::fabs(le) <= std::max(floor, std::fabs(re)) ? "1" : "0") << d;
    } else {
      EXPECT_EQ(c[18], "") << d << ": no verdict";
    }
    ++judged;
  }
  EXPECT_EQ(judged, 3);
  // The half step added when not given is named in its shortest form (euler_0.005 is found).
  EXPECT_EQ(bench("ensemble " + dir.file("s.ini") + " -o " + dir.file("out") + " --samples 3 --case multirate:0.1 --converged",
                  dir).status,
            0);
  EXPECT_EQ(slurp(dir.file("out/multirate_0.1/sample_001/summary.json")), before);
  EXPECT_FALSE(fs::exists(dir.file("out/euler_0.0050000000000000001")));
  for (const char* ref : {"adaptive:1e-3", "heun:0.01"})
    EXPECT_EQ(bench("ensemble " + dir.file("s.ini") + " -o " + dir.file("bad") + " --reference " + ref + " --converged",
                    dir).status,
              2) << ref;
  // --window bubbles=58:51: E/E_hex, mu2, p(n) and |<Delta_theta_5>| as each sample's means
  // over its rows from 58 bubbles down to 51, as froth analyze takes them from that sample
  // alone, and in place of N and the mean area the t~ of the window's two ends; nothing runs
  // again, and the process counts are the whole runs'.
  EXPECT_EQ(bench(args + " --window bubbles=58:51", dir).status, 1);
  EXPECT_EQ(slurp(dir.file("out/multirate_0.1/sample_001/summary.json")), before);
  const auto win = csv_rows(slurp(dir.file("out/ensemble.csv")));
  ASSERT_EQ(win.size(), 4u * 15u);
  std::map<std::string, std::vector<nlohmann::json>> analysed;  // per case, each sample's analysis
  int checked = 0;
  for (const auto& c : win) {
    ASSERT_EQ(c.size(), 20u);
    EXPECT_EQ(c[19], "bubbles=58:51");
    EXPECT_NE(c[8], "bubbles");
    EXPECT_NE(c[8], "mean_area");
    const std::string d = c[1] + "_" + c[3], obs = c[8];
    if (c[3] == "0.5") continue;
    SCOPED_TRACE(d + " " + obs);
    if (!analysed.count(d))
      for (int k = 0; k < 3; ++k) {
        const std::string sample = dir.file("out/" + d + "/sample_00" + std::to_string(k)),
                          an = dir.file("an_" + d + std::to_string(k));
        ASSERT_EQ(command("analyze", sample + " --window bubbles=58:51 --no-figures -o " + an, dir).status, 0);
        analysed[d].push_back(nlohmann::json::parse(slurp(an + "/analysis.json")));
      }
    const std::map<std::string, std::function<double(const nlohmann::json&)>> of = {
        {"t_window_start", [](const nlohmann::json& a) { return a.at("window").at("from").get<double>(); }},
        {"t_window_end", [](const nlohmann::json& a) { return a.at("window").at("to").get<double>(); }},
        {"energy_ratio", [](const nlohmann::json& a) { return a.at("energy_ratio").at("value").get<double>(); }},
        {"mu2", [](const nlohmann::json& a) { return a.at("mu2").at("value").get<double>(); }},
        {"p5", [](const nlohmann::json& a) { return a.at("p").at("5").at("value").get<double>(); }},
        {"dtheta5", [](const nlohmann::json& a) { return std::fabs(a.at("dtheta").at("5").at("value").get<double>()); }}};
    if (!of.count(obs)) {
      if (obs == "t2_4_share" || obs == "t1_total") {  // the whole runs', as without a window
        const auto same = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r[1] == c[1] && r[3] == c[3] && r[8] == obs; });
        ASSERT_NE(same, rows.end());
        EXPECT_EQ((*same)[9], c[9]);
      }
      continue;
    }
    std::vector<double> x;
    for (const nlohmann::json& a : analysed.at(d)) x.push_back(of.at(obs)(a));
    EXPECT_TRUE(close(std::stod(c[9]), mean(x))) << c[9] << " " << mean(x);
    ++checked;
  }
  EXPECT_EQ(checked, 3 * 6);
  EXPECT_EQ(bench(args + " --window t=1:2", dir).status, 2);  // a time window: end the samples there
  EXPECT_EQ(bench(args + " --window bubbles=40:58", dir).status, 2);
  // Bad cases and sizes are refused before anything runs.
  for (const char* bad : {"--case multirate", "--case rk4:0.1", "--case euler:-1", "--case multirate:0.2:wobbly",
                          "--case heun:0.01:equilibrated", "--samples 1"}) {
    const Result b = bench("ensemble " + dir.file("s.ini") + " -o " + dir.file("bad") + " " + bad, dir);
    EXPECT_EQ(b.status, 2) << bad;
    EXPECT_FALSE(fs::exists(dir.file("bad"))) << bad;
  }
  // A folder that is not a bench directory is refused, with --force too, and left as it was.
  std::ofstream(dir.file("other.txt")) << "x";
  EXPECT_EQ(bench("ensemble " + dir.file("s.ini") + " -o " + dir.file("."), dir).status, 2);
  EXPECT_EQ(bench("ensemble " + dir.file("s.ini") + " -o " + dir.file(".") + " --force", dir).status, 2);
  EXPECT_EQ(slurp(dir.file("other.txt")), "x");
}

TEST(Sweep, AGridOfEnsemblesWithTheSameSeedsResumesAndRefusesBadAxes) {
  // froth sweep (MODEL.md §9): two values of gamma, two samples each, 80 bubbles to 40. Every
  // point is an ensemble with the same seeds; sweep.csv has a row per point with its value
  // and the analysis values with errors and sample counts.
  ScratchDir dir("sweep");
  std::ofstream(dir.file("e.ini")) << kEnsembleScene;
  const std::string base = dir.file("e.ini") + " --samples 2 --jobs 2 -o " + dir.file("sw");
  const Result r = command("sweep", base + " --vary model.gamma=0.5,1", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<nlohmann::json> seeds;
  for (const char* p : {"sw/point_000", "sw/point_001"})
    seeds.push_back(nlohmann::json::parse(slurp(dir.file(p) + "/ensemble.json")).at("seeds"));
  EXPECT_EQ(seeds[0], seeds[1]);
  EXPECT_EQ(seeds[0].size(), 2u);
  EXPECT_NE(slurp(dir.file("sw/point_000/sample_000/scene.ini")).find("gamma = 0.5"), std::string::npos);
  EXPECT_NE(slurp(dir.file("sw/point_001/sample_000/scene.ini")).find("gamma = 1"), std::string::npos);
  std::istringstream csv(slurp(dir.file("sw/sweep.csv")));
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("point,model.gamma,window_from,window_to,samples,growth_amplitude,growth_amplitude_err,"
                           "growth_amplitude_samples,energy_ratio,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("point_000,0.5,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("point_001,1,", 0), 0u) << lines[2];
  EXPECT_NE(lines[0].find(",mu2,mu2_err,mu2_samples,"), std::string::npos);

  // Interrupted (a point lost with the table): the same command runs what is missing and
  // leaves the finished point's samples as they were.
  const std::string kept = slurp(dir.file("sw/point_000/sample_000/summary.json"));
  fs::remove_all(dir.file("sw/point_001"));
  fs::remove(dir.file("sw/sweep.csv"));
  ASSERT_EQ(command("sweep", base + " --vary model.gamma=0.5,1", dir).status, 0);
  EXPECT_EQ(slurp(dir.file("sw/point_000/sample_000/summary.json")), kept);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("sw/point_001/ensemble.json"))).at("seeds"), seeds[0]);
  EXPECT_TRUE(fs::exists(dir.file("sw/sweep.csv")));
  // A record written before froth recorded the design and the reference continues too.
  nlohmann::ordered_json old = nlohmann::ordered_json::parse(slurp(dir.file("sw/sweep.json")));  // as froth writes it
  EXPECT_EQ(old.at("reference"), "point_001");  // gamma = 1, the scene's own
  old.erase("design");
  old.erase("reference");
  for (nlohmann::ordered_json& v : old["vary"]) v.erase("reference");
  std::ofstream(dir.file("sw/sweep.json")) << old.dump(2);
  const Result again = command("sweep", base + " --vary model.gamma=0.5,1 --no-figures", dir);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("sw/sweep.json"))).at("design"), "grid");

  // Bad axes and another sweep in the same directory: exit 2, nothing written.
  for (const char* bad : {"model.gamma", "model.gamma=", "model.gamma=1,,2", "model.gamm=1,2", "model.gamma=-1,1",
                          "froth.seed=1,2", "froth.input=a.h5"}) {
    const Result b = command("sweep", dir.file("e.ini") + " --samples 2 -o " + dir.file("bad") + " --vary " + bad, dir);
    EXPECT_EQ(b.status, 2) << bad << ": " << b.err;
    EXPECT_FALSE(fs::exists(dir.file("bad"))) << bad;
  }
  const Result twice = command("sweep", base + " --vary model.gamma=1 --vary model.gamma=2", dir);
  EXPECT_EQ(twice.status, 2);
  const std::string record = slurp(dir.file("sw/sweep.json"));
  const Result other = command("sweep", base + " --vary model.Gamma=1,2", dir);
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("another sweep"), std::string::npos) << other.err;
  EXPECT_EQ(slurp(dir.file("sw/sweep.json")), record);
}

TEST(Sweep, OneKeyAtATimeFromTheReferenceOverAWindowOfBubbleCounts) {
  // --design one-at-a-time: the reference (gamma 1 and D 1, the scene's) first, then each
  // axis's other values with the other at the reference's: three points, not the grid's four.
  // D and the step change together (model.D+integrator.dt): D = 2 runs at dt = 0.005.
  // --window bubbles=70:45 reaches froth analyze: each point's window runs from the mean t~ at
  // which its samples came down to 70 bubbles to that of 45. The figures are drawn (their
  // content is checked by tests/python/test_sweep_figures.py).
  ScratchDir dir("sweep_oaat");
  std::ofstream(dir.file("e.ini")) << kEnsembleScene;
  const std::string base = dir.file("e.ini") + " --samples 2 --jobs 2 -o " + dir.file("sw") +
                           " --design one-at-a-time --vary model.gamma=0.5,1 --vary model.D+integrator.dt=1:0.01,2:0.005"
                           " --window bubbles=70:45";
  const Result r = command("sweep", base, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json rec = nlohmann::json::parse(slurp(dir.file("sw/sweep.json")));
  EXPECT_EQ(rec.at("design"), "one-at-a-time");
  EXPECT_EQ(rec.at("reference"), "point_000");
  ASSERT_EQ(rec.at("points").size(), 3u) << rec;
  EXPECT_EQ(rec["points"][0]["set"], nlohmann::json({"model.gamma=1", "model.D=1", "integrator.dt=0.01"}));
  EXPECT_EQ(rec["points"][1]["set"], nlohmann::json({"model.gamma=0.5", "model.D=1", "integrator.dt=0.01"}));
  EXPECT_EQ(rec["points"][2]["set"], nlohmann::json({"model.gamma=1", "model.D=2", "integrator.dt=0.005"}));
  EXPECT_EQ(rec["vary"][1]["reference"], "1");
  EXPECT_EQ(rec["vary"][1]["with"][0]["key"], "integrator.dt");
  EXPECT_EQ(rec["vary"][1]["with"][0]["values"], nlohmann::json({"0.01", "0.005"}));
  const std::string ran = slurp(dir.file("sw/point_002/sample_000/scene.ini"));
  EXPECT_NE(ran.find("dt = 0.005\n"), std::string::npos) << ran;
  EXPECT_NE(ran.find("D = 2\n"), std::string::npos) << ran;
  for (const char* p : {"point_000", "point_001", "point_002"}) {
    const nlohmann::json a = nlohmann::json::parse(slurp(dir.file("sw/") + p + "/analysis/analysis.json"));
    const nlohmann::json& w = a.at("window");
    EXPECT_EQ(w.at("by"), "bubbles") << p;
    EXPECT_EQ(w.at("lo").get<double>(), 70.0);
    EXPECT_EQ(w.at("hi").get<double>(), 45.0);
    // Between the samples' crossing times: after the start (80 bubbles) and before the end (40).
    EXPECT_GT(w.at("from").get<double>(), 0.0) << p;
    EXPECT_LT(w.at("from").get<double>(), w.at("to").get<double>()) << p;
  }
  std::istringstream csv(slurp(dir.file("sw/sweep.csv")));
  int rows = 0;
  for (std::string l; std::getline(csv, l);) {
    if (rows == 0) {
      EXPECT_EQ(l.rfind("point,model.gamma,model.D,integrator.dt,window_from,", 0), 0u) << l;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  for (const char* fig : {"sw/sweep_model_gamma.png", "sw/sweep_model_D.png", "sw/sweep_dtheta5.png"})
    EXPECT_TRUE(fs::exists(dir.file(fig))) << fig << "\n" << r.out;
  // A step that follows two axes (one at a time only): gamma 4 at dt 0.0025, D 2 at 0.005.
  const Result two = command("sweep", dir.file("e.ini") + " --samples 1 -o " + dir.file("two") +
                                          " --design one-at-a-time --vary model.gamma+integrator.dt=1:0.01,4:0.0025"
                                          " --vary model.D+integrator.dt=1:0.01,2:0.005 --emit slurm", dir);
  ASSERT_EQ(two.status, 0) << two.err;
  const nlohmann::json rec2 = nlohmann::json::parse(slurp(dir.file("two/sweep.json")));
  ASSERT_EQ(rec2.at("points").size(), 3u) << rec2;
  EXPECT_EQ(rec2["points"][1]["set"], nlohmann::json({"model.gamma=4", "integrator.dt=0.0025", "model.D=1"}));
  EXPECT_EQ(rec2["points"][2]["set"], nlohmann::json({"model.gamma=1", "integrator.dt=0.005", "model.D=2"}));
  EXPECT_EQ(rec2["vary"][1]["reference"], "1");  // D's, and the step's under with: the scene's own
  EXPECT_EQ(rec2["vary"][1]["with"][0]["reference"], "0.01");
  // A bad design, a bad window, a window given twice, a one-at-a-time sweep of the scene's own
  // values only, a tuple of the wrong length, a key in two axes of a grid: exit 2, nothing
  // written.
  const std::string scene = dir.file("e.ini") + " --samples 2 -o " + dir.file("bad") + " --vary model.gamma=1";
  for (const char* bad : {" --design latin", " --window bubbles=40:70", " --window area=0.5:2", " --window n=1:2",
                          " --window t=1:2 --from 1", " --design one-at-a-time",
                          " --vary model.D+integrator.dt=1:0.01,2", " --vary model.D+model.gamma=1:1",
                          " --vary model.D+integrator.dt=1:0.01 --vary model.Gamma+integrator.dt=1:0.01"}) {
    const Result b = command("sweep", scene + bad, dir);
    EXPECT_EQ(b.status, 2) << bad << ": " << b.err;
    EXPECT_FALSE(fs::exists(dir.file("bad"))) << bad;
  }
}

TEST(Sweep, OneSlurmArrayOverEverySampleOfEveryPoint) {
  // --emit slurm: one array over the 2 x 2 samples; task t runs sample t % 2 of point t / 2
  // (run here by bash, as a Slurm task would). Emitted again, the array holds what is left; the
  // sweep's command without --emit then runs the rest and writes the table.
  ScratchDir dir("sweep_slurm");
  std::ofstream(dir.file("e.ini")) << kEnsembleScene;
  const std::string base = dir.file("e.ini") + " --samples 2 -o " + dir.file("sw") + " --vary model.gamma=0.5,1";
  ASSERT_EQ(command("sweep", base + " --emit slurm --time 1:00:00 --mem 2G", dir).status, 0);
  const std::string script = slurp(dir.file("sw/sweep.sbatch"));
  for (const char* line : {"#SBATCH --array=0-3\n", "#SBATCH --time=1:00:00\n", "#SBATCH --mem=2G\n",
                           "#SBATCH --requeue\n", "sample=$((SLURM_ARRAY_TASK_ID % 2))\n"})
    EXPECT_NE(script.find(line), std::string::npos) << line << " in\n" << script;
  EXPECT_FALSE(fs::exists(dir.file("sw/point_000/sample_000"))) << "--emit runs nothing";
  const std::string task = "SLURM_ARRAY_TASK_ID=3 bash " + dir.file("sw/sweep.sbatch") + " > " + dir.file("task.txt") + " 2>&1";
  ASSERT_EQ(std::system(task.c_str()), 0) << slurp(dir.file("task.txt"));
  EXPECT_NE(slurp(dir.file("sw/point_001/sample_001/summary.json")).find("\"status\": \"finished\""), std::string::npos);
  EXPECT_NE(slurp(dir.file("sw/point_001/sample_001/scene.ini")).find("gamma = 1"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.file("sw/point_000/sample_000")));
  ASSERT_EQ(command("sweep", base + " --emit slurm", dir).status, 0);
  EXPECT_NE(slurp(dir.file("sw/sweep.sbatch")).find("#SBATCH --array=0-2\n"), std::string::npos);
  const std::string ran = slurp(dir.file("sw/point_001/sample_001/final.h5"));
  ASSERT_EQ(command("sweep", base, dir).status, 0);
  EXPECT_EQ(slurp(dir.file("sw/point_001/sample_001/final.h5")), ran) << "a finished sample is not run again";
  std::istringstream csv(slurp(dir.file("sw/sweep.csv")));
  int rows = 0;
  for (std::string l; std::getline(csv, l);) ++rows;
  EXPECT_EQ(rows, 3);
  // Slurm options without --emit, or another batch system: exit 2.
  EXPECT_EQ(command("sweep", base + " --time 1:00", dir).status, 2);
  EXPECT_EQ(command("sweep", base + " --emit pbs", dir).status, 2);
}
