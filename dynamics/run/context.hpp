// The state of a run, shared by the stages of its step (stages.hpp): what the run works on
// (the froth, the model, the parameters, the run state, the observer), the engine that steps
// it (the integrator, the rate evaluator, the contact screen, the topology engine), where the
// current step is, and the clocks. The stages read and write it; nothing else does.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/processes/contact.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/processes/triggers.hpp"
#include "dynamics/rates.hpp"
#include "dynamics/run/run.hpp"
#include "geometry/bookkeeping.hpp"

namespace froth {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0);
// CPU time of this process, all threads.
double process_cpu_seconds();

struct RunContext {
  RunContext(Froth& f, const ModelParams& m, const RunParams& p, RunState& s, RunObserver& o);
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  // What the run works on.
  Froth& froth;
  const ModelParams& model;
  const RunParams& params;
  RunState& state;
  RunObserver& observer;

  // The engine.
  const std::unique_ptr<Integrator> integrator;
  RateEvaluator evaluator;
  Rates rates;       // of the current state
  Rates prev_rates;  // the rates the last step advanced with (to step back on a contact)
  ContactScreen screen;
  TopologyEngine topology;
  const Thresholds thresholds;
  std::vector<TopoEvent> events;  // of the process (or contact) under way
  std::vector<TopoEvent> step_events;  // flattens on the state the step made, until it passes the screen
  RateEvaluator audit_evaluator;  // RunParams::audit_local_rates
  Rates audit_rates;

  // Where the step is.
  bool processed = false;     // the step had topological processes
  bool audit_failed = false;  // the rate audit found a difference
  bool stepped = false;       // the state is one step from the one prev_rates was evaluated at
  bool stage_failed = false;  // a stage inside the last step met a state the model cannot evaluate
  int64_t contacts_without_step = 0;  // contacts handled without an accepted step in between
  // The bubble (stable id) of the last of them and how many in a row were its (the pinch of
  // a triangle, triggers.hpp).
  int64_t contact_bubble = -1, contacts_of_bubble = 0;
  // The same for the contacts handled together (resolve_contacts): each bubble of the last
  // batch, with its contacts in a row; and scratch marks of the bubbles a batch touched.
  std::vector<std::pair<int64_t, int64_t>> contact_rows;
  std::vector<char> contact_touched;
  double step_cap = 0.0;  // > 0: the step retaken (repeated contacts, a state it could not evaluate) is at most this
  std::vector<double> back_x, back_y;  // step_back(): the positions it leaves (kept buffers)
  double last_dt = 0.0, t_before = 0.0;  // the last step: its size, the time before it
  double last_reach = 0.0;               // and how far its vertices went at most
  double last_strain_step = 0.0;         // the strain its affine flow added (MODEL.md §8)
  double last_flow_reach = 0.0;          // and the flow's reach bound for the screen (motion.hpp)

  // The clocks.
  const Clock::time_point started;
  const double wall_base;  // wall time of earlier invocations
  const double cpu_base;   // CPU time of earlier invocations, less this process's before the run
  Clock::time_point last_checkpoint_time, last_progress;
  int64_t progress_step;

  RunResult result;

  double wall_now() const { return wall_base + seconds_since(started); }
  double cpu_now() const { return cpu_base + process_cpu_seconds(); }
  double ell2_now() const { return thresholds.ell2(froth.box.area(), froth.num_bubbles()); }
  // A row of the time series at this state (the froth-wide values from the evaluator).
  SeriesRow make_row(double wall) const;
  // When an event happens: step, time, bubbles, wall time and the counters, without the
  // froth-wide statistics of a row (a sum over the froth for every process would make a
  // process cost of order N).
  SeriesRow event_time() const;
  // Ends the run as failed, the message prefixed with where it is; the observer gets the froth.
  void fail(const std::string& why);
  // Full validation; on failure reports and returns false.
  bool check(const char* when);
  // Counts the processes in `events` (a contact's T1s as contact T1s) and hands them to the
  // observer, after checking each one's side bookkeeping (MODEL.md §9; on a failure it ends
  // the run as failed and returns false: the process broke the froth's topology rules).
  bool record(bool contact);
  void untrack(const TopoEvent& ev);
  SideBookkeeping side_bookkeeping;
};

}  // namespace froth
