// The run driver: steps the continuous dynamics, decides when to write time-series rows,
// snapshots and checkpoints, checks the froth, and stops loudly on numerical failure. It
// knows no files: an observer (app/) turns its callbacks into a run directory.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/model_params.hpp"
#include "dynamics/run/counters.hpp"
#include "geometry/froth.hpp"

namespace froth {

struct RunParams {
  std::string integrator = "euler";
  AdaptiveParams adaptive;  // integrator = adaptive: its tolerances and bounds (dt: its first step)
  double dt = 0.01;
  int threads = 0;  // OpenMP threads, 0 = all
  // End: whichever comes first; 0 switches a condition off. The run's clock is
  // t~ = t D sigma, or t itself when D sigma = 0 (no gas diffusion).
  double t_tilde_end = 1e4;
  int64_t stop_bubbles = 16;  // small periodic froths have their own hazards
  double wall_seconds = 0.0;  // wall-clock budget of this invocation; resumable after
  int64_t max_steps = 0;
  double strain_end = 0.0;  // a sheared run: end once |strain| reaches this
  // Mechanical equilibrium (quasi-static shear's relaxation, MODEL.md §8): end once no vertex
  // moves faster than this (gamma sigma times the largest net film force per sigma); 0: off.
  double stop_speed = 0.0;
  // Time series: a row at step 0, then at clock = series_first * 10^(k / series_per_decade),
  // k = 0, 1, ... (log-spaced), or every series_interval of the clock if that is > 0.
  int series_per_decade = 10;
  double series_first = 0.01;
  double series_interval = 0.0;
  // Snapshots: at the listed clock values, every snapshot_every of the clock (if > 0) and
  // snapshots_per_decade log-spaced from series_first (if > 0), up to t_tilde_end. A scene
  // gives the list; snapshot_schedule (schedule.hpp) merges the three into snapshot_times.
  std::vector<double> snapshot_times;  // clock values, increasing
  double snapshot_every = 0.0;
  int snapshots_per_decade = 0;
  // Checkpoints: every checkpoint_steps steps or checkpoint_seconds of wall time.
  int64_t checkpoint_steps = 100000;
  double checkpoint_seconds = 300.0;
  int64_t validate_steps = 1000;  // full validate every this many steps (0: at outputs only)
  bool validate_processes = false;  // full validate after every step with a topological process
  // Screen every step for films that touch away from a shared vertex (contact.hpp) and do
  // the contact T1 they call for. Off only to study what the screen prevents.
  bool contacts = true;
  // Tests only: after every step, check the whole froth with a fresh screen too and stop if
  // it finds a contact the running (incremental) screen did not.
  bool audit_contacts = false;
  // Tests only: after every topological process, evaluate the whole froth too and stop if
  // the local re-evaluation (RateEvaluator::update) differs from it in any bit.
  bool audit_local_rates = false;
  // A signal stops the run between two topological processes of one step once the step's
  // processes have taken this long (seconds); before that, at the end of the step.
  double interrupt_processes_after_s = 1.0;
};

// Throws InputError naming the first unusable parameter.
void check_run_params(const RunParams& p);

// Where a run is; saved with every checkpoint so that a resumed run continues bit for bit.
struct RunState {
  int64_t step = 0;
  int64_t next_row = 0;       // index k of the next scheduled row (0 = the row at step 0)
  int64_t next_snapshot = 0;  // index into snapshot_times
  int64_t rows = 0;           // rows written so far
  int64_t last_checkpoint_step = 0;
  int64_t last_row_step = -1;
  // Topological processes so far.
  int64_t events = 0;  // rows of the event log
  EventCounts counts;  // by kind (counters.hpp)
  double wall_s = 0.0;        // wall time of all invocations before this one
  double cpu_s = 0.0;         // CPU time (all threads) of all invocations before this one
  // Model time and the step size the integrator will take next (a fixed-step method: the
  // scene's dt). Checkpointed exactly, so that a method whose step varies resumes bit for bit.
  double t = 0.0;
  double dt = 0.0;
  // The shortest and longest step taken so far (model time; 0 before the first step).
  double dt_min = 0.0;
  double dt_max = 0.0;
};

struct SeriesRow {
  int64_t step = 0;
  double t = 0, t_tilde = 0;
  int32_t bubbles = 0;
  double mean_area = 0, energy_ratio = 0, mu2 = 0, gas_total = 0, area_error = 0;
  double max_speed = 0, wall_s = 0;
  // Shear (MODEL.md §8): the strain applied so far and the stress tensor's parts
  // (geometry/shear.hpp): sigma_xy, N1 = sigma_xx - sigma_yy, the film part's trace (E / A_box)
  // and the pressure part -(1/A_box) sum_b P_b A_b.
  double strain = 0, stress_xy = 0, n1 = 0, stress_film_trace = 0, pressure_part = 0;
  // The films' texture tensor <l l^T> (geometry/shear.hpp).
  double texture_xx = 0, texture_xy = 0, texture_yy = 0;
  // model.t1 = microscopic: the films held at this state (blocked four-fold junctions,
  // processes/hold.hpp); 0 under the rule all.
  int32_t held_films = 0;
  EventCounts counts;
};

struct TopoEvent;
struct Rates;

enum class RunEnd { Finished, Interrupted, WallBudget, Failed };
// RunResult::reason of a run that ended on RunParams::stop_speed.
inline constexpr const char* kReachedEquilibrium = "reached mechanical equilibrium";

// The stages of a step, as RunResult::stage_seconds and kStageNames order them
// (run/stages.hpp).
enum class Stage : int { Evaluate, Contacts, Processes, Outputs, Step };

struct RunResult {
  RunEnd end = RunEnd::Finished;
  std::string reason;  // what ended the run, for a person
  // Interrupted between two topological processes of a step: no checkpoint was written for
  // the state reached, a resume starts from the last checkpoint (if there is none, from the
  // start).
  bool interrupted_mid_step = false;
  int64_t step = 0;
  SeriesRow last;      // the state at the end
  double cpu_s = 0.0;  // CPU time of the whole run (all invocations, all threads)
  // The contact screen's work in this invocation (contact.hpp): whole-froth checks, local
  // catch-ups after processes, bubbles
  // checked again, pairs decided with exact predicates, steps taken back whose travel was
  // taken back out of the budgets.
  int64_t contact_full_checks = 0, contact_local_checks = 0, contact_bubble_checks = 0,
          contact_exact_tests = 0, contact_travel_taken_back = 0;
  // Steps taken back for contacts: one per screen that found any (a method of variable
  // steps handles all of a step's contacts that are apart at once, ContactScreen::collect).
  int64_t contact_retakes = 0;
  // Where this invocation's wall time went, by stage of the driver (kStageNames): the rate
  // evaluation at the start of each step, the contact screen (with the contacts it found,
  // each a step taken back and a process), the topological processes (with the re-evaluation
  // after each and the screen's catching up), the outputs (rows with their structure
  // measurements, snapshots, checkpoints, validation), and the integrator's step.
  static constexpr int kStages = 5;
  double stage_seconds[kStages] = {};
  double& seconds(Stage stage) { return stage_seconds[static_cast<int>(stage)]; }
};
inline constexpr const char* kStageNames[RunResult::kStages] = {"evaluate", "contacts", "processes",
                                                               "outputs", "step"};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void row(const SeriesRow& r) = 0;
  // Right after row(): the froth and the rates of that instant (rates.hpp), for
  // measurements that need more than the row (the structure by side number).
  virtual void row_state(const Froth& f, const Rates& rates) {
    (void)f;
    (void)rates;
  }
  // A validated froth at snapshot_times[index] (index = -1: the final froth).
  virtual void snapshot(const Froth& f, int64_t index) = 0;
  virtual void checkpoint(const Froth& f, const RunState& s) = 0;
  // One topological process, in the order they happen. `when` holds step, t, t_tilde,
  // bubbles, wall_s and the counters after it; its froth-wide statistics are left at zero.
  virtual void event(const TopoEvent& e, const SeriesRow& when) = 0;
  // The froth that failed, before the step that would have used it.
  virtual void failure(const Froth& f, const std::string& message) = 0;
  // About once a second: where the run is and how fast it goes.
  virtual void progress(const SeriesRow&, double steps_per_s, double eta_s) {
    (void)steps_per_s;
    (void)eta_s;
  }
  // Polled every step: true asks the driver to checkpoint and stop (SIGINT, SIGTERM).
  virtual bool interrupted() { return false; }
};

// Runs f from state s until an end condition. f and s are left at the end state.
RunResult run(Froth& f, const ModelParams& model, const RunParams& run, RunState& s,
              RunObserver& obs);

// The run's clock for model time t (t~ = t D sigma, or t when D sigma = 0).
double run_clock(const ModelParams& m, double t);

}  // namespace froth
