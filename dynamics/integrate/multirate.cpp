// Multirate forward Euler (multirate.hpp): substeps for the vertices of short films, and
// linearly implicit steps for the stiff curvatures and the gas of small bubbles. A try of a
// step runs its stages in order: choose the fast set, the curvature steps, choose the watched
// bubbles and their films, the substeps, the slow part (vertices, curvatures, gas).
#include "dynamics/integrate/multirate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dynamics/integrate/boundary.hpp"
#include "dynamics/motion.hpp"
#include "dynamics/processes/hold.hpp"
#include "dynamics/processes/triggers.hpp"
#include "geometry/arc.hpp"
#include "geometry/numerics.hpp"

namespace froth {
namespace {


// The chord of half-edge k in the substeps: every position is in the box. (The stages pass
// their own copy of f.box to this and to place(): for the compiler a store into the froth's
// arrays could change the froth's box, which it would then read again after every store.)
inline Vec2 chord_in_box(const Box& box, const Froth& f, int32_t k) {
  return box.min_image_in_box(f.pos(f.head(k)) - f.pos(f.he_origin[k]));
}

}  // namespace

MultirateEuler::MultirateEuler(const AdaptiveParams& a, const ModelParams& m, double dt)
    : Integrator(Method::Multirate), a_(a), m_(m), dt_(dt) {}

void MultirateEuler::step_back(Froth& f, const Rates&, double) { start_.restore(f); }

double MultirateEuler::slow_step(const Froth& f) const {
  if (!(a_.dt_area > 0.0) || f.num_bubbles() == 0) return dt_;
  const double mean_area = f.box.area() / static_cast<double>(f.num_bubbles());
  if (mean_area > a_.dt_area) return std::max(dt_, std::min(a_.dt_max, dt_ * std::sqrt(mean_area / a_.dt_area)));
  // Below dt_area: a froth of smaller bubbles has shorter films that relax faster, and a slow
  // step kept at dt took them too far (a froth of mean area 10 at dt 1 and dt_area 1000
  // coarsened to 187 bubbles where forward Euler at 0.01 has 104: RunCli.
  // AMultirateSlowStepFollowsAFrothOfSmallBubbles). A froth generated at dt_area is within
  // rounding of it (box area / N): it takes dt itself, as before.
  if (mean_area >= a_.dt_area * (1.0 - 1e-12)) return dt_;
  return dt_ * std::sqrt(mean_area / a_.dt_area);
}

StepResult MultirateEuler::advance(Froth& f, const Rates& r, RateEvaluator& eval, double dt) {
  start_.save(f);
  double h = dt;
  for (int tries = 0; tries < 30 && h >= a_.dt_min; ++tries) {
    double taken = 0.0;
    if (attempt(f, r, eval, h, taken)) {
      // The slow vertices moved by at most taken max |v|, each fast one by its path.
      const double reach = std::max(taken * eval.max_speed(), fast_reach_) * (1.0 + numerics::kReachMargin) +
                           numerics::kChordRounding * f.box.scale();
      return {true, 0.0, slow_step(f), taken, reach};
    }
    start_.restore(f);
    h *= 0.25;
  }
  return {false, 0.0, h, h};
}

bool MultirateEuler::attempt(Froth& f, const Rates& r, const RateEvaluator& eval, double h, double& taken) {
  const Thresholds th(m_);
  const Try t{r,
              eval,
              h,
              m_.gamma * m_.sigma,
              th.t1_length,
              th.fresh_floor,
              th.t2_area,
              r.kappa_rule == KappaRule::Rate || r.kappa_rule == KappaRule::Laplace,
              r.kappa_rule == KappaRule::Rate,
              r.gas_flows,
              sized_motion(f.num_vertices())};
  stats_ = {};
  choose_fast(f, t);
  if (t.curv) curvature_steps(f, r, eval, h);
  choose_watched(f, t);
  watch_films(f, t);
  double tau = 0.0;
  bool stop = false;
  bool ok = substeps(f, t, tau, stop);
  stats_.stopped_early = stop && tau < h;
  if (ok) {
    taken = tau;
    slow_vertices(f, t, tau);
    if (t.curv) ok = slow_curvatures(f, t, tau);
  }
  if (ok && t.gas) slow_gas(f, t, tau);
  clear_marks();
  return ok;
}

// The fast films: short now, or by the end of the step at their present rate (d^2 + h d dd/dt
// < fast_length d, d dd/dt from the chord and the end velocities). Every film's chord at the
// start is kept (the curvature slopes and the semicircle check read them), and each bubble's
// perimeter bound: pi / 2 times its chords', at least its arcs' for arcs up to a semicircle.
void MultirateEuler::choose_fast(const Froth& f, const Try& t) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  const Box box = f.box;
  const Rates& r = t.r;
  if (film_mark_.size() != static_cast<size_t>(E)) film_mark_.assign(E, 0);
  if (vertex_mark_.size() != static_cast<size_t>(V)) vertex_mark_.assign(V, 0);
  if (fast_slot_.size() != static_cast<size_t>(V)) fast_slot_.assign(V, -1);
  fast_.clear();
  near_.clear();
  fast_films_.clear();
  near_films_.clear();
  fast_d_.clear();
  const double fast_length = a_.fast_factor * t.gs * t.h;
  chord0_.resize(E);
  perimeter_.assign(F, 0.0);
  for (int32_t e = 0; e < E; ++e) {
    const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
    const Vec2 c = box.min_image_in_box({f.x[b] - f.x[a], f.y[b] - f.y[a]});
    const double d = std::sqrt(dot(c, c));
    chord0_[e] = d;
    const int32_t left = f.he_bubble[2 * e], right = f.he_bubble[2 * e + 1];
    perimeter_[left] += d;
    perimeter_[right] += d;
    if (d >= fast_length) {
      const double rate_d = c.x * (r.vx[b] - r.vx[a]) + c.y * (r.vy[b] - r.vy[a]);  // = d * dd/dt
      if (!(d * d + t.h * rate_d < fast_length * d)) continue;
    }
    film_mark_[e] = 1;
    fast_films_.push_back(e);
    fast_d_.push_back(d);
    for (int32_t v : {a, b})
      if (!vertex_mark_[v]) {  // (no vertex is near yet)
        vertex_mark_[v] = 1;
        fast_slot_[v] = static_cast<int32_t>(fast_.size());
        fast_.push_back(v);
      }
  }
  for (int32_t b = 0; b < F; ++b) perimeter_[b] *= 0.5 * std::numbers::pi;
}

// The curvatures (laplace.hpp). Dynamic: the films of the bubbles whose h Gamma a_b sum_b s
// exceeds integrator.stiff_threshold (3/4: where forward Euler on the bubble's breathing mode,
// at rate up to Gamma (sigma + 2 a_b sum_b s), would be near its limit; 0: every bubble) take
// a linearly implicit (Rosenbrock-Euler) step together, which sees how the vertices and the gas
// move their Laplace values over the step (laplace_drift); the others the Euler step.
// Measured on the relaxed froth of the work-precision chart (docs/methods.md), position errors
// at t~ = 250 against Heun at a small step, at h = 0.2 and 0.5: with the drift and every bubble
// implicit, forward Euler's first-order line (3.3e-4, 1.0e-3); with the drift and the threshold
// 3/4, 0.0081 and 0.0041 (the responses of the bubbles left out of the system); without the
// drift and the threshold 3/4, 0.024 and 0.10 (the implicit step's lag of (1 + lambda h) /
// lambda behind a drifting target, which made every film implicit 3-17x worse than Euler).
// Equilibrated: the Newton step to the Laplace values, spread over the step.
void MultirateEuler::curvature_steps(const Froth& f, const Rates& r, const RateEvaluator& eval, double h) {
  laplace_.slopes(f, &chord0_);
  if (r.kappa_rule == KappaRule::Laplace) {
    stats_.stiff_bubbles = laplace_.solve(f, eval, r.dkappa, m_.sigma, 1.0, 0.0, m_.sigma, dk_);
    for (double& k : dk_) k /= h;
  } else {
    const double hG = h * m_.Gamma;
    // (Below the threshold the films take the Euler step: y = f.)
    if (a_.drift) laplace_drift(f, r, eval, hG);
    stats_.stiff_bubbles =
        laplace_.solve(f, eval, r.dkappa, 1.0 + hG * m_.sigma, hG, a_.stiff_threshold, 1.0, dk_,
                       a_.drift ? &drift_ : nullptr);
  }
  stats_.solver_iterations = laplace_.iterations();
}

// How the vertices and the gas move each film's Laplace value P_l - P_r over the step, at
// fixed curvatures: drift_e = h Gamma (dP_l/dt - dP_r/dt), dP_b/dt = (dN_b/dt - P_b dA_b/dt)
// / A_b with dA_b/dt the area the films of b sweep at the vertex velocities (their chords'
// ends, and their segments' growth with their chords at fixed kappa). In the linearly implicit
// step this is the W-method's term h J_kappa,x x' + h J_kappa,N N': without it, a stiff film
// relaxing at rate lambda toward a Laplace value that drifts at rate c lags it by c (1 +
// lambda h) / lambda instead of the model's c / lambda (forward Euler's lag is the model's),
// so the stiff curvatures sat off the slow manifold by about c h, and the instantaneous rates
// at the end of every step were off by lambda c h: 5-sided bubbles' dA/dt 2% from their
// actual change at multirate's 0.2 (structure.csv's dadt against dadt_track).
void MultirateEuler::laplace_drift(const Froth& f, const Rates& r, const RateEvaluator& eval, double hG) {
  const int32_t E = f.num_films(), F = f.num_bubbles();
  const std::vector<double>& area = eval.area();
  const std::vector<double>& P = eval.pressure();
  // Only the films of the implicit system use it (the bubbles LaplaceSolve::solve takes), and
  // they need dP/dt of those bubbles and of their neighbours: marks 2 and 1.
  bubble_need_.assign(F, 0);
  laplace_.select(f, eval, hG, a_.stiff_threshold);
  for (int32_t b = 0; b < F; ++b)
    if (laplace_.member(b)) bubble_need_[b] = 2;
  for (int32_t e = 0; e < E; ++e) {
    uint8_t& l = bubble_need_[f.he_bubble[2 * e]];
    uint8_t& rr = bubble_need_[f.he_bubble[2 * e + 1]];
    if (l == 2 && rr == 0) rr = 1;
    if (rr == 2 && l == 0) l = 1;
  }
  area_rate_.assign(F, 0.0);
  const Box box = f.box;
  for (int32_t e = 0; e < E; ++e) {
    const int32_t left = f.he_bubble[2 * e], right = f.he_bubble[2 * e + 1];
    if (!bubble_need_[left] && !bubble_need_[right]) continue;
    const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
    const Vec2 c = box.min_image_in_box({f.x[b] - f.x[a], f.y[b] - f.y[a]});
    const double d = chord0_[e];
    // The area film e sweeps for its left bubble: its chord at its ends' mean normal velocity,
    // and its segment S = (d^2 / 4) x area(x), x = kappa d / 2, growing with its chord at
    // dS/dd = (kappa d^2 / 4)(area(x) + arc_area_slope(x)) (the series of area(x) to x^4 below
    // |x| = 0.3, 1e-4 relative, as the slope's estimate); rate_d is d dd/dt.
    double rate = 0.5 * ((r.vx[a] + r.vx[b]) * c.y - (r.vy[a] + r.vy[b]) * c.x);
    const double k = f.kappa[e];
    if (k != 0.0) {
      const double rate_d = c.x * (r.vx[b] - r.vx[a]) + c.y * (r.vy[b] - r.vy[a]);
      const double x = std::clamp(0.5 * k * d, -1.0, 1.0), u = x * x;
      const double ratio = u < 0.09 ? 2.0 / 3.0 + u * (0.2 + u * (3.0 / 28.0)) : arc_ratios(x).area;
      rate += 0.25 * k * d * (ratio + arc_area_slope_estimate(x)) * rate_d;
    }
    area_rate_[left] += rate;
    area_rate_[right] -= rate;
  }
  // Now dP/dt of each bubble that needs it.
  for (int32_t b = 0; b < F; ++b)
    area_rate_[b] = bubble_need_[b] && area[b] > 0.0
                        ? ((r.gas_flows ? r.dgas[b] : 0.0) - P[b] * area_rate_[b]) / area[b]
                        : 0.0;
  drift_.resize(E);
  for (int32_t e = 0; e < E; ++e) drift_[e] = hG * (area_rate_[f.he_bubble[2 * e]] - area_rate_[f.he_bubble[2 * e + 1]]);
}

// Bubble b's pressure rate over the slow step: its rate at fixed curvatures (the drift's,
// where the implicit system computed it) and what its films' curvature rates of the step do
// to its area, dP_b/dt = -(P_b / A_b) sum_f U_fb s_f dkappa_f/dt (summed in film order). The
// watched films' substeps read their unwatched side's pressure along it: frozen at the step's
// start, a large bubble next to a watched one was answered by the implicit step but not by
// that film, and its area could swing by a fifth from step to step.
double MultirateEuler::pressure_rate(const Froth& f, const Try& t, int32_t b) {
  const double area = t.eval.area()[b];
  if (!t.watch_curv || !(area > 0.0)) return 0.0;  // (dk_ is not a rate under the equilibrated rule)
  const std::vector<double>& s = laplace_.slope();
  side_terms_.clear();
  for_each_side(f, b, [&](int32_t k) {
    const int32_t e = Froth::film_of(k);
    side_terms_.push_back({e, (k & 1 ? -1.0 : 1.0) * (s[e] * dk_[e])});
  });
  std::sort(side_terms_.begin(), side_terms_.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  double sum = 0.0;
  for (const auto& term : side_terms_) sum += term.second;
  const bool drift = a_.drift && area_rate_.size() == static_cast<size_t>(f.num_bubbles());
  return (drift ? area_rate_[b] : 0.0) - t.eval.pressure()[b] / area * sum;
}

// The watched bubbles: small enough that their area could reach the T2 trigger within the
// step (their boundary moving at their fastest vertex's bound, below). Their vertices and
// films are near, and so are the films and other ends of the fast vertices' films.
void MultirateEuler::choose_watched(const Froth& f, const Try& t) {
  auto near_vertex = [&](int32_t v) {
    if (!vertex_mark_[v]) {
      vertex_mark_[v] = 2;
      near_.push_back(v);
    }
  };
  auto near_film = [&](int32_t e) {
    if (!film_mark_[e]) {
      film_mark_[e] = 2;
      near_films_.push_back(e);
    }
  };
  const std::vector<double>& area = t.eval.area();
  const int32_t F = f.num_bubbles();
  const double most = 3.0 * t.gs;  // no vertex moves faster (three unit tensions)
  watched_.clear();
  watch_area_.clear();
  watch_speed_.clear();
  watch_curv_rate_.clear();
  for (int32_t b = 0; b < F; ++b) {
    if (!(area[b] < t.t2_area + most * t.h * perimeter_[b] && area[b] >= t.t2_area)) continue;
    // How fast its area can change in this step: its boundary moves no faster than its
    // fastest vertex, a slow one on its line at its speed at the start and a fast one at
    // most 3 gamma sigma; its films' segments change by dS/dkappa at their curvatures' rates.
    double speed = 0.0, curv_rate = 0.0;
    for_each_side(f, b, [&](int32_t k) {
      const int32_t v = f.he_origin[k];
      speed = std::max(speed, vertex_mark_[v] == 1 ? most : std::hypot(t.r.vx[v], t.r.vy[v]));
      if (t.curv) curv_rate += laplace_.slope()[Froth::film_of(k)] * std::fabs(dk_[Froth::film_of(k)]);
    });
    speed = std::min(speed, most);
    if (!(area[b] < t.t2_area + t.h * (speed * perimeter_[b] + curv_rate))) continue;
    watched_.push_back(b);
    watch_area_.push_back(area[b]);
    watch_speed_.push_back(speed);
    watch_curv_rate_.push_back(curv_rate);
    for_each_side(f, b, [&](int32_t k) {
      near_vertex(f.he_origin[k]);
      near_film(Froth::film_of(k));
    });
  }
  for (int32_t v : fast_)
    for (int j = 0; j < 3; ++j) {
      const int32_t k = f.vertex_he[3 * v + j];
      near_film(Froth::film_of(k));
      near_vertex(f.head(k));
    }
  stats_.fast_vertices = static_cast<int64_t>(fast_.size());
  stats_.watched = static_cast<int64_t>(watched_.size());
}

// The films of watched bubbles: their gas fluxes and curvatures follow the bubble's area in
// the substeps (a collapsing bubble's pressure N / A rises within one slow step; frozen at
// the step's start, its films stayed too straight and its gas too slow to leave, and 30%
// more bubbles vanished as triangles than in forward Euler at the paper's step).
void MultirateEuler::watch_films(const Froth& f, const Try& t) {
  const std::vector<double>& P0 = t.eval.pressure();
  const int32_t E = f.num_films(), F = f.num_bubbles();
  if (wfilm_of_.size() != static_cast<size_t>(E)) wfilm_of_.assign(E, -1);
  if (watch_of_.size() != static_cast<size_t>(F)) watch_of_.assign(F, -1);
  wfilms_.clear();
  wq_.clear();
  wflux0_.clear();
  ws_.clear();
  wrate_.clear();
  watch_gas_.resize(watched_.size());
  watch_perim_.resize(watched_.size());
  watch_P_.resize(watched_.size());
  for (size_t i = 0; i < watched_.size(); ++i) {
    watch_of_[watched_[i]] = static_cast<int32_t>(i);
    watch_gas_[i] = f.gas[watched_[i]];
  }
  for (int32_t b : watched_)
    for_each_side(f, b, [&](int32_t k) {
      const int32_t e = Froth::film_of(k);
      if (wfilm_of_[e] >= 0) return;
      wfilm_of_[e] = static_cast<int32_t>(wfilms_.size());
      wfilms_.push_back(e);
      wq_.push_back(0.0);
      const double s = t.eval.arc_length(e);
      ws_.push_back(s);
      wflux0_.push_back(t.gas ? m_.D * s * (P0[f.he_bubble[2 * e + 1]] - P0[f.he_bubble[2 * e]]) : 0.0);
      for (int side = 0; side < 2; ++side) {
        const int32_t other = f.he_bubble[2 * e + side];
        wrate_.push_back(watch_of_[other] >= 0 ? 0.0 : pressure_rate(f, t, other));
      }
    });
}

// The clusters of the substeps: union-find over the fast vertices (unit i) and the watched
// bubbles (unit fast_.size() + w). Two fast vertices joined by a film read each other's
// position; a watched bubble reads its fast vertices' positions and its films' state, and
// they read its films' curvatures; two watched bubbles share a film's gas and curvature. What
// else a cluster reads (the near vertices, the other films' curvatures) moves on its line
// from the step's start. Per cluster its fast vertices, fast films, watched bubbles and their
// films, the held films of its vertices, and the near vertices and films it reads, grouped in
// the c_ lists (cluster k's part from clusters_[k] to clusters_[k + 1]).
void MultirateEuler::build_clusters(const Froth& f, const Try& t) {
  const int32_t nf = static_cast<int32_t>(fast_.size()), nw = static_cast<int32_t>(watched_.size());
  uf_.resize(nf + nw);
  for (int32_t i = 0; i < nf + nw; ++i) uf_[i] = i;
  auto find = [&](int32_t i) {
    while (uf_[i] != i) i = uf_[i] = uf_[uf_[i]];
    return i;
  };
  auto join = [&](int32_t i, int32_t j) {
    i = find(i);
    j = find(j);
    if (i != j) uf_[std::max(i, j)] = std::min(i, j);  // the root is the cluster's first unit
  };
  for (int32_t i = 0; i < nf; ++i)
    for (int j = 0; j < 3; ++j) {
      const int32_t o = fast_slot_[f.head(f.vertex_he[3 * fast_[i] + j])];
      if (o >= 0) join(i, o);
    }
  for (int32_t w = 0; w < nw; ++w)
    for_each_side(f, watched_[w], [&](int32_t k) {
      const int32_t o = fast_slot_[f.he_origin[k]];
      if (o >= 0) join(nf + w, o);
      const int32_t other = watch_of_[f.he_bubble[k ^ 1]];
      if (other >= 0) join(nf + w, nf + other);
    });
  // Cluster numbers in the order of their first units.
  cluster_of_.resize(nf + nw);
  int32_t n = 0;
  for (int32_t i = 0; i < nf + nw; ++i) cluster_of_[i] = find(i) == i ? n++ : cluster_of_[find(i)];
  clusters_.assign(n + 1, Cluster{});
  // Counts, then starts, then the lists (each cluster's part in ascending order).
  auto group = [&](std::vector<int32_t>& out, int32_t count, int32_t Cluster::*field, auto&& cluster) {
    for (int32_t k = 0; k <= n; ++k) clusters_[k].*field = 0;
    for (int32_t i = 0; i < count; ++i) ++(clusters_[cluster(i) + 1].*field);
    for (int32_t k = 0; k < n; ++k) clusters_[k + 1].*field += clusters_[k].*field;
    out.resize(count);
    cursor_.resize(n);
    for (int32_t k = 0; k < n; ++k) cursor_[k] = clusters_[k].*field;
    for (int32_t i = 0; i < count; ++i) out[cursor_[cluster(i)]++] = i;
  };
  group(c_fast_, nf, &Cluster::fast, [&](int32_t i) { return cluster_of_[i]; });
  group(c_watch_, nw, &Cluster::watched, [&](int32_t w) { return cluster_of_[nf + w]; });
  group(c_ffilm_, static_cast<int32_t>(fast_films_.size()), &Cluster::fast_films,
        [&](int32_t i) { return cluster_of_[fast_slot_[f.he_origin[2 * fast_films_[i]]]]; });
  group(c_wfilm_, static_cast<int32_t>(wfilms_.size()), &Cluster::wfilms, [&](int32_t j) {
    const int32_t e = wfilms_[j], wl = watch_of_[f.he_bubble[2 * e]];
    return cluster_of_[nf + (wl >= 0 ? wl : watch_of_[f.he_bubble[2 * e + 1]])];
  });
  // The held films whose two vertices are fast (the others are not held in the substeps).
  held_fast_.clear();
  for (size_t i = 0; i < t.r.held.size(); ++i) {
    const int32_t e = t.r.held[i];
    if (fast_slot_[f.he_origin[2 * e]] >= 0 && fast_slot_[f.he_origin[2 * e + 1]] >= 0) held_fast_.push_back(static_cast<int32_t>(i));
  }
  group(c_held_, static_cast<int32_t>(held_fast_.size()), &Cluster::held,
        [&](int32_t i) { return cluster_of_[fast_slot_[f.he_origin[2 * t.r.held[held_fast_[i]]]]]; });
  // The near vertices and the films each cluster reads, listed once per cluster (a near
  // vertex can be read by several; a film by one, as the unions above say).
  const int32_t V = f.num_vertices(), E = f.num_films();
  if (vertex_seen_.size() != static_cast<size_t>(V)) vertex_seen_.assign(V, -1);
  if (film_seen_.size() != static_cast<size_t>(E)) film_seen_.assign(E, -1);
  c_near_.clear();
  c_nfilm_.clear();
  for (int32_t k = 0; k < n; ++k) {
    clusters_[k].near = static_cast<int32_t>(c_near_.size());
    clusters_[k].near_films = static_cast<int32_t>(c_nfilm_.size());
    auto read_film = [&](int32_t e) {
      if (film_seen_[e] != k) {
        film_seen_[e] = k;
        c_nfilm_.push_back(e);
      }
    };
    auto read_vertex = [&](int32_t v) {
      if (vertex_mark_[v] != 1 && vertex_seen_[v] != k) {
        vertex_seen_[v] = k;
        c_near_.push_back(v);
      }
    };
    for (int32_t q = clusters_[k].fast; q < clusters_[k + 1].fast; ++q)
      for (int j = 0; j < 3; ++j) {
        const int32_t he = f.vertex_he[3 * fast_[c_fast_[q]] + j];
        read_film(Froth::film_of(he));
        read_vertex(f.head(he));
      }
    for (int32_t q = clusters_[k].watched; q < clusters_[k + 1].watched; ++q)
      for_each_side(f, watched_[c_watch_[q]], [&](int32_t he) {
        read_film(Froth::film_of(he));
        read_vertex(f.he_origin[he]);
      });
  }
  clusters_[n].near = static_cast<int32_t>(c_near_.size());
  clusters_[n].near_films = static_cast<int32_t>(c_nfilm_.size());
  for (int32_t v : c_near_) vertex_seen_[v] = -1;
  for (int32_t e : c_nfilm_) film_seen_[e] = -1;
}

// Each cluster takes its substeps from the step's start up to the bound (h, or the earliest
// substep end where a trigger was crossed in a cluster before it); the clusters that went past
// the final bound are taken again from the start up to it. False if a substep met a state the
// model cannot evaluate.
bool MultirateEuler::substeps(Froth& f, const Try& t, double& tau, bool& stop) {
  fast_path_.assign(fast_.size(), 0.0);
  fast_reach_ = 0.0;
  fvx_.resize(fast_.size());
  fvy_.resize(fast_.size());
  if (fast_.empty() && watched_.empty()) {  // forward Euler
    tau = t.h;
    return true;
  }
  build_clusters(f, t);
  path0_.resize(fast_.size());
  if (t.motion)
    for (size_t i = 0; i < fast_.size(); ++i) path0_[i] = t.motion->path[fast_[i]];
  const int32_t n = static_cast<int32_t>(clusters_.size()) - 1;
  stats_.clusters = n;
  reached_.resize(n);
  // A cluster that meets a state the model cannot evaluate fails the try only if that comes
  // before the step's end (the earliest trigger of any cluster, found in any order); one past
  // it is taken again to the end.
  double bound = t.h, failed_at = std::numeric_limits<double>::infinity();
  for (int32_t k = 0; k < n; ++k) {
    bool s = false;
    if (!cluster_substeps(f, t, k, bound, reached_[k], s)) {
      failed_at = std::min(failed_at, reached_[k]);
      reached_[k] = std::numeric_limits<double>::infinity();
      continue;
    }
    if (!s) continue;
    // integrator.trigger_wait: the cluster waits where it crossed the trigger, the others go
    // on to the end of the step (its process then comes at most one slow step late).
    if (a_.trigger_wait) {
      ++stats_.waiting;
      reached_[k] = t.h;
    } else {
      stop = true;
      bound = std::min(bound, reached_[k]);
    }
  }
  if (failed_at <= bound) return false;
  for (int32_t k = 0; k < n; ++k)
    if (reached_[k] > bound) {
      restart_cluster(f, t, k);
      bool s = false;
      if (!cluster_substeps(f, t, k, bound, reached_[k], s)) return false;
    }
  tau = bound;
  for (double p : fast_path_) fast_reach_ = std::max(fast_reach_, p);
  return true;
}

// Cluster k back to the step's start: its fast vertices, their paths and their films' chords,
// its watched bubbles' areas and gas, its watched films' gas and curvatures.
void MultirateEuler::restart_cluster(Froth& f, const Try& t, int32_t k) {
  const Box box = f.box;
  const Cluster &c = clusters_[k], &next = clusters_[k + 1];
  for (int32_t q = c.fast; q < next.fast; ++q) {
    const int32_t i = c_fast_[q], v = fast_[i];
    place(box, f, v, start_.x()[v], start_.y()[v]);
    fast_path_[i] = 0.0;
    if (t.motion) t.motion->path[v] = path0_[i];
  }
  for (int32_t q = c.fast_films; q < next.fast_films; ++q) fast_d_[c_ffilm_[q]] = chord0_[fast_films_[c_ffilm_[q]]];
  for (int32_t q = c.watched; q < next.watched; ++q) {
    const int32_t w = c_watch_[q];
    watch_area_[w] = t.eval.area()[watched_[w]];
    watch_gas_[w] = f.gas[watched_[w]];
  }
  for (int32_t q = c.wfilms; q < next.wfilms; ++q) {
    const int32_t j = c_wfilm_[q];
    wq_[j] = 0.0;
    f.kappa[wfilms_[j]] = start_.kappa()[wfilms_[j]];
  }
}

// Cluster k's substeps from the step's start up to bound, or to the end of the substep where
// one of its triggers is crossed (stop); reached: the time it got to.
bool MultirateEuler::cluster_substeps(Froth& f, const Try& t, int32_t k, double bound, double& reached, bool& stop) {
  follow_slow(f, t, k, 0.0);
  double tau = 0.0;
  int64_t sub_count = 0;
  // reached: also where it failed (false).
  reached = 0.0;
  for (int64_t sub = 0; tau < bound; ++sub, ++sub_count, reached = tau) {
    if (sub > 1000000) return false;  // the fast films can no longer be followed
    double lmin = std::numeric_limits<double>::infinity();
    if (!fast_velocities(f, t, k, lmin)) return false;
    // A watched bubble that has crossed the T2 area in the last substep ends the step here.
    if (!measure_watched(f, t, k, stop)) return false;
    if (stop) break;
    const double delta = substep_size(t, k, bound - tau, lmin);
    watched_films_substep(f, t, k, tau, delta);
    const bool last = delta >= bound - tau;
    move_fast(f, t, k, delta);
    tau = last ? bound : tau + delta;
    ++stats_.substeps;
    follow_slow(f, t, k, tau);
    // Triggers crossed in this substep end the step here.
    if (!fast_triggers(f, t, k, stop)) {
      reached = tau;
      return false;
    }
    if (stop) break;
  }
  reached = tau;
  stats_.most_substeps = std::max<int64_t>(stats_.most_substeps, sub_count);
  return true;
}

// The velocities of cluster k's fast vertices from their three films, and the shortest of
// those films. False at a film of no length or beyond a semicircle.
bool MultirateEuler::fast_velocities(const Froth& f, const Try& t, int32_t k, double& lmin) {
  const Box box = f.box;
  const double gs = t.gs;
  const Cluster &c = clusters_[k], &next = clusters_[k + 1];
  for (int32_t q = c.fast; q < next.fast; ++q) {
    const int32_t i = c_fast_[q], v = fast_[i];
    double sx = 0.0, sy = 0.0;
    for (int j = 0; j < 3; ++j) {
      const int32_t he = f.vertex_he[3 * v + j];
      const Vec2 ch = chord_in_box(box, f, he);
      const double d = std::sqrt(dot(ch, ch));
      const double x = 0.5 * f.kappa_of(he) * d;
      if (!(d > 0.0) || !(std::fabs(x) <= 1.0)) return false;
      lmin = std::min(lmin, d);
      const ArcTangents a = arc_tangents(ch.x / d, ch.y / d, x, arc_cos(x));
      sx += a.ax;
      sy += a.ay;
    }
    fvx_[i] = gs * sx;
    fvy_[i] = gs * sy;
  }
  // model.t1 = microscopic: the films held at the step's start (hold.hpp) stay held while
  // they are short (both their vertices are fast: their chords are below the fast length).
  const double hold = kHoldLength * m_.rc;
  hold_all(static_cast<size_t>(next.held - c.held), gs, [&](size_t q) {
    const int32_t e = t.r.held[held_fast_[c_held_[c.held + static_cast<int32_t>(q)]]];
    const int32_t iu = fast_slot_[f.he_origin[2 * e]], iv = fast_slot_[f.he_origin[2 * e + 1]];
    const Vec2 ch = chord_in_box(box, f, 2 * e);
    return dot(ch, ch) < hold * hold ? hold_film(ch.x, ch.y, fvx_[iu], fvy_[iu], fvx_[iv], fvy_[iv]) : 0.0;
  });
  return true;
}

// Cluster k's watched bubbles now: areas (the polygon of their chords plus the arcs'
// segments, as the rate evaluation's bubble pass sums them), perimeters, the arc lengths of
// their films, pressures. stop: one crossed the T2 area since the last substep. False at a
// film beyond a semicircle or an area that is not positive (every bubble is still measured).
bool MultirateEuler::measure_watched(const Froth& f, const Try& t, int32_t k, bool& stop) {
  const Box box = f.box;
  const double t2_area = t.t2_area;
  bool ok = true;
  for (int32_t q = clusters_[k].watched; q < clusters_[k + 1].watched; ++q) {
    const int32_t i = c_watch_[q];
    Vec2 p{0.0, 0.0};
    double twice_poly = 0.0, segments = 0.0, perim = 0.0;
    for_each_side(f, watched_[i], [&](int32_t he) {
      const Vec2 c = chord_in_box(box, f, he);
      const Vec2 pq = p + c;
      twice_poly += cross(p, pq);
      const double d = std::sqrt(dot(c, c)), x = 0.5 * f.kappa_of(he) * d;
      if (!(std::fabs(x) <= 1.0)) ok = false;
      const ArcMeasure arc = arc_measure(d, std::clamp(x, -1.0, 1.0));
      segments += arc.S;  // signed so that it adds to this bubble
      ws_[wfilm_of_[Froth::film_of(he)]] = arc.s;
      perim += arc.s;
      p = pq;
    });
    const double A = 0.5 * twice_poly + segments;
    if (!(A > 0.0)) ok = false;
    if (A < t2_area && watch_area_[i] >= t2_area) stop = true;
    watch_area_[i] = A;
    watch_perim_[i] = perim;
    watch_P_[i] = watch_gas_[i] / A;
  }
  return ok;
}

// Cluster k's substep, of at most rest: at most substep l_min / (gamma sigma) where it has
// fast films (l_min not below the fresh floor), and for each of its watched bubbles at most a
// substep's fraction of its way to the T2 area (at least of half that area) at the fastest
// its area can change: its fastest vertex's speed bound times its perimeter, plus its films'
// segments at their curvatures' rates.
double MultirateEuler::substep_size(const Try& t, int32_t k, double rest, double lmin) const {
  double delta = rest;
  const Cluster &c = clusters_[k], &next = clusters_[k + 1];
  if (next.fast > c.fast) delta = std::min(delta, a_.substep * std::max(lmin, t.floor) / t.gs);
  for (int32_t q = c.watched; q < next.watched; ++q) {
    const int32_t i = c_watch_[q];
    delta = std::min(delta, a_.substep * std::max(watch_area_[i] - t.t2_area, 0.5 * t.t2_area) /
                                (watch_speed_[i] * watch_perim_[i] + watch_curv_rate_[i]));
  }
  return delta;
}

// Cluster k's watched films' gas fluxes and curvature rates at the pressures now (the other
// side's, unless it is watched too, along the slow step's solution: pressure_rate), an Euler
// substep of delta from tau: each film's
// flux cut as in the slow step where the gas is stiff at this substep, and its curvature's
// step where Euler would be unstable.
void MultirateEuler::watched_films_substep(Froth& f, const Try& t, int32_t k, double tau, double delta) {
  const std::vector<double>& area = t.eval.area();
  const std::vector<double>& P0 = t.eval.pressure();
  // An unwatched side's pressure along the slow step's solution, at the substep's middle.
  const double mid = tau + 0.5 * delta;
  for (int32_t q = clusters_[k].wfilms; q < clusters_[k + 1].wfilms; ++q) {
    const int32_t j = c_wfilm_[q];
    const int32_t e = wfilms_[j], left = f.he_bubble[2 * e], right = f.he_bubble[2 * e + 1];
    const int32_t wl = watch_of_[left], wr = watch_of_[right];
    const double Pl = wl >= 0 ? watch_P_[wl] : P0[left] + mid * wrate_[2 * j];
    const double Pr = wr >= 0 ? watch_P_[wr] : P0[right] + mid * wrate_[2 * j + 1];
    if (t.gas) {
      auto stiffness = [&](int32_t b, int32_t w) {
        return w >= 0 ? watch_perim_[w] / watch_area_[w] : (area[b] > 0.0 ? perimeter_[b] / area[b] : 0.0);
      };
      const double x = delta * m_.D * (stiffness(left, wl) + stiffness(right, wr));
      const double dq = delta * m_.D * ws_[j] * (Pr - Pl) / std::max(1.0, x);
      wq_[j] += dq;
      if (wl >= 0) watch_gas_[wl] += dq;
      if (wr >= 0) watch_gas_[wr] -= dq;
    }
    if (t.watch_curv) {
      // Euler where it is stable; where the film's Gershgorin bound g (laplace.hpp) says it
      // is not (the long walls of a small needle bubble), the diagonal linearly implicit step.
      // Only a watched bubble's pressure answers its films within the substeps (the other
      // side's follows the slow step's solution, given), so only watched bubbles make g.
      // With the other side's a_b sum_b s in it too (a large bubble's is large), a watched
      // film next to a large bubble was slowed as if that bubble answered it, and a small
      // bubble's films lagged its rising pressure
      // (RunCli.AMultirateStepShrinksSmallBubblesAsForwardEulerDoes).
      const std::vector<double>& bs = laplace_.bubble_slope();
      const double g = (wl >= 0 ? watch_P_[wl] / watch_area_[wl] * bs[left] : 0.0) +
                       (wr >= 0 ? watch_P_[wr] / watch_area_[wr] * bs[right] : 0.0);
      const double dG = delta * m_.Gamma;
      f.kappa[e] += dG * (Pl - Pr - m_.sigma * f.kappa[e]) / std::max(1.0, dG * (m_.sigma + g));
    }
  }
}

// Cluster k's fast vertices' Euler substep of delta, their motion paths (the contact
// screen's, and their own for the step's reach).
void MultirateEuler::move_fast(Froth& f, const Try& t, int32_t k, double delta) {
  const Box box = f.box;
  const MotionStep fast_step(delta, box);
  for (int32_t q = clusters_[k].fast; q < clusters_[k + 1].fast; ++q) {
    const int32_t i = c_fast_[q], v = fast_[i];
    place(box, f, v, f.x[v] + delta * fvx_[i], f.y[v] + delta * fvy_[i]);
    if (t.motion) t.motion->path[v] += fast_step.travel(fvx_[i], fvy_[i]) + fast_step.rounding;
    fast_path_[i] += delta * std::sqrt(fvx_[i] * fvx_[i] + fvy_[i] * fvy_[i]);
  }
}

// The near vertices and the films cluster k reads, at tau on their lines from the step's
// start (a watched film's curvature follows its own substeps instead).
void MultirateEuler::follow_slow(Froth& f, const Try& t, int32_t k, double tau) {
  const std::vector<double>& x0 = start_.x();
  const std::vector<double>& y0 = start_.y();
  const std::vector<double>& kappa0 = start_.kappa();
  const Box box = f.box;
  const Cluster &c = clusters_[k], &next = clusters_[k + 1];
  for (int32_t q = c.near; q < next.near; ++q) {
    const int32_t v = c_near_[q];
    place(box, f, v, x0[v] + tau * t.r.vx[v], y0[v] + tau * t.r.vy[v]);
  }
  if (t.curv)
    for (int32_t q = c.near_films; q < next.near_films; ++q) {
      const int32_t e = c_nfilm_[q];
      if (!t.watch_curv || wfilm_of_[e] < 0) f.kappa[e] = kappa0[e] + tau * dk_[e];
    }
}

// stop: one of cluster k's fast films fell below rc, or below the fresh floor, in the last
// substep. False at a chord that is not finite (every film is still measured).
bool MultirateEuler::fast_triggers(const Froth& f, const Try& t, int32_t k, bool& stop) {
  const Box box = f.box;
  const double rc = t.rc, floor = t.floor;
  bool ok = true;
  for (int32_t q = clusters_[k].fast_films; q < clusters_[k + 1].fast_films; ++q) {
    const int32_t i = c_ffilm_[q];
    const Vec2 c = chord_in_box(box, f, 2 * fast_films_[i]);
    const double d = std::sqrt(dot(c, c));
    if (!std::isfinite(d)) ok = false;
    if ((d < rc && fast_d_[i] >= rc) || (d < floor && fast_d_[i] >= floor)) stop = true;
    fast_d_[i] = d;
  }
  return ok;
}

// The slow vertices: one Euler step of tau from the rates at the start. Every vertex's path
// past its limit is counted (the fast ones' paths grew in the substeps).
void MultirateEuler::slow_vertices(Froth& f, const Try& t, double tau) {
  const int32_t V = f.num_vertices();
  const std::vector<double>& x0 = start_.x();
  const std::vector<double>& y0 = start_.y();
  VertexMotion* m = t.motion;
  const Box box = f.box;
  const MotionStep slow(tau, box);
  int64_t over = 0;
  for (int32_t v = 0; v < V; ++v) {
    if (vertex_mark_[v] != 1) {
      place(box, f, v, x0[v] + tau * t.r.vx[v], y0[v] + tau * t.r.vy[v]);
      if (m) m->path[v] += slow.travel(t.r.vx[v], t.r.vy[v]) + slow.rounding;
    }
    if (m && m->path[v] > static_cast<double>(m->limit[v])) {
      m->block_over[v / VertexMotion::kBlock] = 1;
      ++over;
    }
  }
  if (m) m->over += over;
}

// Every curvature at tau (a watched film's as its substeps left it). No film may end beyond a
// semicircle: its chord is at most its first one plus 2 * 3 gamma sigma tau, and only a film
// that could be is measured.
bool MultirateEuler::slow_curvatures(Froth& f, const Try& t, double tau) {
  const int32_t E = f.num_films();
  const std::vector<double>& kappa0 = start_.kappa();
  const Box box = f.box;
  const double grow = 6.0 * t.gs * tau;
  bool ok = true;
  for (int32_t e = 0; e < E; ++e) {
    const double k = t.watch_curv && wfilm_of_[e] >= 0 ? f.kappa[e] : kappa0[e] + tau * dk_[e];
    f.kappa[e] = k;
    if (std::fabs(k) * (chord0_[e] + grow) > 2.0) {
      const Vec2 c = chord_in_box(box, f, 2 * e);
      if (!(std::fabs(k) * std::sqrt(dot(c, c)) <= 2.0)) ok = false;
    }
  }
  return ok;
}

// The gas: the Euler step, then for the films between bubbles whose gas is stiff at this step
// (tau D (S_l / A_l + S_r / A_r) > 1, S the perimeter, here its bound) the flux is cut by
// that factor: the linearly implicit step with the diagonal of the gas Jacobian, which keeps
// a tiny bubble's gas from overshooting. Each film still moves as much gas out of one bubble
// as into the other.
void MultirateEuler::slow_gas(Froth& f, const Try& t, double tau) {
  const int32_t E = f.num_films(), F = f.num_bubbles();
  const std::vector<double>& gas0 = start_.gas();
  const std::vector<double>& area = t.eval.area();
  const std::vector<double>& P0 = t.eval.pressure();
  const double D = m_.D;
  for (int32_t b = 0; b < F; ++b) {
    f.gas[b] = gas0[b] + tau * t.r.dgas[b];
    perimeter_[b] = area[b] > 0.0 ? tau * D * perimeter_[b] / area[b] : 0.0;  // now the stiffness
  }
  for (int32_t e = 0; e < E; ++e) {
    const int32_t left = f.he_bubble[2 * e], right = f.he_bubble[2 * e + 1];
    const double stiff = perimeter_[left] + perimeter_[right];
    if (!(stiff > 1.0) || wfilm_of_[e] >= 0) continue;
    const double q = tau * D * t.eval.arc_length(e) * (P0[right] - P0[left]) * (1.0 / stiff - 1.0);
    f.gas[left] += q;
    f.gas[right] -= q;
  }
  // The watched films: what the substeps moved instead of the slow step's share.
  for (size_t j = 0; j < wfilms_.size(); ++j) {
    const int32_t e = wfilms_[j];
    const double dq = wq_[j] - tau * wflux0_[j];
    f.gas[f.he_bubble[2 * e]] += dq;
    f.gas[f.he_bubble[2 * e + 1]] -= dq;
  }
}

void MultirateEuler::clear_marks() {
  for (int32_t v : fast_) {
    vertex_mark_[v] = 0;
    fast_slot_[v] = -1;
  }
  for (int32_t v : near_) vertex_mark_[v] = 0;
  for (int32_t e : fast_films_) film_mark_[e] = 0;
  for (int32_t e : near_films_) film_mark_[e] = 0;
  for (int32_t b : watched_) watch_of_[b] = -1;
  for (int32_t e : wfilms_) wfilm_of_[e] = -1;
}

}  // namespace froth
