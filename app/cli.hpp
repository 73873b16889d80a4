// Shared pieces of the froth command line: exit statuses, option parsing with clear errors.
#pragma once

#include <signal.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "analysis/scaling.hpp"

namespace froth::cli {

namespace po = boost::program_options;

// Exit statuses of every sub-command.
constexpr int kOk = 0;
constexpr int kInvalid = 1;   // the froth is not valid (validate), or a check failed
constexpr int kBadInput = 2;  // unusable input: a file, a flag, a value
constexpr int kResumable = 3; // a run interrupted or out of budget, with a checkpoint

// The positional arguments of a command, in order: an option's name and how many of them it
// takes (-1: all that are left).
using Positional = std::vector<std::pair<const char*, int>>;

// Parses args against opts, the positional arguments as `positional` says. Prints usage and
// the options and returns false on --help; throws InputError for unknown or malformed options.
bool parse(const std::vector<std::string>& args, const po::options_description& opts, const Positional& positional,
           po::variables_map& vm, const std::string& usage);

// Throws InputError if path exists and force is false.
void refuse_overwrite(const std::string& path, bool force);

// Runs `froth ARGV...` (argv[0] is the sub-command) and returns its exit status; every error
// becomes a message on stderr (dispatch.cpp).
int dispatch(const std::vector<std::string>& argv);

// The sub-command of that name (one of the cmd_* below), or nullptr.
using Command = int (*)(const std::vector<std::string>& args);
Command find_command(const std::string& name);

// Runs program ARGV (argv[0] is the program, a full path) and waits for it: its exit status,
// -1 if it could not start or did not exit.
int run_program(const std::vector<std::string>& argv);

// A script of froth's scripts folder: $FROTH_SCRIPTS/name, else PREFIX/share/froth/scripts/name
// beside an installed PREFIX/bin/froth, else the first scripts/name found going up from the
// program's folder (the source tree of a build); empty if none.
std::filesystem::path script_path(const std::string& name);

// Draws what tables already written show: /usr/bin/python3 scripts/NAME ARGS... (Debian's
// matplotlib). Says on stdout, as "WHAT: ..." ("figures", "chart"), what came of it: `made` when
// the script ran (nothing if empty: the script says it), else why not (no script or no python3;
// no matplotlib, for which the scripts exit 3; or the script failed, its message above). The
// tables stand without it.
void draw_with_script(const std::string& what, const std::string& name, const std::vector<std::string>& args,
                      const std::string& made);

// SIGINT and SIGTERM as a request to stop, for the commands that checkpoint or wind their
// samples down first (run, ensemble): while a StopSignals lives, either signal only sets a flag
// (SA_RESTART: reads and writes carry on) that received() reports; the handlers it found are put
// back when it dies, however the command ends.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  static int received();  // the signal that came since, or 0

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// A word for bash, in single quotes; "0-3,5,7-9" for Slurm's --array (cmd_ensemble.cpp).
std::string shell_quote(const std::string& s);
std::string array_spec(const std::vector<int64_t>& ks);
// The #SBATCH lines of a job array of single tasks: its name, array, output file, the CPUs
// of a task (the scene's integrator.threads; 0: one, with OMP_NUM_THREADS exported to match),
// memory, and the time limit and partition where given; requeued, SIGTERM 120 s before the end.
std::string sbatch_directives(const std::string& name, const std::string& array, const std::filesystem::path& output,
                              int threads, const std::string& mem, const std::string& time, const std::string& partition);

// An analysis window given as --window: "t=T1:T2" (t~), "area=R1:R2" (<A>/A0 from R1 to R2)
// or "bubbles=N1:N2" (N from N1 down to N2). Sets by to "t", "area" or "bubbles"; an InputError
// for anything else.
void parse_window(const std::string& text, std::string& by, double& lo, double& hi);

// A run directory's time series, structure table and (events = false: not) its event log, as
// froth analyze reads them; InputError for a malformed table.
Sample read_sample(const std::filesystem::path& dir, bool events = true);

int cmd_generate(const std::vector<std::string>& args);
int cmd_validate(const std::vector<std::string>& args);
int cmd_export(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args);
int cmd_ensemble(const std::vector<std::string>& args);
int cmd_analyze(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_shear(const std::vector<std::string>& args);
int cmd_movie(const std::vector<std::string>& args);
int cmd_sweep(const std::vector<std::string>& args);

}  // namespace froth::cli
