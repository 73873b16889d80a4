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

#include <atomic>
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
namespace {

namespace fs = std::filesystem;

std::atomic<int> g_stop{0};
extern "C" void on_stop(int sig) { g_stop.store(sig); }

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

// A word for bash, in single quotes.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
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
    << "#SBATCH --job-name=froth-" << abs.filename().string() << "\n"
    << "#SBATCH --array=" << array_spec(left) << "\n"
    << "#SBATCH --output=" << (abs / "slurm" / "sample_%3a.out").string() << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << (so.threads > 0 ? so.threads : 1) << "\n"
    << "#SBATCH --mem=" << so.mem << "\n";
  if (!so.time.empty()) b << "#SBATCH --time=" << so.time << "\n";
  if (!so.partition.empty()) b << "#SBATCH --partition=" << so.partition << "\n";
  b << "#SBATCH --requeue\n"
    << "#SBATCH --signal=B:TERM@120\n";
  if (so.threads == 0) b << "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}\n";
  b << "echo \"froth: sample $SLURM_ARRAY_TASK_ID, attempt $((${SLURM_RESTART_COUNT:-0} + 1)), on $(hostname), "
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

}  // namespace

int cmd_ensemble(const std::vector<std::string>& args) {
  std::string scene_file, out;
  std::vector<std::string> sets;
  int64_t samples = 0, only = -1;
  int jobs = 1;
  std::string emit, slurm_time, partition, mem;
  po::options_description o("ensemble options");
  o.add_options()
      ("scene", po::value<std::string>(&scene_file), "scene file (INI)")
      ("samples", po::value<int64_t>(&samples), "number of samples K (>= 1)")
      ("jobs,j", po::value<int>(&jobs), "samples run at a time (default 1)")
      ("output,o", po::value<std::string>(&out), "ensemble directory (default: runs/<scene name>_ensemble)")
      ("set", po::value<std::vector<std::string>>(&sets)->composing(),
       "override a scene key for every sample: --set section.key=value (repeatable)")
      ("emit", po::value<std::string>(&emit), "write a batch script instead of running: slurm")
      ("time", po::value<std::string>(&slurm_time), "with --emit slurm: time limit of each task (sbatch --time, e.g. 2:00:00)")
      ("partition", po::value<std::string>(&partition), "with --emit slurm: partition (sbatch --partition)")
      ("mem", po::value<std::string>(&mem), "with --emit slurm: memory of each task (sbatch --mem, e.g. 2G; default 1G)")
      ("sample", po::value<int64_t>(&only), "run only sample K (0-based), in the foreground: what each Slurm task runs")
      ("help,h", "this help");
  po::positional_options_description pos;
  pos.add("scene", 1);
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
  if (!parse(args, o, pos, vm, usage)) return kOk;
  if (scene_file.empty()) throw InputError("no scene file given (see --help)");
  if (samples < 1 || samples > 100000) throw InputError("--samples must be between 1 and 100000");
  if (jobs < 1 || jobs > 1024) throw InputError("--jobs must be between 1 and 1024");
  if (!emit.empty() && emit != "slurm") throw InputError("--emit: unknown batch system '" + emit + "' (known: slurm)");
  if (emit.empty() && !(slurm_time.empty() && partition.empty() && mem.empty()))
    throw InputError("--time, --partition and --mem go with --emit slurm");
  if (!emit.empty() && only >= 0) throw InputError("--emit and --sample do not go together");
  if (vm.count("sample") && (only < 0 || only >= samples))
    throw InputError("--sample must be between 0 and --samples - 1");
  for (const std::string* v : {&slurm_time, &partition, &mem})
    if (!sbatch_safe(*v))
      throw InputError("--time, --partition and --mem take letters, digits and - _ : . , only");
  Scene scene = load_scene(scene_file, sets);
  if (!scene.input.empty())
    throw InputError("froth.input is set: every sample would start from the same froth (an "
                     "ensemble generates its samples; leave froth.input empty)");
  const fs::path dir = out.empty() ? fs::path("runs") / (fs::path(scene_file).stem().string() + "_ensemble")
                                   : fs::path(out);
  const std::string resolved = resolved_ini(scene);
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError(dir.string() + " exists and is not a directory");
  if (fs::exists(dir / kEnsembleRecord)) {
    if (read_text(dir / run_file::kScene) != resolved)
      throw InputError(dir.string() + " holds an ensemble of another scene (its scene.ini differs); "
                       "use another -o, or the same scene and --set values");
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw InputError(dir.string() + " exists and is not an ensemble directory; use another -o");
  }
  const bool task = only >= 0;
  if (task && !fs::exists(dir / kEnsembleRecord))
    throw InputError(dir.string() + " holds no ensemble; --sample runs one sample of an ensemble "
                     "prepared by --emit slurm (or by a local froth ensemble)");
  fs::create_directories(dir);
  // The tasks of a Slurm array share DIR; each one's sample lock keeps samples apart.
  std::optional<RunLock> lock;
  if (!task) lock.emplace(dir, "froth ensemble");
  const uint64_t base = scene.generate.seed;
  if (!task) {
    write_text_atomically((dir / run_file::kScene).string(), resolved);
    Json seeds = Json::array(), dirs = Json::array();
    for (int64_t k = 0; k < samples; ++k) {
      seeds.push_back(sample_seed(base, k));
      dirs.push_back(sample_name(k));
    }
    write_json(dir / kEnsembleRecord, {{"scene", run_file::kScene}, {"base_seed", base}, {"samples", samples},
                                       {"seeds", seeds}, {"dirs", dirs}});
  }
  if (!emit.empty()) {
    SlurmOptions so{slurm_time, partition, mem.empty() ? "1G" : mem, scene.run.threads};
    return emit_slurm(dir, samples, so);
  }

  // What each sample needs.
  std::vector<int64_t> todo;
  int64_t done = 0, failed = 0;
  std::vector<double> walls;
  const int64_t first = task ? only : 0, count = task ? 1 : samples;
  for (int64_t k = first; k < first + count; ++k) {
    const fs::path sd = dir / sample_name(k);
    const std::string st = run_status(sd);
    if (st == kFinished) {
      ++done;
      walls.push_back(run_wall(sd));
    } else if (st == kFailed) {  // deterministic: running it again fails again
      ++failed;
      std::cerr << "froth ensemble: " << sample_name(k) << " failed before (see "
                << (dir / sample_log(k)).string() << "); not run again\n";
    } else {
      todo.push_back(k);
    }
  }
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a signal only sets a flag: reads and writes carry on
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_stop.store(0);
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::vector<Child> running;
  size_t next = 0;
  bool stopping = false;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0 - std::chrono::seconds(10);
  auto progress = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!tty || (!force && now - last_progress < std::chrono::seconds(1))) return;
    last_progress = now;
    const int64_t left = count - done - failed;
    std::ostringstream line;
    line << "\rsamples: " << done << " done, " << running.size() << " running, " << failed
         << " failed, " << left - static_cast<int64_t>(running.size()) << " waiting";
    if (!walls.empty() && left > 0) {
      double mean = 0.0;
      for (double w : walls) mean += w;
      mean /= static_cast<double>(walls.size());
      const long eta = std::lround(mean * std::ceil(static_cast<double>(left) / jobs));
      char buf[48];
      std::snprintf(buf, sizeof buf, "  ETA %ld:%02ld:%02ld", eta / 3600, (eta / 60) % 60, eta % 60);
      line << buf;
    }
    std::cerr << line.str() << "    " << std::flush;
  };
  while (!running.empty() || (next < todo.size() && !stopping)) {
    if (g_stop.load() && !stopping) {
      stopping = true;
      for (const Child& c : running) kill(c.pid, SIGTERM);
    }
    while (!stopping && next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const int64_t k = todo[next++];
      const fs::path sd = dir / sample_name(k);
      std::vector<std::string> a;
      if (fs::exists(sd / run_file::kCheckpoint) && fs::exists(sd / run_file::kScene)) {
        a = {"run", "--resume", sd.string()};
      } else {
        a = {"run", (dir / run_file::kScene).string(), "-o", sd.string(), "--force", "--set",
             "froth.seed=" + std::to_string(sample_seed(base, k))};
      }
      running.push_back({start(a, dir / (sample_name(k) + ".log")), k, std::chrono::steady_clock::now()});
    }
    progress(false);
    int st = 0;
    const pid_t pid = waitpid(-1, &st, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    for (size_t i = 0; i < running.size(); ++i) {
      if (running[i].pid != pid) continue;
      const fs::path sd = dir / sample_name(running[i].sample);
      const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      if (code == kOk && run_status(sd) == kFinished) {
        ++done;
        walls.push_back(run_wall(sd));
      } else if (code == kResumable || (!WIFEXITED(st) && stopping)) {
        // Interrupted, or the machine failed a write: resumes next time.
      } else {
        ++failed;
        std::cerr << (tty ? "\n" : "") << "froth ensemble: " << sample_name(running[i].sample)
                  << " ended with status " << code << " (see " << (dir / sample_log(running[i].sample)).string()
                  << ")\n";
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
  }
  progress(true);
  if (tty) std::cerr << '\n';
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  const int64_t left = count - done - failed;
  std::cout << (task ? (dir / sample_name(only)).string() : dir.string()) << ": " << done << " of "
            << count << (count == 1 ? " sample" : " samples") << " finished";
  if (failed) std::cout << ", " << failed << " failed";
  if (left) std::cout << ", " << left << " to go (run the same command again to continue)";
  std::cout << " (" << std::lround(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
            << " s)\n";
  if (failed) return kInvalid;
  return left ? kResumable : kOk;
}

}  // namespace froth::cli
