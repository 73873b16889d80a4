#include "dynamics/run/run.hpp"

#include <chrono>
#include <cmath>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/run/context.hpp"
#include "dynamics/run/schedule.hpp"
#include "dynamics/run/stages.hpp"
#include "geometry/errors.hpp"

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
  need(p.strain_end >= 0.0 && std::isfinite(p.strain_end), "stop.strain must be >= 0");
  need(p.stop_speed >= 0.0 && std::isfinite(p.stop_speed), "the equilibrium speed must be >= 0");
  need(p.t_tilde_end > 0.0 || p.max_steps > 0 || p.wall_seconds > 0.0 || p.stop_bubbles > 0 ||
           p.stop_speed > 0.0 || p.strain_end > 0.0,
       "the run has no end: set stop.t_tilde, stop.steps, stop.wall_seconds, stop.bubbles or "
       "stop.strain");
  need(p.series_per_decade >= 1, "output.series_per_decade must be >= 1");
  need(p.series_first > 0.0 && std::isfinite(p.series_first), "output.series_first must be > 0");
  need(p.series_interval >= 0.0, "output.series_interval must be >= 0");
  // The snapshot times the run uses (the interval and log schedules are merged into them by
  // snapshot_schedule, which checks their keys).
  check_snapshot_list(p.snapshot_times);
  need(p.checkpoint_steps >= 0 && p.checkpoint_seconds >= 0.0,
       "output.checkpoint_steps and output.checkpoint_seconds must be >= 0");
  need(p.validate_steps >= 0, "output.validate_steps must be >= 0");
  check_adaptive_params(p.adaptive);  // whatever the method: a bad tolerance is a mistake
  make_integrator(p.integrator, p.adaptive);  // throws for an unknown name
}

namespace {

// The time since the last lap goes to a stage.
class StageTimer {
 public:
  explicit StageTimer(RunResult& r) : result_(r), mark_(Clock::now()) {}
  void lap(Stage stage) {
    const Clock::time_point now = Clock::now();
    result_.seconds(stage) += std::chrono::duration<double>(now - mark_).count();
    mark_ = now;
  }

 private:
  RunResult& result_;
  Clock::time_point mark_;
};

// The steps of the run until a stage ends it (stages.hpp).
void step_until_end(RunContext& ctx) {
  StageTimer timer(ctx.result);
  for (;;) {
    stage::evaluate(ctx);
    timer.lap(Stage::Evaluate);
    if (ctx.audit_failed) break;
    if (stage::retake_shorter(ctx)) continue;
    const stage::Screened c = stage::screen_contacts(ctx);
    timer.lap(Stage::Contacts);
    if (c == stage::Screened::Stop) break;
    if (c == stage::Screened::Again) continue;  // evaluate again on the new topology, step again
    // A step that the screen let through is accepted: only then does the count of contacts
    // without an accepted step start again. (Reset after every clean screen, it let a step
    // that met the same contact every time it was taken again, its films flattened by the
    // contact and bulged again by the step, loop forever: a tiny high-pressure bubble.)
    if (ctx.stepped) {
      ctx.contacts_without_step = 0;
      ctx.contact_bubble = -1;
      ctx.contacts_of_bubble = 0;
      ctx.contact_rows.clear();
      ctx.step_cap = 0.0;
    }
    const bool processed_ok = stage::processes(ctx) && stage::settle(ctx);
    timer.lap(Stage::Processes);
    if (!processed_ok) break;
    FROTH_ASSERT(sizes_in_step(ctx.froth), "the processes left the froth's arrays out of step");
    FROTH_ASSERT(ctx.rates.vx.size() == static_cast<size_t>(ctx.froth.num_vertices()) &&
                     ctx.rates.dgas.size() == static_cast<size_t>(ctx.froth.num_bubbles()),
                 "the rates do not describe the froth after its processes");
    FROTH_ASSERT(ctx.topology.changes().vertices.empty() && ctx.topology.changes().moves.empty(),
                 "changes left unread after the processes");
    if (!stage::numerics(ctx)) break;
    bool row_done = false;
    const bool go_on = stage::outputs(ctx, row_done) && !stage::end(ctx, row_done) && !stage::checkpoint(ctx);
    if (go_on) stage::progress(ctx);
    timer.lap(Stage::Outputs);
    if (!go_on) break;
    const int32_t vertices = ctx.froth.num_vertices();
    stage::advance(ctx);
    timer.lap(Stage::Step);
    FROTH_ASSERT(ctx.froth.num_vertices() == vertices && sizes_in_step(ctx.froth),
                 "a step changed the network");
  }
}

}  // namespace

RunResult run(Froth& f, const ModelParams& model, const RunParams& p, RunState& s,
              RunObserver& obs) {
  check_model_params(model);
  check_run_params(p);
  RunContext ctx(f, model, p, s, obs);
  step_until_end(ctx);
  RunResult& result = ctx.result;
  const ContactStats& screened = ctx.screen.stats();
  result.contact_full_checks = screened.full_checks;
  result.contact_local_checks = screened.local_checks;
  result.contact_bubble_checks = screened.bubble_checks;
  result.contact_exact_tests = screened.exact_tests;
  result.contact_travel_taken_back = screened.travel_taken_back;
  result.step = s.step;
  s.wall_s = ctx.wall_now();
  s.cpu_s = result.cpu_s = ctx.cpu_now();
  result.last = ctx.make_row(s.wall_s);
  return result;
}

}  // namespace froth
