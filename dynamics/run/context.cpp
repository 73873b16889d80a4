#include "dynamics/run/context.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include "dynamics/run/counters.hpp"
#include "geometry/shear.hpp"
#include "geometry/stats.hpp"
#include "geometry/validate.hpp"

namespace froth {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

RunContext::RunContext(Froth& f, const ModelParams& m, const RunParams& p, RunState& s,
                       RunObserver& o)
    : froth(f),
      model(m),
      params(p),
      state(s),
      observer(o),
      integrator(make_integrator(p.integrator, p.adaptive, m, p.dt)),
      evaluator(m),
      topology(m),
      thresholds(m),
      audit_evaluator(m),
      started(Clock::now()),
      wall_base(s.wall_s),
      cpu_base(s.cpu_s - process_cpu_seconds()),
      last_checkpoint_time(started),
      last_progress(started),
      progress_step(s.step) {
  rates.resize(f);
  topology.keep_index(true);
  // The evaluator's layout and the screen's budgets follow the processes' compaction.
  topology.listen(&evaluator);
  topology.listen(&screen);
  state.t = f.time;
  if (!(state.dt > 0.0)) state.dt = integrator->first_step(f, p.dt);
  if (p.contacts) {
    evaluator.set_envelope(&screen.envelope_center(), screen.envelope_width());
    integrator->set_motion(&screen.motion());
    // A method that retakes a step shorter takes long ones: every contact of a step at once.
    screen.collect(integrator->adaptive());
    // The screen's bound on the affine flow needs the bubbles' heights (stages.cpp, shear_flow).
    if (m.shear.active()) evaluator.set_track_heights(true);
  }
}

SeriesRow RunContext::make_row(double wall) const {
  SeriesRow r;
  r.step = state.step;
  r.t = froth.time;
  r.t_tilde = run_clock(model, froth.time);
  r.bubbles = froth.num_bubbles();
  const double N = r.bubbles;
  r.mean_area = froth.box.area() / N;
  r.energy_ratio = energy_ratio(model.sigma * evaluator.total_length(), N, r.mean_area, model.sigma);
  r.mu2 = side_number_mu2(evaluator.sides());
  r.gas_total = evaluator.total_gas();
  r.area_error = std::fabs(evaluator.total_area() - froth.box.area()) / froth.box.area();
  r.max_speed = evaluator.max_speed();
  r.wall_s = wall;
  const Stress stress = froth_stress(froth, model.sigma);
  r.strain = froth.strain;
  r.stress_xy = stress.xy();
  r.n1 = stress.n1();
  r.stress_film_trace = stress.film_trace();
  r.pressure_part = stress.pressure;
  const Texture texture = film_texture(froth);
  r.texture_xx = texture.xx;
  r.texture_xy = texture.xy;
  r.texture_yy = texture.yy;
  r.held_films = static_cast<int32_t>(rates.held.size());
  r.counts = state.counts;
  return r;
}

SeriesRow RunContext::event_time() const {
  SeriesRow r;
  r.step = state.step;
  r.t = froth.time;
  r.t_tilde = run_clock(model, froth.time);
  r.bubbles = froth.num_bubbles();
  r.wall_s = wall_now();
  r.counts = state.counts;
  return r;
}

void RunContext::fail(const std::string& why) {
  std::ostringstream m;
  m.precision(10);
  m << "step " << state.step << " (t = " << froth.time << ", t~ = " << run_clock(model, froth.time)
    << "): " << why;
  result.end = RunEnd::Failed;
  result.reason = m.str();
  observer.failure(froth, result.reason);
}

bool RunContext::check(const char* when) {
  const ValidationReport v = validate(froth);
  if (v.valid()) return true;
  std::string why = std::string("the froth failed validation ") + when + ":";
  for (size_t i = 0; i < v.problems.size() && i < 10; ++i) why += "\n  " + v.problems[i].message;
  if (v.problems_total > 10) why += "\n  and " + std::to_string(v.problems_total - 10) + " more";
  fail(why);
  return false;
}

// The bubbles of a process leave the area rates measured along the trajectory until the next
// series row (Froth::bubble_row_area): their areas changed by the process, not by the flow.
void RunContext::untrack(const TopoEvent& ev) {
  for (size_t k = 0; k < ev.bubbles.size(); ++k) {
    int32_t b = k < ev.index_after.size() ? ev.index_after[k] : -1;
    if (k < ev.sides_after.size() && ev.sides_after[k] == 0) continue;  // vanished
    // A later process of the same contact may have moved it (never seen; found by its id).
    if (b < 0 || b >= froth.num_bubbles() || froth.bubble_id[b] != ev.bubbles[k])
      b = static_cast<int32_t>(std::find(froth.bubble_id.begin(), froth.bubble_id.end(), ev.bubbles[k]) -
                               froth.bubble_id.begin());
    if (b < froth.num_bubbles()) froth.bubble_row_area[b] = 0.0;
  }
}

bool RunContext::record(bool contact) {
  EventSides sides;
  for (TopoEvent& ev : events) {
    if (contact && ev.kind == EventKind::T1) ev.kind = EventKind::Contact;
    sides.kind = event_kind_name(ev.kind);
    sides.triangle_pair = ev.repair.triangle_pair;
    sides.bubbles = ev.bubbles;
    sides.before = ev.sides_before;
    sides.after = ev.sides_after;
    const std::string broke = side_bookkeeping.add(sides);
    if (!broke.empty()) {
      fail("side bookkeeping (MODEL.md §9): " + broke);
      return false;
    }
    count_event(state.counts, ev.kind, ev.macroscopic, ev.sides_at_ell);
    untrack(ev);
    ++state.events;
    observer.event(ev, event_time());
  }
  return true;
}

}  // namespace froth
