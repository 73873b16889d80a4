#include "dynamics/run/stages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dynamics/motion.hpp"
#include "dynamics/parallel.hpp"
#include "dynamics/processes/resolve_contact.hpp"
#include "dynamics/run/schedule.hpp"
#include "geometry/numerics.hpp"

namespace froth::stage {
namespace {

template <class T>
std::string list(const std::vector<T>& ids, const char* what) {
  std::ostringstream s;
  s << what;
  for (size_t i = 0; i < ids.size() && i < 10; ++i) s << (i ? ", " : " ") << ids[i];
  if (ids.size() > 10) s << " and " << ids.size() - 10 << " more";
  return s.str();
}

// The affine flow of an imposed shear (MODEL.md §8) by strain d: every vertex x -> x + d y
// (y in [0, Ly): no period crossed along y) and the box's tilt with the froth's strain. The
// relaxation's step already moved the vertices by their friction-limited velocities, so this
// is the flow relative to which their friction acts, integrated exactly (a splitting of the
// step, first order in dt for the coupling of the two).
// For the contact screen each vertex's path gains |d| `flow_reach` (rounded up; motion.hpp). The
// screen's bound is on how the films of one bubble move relative to each other, whatever
// translation the bubble as a whole makes (docs/contact_screen.md): drawn in its own frame
// (a bubble never wraps round the torus), the flow moves each vertex of a bubble by d y' for
// its height y' there, which is d y_c, a translation of the whole bubble, plus d (y' - y_c),
// so with y_c the middle of the bubble's extent along y each vertex moves at most |d| h / 2
// relative to it, h that extent. flow_reach = H / 2 + the step's reach, H the largest extent at
// the step's start (RateEvaluator::max_bubble_height) and the relaxation's step having moved
// each vertex by at most its reach: one bound for every vertex and every bubble. (Against
// |d| |y - Ly/2|, the flow's own displacement about the box's middle, this is Ly / H times
// smaller on average: rechecks of bubbles all over a large froth at every step of a multirate
// run are what it spares.)
// The local-check index is told that vertices moved by up to |d| Ly. The pass is its own
// (flow_pass.hpp, vectorised), not folded into the integrators' update passes: calling the
// vector code block by block from inside forward Euler's scalar update loop cost ten times
// the separate pass (measured: 110 against 11 us per step at 1e4 bubbles).
void shear_flow(RunContext& ctx, double d, double flow_reach) {
  Froth& f = ctx.froth;
  const int32_t V = f.num_vertices();
  const Box box = f.box;
  VertexMotion* m = ctx.params.contacts ? &ctx.screen.motion() : nullptr;
  if (m && (m->path.size() != static_cast<size_t>(V) || m->block_over.size() != VertexMotion::blocks(V)))
    m = nullptr;  // the screen checks the whole froth next (a new topology or size)
  const AffineFlow flow(d, box, flow_reach);
  const int32_t K = VertexMotion::kBlock, blocks = static_cast<int32_t>(VertexMotion::blocks(V));
  int64_t over = 0;
#pragma omp parallel for schedule(static) reduction(+ : over) if (f.num_bubbles() > kParallelBubbles)
  for (int32_t blk = 0; blk < blocks; ++blk) {
    const int32_t end = std::min(V, (blk + 1) * K);
    const int64_t local = flow.apply(f.x.data(), f.y.data(), m ? m->path.data() : nullptr,
                                     m ? m->limit.data() : nullptr, blk * K, end);
    if (local) {
      m->block_over[blk] = 1;
      over += local;
    }
  }
  if (m) m->over += over;
  const double rounding = VertexMotion::rounding(box);
  f.strain += d;
  f.box.set_strain(f.strain);
  const double reach = std::fabs(d) * box.Ly * (1.0 + numerics::kReachMargin) + rounding;
  ctx.last_reach += reach;
  ctx.topology.moved(reach);
}

// The shear rate at a fixed Peclet number now: Pe D sigma / <A>, <A> = A_box / N.
double fixed_pe_rate(const RunContext& ctx) {
  const ModelParams& m = ctx.model;
  return m.shear.pe * m.D * m.sigma * ctx.froth.num_bubbles() / ctx.froth.box.area();
}

// The largest |d strain / dt| of the flow over the next step.
double shear_rate_bound(const RunContext& ctx) {
  return ctx.model.shear.pe > 0.0 ? fixed_pe_rate(ctx) : ctx.model.shear.max_rate();
}

// RunParams::audit_local_rates: the local re-evaluation against a full one.
bool audit_rates(RunContext& ctx) {
  ctx.audit_evaluator.set_ell2(ctx.ell2_now());
  ctx.audit_evaluator.evaluate(ctx.froth, ctx.audit_rates);
  const std::string d = ctx.evaluator.compare(ctx.audit_evaluator, ctx.rates, ctx.audit_rates);
  if (d.empty()) return true;
  ctx.fail("rate audit: after a topological process the evaluation differs from a full one in the " + d);
  return false;
}

// The next due process: the smallest bubble below the T2 area, else the shortest film below
// the T1 length that is not a fresh one (triggers.hpp). -1 if none.
int32_t next_trigger(const RunContext& ctx, bool& is_t2) {
  const RateEvaluator& eval = ctx.evaluator;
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
  const Froth& f = ctx.froth;
  for (int32_t e : eval.short_films()) {
    const double d = norm(f.chord(2 * e));
    if (ctx.thresholds.fresh(f.time, f.film_fresh_until[e], d)) continue;  // just made
    if (best < 0 || d < best_v) {
      best = e;
      best_v = d;
    }
  }
  is_t2 = false;
  return best;
}

// The contacts of one screen update (ContactScreen::collect), on the froth before the step:
// c and then each further one whose bubble and its neighbours no process of this batch has
// touched (a contact next to one handled may not come back when the step is taken again),
// until a process removes a bubble (the ids of the rest would move). A contact left out is
// found again by the step taken again. A bubble's contacts in a row count across batches,
// for the pinch of a triangle (kContactsBeforePinch): a bubble with no contact in a batch
// starts again at 0.
bool resolve_contacts(RunContext& ctx, const Contact& c) {
  Froth& f = ctx.froth;
  std::vector<Contact> all{c};
  all.insert(all.end(), ctx.screen.more_contacts().begin(), ctx.screen.more_contacts().end());
  std::vector<std::pair<int64_t, int64_t>> counts;  // this batch's bubbles: contacts in a row
  std::vector<char>& touched = ctx.contact_touched;
  touched.assign(f.num_bubbles(), 0);
  std::vector<int32_t> changed;
  std::string why;
  for (size_t k = 0; k < all.size(); ++k) {
    const Contact& ck = all[k];
    if (k > 0) {
      if (!contact_has_process(ck)) continue;
      bool near = touched[ck.bubble] != 0;
      const int32_t h0 = f.bubble_he[ck.bubble];
      for (int32_t h = h0; !near; h = f.he_next[h]) {
        near = touched[f.he_bubble[Froth::twin(h)]] != 0;
        if (f.he_next[h] == h0) break;
      }
      if (near) continue;
    }
    const int64_t id = f.bubble_id[ck.bubble];
    int64_t row = 1;
    for (const auto& [bid, n] : ctx.contact_rows)
      if (bid == id) row = n + 1;
    counts.emplace_back(id, row);
    const int32_t bubbles = f.num_bubbles();
    changed.clear();
    if (!resolve_contact(f, ctx.topology, ctx.screen, ck, ctx.ell2_now(), ctx.events, why,
                         row >= kContactsBeforePinch, &changed)) {
      ctx.fail(why);
      return false;
    }
    if (f.num_bubbles() != bubbles) break;
    for (int32_t v : changed)
      if (v >= 0 && v < f.num_vertices())
        for (int j = 0; j < 3; ++j) touched[f.he_bubble[f.vertex_he[3 * v + j]]] = 1;
  }
  ctx.contact_rows = std::move(counts);
  return true;
}

// A contact found in the state the last step made (resolve_contact.hpp): the step is taken
// back, the contact's process done on the froth before it, the step then taken again. With
// more than one contact from the screen's update (a method of variable steps: collect), all
// that are apart are handled before the step is taken again (resolve_contacts; alone, the
// same process as without collecting).
bool handle_contact(RunContext& ctx, const Contact& c) {
  if (!contact_has_process(c)) {
    ctx.fail("contact: " + c.describe() + "; froth has no process for this contact (a pinch-off)");
    return false;
  }
  if (!ctx.stepped) {
    ctx.fail("contact: " + c.describe() + "; there is no step to take back");
    return false;
  }
  if (++ctx.contacts_without_step > kMaxContactsPerStep) {  // it stops on the froth before the step, valid
    step_back(ctx);
    ctx.fail("contact: " + c.describe() + "; more than " + std::to_string(kMaxContactsPerStep) +
             " contacts without a step (the films are "
             "flattened and the step bulges them back; the froth before the step is kept" +
             (ctx.integrator->adaptive() ? std::string(", the step was shortened to ") + std::to_string(ctx.last_dt)
                                         : std::string("; a method with variable steps, multirate or adaptive, "
                                                       "would retake the step shorter")) + ")");
    return false;
  }
  // The same step has met contacts again and again: a method that can shortens it (a step
  // longer than the films' curvature relaxation bulges flattened films back each time).
  if (ctx.integrator->adaptive() && ctx.contacts_without_step % kContactsBeforeShorterStep == 0 &&
      ctx.last_dt > 1e-9 * ctx.params.dt)
    ctx.step_cap = 0.25 * ctx.last_dt;
  step_back(ctx);
  ++ctx.result.contact_retakes;
  ctx.events.clear();
  std::string why;
  if (!ctx.screen.collecting()) {
    const int64_t id = ctx.froth.bubble_id[c.bubble];
    ctx.contacts_of_bubble = id == ctx.contact_bubble ? ctx.contacts_of_bubble + 1 : 1;
    ctx.contact_bubble = id;
    const bool pinch = ctx.contacts_of_bubble >= kContactsBeforePinch;
    if (!resolve_contact(ctx.froth, ctx.topology, ctx.screen, c, ctx.ell2_now(), ctx.events, why, pinch)) {
      ctx.fail(why);
      return false;
    }
  } else if (!resolve_contacts(ctx, c)) {
    return false;
  }
  if (!ctx.record(true)) return false;
  if (ctx.params.validate_processes && !ctx.check("after a contact process")) return false;
  return true;
}

// The processes due, one after another (between begin_processes and end_processes).
bool process_all(RunContext& ctx) {
  const RunParams& p = ctx.params;
  const auto processes_start = Clock::now();
  ctx.processed = false;
  for (int guard = 0; ctx.evaluator.flags().triggered() && !ctx.evaluator.flags().failed(); ++guard) {
    // A step can hold hundreds of processes (a fresh froth of 1e6 bubbles: minutes of them).
    // Once they have taken p.interrupt_processes_after_s, a signal stops the run between two
    // of them: the froth is then part way through its step, so no checkpoint is written and
    // the run resumes from the last one. (A signal during a short step waits for its end and
    // its checkpoint, as between steps.)
    if (guard > 0 && seconds_since(processes_start) >= p.interrupt_processes_after_s &&
        ctx.observer.interrupted()) {
      ctx.result.end = RunEnd::Interrupted;
      ctx.result.reason = "interrupted during the topological processes of step " +
                          std::to_string(ctx.state.step) + " (the froth goes back to the last checkpoint, step " +
                          std::to_string(ctx.state.last_checkpoint_step) + "); resume to go on";
      ctx.result.interrupted_mid_step = true;
      return false;
    }
    bool is_t2 = false;
    const int32_t which = next_trigger(ctx, is_t2);
    if (which < 0) break;  // only fresh films are short
    if (guard > kMaxProcessesPerStep) {
      ctx.fail("more than " + std::to_string(kMaxProcessesPerStep) + " topological processes in one step");
      return false;
    }
    ctx.events.clear();
    std::string why;
    const double ell2 = ctx.ell2_now();
    const EditLog& ch = ctx.topology.changes();
    const size_t vertices_from = ch.vertices.size();
    const bool ok = is_t2 ? ctx.topology.t2(ctx.froth, which, ell2, ctx.events, why)
                          : ctx.topology.t1(ctx.froth, which, ell2, ctx.events, why);
    if (!ok) {
      ctx.fail("topological process failed: " + why);
      return false;
    }
    // The rates again, where the process changed them (the same bits as a full evaluation).
    ctx.evaluator.set_ell2(ctx.ell2_now());
    ctx.evaluator.update(ctx.froth, ctx.rates, ch.vertices, vertices_from);
    ctx.processed = true;
    if (p.audit_local_rates && !audit_rates(ctx)) return false;
    if (!ctx.record(false)) return false;
  }
  return true;
}

// How far a step of dt can move any vertex (the local-check index is kept while the sum
// stays below its margin): the velocity is gamma sigma times a sum of three unit tensions.
double step_reach(const ModelParams& m, double dt) { return 3.0 * m.gamma * m.sigma * dt * (1.0 + 1e-9); }

}  // namespace

void evaluate(RunContext& ctx) {
  Froth& f = ctx.froth;
  // Straight films: whatever curvature the input or a topological process gave a film.
  if (ctx.model.curvature == CurvatureLevel::Straight) std::fill(f.kappa.begin(), f.kappa.end(), 0.0);
  std::swap(ctx.rates, ctx.prev_rates);
  ctx.evaluator.set_ell2(ctx.ell2_now());
  ctx.evaluator.evaluate(f, ctx.rates);
  // The layout update() left (bubbles moved to its end) evaluated in full, against a fresh one.
  if (ctx.params.audit_local_rates && ctx.processed && !audit_rates(ctx)) ctx.audit_failed = true;
}

void step_back(RunContext& ctx) {
  Froth& f = ctx.froth;
  if (ctx.last_strain_step != 0.0) {  // the affine flow first: it came after the relaxation's step
    shear_flow(ctx, -ctx.last_strain_step, ctx.last_flow_reach);
    ctx.last_strain_step = 0.0;
  }
  ctx.topology.moved(ctx.last_reach);  // back where the step started: as far again
  ctx.back_x = f.x;  // kept buffers: no allocation once sized
  ctx.back_y = f.y;
  ctx.integrator->step_back(f, ctx.prev_rates, ctx.last_dt);
  // The step's travel taken back out of the vertices' paths where the integrator can (its
  // own bound, rounded up), else the way back counted as travel too: every budget holds.
  if (ctx.params.contacts && ctx.screen.can_take_back(f) &&
      ctx.integrator->take_back_motion(f, ctx.prev_rates, ctx.last_dt))
    ctx.screen.took_step_back(f, ctx.back_x, ctx.back_y);
  else
    ctx.screen.add_motion(f, ctx.back_x, ctx.back_y);
  --ctx.state.step;
  f.time = ctx.integrator->adaptive() ? ctx.t_before : static_cast<double>(ctx.state.step) * ctx.params.dt;
  ctx.state.t = f.time;
  ctx.stepped = false;
}

// A method of variable steps (the screen collects) meets, at the end of its step, only
// contacts of two films at a vertex touching again: their curvatures are scaled down the
// ladder there, on the state the step made (flatten), when that clears them and every bubble
// around, instead of taking the whole step back to flatten them before it. A step longer
// than the films' curvature relaxation bulged films flattened before it back each time it
// was taken again (kContactsBeforeShorterStep times, then a quarter step for the whole
// froth), and such bubbles come in proportion to the froth's size. The flattens' events are
// recorded with the step, once it passes the screen (a later contact that takes the step
// back takes them back too). False, with the state as the step made it, if this does not
// apply or does not clear the contacts.
constexpr int kFlattensInPlace = 3;  // screens of one step that flatten in place; then the step goes back
bool flatten_in_place(RunContext& ctx, const Contact& c) {
  if (!ctx.screen.collecting() || !ctx.stepped) return false;
  std::vector<Contact> all{c};
  all.insert(all.end(), ctx.screen.more_contacts().begin(), ctx.screen.more_contacts().end());
  for (const Contact& ck : all)
    if (!ck.adjacent) return false;
  Froth& f = ctx.froth;
  std::vector<std::pair<int32_t, double>> k0;  // the curvatures the step made
  std::vector<TopoEvent> events;
  std::string why;
  EditLog& ch = ctx.topology.changes();
  auto restore = [&] {
    for (auto it = k0.rbegin(); it != k0.rend(); ++it) f.kappa[it->first] = it->second;
    ch.clear();
  };
  for (const Contact& ck : all) {
    for (int32_t e : {ck.film_a, ck.film_b}) k0.emplace_back(e, f.kappa[e]);
    if (!flatten(f, ctx.topology, ck, events, why)) {
      restore();
      return false;
    }
    for (int32_t e : {ck.film_a, ck.film_b})
      for (int k = 0; k < 2; ++k) ch.vertices.push_back(f.he_origin[2 * e + k]);
  }
  Contact left;
  const bool touching = ctx.screen.after_processes(f, ch, left);
  if (touching) {  // back to the state the step made; the screen looks at it afresh
    restore();
    ctx.screen.invalidate();
    return false;
  }
  ch.clear();
  ctx.evaluator.set_ell2(ctx.ell2_now());
  ctx.evaluator.evaluate(f, ctx.rates);
  ctx.step_events.insert(ctx.step_events.end(), events.begin(), events.end());
  return true;
}

Screened screen_contacts(RunContext& ctx) {
  if (!ctx.params.contacts || ctx.evaluator.flags().failed()) return Screened::Go;  // numerics() reports it
  Contact c;
  for (int in_place = 0; ctx.screen.update(ctx.froth, ctx.evaluator, c); ++in_place)
    if (in_place >= kFlattensInPlace || !flatten_in_place(ctx, c)) {
      ctx.step_events.clear();
      return handle_contact(ctx, c) ? Screened::Again : Screened::Stop;
    }
  if (!ctx.step_events.empty()) {
    ctx.events.swap(ctx.step_events);
    ctx.step_events.clear();
    if (!ctx.record(true)) return Screened::Stop;
    if (ctx.params.validate_processes && !ctx.check("after a contact process")) return Screened::Stop;
  }
  if (ctx.params.audit_contacts) {
    ContactScreen fresh;
    Contact missed;
    if (fresh.update(ctx.froth, ctx.evaluator, missed)) {
      ctx.fail("contact screen audit: a full check finds " + missed.describe() +
               ", the running screen did not");
      return Screened::Stop;
    }
  }
  return Screened::Go;
}

namespace {
// A row of the time series and of the structure table; then every bubble's area at this row,
// from which the next row measures the area rates along the trajectory
// (Froth::bubble_row_area; a process until then takes its bubbles out again).
void write_row(RunContext& ctx) {
  ctx.observer.row(ctx.make_row(ctx.wall_now()));
  ctx.observer.row_state(ctx.froth, ctx.rates);
  ++ctx.state.rows;
  ctx.state.last_row_step = ctx.state.step;
  Froth& f = ctx.froth;
  const std::vector<double>& area = ctx.evaluator.area();
  std::copy(area.begin(), area.begin() + f.num_bubbles(), f.bubble_row_area.begin());
  f.row_time = f.time;
}

// Side numbers of the bubbles whose area has first fallen below ell^2 (the T2_n statistics of
// MODEL.md §5), on the state of the last evaluation.
void record_sides_at_ell(RunContext& ctx) {
  for (int32_t b : ctx.evaluator.unrecorded_below(ctx.froth, ctx.ell2_now())) {
    ctx.froth.bubble_sides_at_ell[b] = ctx.evaluator.sides()[b];
    ctx.evaluator.recorded(ctx.froth, b);
  }
}
}  // namespace

bool retake_shorter(RunContext& ctx) {
  if (!ctx.evaluator.flags().failed() || !ctx.stepped || !ctx.integrator->adaptive()) return false;
  if (!(ctx.last_dt > 1e-6 * ctx.params.dt)) return false;
  // Vertices at non-finite positions would leave non-finite motion paths in the contact
  // screen (its budgets never exceeded again): numerics() stops the run there instead.
  if (!ctx.evaluator.failing_vertices(ctx.froth).empty()) return false;
  step_back(ctx);
  ctx.step_cap = 0.25 * ctx.last_dt;
  return true;
}

bool processes(RunContext& ctx) {
  // Before the step's processes: a bubble's area crossed ell^2 during the step, and a
  // trigger was reached at its end (multirate ends its step in the substep where a film falls
  // below rc), so the crossing came first. After them, a bubble whose own T1 ended the step
  // would be counted with the side that T1 took
  // (EveryMethod.GivesTheSidesAtEll2OfABubbleWhoseT1EndsTheStepOfItsCrossing).
  if (ctx.evaluator.flags().newly_below_ell > 0) record_sides_at_ell(ctx);
  ctx.topology.begin_processes();
  const bool ok = process_all(ctx);
  ctx.topology.end_processes();
  return ok;
}

bool settle(RunContext& ctx) {
  if (ctx.params.contacts) {
    Contact c;
    if (ctx.screen.after_processes(ctx.froth, ctx.topology.changes(), c)) {
      ctx.fail("contact after a topological process: " + c.describe());
      return false;
    }
  }
  ctx.topology.changes().clear();
  if (ctx.params.validate_processes && !ctx.events.empty() && !ctx.check("after a topological process"))
    return false;
  // Bubbles the processes brought below ell^2 (a T2's neighbours, or ell^2 itself grown as
  // N fell), with their sides after them. The count is not kept after processes
  // (RateEvaluator::update): scan.
  if (ctx.processed) record_sides_at_ell(ctx);
  return true;
}

bool numerics(RunContext& ctx) {
  const RateEvaluator& eval = ctx.evaluator;
  if (ctx.stage_failed) {
    ctx.fail("numerical failure inside step " + std::to_string(ctx.state.step) + " of the " +
             ctx.integrator->name() +
             " integrator: one of its stages met a film beyond a semicircle or a non-finite value "
             "(is dt below the stability limit l_min / (gamma sigma)?); the froth is kept as it was "
             "before that step");
    return false;
  }
  if (!eval.flags().failed()) return true;
  std::vector<std::string> parts;
  if (!eval.failing_vertices(ctx.froth).empty())
    parts.push_back(list(eval.failing_vertices(ctx.froth), "vertices at non-finite positions:"));
  if (!eval.failing_films().empty())
    parts.push_back(list(eval.failing_films(), "films curved beyond a semicircle or not finite:"));
  if (!eval.failing_bubbles().empty())
    parts.push_back(list(eval.failing_bubbles(), "bubbles with non-positive area or bad gas:"));
  std::string why = "numerical failure (is dt below the stability limit l_min / (gamma sigma)?): ";
  for (size_t i = 0; i < parts.size(); ++i) why += (i ? "; " : "") + parts[i];
  ctx.fail(why);
  return false;
}

bool outputs(RunContext& ctx, bool& row_done) {
  const RunParams& p = ctx.params;
  RunState& s = ctx.state;
  const double clock = run_clock(ctx.model, ctx.froth.time);
  if (row_due(p, s, clock)) {
    write_row(ctx);
    row_done = true;
    schedule_next_row(p, s, clock);
  }
  if (snapshot_due(p, s, clock)) {
    if (!ctx.check("at a snapshot")) return false;
    ctx.observer.snapshot(ctx.froth, s.next_snapshot);
    schedule_next_snapshot(p, s, clock);
  }
  return true;
}

bool end(RunContext& ctx, bool row_done) {
  const RunParams& p = ctx.params;
  RunState& s = ctx.state;
  const double clock = run_clock(ctx.model, ctx.froth.time);
  std::string reached;
  if (p.t_tilde_end > 0.0 && clock >= p.t_tilde_end) reached = "reached the end time";
  if (p.stop_bubbles > 0 && ctx.froth.num_bubbles() <= p.stop_bubbles) reached = "reached stop.bubbles";
  if (p.max_steps > 0 && s.step >= p.max_steps) reached = "reached stop.steps";
  if (p.strain_end > 0.0 && std::abs(ctx.froth.strain) >= p.strain_end) reached = "reached stop.strain";
  if (p.stop_speed > 0.0 && ctx.evaluator.max_speed() < p.stop_speed) reached = kReachedEquilibrium;
  if (reached.empty()) return false;
  if (!row_done && s.last_row_step != s.step) {  // a resumed, finished run has it already
    write_row(ctx);
  }
  if (!ctx.check("at the end")) return true;
  ctx.observer.snapshot(ctx.froth, -1);
  s.last_checkpoint_step = s.step;
  s.wall_s = ctx.wall_now();
  s.cpu_s = ctx.cpu_now();
  ctx.observer.checkpoint(ctx.froth, s);
  ctx.result.end = RunEnd::Finished;
  ctx.result.reason = reached;
  return true;
}

bool checkpoint(RunContext& ctx) {
  const RunParams& p = ctx.params;
  RunState& s = ctx.state;
  // Between a contact's process and the step taken again the run holds what no checkpoint
  // keeps (the count of contacts, a shortened step, the bubbles the integrator substeps):
  // a checkpoint, a budget's or a signal's stop waits for the step that passes the screen.
  if (ctx.contacts_without_step > 0) return false;
  const bool budget = p.wall_seconds > 0.0 && seconds_since(ctx.started) >= p.wall_seconds;
  const bool interrupted = ctx.observer.interrupted();
  const bool due =
      s.step > s.last_checkpoint_step &&
      ((p.checkpoint_steps > 0 && s.step - s.last_checkpoint_step >= p.checkpoint_steps) ||
       (p.checkpoint_seconds > 0.0 && seconds_since(ctx.last_checkpoint_time) >= p.checkpoint_seconds));
  if (budget || interrupted || due) {
    if (!ctx.check("at a checkpoint")) return true;
    s.last_checkpoint_step = s.step;
    s.wall_s = ctx.wall_now();  // what a resumed run starts counting from
    s.cpu_s = ctx.cpu_now();
    ctx.observer.checkpoint(ctx.froth, s);
    ctx.last_checkpoint_time = Clock::now();
    if (budget || interrupted) {
      ctx.result.end = budget ? RunEnd::WallBudget : RunEnd::Interrupted;
      ctx.result.reason = budget ? "used the wall-clock budget (stop.wall_seconds); resume to go on"
                                 : "interrupted; resume to go on";
      return true;
    }
  } else if (p.validate_steps > 0 && s.step % p.validate_steps == 0) {
    if (!ctx.check("on schedule")) return true;
  }
  return false;
}

void progress(RunContext& ctx) {
  if (seconds_since(ctx.last_progress) < 1.0) return;
  const double dt_wall = seconds_since(ctx.last_progress);
  const double rate = static_cast<double>(ctx.state.step - ctx.progress_step) / dt_wall;
  double eta = std::numeric_limits<double>::quiet_NaN();
  const double clock = run_clock(ctx.model, ctx.froth.time);
  if (ctx.params.t_tilde_end > 0.0 && rate > 0.0)
    eta = (ctx.params.t_tilde_end - clock) / (run_clock(ctx.model, ctx.params.dt) * rate);
  ctx.observer.progress(ctx.make_row(ctx.wall_now()), rate, eta);
  ctx.last_progress = Clock::now();
  ctx.progress_step = ctx.state.step;
}

void advance(RunContext& ctx) {
  Froth& f = ctx.froth;
  RunState& s = ctx.state;
  const bool adaptive = ctx.integrator->adaptive();
  double h = ctx.params.dt, target = std::numeric_limits<double>::infinity();
  if (adaptive) {
    h = s.dt;
    if (ctx.model.shear.active()) h = std::min(h, ctx.model.shear.max_strain_step / shear_rate_bound(ctx));
    if (ctx.step_cap > 0.0) h = std::min(h, ctx.step_cap);
    target = landing(ctx.params, ctx.model, s, h);
    if (std::isfinite(target)) h = target - s.t;
  }
  // The bubbles' largest height at the step's start, for the flow's bound (shear_flow).
  const double height = ctx.model.shear.active() && ctx.params.contacts ? ctx.evaluator.max_bubble_height() : 0.0;
  const StepResult r = ctx.integrator->advance(f, ctx.rates, ctx.evaluator, h);
  ctx.last_dt = r.dt;
  // How far the vertices went, for the kept index of the local checks: the method's bound if
  // it has one (forward Euler: dt times the largest speed), else three unit tensions. Under
  // model.t1 = microscopic a held film's two vertices share their approach (hold.hpp), which
  // can take one past three unit tensions (up to sqrt(k) times for k vertices held together):
  // only the method's own bound counts (none: the index is built again).
  ctx.last_reach = ctx.model.t1 == T1Rule::Microscopic ? r.reach : std::min(step_reach(ctx.model, h), r.reach);
  ctx.topology.moved(ctx.last_reach);
  if (!r.accepted) {  // back to where the step started; numerics() stops the run there
    ctx.integrator->step_back(f, ctx.rates, r.dt);
    ctx.stage_failed = true;
    return;
  }
  ctx.stepped = true;
  ++s.step;
  ctx.t_before = s.t;
  if (adaptive) {
    s.t = r.dt == h && std::isfinite(target) ? target : s.t + r.dt;
    f.time = s.t;
  } else {
    f.time = static_cast<double>(s.step) * ctx.params.dt;  // not accumulated: the same after a resume
    s.t = f.time;
  }
  s.dt = r.dt_next;
  s.dt_min = s.dt_min > 0.0 ? std::min(s.dt_min, r.dt) : r.dt;
  s.dt_max = std::max(s.dt_max, r.dt);
  ctx.last_strain_step = 0.0;
  if (ctx.model.shear.active()) {
    const ShearFlow& shear = ctx.model.shear;
    ctx.last_strain_step = shear.pe > 0.0 ? fixed_pe_rate(ctx) * (s.t - ctx.t_before)
                                          : shear.strain_between(ctx.t_before, s.t);
    ctx.last_flow_reach = 0.5 * height + ctx.last_reach;
    shear_flow(ctx, ctx.last_strain_step, ctx.last_flow_reach);
  }
}

}  // namespace froth::stage
