#include "dynamics/run/run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <sstream>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/processes/contact.hpp"
#include "dynamics/processes/topology.hpp"
#include "dynamics/processes/triggers.hpp"
#include "dynamics/rates.hpp"
#include "geometry/errors.hpp"
#include "geometry/exact/exact_checks.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth {

double run_clock(const ModelParams& m, double t) {
  const double rate = m.D * m.sigma;
  return rate > 0.0 ? t * rate : t;
}

void check_run_params(const RunParams& p) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError(what);
  };
  need(p.dt > 0.0 && std::isfinite(p.dt), "integrator.dt must be a positive number");
  need(p.threads >= 0, "integrator.threads must be >= 0 (0 = all)");
  need(p.t_tilde_end >= 0.0 && std::isfinite(p.t_tilde_end), "stop.t_tilde must be >= 0");
  need(p.stop_bubbles >= 0, "stop.bubbles must be >= 0");
  need(p.wall_seconds >= 0.0, "stop.wall_seconds must be >= 0");
  need(p.max_steps >= 0, "stop.steps must be >= 0");
  need(p.t_tilde_end > 0.0 || p.max_steps > 0 || p.wall_seconds > 0.0 || p.stop_bubbles > 0,
       "the run has no end: set stop.t_tilde, stop.steps, stop.wall_seconds or stop.bubbles");
  need(p.series_per_decade >= 1, "output.series_per_decade must be >= 1");
  need(p.series_first > 0.0 && std::isfinite(p.series_first), "output.series_first must be > 0");
  need(p.series_interval >= 0.0, "output.series_interval must be >= 0");
  for (size_t i = 0; i < p.snapshot_times.size(); ++i) {
    need(p.snapshot_times[i] >= 0.0, "output.snapshot_t_tilde values must be >= 0");
    need(i == 0 || p.snapshot_times[i] > p.snapshot_times[i - 1],
         "output.snapshot_t_tilde must be increasing");
  }
  need(p.checkpoint_steps >= 0 && p.checkpoint_seconds >= 0.0,
       "output.checkpoint_steps and output.checkpoint_seconds must be >= 0");
  need(p.validate_steps >= 0, "output.validate_steps must be >= 0");
  check_adaptive_params(p.adaptive);  // whatever the method: a bad tolerance is a mistake
  make_integrator(p.integrator, p.adaptive);  // throws for an unknown name
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this process, all threads.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Clock value of scheduled row k >= 1 (row 0 is step 0).
double row_time(const RunParams& p, int64_t k) {
  if (p.series_interval > 0.0) return p.series_interval * static_cast<double>(k);
  return p.series_first * std::pow(10.0, static_cast<double>(k - 1) / p.series_per_decade);
}

template <class T>
std::string list(const std::vector<T>& ids, const char* what) {
  std::ostringstream s;
  s << what;
  for (size_t i = 0; i < ids.size() && i < 10; ++i) s << (i ? ", " : " ") << ids[i];
  if (ids.size() > 10) s << " and " << ids.size() - 10 << " more";
  return s.str();
}

// The driver: one context (the froth, the model, the schedule, the evaluator, the screen, the
// topology engine, the clocks) and the stages of one step as its member functions, in the
// order run() calls them:
//   evaluate      rates of the current state (MODEL.md §3)
//   screen        contacts of films (contact.hpp): a contact takes the step back, is resolved
//                 and the step is taken again
//   processes     T1 and T2 one after another, each on the froth the previous one left
//   settle        the screen catches up on what the processes changed; validation after
//                 processes; side numbers at ell^2
//   numerics      a non-finite or unphysical state stops the run
//   outputs       the rows, snapshots due at this step
//   end           an end condition: last row, final snapshot and checkpoint
//   checkpoint    on schedule, on the wall budget, on a signal (then stop)
//   progress      about once a second
//   advance       one step of the integrator
class Driver {
 public:
  Driver(Froth& froth, const ModelParams& m, const RunParams& params, RunState& state,
         RunObserver& observer)
      : f(froth), model(m), p(params), s(state), obs(observer),
        integrator(make_integrator(params.integrator, params.adaptive, m, params.dt)), eval(m), topo(m), th(m), t0(Clock::now()),
        wall_base(state.wall_s), cpu_base(state.cpu_s - process_cpu_seconds()), last_checkpoint_time(t0), last_progress(t0),
        progress_step(state.step) {
    rates.resize(f);
    topo.keep_index(true);
    // The evaluator's layout and the screen's budgets follow the processes' compaction.
    topo.listen(&eval);
    topo.listen(&screen);
    s.t = f.time;
    if (!(s.dt > 0.0)) s.dt = p.dt;
    if (p.contacts) {
      eval.set_envelope(&screen.envelope_center(), screen.envelope_width());
      integrator->set_motion(&screen.motion());
    }
  }

  RunResult go() {
    Clock::time_point mark = Clock::now();
    auto lap = [&](int stage) {  // the time since the last lap goes to `stage`
      const Clock::time_point now = Clock::now();
      result.stage_seconds[stage] += std::chrono::duration<double>(now - mark).count();
      mark = now;
    };
    for (;;) {
      evaluate();
      lap(0);
      if (audit_failed) break;
      const Screened c = screen_contacts();
      lap(1);
      if (c == Screened::Stop) break;
      if (c == Screened::Again) continue;  // evaluate again on the new topology, step again
      // A step that the screen let through is accepted: only then does the count of contacts
      // without an accepted step start again. (Reset after every clean screen, it let a step
      // that met the same contact every time it was taken again, its films flattened by the
      // contact and bulged again by the step, loop forever: a tiny high-pressure bubble.)
      if (stepped) contact_guard = 0;
      const bool processed_ok = processes() && settle();
      lap(2);
      if (!processed_ok) break;
      if (!numerics()) break;
      bool row_done = false;
      const bool go_on = outputs(row_done) && !end(row_done) && !checkpoint();
      if (go_on) progress();
      lap(3);
      if (!go_on) break;
      advance();
      lap(4);
    }
    result.contact_full_checks = screen.stats().full_checks;
    result.contact_local_checks = screen.stats().local_checks;
    result.contact_bubble_checks = screen.stats().bubble_checks;
    result.contact_exact_tests = screen.stats().exact_tests;
    result.contact_travel_taken_back = screen.stats().travel_taken_back;
    result.step = s.step;
    s.wall_s = wall_now();
    s.cpu_s = result.cpu_s = cpu_now();
    result.last = make_row(s.wall_s);
    return result;
  }

 private:
  enum class Screened { Go, Again, Stop };

  Froth& f;
  const ModelParams& model;
  const RunParams& p;
  RunState& s;
  RunObserver& obs;
  const std::unique_ptr<Integrator> integrator;
  RateEvaluator eval;
  RateEvaluator audit_eval{model};  // RunParams::audit_local_rates
  Rates audit;
  bool processed = false;  // the step had topological processes
  bool audit_failed = false;
  std::vector<double> back_x, back_y;  // step_back(): the positions it leaves
  double last_dt = 0.0, t_before = 0.0;  // the last step: its size, the time before it
  double last_reach = 0.0;                 // and how far its vertices went at most
  Rates rates, prev;  // prev: the rates the last step advanced with (to step back on a contact)
  ContactScreen screen;
  TopologyEngine topo;
  const Thresholds th;
  std::vector<TopoEvent> events;
  bool stepped = false;       // the state is one step from the one `prev` was evaluated at
  bool stage_failed = false;  // a stage inside the last step met a state the model cannot evaluate
  int64_t contact_guard = 0;  // contacts handled without an accepted step in between
  const Clock::time_point t0;
  const double wall_base;  // wall time of earlier invocations
  const double cpu_base;   // CPU time of earlier invocations, less this process's before the run
  Clock::time_point last_checkpoint_time, last_progress;
  int64_t progress_step;
  RunResult result;

  double wall_now() const { return wall_base + seconds_since(t0); }
  double cpu_now() const { return cpu_base + process_cpu_seconds(); }
  double ell2_now() const { return th.ell2(f.box.area(), f.num_bubbles()); }

  SeriesRow make_row(double wall) const {
    SeriesRow r;
    r.step = s.step;
    r.t = f.time;
    r.t_tilde = run_clock(model, f.time);
    r.bubbles = f.num_bubbles();
    const double N = r.bubbles;
    r.mean_area = f.box.area() / N;
    r.energy_ratio = energy_ratio(model.sigma * eval.total_length(), N, r.mean_area, model.sigma);
    r.mu2 = side_number_mu2(eval.sides());
    r.gas_total = eval.total_gas();
    r.area_error = std::fabs(eval.total_area() - f.box.area()) / f.box.area();
    r.max_speed = eval.max_speed();
    r.wall_s = wall;
    r.counts = s.counts;
    return r;
  }

  // When an event happens: step, time, bubbles, wall time and the counters, without the
  // froth-wide statistics of a row (a sum over the froth for every process would make a
  // process cost of order N).
  SeriesRow event_time() const {
    SeriesRow r;
    r.step = s.step;
    r.t = f.time;
    r.t_tilde = run_clock(model, f.time);
    r.bubbles = f.num_bubbles();
    r.wall_s = wall_now();
    r.counts = s.counts;
    return r;
  }

  // The next due process: the smallest bubble below the T2 area, else the shortest film below
  // the T1 length that is not a fresh one (triggers.hpp). -1 if none.
  int32_t next_trigger(bool& is_t2) const {
    int32_t best = -1;
    double best_v = 0.0;
    if (eval.flags().small_bubbles > 0) {
      for (int32_t b : eval.small_bubbles())
        if (best < 0 || eval.area()[b] < best_v) {
          best = b;
          best_v = eval.area()[b];
        }
      is_t2 = true;
      return best;
    }
    for (int32_t e : eval.short_films()) {
      const double d = norm(f.chord(2 * e));
      if (th.fresh(f.time, f.film_fresh_until[e], d)) continue;  // just made
      if (best < 0 || d < best_v) {
        best = e;
        best_v = d;
      }
    }
    is_t2 = false;
    return best;
  }

  void fail(const std::string& why) {
    std::ostringstream m;
    m.precision(10);
    m << "step " << s.step << " (t = " << f.time << ", t~ = " << run_clock(model, f.time)
      << "): " << why;
    result.end = RunEnd::Failed;
    result.reason = m.str();
    obs.failure(f, result.reason);
  }

  // Full validation; on failure reports and returns false.
  bool check(const char* when) {
    const ValidationReport v = validate(f);
    if (v.valid()) return true;
    std::string why = std::string("the froth failed validation ") + when + ":";
    for (size_t i = 0; i < v.problems.size() && i < 10; ++i) why += "\n  " + v.problems[i].message;
    if (v.problems_total > 10) why += "\n  and " + std::to_string(v.problems_total - 10) + " more";
    fail(why);
    return false;
  }

  // Counts the processes in `events` and hands them to the observer.
  void record(bool contact) {
    EventCounts& c = s.counts;
    for (TopoEvent& ev : events) {
      switch (ev.kind) {
        case EventKind::T1:
        case EventKind::Contact:
          ++c[Counter::T1Total];
          c[Counter::T1Macro] += ev.macroscopic;
          if (contact) {
            ev.kind = EventKind::Contact;
            ++c[Counter::T1Contact];
          }
          break;
        case EventKind::T1Reverted: ++c[Counter::T1Reverted]; break;
        case EventKind::Flatten: ++c[Counter::Flatten]; break;
        case EventKind::T2: {
          const int n = ev.sides_at_ell;
          ++c[n == 3 ? Counter::T2_3 : n == 4 ? Counter::T2_4 : n == 5 ? Counter::T2_5 : Counter::T2Other];
          break;
        }
      }
      ++s.events;
      obs.event(ev, event_time());
    }
  }

  // Stage: the rates of the current state.
  void evaluate() {
    // Straight films: whatever curvature the input or a topological process gave a film.
    if (model.curvature == CurvatureLevel::Straight) std::fill(f.kappa.begin(), f.kappa.end(), 0.0);
    std::swap(rates, prev);
    eval.set_ell2(ell2_now());
    eval.evaluate(f, rates);
    // The layout update() left (bubbles moved to its end) evaluated in full, against a fresh one.
    if (p.audit_local_rates && processed && !audit_rates()) audit_failed = true;
  }

  // A contact (contact.hpp) found in the state the last step made. Every rule works on the
  // froth of the step before (the step is taken back: state minus dt times the rates it
  // used), which had no contact, so no process ever works on crossed films; the step is then
  // taken again. The rules, by where the two films of the bubble touch:
  //  - they flank one film e: the bubble is pinched at e, which was about to vanish in a T1;
  //    the T1 is done now (a "contact" T1, TopologyEngine::t1 with the walls). Across a short
  //    chain of films (up to kMaxChain) the bubble is pinched at the chain: the T1 on its
  //    shortest film is done (the others follow as the walls keep touching);
  //  - they share a vertex and meet again elsewhere: two circular arcs leave the vertex with
  //    a corner angle smaller than the turning of their arcs (a cusp, typically right after a
  //    contact T1 while the vertex is still far from 120 degrees). The curvature of the two
  //    films is the variable out of step (it relaxes toward the Laplace value at rate
  //    Gamma sigma whatever the corner does), so both are halved ("flatten", up to four
  //    times, then straight) until the films are clear of each other; gas and chords are kept,
  //    areas change by the segment areas;
  //  - anything else (a bubble pinched between two films far apart on its boundary) would
  //    need a pinch-off, which froth does not model: the run stops at this step.
  void step_back() {
    topo.moved(last_reach);  // back where the step started: as far again
    back_x = f.x;  // kept buffers: no allocation once sized
    back_y = f.y;
    integrator->step_back(f, prev, last_dt);
    // The step's travel taken back out of the vertices' paths where the integrator can (its
    // own bound, rounded up), else the way back counted as travel too: every budget holds.
    if (p.contacts && screen.can_take_back(f) && integrator->take_back_motion(f, prev, last_dt))
      screen.took_step_back(f, back_x, back_y);
    else
      screen.add_motion(f, back_x, back_y);
    --s.step;
    f.time = integrator->adaptive() ? t_before : static_cast<double>(s.step) * p.dt;
    s.t = f.time;
    stepped = false;
  }

  bool flatten(const Contact& c, std::string& why) {
    const double k0[2] = {f.kappa[c.film_a], f.kappa[c.film_b]};
    const int32_t films[2] = {c.film_a, c.film_b};
    std::vector<int32_t> ends;
    for (int32_t e : films) {
      ends.push_back(f.he_origin[2 * e]);
      ends.push_back(f.he_origin[2 * e + 1]);
    }
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    TopoEvent ev;
    ev.kind = EventKind::Flatten;
    ev.bubbles.push_back(f.bubble_id[c.bubble]);
    ev.areas.push_back(bubble_area(f, c.bubble));
    for (int32_t e : films) {
      const int32_t other = f.he_bubble[2 * e] == c.bubble ? f.he_bubble[2 * e + 1] : f.he_bubble[2 * e];
      ev.bubbles.push_back(f.bubble_id[other]);
      ev.areas.push_back(bubble_area(f, other));
    }
    constexpr double kScales[] = {0.5, 0.25, 0.125, 0.0625, 0.0};
    for (int k = 0; k < 5; ++k) {
      for (int i = 0; i < 2; ++i) f.kappa[films[i]] = kScales[k] * k0[i];
      ValidationReport r;
      topo.check_curvatures(f, ends, r);
      if (r.valid()) {
        ev.repair.scale = kScales[k];
        events.push_back(ev);
        return true;
      }
      why = r.problems.front().message;
    }
    for (int i = 0; i < 2; ++i) f.kappa[films[i]] = k0[i];
    return false;
  }

  bool handle_contact(const Contact& c) {
    const bool flanking = !c.adjacent && c.between >= 0;
    if (!c.adjacent && !flanking) {
      fail("contact: " + c.describe() + "; froth has no process for this contact (a pinch-off)");
      return false;
    }
    if (!stepped) {
      fail("contact: " + c.describe() + "; there is no step to take back");
      return false;
    }
    if (++contact_guard > kMaxContactsPerStep) {  // it stops on the froth before the step, valid
      step_back();
      fail("contact: " + c.describe() + "; more than " + std::to_string(kMaxContactsPerStep) +
           " contacts without a step (the films are "
           "flattened and the step bulges them back; the froth before the step is kept)");
      return false;
    }
    step_back();
    events.clear();
    std::string why;
    if (flanking) {
      const std::array<int32_t, 2> walls = {c.film_a, c.film_b};
      topo.begin_processes();
      const bool done = topo.t1(f, c.between, ell2_now(), events, why, &walls);
      topo.end_processes();
      if (!done) {
        fail("contact: " + c.describe() + "; the T1 on film " + std::to_string(c.between) +
             " failed: " + why);
        return false;
      }
    } else if (!flatten(c, why)) {
      fail("contact: " + c.describe() + "; no flattening of the two films clears them: " + why);
      return false;
    }
    // The screen catches up around the process (and the bubbles its update had still to
    // check when it found the contact). A contact left there has no step to take back.
    if (!flanking) {
      EditLog& ch = topo.changes();
      for (int32_t e : {c.film_a, c.film_b})
        for (int k = 0; k < 2; ++k) ch.vertices.push_back(f.he_origin[2 * e + k]);
    }
    Contact left;
    const bool touching = screen.after_processes(f, topo.changes(), left);
    topo.changes().clear();
    if (touching) {
      fail("contact: " + left.describe() + ", left after the contact " + c.describe() +
           " was handled; there is no step to take back");
      return false;
    }
    record(true);
    if (p.validate_processes && !check("after a contact process")) return false;
    return true;
  }

  // Stage: contacts in the state the last step made.
  Screened screen_contacts() {
    if (!p.contacts || eval.flags().failed()) return Screened::Go;  // numerics() reports it
    Contact c;
    if (screen.update(f, eval, c)) return handle_contact(c) ? Screened::Again : Screened::Stop;
    if (p.audit_contacts) {
      ContactScreen fresh;
      Contact missed;
      if (fresh.update(f, eval, missed)) {
        fail("contact screen audit: a full check finds " + missed.describe() +
             ", the running screen did not");
        return Screened::Stop;
      }
    }
    return Screened::Go;
  }

  // Stage: the topological processes due, one after another, each on the froth the previous
  // one left. False stops the run (a process failed, or a signal between processes).
  bool processes() {
    topo.begin_processes();
    const bool ok = process_all();
    topo.end_processes();
    return ok;
  }
  bool process_all() {
    const auto processes_start = Clock::now();
    processed = false;
    for (int guard = 0; eval.flags().triggered() && !eval.flags().failed(); ++guard) {
      // A step can hold hundreds of processes (a fresh froth of 1e6 bubbles: minutes of
      // them). Once they have taken p.interrupt_processes_after_s, a signal stops the run
      // between two of them: the froth is then part way through its step, so no checkpoint is
      // written and the run resumes from the last one. (A signal during a short step waits for
      // its end and its checkpoint, as between steps.)
      if (guard > 0 && seconds_since(processes_start) >= p.interrupt_processes_after_s &&
          obs.interrupted()) {
        result.end = RunEnd::Interrupted;
        result.reason = "interrupted during the topological processes of step " +
                        std::to_string(s.step) + " (the froth goes back to the last checkpoint, step " +
                        std::to_string(s.last_checkpoint_step) + "); resume to go on";
        result.interrupted_mid_step = true;
        return false;
      }
      bool is_t2 = false;
      const int32_t which = next_trigger(is_t2);
      if (which < 0) break;  // only fresh films are short
      if (guard > kMaxProcessesPerStep) {
        fail("more than " + std::to_string(kMaxProcessesPerStep) + " topological processes in one step");
        return false;
      }
      events.clear();
      std::string why;
      const double ell2 = ell2_now();
      const EditLog& ch = topo.changes();
      const size_t vertices_from = ch.vertices.size();
      const bool ok = is_t2 ? topo.t2(f, which, ell2, events, why) : topo.t1(f, which, ell2, events, why);
      if (!ok) {
        fail("topological process failed: " + why);
        return false;
      }
      // The rates again, where the process changed them (the same bits as a full evaluation).
      eval.set_ell2(ell2_now());
      eval.update(f, rates, ch.vertices, vertices_from);
      processed = true;
      if (p.audit_local_rates && !audit_rates()) return false;
      record(false);
    }
    return true;
  }

  // RunParams::audit_local_rates: the local re-evaluation against a full one.
  bool audit_rates() {
    audit_eval.set_ell2(ell2_now());
    audit_eval.evaluate(f, audit);
    const std::string d = eval.compare(audit_eval, rates, audit);
    if (d.empty()) return true;
    fail("rate audit: after a topological process the evaluation differs from a full one in the " + d);
    return false;
  }

  // Stage: after the processes of the step.
  bool settle() {
    if (p.contacts) {
      Contact c;
      if (screen.after_processes(f, topo.changes(), c)) {
        fail("contact after a topological process: " + c.describe());
        return false;
      }
    }
    topo.changes().clear();
    if (p.validate_processes && !events.empty() && !check("after a topological process")) return false;
    // Side numbers of bubbles whose area first falls below ell^2 (for the T2_n statistics).
    // After processes the count is not kept (RateEvaluator::update): scan.
    if (eval.flags().newly_below_ell > 0 || processed)
      for (int32_t b : eval.unrecorded_below(f, ell2_now())) f.bubble_sides_at_ell[b] = eval.sides()[b];
    return true;
  }

  // Stage: a numerical failure found by the evaluation stops the run, naming the elements.
  bool numerics() {
    if (stage_failed) {
      fail("numerical failure inside step " + std::to_string(s.step) + " of the " + integrator->name() +
           " integrator: one of its stages met a film beyond a semicircle or a non-finite value "
           "(is dt below the stability limit l_min / (gamma sigma)?); the froth is kept as it was "
           "before that step");
      return false;
    }
    if (!eval.flags().failed()) return true;
    std::vector<std::string> parts;
    if (!eval.failing_vertices(f).empty())
      parts.push_back(list(eval.failing_vertices(f), "vertices at non-finite positions:"));
    if (!eval.failing_films().empty())
      parts.push_back(list(eval.failing_films(), "films curved beyond a semicircle or not finite:"));
    if (!eval.failing_bubbles().empty())
      parts.push_back(list(eval.failing_bubbles(), "bubbles with non-positive area or bad gas:"));
    std::string why = "numerical failure (is dt below the stability limit l_min / (gamma sigma)?): ";
    for (size_t i = 0; i < parts.size(); ++i) why += (i ? "; " : "") + parts[i];
    fail(why);
    return false;
  }

  // Stage: the row and the snapshots due at this step. row_done: a row was written.
  bool outputs(bool& row_done) {
    const double clock = run_clock(model, f.time);
    if (s.next_row == 0 || clock >= row_time(p, s.next_row)) {
      obs.row(make_row(wall_now()));
      obs.row_state(f, rates);
      ++s.rows;
      s.last_row_step = s.step;
      row_done = true;
      if (s.next_row == 0) s.next_row = 1;
      if (p.series_interval > 0.0) {
        // Directly, not one row time at a time: an interval far below the step would take
        // forever (and a row is written at most once a step anyway).
        const double k = std::floor(clock / p.series_interval) + 1.0;
        s.next_row = k < 9e18 ? std::max(s.next_row, static_cast<int64_t>(k))
                              : std::numeric_limits<int64_t>::max();
      }
      while (s.next_row < std::numeric_limits<int64_t>::max() && clock >= row_time(p, s.next_row))
        ++s.next_row;
    }
    if (s.next_snapshot < static_cast<int64_t>(p.snapshot_times.size()) &&
        clock >= p.snapshot_times[s.next_snapshot]) {
      if (!check("at a snapshot")) return false;
      obs.snapshot(f, s.next_snapshot);
      while (s.next_snapshot < static_cast<int64_t>(p.snapshot_times.size()) &&
             clock >= p.snapshot_times[s.next_snapshot])
        ++s.next_snapshot;
    }
    return true;
  }

  // Stage: an end condition: the last row, the final snapshot and checkpoint. True: stop.
  bool end(bool row_done) {
    const double clock = run_clock(model, f.time);
    std::string reached;
    if (p.t_tilde_end > 0.0 && clock >= p.t_tilde_end) reached = "reached the end time";
    if (p.stop_bubbles > 0 && f.num_bubbles() <= p.stop_bubbles) reached = "reached stop.bubbles";
    if (p.max_steps > 0 && s.step >= p.max_steps) reached = "reached stop.steps";
    if (reached.empty()) return false;
    if (!row_done && s.last_row_step != s.step) {  // a resumed, finished run has it already
      obs.row(make_row(wall_now()));
      obs.row_state(f, rates);
      ++s.rows;
      s.last_row_step = s.step;
    }
    if (!check("at the end")) return true;
    obs.snapshot(f, -1);
    s.last_checkpoint_step = s.step;
    s.wall_s = wall_now();
    s.cpu_s = cpu_now();
    obs.checkpoint(f, s);
    result.end = RunEnd::Finished;
    result.reason = reached;
    return true;
  }

  // Stage: a checkpoint on schedule, on the wall budget or on a signal (the last two stop the
  // run), else the scheduled validation. True: stop.
  bool checkpoint() {
    const bool budget = p.wall_seconds > 0.0 && seconds_since(t0) >= p.wall_seconds;
    const bool interrupted = obs.interrupted();
    const bool due =
        s.step > s.last_checkpoint_step &&
        ((p.checkpoint_steps > 0 && s.step - s.last_checkpoint_step >= p.checkpoint_steps) ||
         (p.checkpoint_seconds > 0.0 && seconds_since(last_checkpoint_time) >= p.checkpoint_seconds));
    if (budget || interrupted || due) {
      if (!check("at a checkpoint")) return true;
      s.last_checkpoint_step = s.step;
      s.wall_s = wall_now();  // what a resumed run starts counting from
      s.cpu_s = cpu_now();
      obs.checkpoint(f, s);
      last_checkpoint_time = Clock::now();
      if (budget || interrupted) {
        result.end = budget ? RunEnd::WallBudget : RunEnd::Interrupted;
        result.reason = budget ? "used the wall-clock budget (stop.wall_seconds); resume to go on"
                               : "interrupted; resume to go on";
        return true;
      }
    } else if (p.validate_steps > 0 && s.step % p.validate_steps == 0) {
      if (!check("on schedule")) return true;
    }
    return false;
  }

  // Stage: where the run is and how fast it goes, about once a second.
  void progress() {
    if (seconds_since(last_progress) < 1.0) return;
    const double dt_wall = seconds_since(last_progress);
    const double rate = static_cast<double>(s.step - progress_step) / dt_wall;
    double eta = std::numeric_limits<double>::quiet_NaN();
    const double clock = run_clock(model, f.time);
    if (p.t_tilde_end > 0.0 && rate > 0.0)
      eta = (p.t_tilde_end - clock) / (run_clock(model, p.dt) * rate);
    obs.progress(make_row(wall_now()), rate, eta);
    last_progress = Clock::now();
    progress_step = s.step;
  }

  // Stage: one step.
  // How far a step of dt can move any vertex (the local-check index is kept while the sum
  // stays below its margin): the velocity is gamma sigma times a sum of three unit tensions.
  double step_reach(double dt) const { return 3.0 * model.gamma * model.sigma * dt * (1.0 + 1e-9); }

  // An adaptive method's next output or end (a row, a snapshot, stop.t_tilde) as model time,
  // if it comes within dt: the step is cut to land on it exactly. Infinite if none.
  double landing(double dt) const {
    double clock = std::numeric_limits<double>::infinity();
    if (s.next_row > 0 && s.next_row < std::numeric_limits<int64_t>::max()) clock = row_time(p, s.next_row);
    if (s.next_snapshot < static_cast<int64_t>(p.snapshot_times.size()))
      clock = std::min(clock, p.snapshot_times[s.next_snapshot]);
    if (p.t_tilde_end > 0.0) clock = std::min(clock, p.t_tilde_end);
    if (!std::isfinite(clock)) return clock;
    const double scale = run_clock(model, 1.0);
    double t = clock / scale;
    while (run_clock(model, t) < clock) t = std::nextafter(t, std::numeric_limits<double>::infinity());
    // (Within a hair of dt it lands too: a step of dt would stop short of t by round-off, and
    // the next step would be of 1e-13 or so, shorter than any method takes.)
    return t > s.t && t - s.t <= dt * (1.0 + 1e-9) ? t : std::numeric_limits<double>::infinity();
  }

  void advance() {
    const bool adaptive = integrator->adaptive();
    double h = p.dt, target = std::numeric_limits<double>::infinity();
    if (adaptive) {
      h = s.dt;
      target = landing(h);
      if (std::isfinite(target)) h = target - s.t;
    }
    const StepResult r = integrator->advance(f, rates, eval, h);
    last_dt = r.dt;
    // How far the vertices went, for the kept index of the local checks: the method's bound
    // if it has one (forward Euler: dt times the largest speed), else three unit tensions.
    last_reach = std::min(step_reach(h), r.reach);
    topo.moved(last_reach);
    if (!r.accepted) {  // back to where the step started; numerics() stops the run there
      integrator->step_back(f, rates, r.dt);
      stage_failed = true;
      return;
    }
    stepped = true;
    ++s.step;
    t_before = s.t;
    if (adaptive) {
      s.t = r.dt == h && std::isfinite(target) ? target : s.t + r.dt;
      f.time = s.t;
    } else {
      f.time = static_cast<double>(s.step) * p.dt;  // not accumulated: the same after a resume
      s.t = f.time;
    }
    s.dt = r.dt_next;
  }
};

}  // namespace

RunResult run(Froth& f, const ModelParams& model, const RunParams& p, RunState& s,
              RunObserver& obs) {
  check_model_params(model);
  check_run_params(p);
  return Driver(f, model, p, s, obs).go();
}

}  // namespace froth
