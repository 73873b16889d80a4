// froth ensemble: K independent samples of one scene (MODEL.md §5: statistics come from
// ensembles), each a run directory of its own, J at a time on this machine.
//
//   DIR/scene.ini        the resolved scene every sample runs (its froth.seed is the base seed)
//   DIR/ensemble.json    samples and the seed of each, written before any sample starts
//   DIR/sample_NNN/      a run directory (froth run), its output in DIR/sample_NNN.log
//
// Seeds are derived from the base seed and the sample's index alone (splitmix64), so an
// ensemble of more samples extends a smaller one with the same first samples. Running the
// command again on DIR continues: finished samples are left alone, interrupted ones resume from
// their checkpoints, the rest start. Each sample is a child process `froth run` holding its run
// directory's lock, and the ensemble holds DIR's, so no sample ever runs twice at once.
// SIGINT or SIGTERM reach the running samples, which checkpoint and stop; the ensemble then
// exits 3 and continues when run again.
//
// On a cluster, `--emit slurm` prepares DIR the same way and writes DIR/ensemble.sbatch, a
// Slurm job array with one task per unfinished sample. Each task runs `froth ensemble ...
// --sample K`: that one sample, in the foreground, without DIR's lock (the tasks share DIR;
// the sample's own run lock keeps a sample from running twice). Slurm sends the task SIGTERM
// shortly before its time limit and on preemption, the sample checkpoints, and a requeued or
// resubmitted task resumes it. The analysis is `froth analyze DIR`, as for a local ensemble.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/cli.hpp"
#include "app/json.hpp"
#include "app/run_dir.hpp"
#include "app/run_lock.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"

namespace froth::cli {
// A word for bash, in single quotes.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string sbatch_directives(const std::string& name, const std::string& array, const std::filesystem::path& output, int threads,
                              const std::string& mem, const std::string& time, const std::string& partition) {
  std::ostringstream b;
  b << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --array=" << array << "\n"
    << "#SBATCH --output=" << output.string() << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << (threads > 0 ? threads : 1) << "\n"
    << "#SBATCH --mem=" << mem << "\n";
  if (!time.empty()) b << "#SBATCH --time=" << time << "\n";
  if (!partition.empty()) b << "#SBATCH --partition=" << partition << "\n";
  b << "#SBATCH --requeue\n"
    << "#SBATCH --signal=B:TERM@120\n";
  if (threads == 0) b << "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}\n";
  return b.str();
}

// "0-3,5,7-9" for Slurm's --array.
std::string array_spec(const std::vector<int64_t>& ks) {
  std::string spec;
  for (size_t i = 0; i < ks.size();) {
    size_t j = i;
    while (j + 1 < ks.size() && ks[j + 1] == ks[j] + 1) ++j;
    if (!spec.empty()) spec += ',';
    spec += std::to_string(ks[i]);
    if (j > i) spec += '-' + std::to_string(ks[j]);
    i = j + 1;
  }
  return spec;
}

namespace {

namespace fs = std::filesystem;

// The seed of sample k: splitmix64 of the base seed and k, cut to 53 bits (exact in JSON).
uint64_t sample_seed(uint64_t base, int64_t k) {
  uint64_t z = base + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return z >> 11;
}

// The wall time of the finished run in dir (0 if its summary did not record it).
double run_wall(const fs::path& dir) {
  const std::optional<RunSummary> s = read_summary(dir);
  return s && !std::isnan(s->wall_s) ? s->wall_s : 0.0;
}

struct Child {
  pid_t pid = -1;
  int64_t sample = -1;
  std::chrono::steady_clock::time_point start;
};

// Starts `froth ARGS` with stdout and stderr to log.
pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw ResourceError(std::string("cannot start a sample: fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    std::vector<std::string> all = {"froth"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    std::fprintf(stderr, "froth ensemble: cannot run /proc/self/exe: %s\n", std::strerror(errno));
    _exit(kResumable);
  }
  return pid;
}

// True for values that go into an #SBATCH line as they are.
bool sbatch_safe(const std::string& v) {
  for (char c : v)
    if (!std::isalnum(static_cast<unsigned char>(c)) && !std::strchr("-_:.,", c)) return false;
  return true;
}

struct SlurmOptions {
  std::string time, partition, mem;
  int threads = 1;  // the scene's integrator.threads (0: all the task's CPUs)
};

// Writes DIR/ensemble.sbatch: a job array of the samples not yet finished (or failed).
int emit_slurm(const fs::path& dir, int64_t samples, const SlurmOptions& so) {
  std::vector<int64_t> left;
  for (int64_t k = 0; k < samples; ++k) {
    const std::string st = run_status(dir / sample_name(k));
    if (st != kFinished && st != kFailed) left.push_back(k);
  }
  const fs::path abs = fs::absolute(dir).lexically_normal();
  const fs::path script = abs / "ensemble.sbatch";
  if (left.empty()) {
    std::cout << dir.string() << ": every sample has finished or failed; nothing to submit "
              << "(froth analyze " << dir.string() << ")\n";
    std::error_code ec;
    fs::remove(script, ec);
    return kOk;
  }
  fs::create_directories(abs / "slurm");
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  std::ostringstream b;
  b << "#!/bin/bash\n"
    << "# froth ensemble " << abs.string() << " as a Slurm job array: one task per sample not yet\n"
    << "# finished, written by froth ensemble --emit slurm. Submit: sbatch " << script.string() << "\n"
    << "# A task at its time limit or preempted gets SIGTERM 120 s before it is killed; its sample\n"
    << "# checkpoints, and the requeued or resubmitted task resumes it. Finished samples are never\n"
    << "# run again. When the array is done: froth analyze " << abs.string() << "\n"
    << sbatch_directives("froth-" + abs.filename().string(), array_spec(left), abs / "slurm" / "sample_%3a.out",
                         so.threads, so.mem, so.time, so.partition)
    << "echo \"froth: sample $SLURM_ARRAY_TASK_ID, attempt $((${SLURM_RESTART_COUNT:-0} + 1)), on $(hostname), "
       "$(date -u +%FT%TZ)\"\n";
  b << "exec " << shell_quote(exe) << " ensemble " << shell_quote((abs / run_file::kScene).string())
    << " --samples " << samples << " -o " << shell_quote(abs.string())
    << " --sample \"$SLURM_ARRAY_TASK_ID\"\n";
  write_text_atomically(script.string(), b.str());
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  std::cout << script.string() << ": a job array of " << left.size() << " of " << samples
            << " samples; submit it with\n  sbatch " << script.string() << "\nand when it is done: froth analyze "
            << dir.string() << "\n";
  if (left.back() >= 1000)
    std::cout << "(array indices reach " << left.back() << ": Slurm's MaxArraySize must exceed that)\n";
  return kOk;
}

// Where the samples of this invocation stand.
struct Tally {
  int64_t count = 0, done = 0, failed = 0;
  std::vector<int64_t> todo;  // to run: never begun, or interrupted
  std::vector<double> walls;  // of the finished samples
  int64_t left() const { return count - done - failed; }
};

// Samples first .. first + count - 1 of the ensemble in dir: finished, failed before (a run
// fails deterministically: not run again) or to run.
Tally survey(const fs::path& dir, int64_t first, int64_t count) {
  Tally t;
  t.count = count;
  for (int64_t k = first; k < first + count; ++k) {
    const fs::path sd = dir / sample_name(k);
    const std::string st = run_status(sd);
    if (st == kFinished) {
      ++t.done;
      t.walls.push_back(run_wall(sd));
    } else if (st == kFailed) {
      ++t.failed;
      std::cerr << "froth ensemble: " << sample_name(k) << " failed before (see " << (dir / sample_log(k)).string()
                << "); not run again\n";
    } else {
      t.todo.push_back(k);
    }
  }
  return t;
}

// The progress line on a terminal: samples done, running, failed and waiting, and the time
// left at the mean wall time of the finished ones; at most once a second unless forced.
class Progress {
 public:
  explicit Progress(int jobs) : jobs_(jobs), tty_(isatty(STDERR_FILENO) != 0) {}
  bool tty() const { return tty_; }
  void show(const Tally& t, size_t running, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!tty_ || (!force && now - last_ < std::chrono::seconds(1))) return;
    last_ = now;
    std::ostringstream line;
    line << "\rsamples: " << t.done << " done, " << running << " running, " << t.failed << " failed, "
         << t.left() - static_cast<int64_t>(running) << " waiting";
    if (!t.walls.empty() && t.left() > 0) {
      double mean = 0.0;
      for (double w : t.walls) mean += w;
      mean /= static_cast<double>(t.walls.size());
      const long eta = std::lround(mean * std::ceil(static_cast<double>(t.left()) / jobs_));
      char buf[48];
      std::snprintf(buf, sizeof buf, "  ETA %ld:%02ld:%02ld", eta / 3600, (eta / 60) % 60, eta % 60);
      line << buf;
    }
    std::cerr << line.str() << "    " << std::flush;
  }

 private:
  int jobs_;
  bool tty_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now() - std::chrono::seconds(10);
};

// Starts sample k: `froth run` from its checkpoint, or from the ensemble's scene with its seed.
Child start_sample(const fs::path& dir, uint64_t base, int64_t k) {
  const fs::path sd = dir / sample_name(k);
  std::vector<std::string> a;
  if (fs::exists(sd / run_file::kCheckpoint) && fs::exists(sd / run_file::kScene))
    a = {"run", "--resume", sd.string()};
  else
    a = {"run", (dir / run_file::kScene).string(), "-o", sd.string(), "--force", "--set",
         "froth.seed=" + std::to_string(sample_seed(base, k))};
  return {start(a, dir / sample_log(k)), k, std::chrono::steady_clock::now()};
}

// Counts the sample `c` that ended with wait status `st` into t.
void sample_ended(const fs::path& dir, const Child& c, int st, bool stopping, bool tty, Tally& t) {
  const fs::path sd = dir / sample_name(c.sample);
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (code == kOk && run_status(sd) == kFinished) {
    ++t.done;
    t.walls.push_back(run_wall(sd));
  } else if (code == kResumable || (!WIFEXITED(st) && stopping)) {
    // Interrupted, or the machine failed a write: resumes next time.
  } else {
    ++t.failed;
    std::cerr << (tty ? "\n" : "") << "froth ensemble: " << sample_name(c.sample) << " ended with status " << code
              << " (see " << (dir / sample_log(c.sample)).string() << ")\n";
  }
}

// Runs the samples of t.todo, `jobs` at a time. SIGINT or SIGTERM reach the running samples,
// which checkpoint and stop, and no other one starts.
void run_samples(const fs::path& dir, uint64_t base, int jobs, Tally& t) {
  const StopSignals stop;
  Progress progress(jobs);
  std::vector<Child> running;
  size_t next = 0;
  bool stopping = false;
  while (!running.empty() || (next < t.todo.size() && !stopping)) {
    if (StopSignals::received() && !stopping) {
      stopping = true;
      for (const Child& c : running) kill(c.pid, SIGTERM);
    }
    while (!stopping && next < t.todo.size() && static_cast<int>(running.size()) < jobs)
      running.push_back(start_sample(dir, base, t.todo[next++]));
    progress.show(t, running.size(), false);
    int st = 0;
    const pid_t pid = waitpid(-1, &st, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = std::find_if(running.begin(), running.end(), [&](const Child& c) { return c.pid == pid; });
    if (it == running.end()) continue;
    sample_ended(dir, *it, st, stopping, progress.tty(), t);
    running.erase(it);
  }
  progress.show(t, 0, true);
  if (progress.tty()) std::cerr << '\n';
}

// The keys whose values differ between two resolved scenes (resolved_ini's text: [section]
// lines, then key = value), as "section.key (A there, B here)", the first three and how many
// more; a key in one text only counts as differing.
std::string differing_keys(const std::string& there, const std::string& here) {
  const auto parse = [](const std::string& text) {
    std::map<std::string, std::string> out;
    std::istringstream in(text);
    std::string section;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      if (line[0] == '[') {
        section = line.substr(1, line.find(']') - 1);
        continue;
      }
      const size_t eq = line.find(" = ");
      if (eq != std::string::npos) out[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
    }
    return out;
  };
  const auto a = parse(there), b = parse(here);
  std::vector<std::string> keys;
  for (const auto& [k, v] : a)
    if (!b.count(k) || b.at(k) != v) keys.push_back(k);
  for (const auto& [k, v] : b)
    if (!a.count(k)) keys.push_back(k);
  std::string out;
  for (size_t i = 0; i < keys.size() && i < 3; ++i) {
    const auto value = [&](const auto& m) { return m.count(keys[i]) ? m.at(keys[i]) : std::string("none"); };
    out += (i ? ", " : "") + keys[i] + " (" + value(a) + " there, " + value(b) + " here)";
  }
  if (keys.size() > 3) out += " and " + std::to_string(keys.size() - 3) + " more";
  return out;
}

// The ensemble directory for the scene: refused if it holds something else or another scene's
// ensemble. Unless this is one task of a Slurm array (which shares DIR with the others), its
// scene.ini and ensemble.json are written, under DIR's lock (held by `lock`).
void prepare_dir(const fs::path& dir, const Scene& scene, int64_t samples, bool task, std::optional<RunLock>& lock) {
  const std::string resolved = resolved_ini(scene);
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError(dir.string() + " exists and is not a directory");
  if (fs::exists(dir / kEnsembleRecord)) {
    if (const std::string there = read_text(dir / run_file::kScene); there != resolved)
      throw InputError(dir.string() + " holds an ensemble of another scene (its scene.ini differs: " +
                       differing_keys(there, resolved) + "); use another -o, or the same scene and --set values");
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw InputError(dir.string() + " exists and is not an ensemble directory; use another -o");
  }
  if (task && !fs::exists(dir / kEnsembleRecord))
    throw InputError(dir.string() + " holds no ensemble; --sample runs one sample of an ensemble "
                     "prepared by --emit slurm (or by a local froth ensemble)");
  fs::create_directories(dir);
  if (task) return;
  lock.emplace(dir, "froth ensemble");
  write_text_atomically((dir / run_file::kScene).string(), resolved);
  const uint64_t base = scene.generate.seed;
  Json seeds = Json::array(), dirs = Json::array();
  for (int64_t k = 0; k < samples; ++k) {
    seeds.push_back(sample_seed(base, k));
    dirs.push_back(sample_name(k));
  }
  write_json(dir / kEnsembleRecord, {{"scene", run_file::kScene}, {"base_seed", base}, {"samples", samples},
                                     {"seeds", seeds}, {"dirs", dirs}});
}

struct EnsembleOptions {
  std::string scene_file, out;
  std::vector<std::string> sets;
  int64_t samples = 0, only = -1;  // only >= 0: that one sample (--sample)
  int jobs = 1;
  std::string emit, slurm_time, partition, mem;
};

// Throws InputError for options that do not go together or are out of range.
void check_options(const EnsembleOptions& e, bool sample_given) {
  if (e.scene_file.empty()) throw InputError("no scene file given (see --help)");
  if (e.samples < 1 || e.samples > 100000) throw InputError("--samples must be between 1 and 100000");
  if (e.jobs < 1 || e.jobs > 1024) throw InputError("--jobs must be between 1 and 1024");
  if (!e.emit.empty() && e.emit != "slurm") throw InputError("--emit: unknown batch system '" + e.emit + "' (known: slurm)");
  if (e.emit.empty() && !(e.slurm_time.empty() && e.partition.empty() && e.mem.empty()))
    throw InputError("--time, --partition and --mem go with --emit slurm");
  if (!e.emit.empty() && e.only >= 0) throw InputError("--emit and --sample do not go together");
  if (sample_given && (e.only < 0 || e.only >= e.samples))
    throw InputError("--sample must be between 0 and --samples - 1");
  for (const std::string* v : {&e.slurm_time, &e.partition, &e.mem})
    if (!sbatch_safe(*v)) throw InputError("--time, --partition and --mem take letters, digits and - _ : . , only");
}

}  // namespace

int cmd_ensemble(const std::vector<std::string>& args) {
  EnsembleOptions e;
  po::options_description o("ensemble options");
  o.add_options()
      ("scene", po::value<std::string>(&e.scene_file), "scene file (INI)")
      ("samples", po::value<int64_t>(&e.samples), "number of samples K (>= 1)")
      ("jobs,j", po::value<int>(&e.jobs), "samples run at a time (default 1)")
      ("output,o", po::value<std::string>(&e.out), "ensemble directory (default: runs/<scene name>_ensemble)")
      ("set", po::value<std::vector<std::string>>(&e.sets)->composing(),
       "override a scene key for every sample: --set section.key=value (repeatable)")
      ("emit", po::value<std::string>(&e.emit), "write a batch script instead of running: slurm")
      ("time", po::value<std::string>(&e.slurm_time), "with --emit slurm: time limit of each task (sbatch --time, e.g. 2:00:00)")
      ("partition", po::value<std::string>(&e.partition), "with --emit slurm: partition (sbatch --partition)")
      ("mem", po::value<std::string>(&e.mem), "with --emit slurm: memory of each task (sbatch --mem, e.g. 2G; default 1G)")
      ("sample", po::value<int64_t>(&e.only), "run only sample K (0-based), in the foreground: what each Slurm task runs")
      ("help,h", "this help");
  po::variables_map vm;
  const std::string usage =
      "usage: froth ensemble SCENE.ini --samples K [--jobs J] [-o DIR] [--set section.key=value ...]\n"
      "Runs K samples of the scene, each with its own seed (derived from the scene's froth.seed\n"
      "and the sample's index, recorded in DIR/ensemble.json), J at a time, each in its own run\n"
      "directory DIR/sample_NNN. The same command again continues an interrupted ensemble:\n"
      "finished samples are kept, interrupted ones resume, a larger K adds samples.\n"
      "Exit status: 0 every sample finished, 1 a sample failed (see its log), 2 bad input,\n"
      "3 interrupted (SIGINT/SIGTERM reach the samples, which checkpoint): run it again.\n"
      "On a cluster: --emit slurm [--time T] [--partition P] [--mem M] writes DIR/ensemble.sbatch,\n"
      "a Slurm job array of the unfinished samples (submit it with sbatch; submit it again after\n"
      "time limits to continue), then froth analyze DIR.\n";
  if (!parse(args, o, {{"scene", 1}}, vm, usage)) return kOk;
  check_options(e, vm.count("sample") > 0);
  const Scene scene = load_scene(e.scene_file, e.sets);
  if (!scene.input.empty())
    throw InputError("froth.input is set: every sample would start from the same froth (an "
                     "ensemble generates its samples; leave froth.input empty)");
  const fs::path dir = e.out.empty() ? fs::path("runs") / (fs::path(e.scene_file).stem().string() + "_ensemble")
                                     : fs::path(e.out);
  const bool task = e.only >= 0;
  std::optional<RunLock> lock;
  prepare_dir(dir, scene, e.samples, task, lock);
  if (!e.emit.empty()) return emit_slurm(dir, e.samples, {e.slurm_time, e.partition, e.mem.empty() ? "1G" : e.mem, scene.run.threads});

  const auto t0 = std::chrono::steady_clock::now();
  Tally t = survey(dir, task ? e.only : 0, task ? 1 : e.samples);
  run_samples(dir, scene.generate.seed, e.jobs, t);
  std::cout << (task ? (dir / sample_name(e.only)).string() : dir.string()) << ": " << t.done << " of " << t.count
            << (t.count == 1 ? " sample" : " samples") << " finished";
  if (t.failed) std::cout << ", " << t.failed << " failed";
  if (t.left()) std::cout << ", " << t.left() << " to go (run the same command again to continue)";
  std::cout << " (" << std::lround(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
            << " s)\n";
  if (t.failed) return kInvalid;
  return t.left() ? kResumable : kOk;
}

}  // namespace froth::cli
