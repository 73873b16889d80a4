// Multirate forward Euler (integrator.hpp): substeps for the vertices of short films, and
// linearly implicit steps for the stiff curvatures and the gas of small bubbles.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/processes/contact.hpp"
#include "geometry/arc.hpp"

namespace froth {

struct MultirateEuler::StiffSolve {
  std::vector<int32_t> index;    // per bubble: its row among the stiff bubbles, or -1
  std::vector<int32_t> bubbles;  // the stiff bubbles
  std::vector<double> rhs, q, res, z, p, Ap, diag, self, weight;
  std::vector<int32_t> row, col;
  int64_t iterations = 0;
};

MultirateEuler::MultirateEuler(const AdaptiveParams& a, const ModelParams& m, double dt)
    : solve_(std::make_unique<StiffSolve>()), a_(a), m_(m), dt_(dt) {}
MultirateEuler::~MultirateEuler() = default;

// The curvature equation dkappa_e/dt = Gamma ((P_l - P_r) - sigma kappa_e) is stiff where the
// curvatures move their own Laplace values: a film's segment area S_e changes the areas, so
// the pressures P = N / A, of both its bubbles l and r. In matrix form the Jacobian is
//   J = -Gamma (sigma I + U Da U^T S),
// U the film-bubble incidence (U_eb = +1 if b is on the left of e, -1 on its right),
// Da = diag(a_b = P_b / A_b), S = diag(s_e = dS_e/dkappa_e). A bubble's "breathing" (all its
// films bulging out together) relaxes at a rate up to Gamma (sigma + 2 a_b sum_{f of b} s_f):
// about 4 at the reference setting's mean area (a_b sum s ~ 4; it grows like sqrt(A) as the
// froth coarsens) and 100 and more on a needle bubble's long walls, so forward Euler on the
// curvatures limits the step long before the vertices do once their stiffness is handled.
// The bubbles with h Gamma a_b sum_b s > 1/2 are stiff; the films of stiff bubbles take a
// linearly implicit (Rosenbrock-Euler) step (c I + h Gamma U Da U^T S) y = f (c = 1 + h Gamma
// sigma, f the rates at the start), the other films the Euler step y = f (both are their
// dkappa/dt over the step). With q = Da U^T S y (the pressure responses) the system reduces,
// exactly (Woodbury), to one over the stiff bubbles:
//   (c / a_b) q_b + h Gamma sum_{films f of b} s_f (q_b - q_other(f)) = (U^T S f)_b
// (a graph Laplacian with weights s_f plus a positive diagonal: symmetric positive definite,
// solved by conjugate gradients with a Jacobi preconditioner, matrix-free over the bubble
// boundaries), and then y_e = (f_e - h Gamma (q_l - q_r)) / c; a non-stiff bubble's response
// is taken at the start of the step (q = 0).
void MultirateEuler::curvature_steps(const Froth& f, const Rates& r, const RateEvaluator& eval, double h) {
  const int32_t E = f.num_films(), F = f.num_bubbles();
  const std::vector<double>& area = eval.area();
  const std::vector<double>& P = eval.pressure();
  // bubble_s_[b] = sum_{films f of b} s_f.
  bubble_s_.assign(F, 0.0);
  for (int32_t e = 0; e < E; ++e) {
    bubble_s_[f.he_bubble[2 * e]] += sprime_[e];
    bubble_s_[f.he_bubble[2 * e + 1]] += sprime_[e];
  }
  dk_.assign(r.dkappa.begin(), r.dkappa.end());
  const double hG = h * m_.Gamma, c = 1.0 + hG * m_.sigma;
  StiffSolve& S = *solve_;
  if (S.index.size() != static_cast<size_t>(F)) S.index.assign(F, -1);
  S.bubbles.clear();
  for (int32_t b = 0; b < F; ++b)
    if (area[b] > 0.0 && P[b] > 0.0 && hG * P[b] / area[b] * bubble_s_[b] > 0.75) {
      S.index[b] = static_cast<int32_t>(S.bubbles.size());
      S.bubbles.push_back(b);
    }
  const int32_t n = static_cast<int32_t>(S.bubbles.size());
  stats_.stiff_bubbles = n;
  S.iterations = 0;
  if (n == 0) return;
  S.rhs.assign(n, 0.0);
  S.diag.resize(n);
  S.self.resize(n);
  auto boundary = [&](int32_t b, auto&& each) {
    const int32_t start = f.bubble_he[b];
    int32_t k = start;
    do {
      each(k);
      k = f.he_next[k];
    } while (k != start);
  };
  // The Laplacian part as compact rows: per stiff bubble its films' weights h Gamma s_f and
  // the row of the bubble across (-1 when that one is not stiff).
  S.row.resize(n + 1);
  S.col.clear();
  S.weight.clear();
  // On the same walk, the right-hand side (U^T S f)_b and the Jacobi preconditioner.
  for (int32_t i = 0; i < n; ++i) {
    const int32_t b = S.bubbles[i];
    S.row[i] = static_cast<int32_t>(S.col.size());
    S.self[i] = c * area[b] / P[b];
    S.diag[i] = S.self[i] + hG * bubble_s_[b];
    double rhs = 0.0;
    boundary(b, [&](int32_t k) {
      const int32_t e = Froth::film_of(k);
      S.col.push_back(S.index[f.he_bubble[k ^ 1]]);
      S.weight.push_back(hG * sprime_[e]);
      rhs += ((k & 1) ? -1.0 : 1.0) * sprime_[e] * r.dkappa[e];
    });
    S.rhs[i] = rhs;
  }
  S.row[n] = static_cast<int32_t>(S.col.size());
  auto apply = [&](const std::vector<double>& x, std::vector<double>& out) {
    for (int32_t i = 0; i < n; ++i) {
      double sum = S.self[i] * x[i];
      for (int32_t k = S.row[i]; k < S.row[i + 1]; ++k) {
        const int32_t j = S.col[k];
        sum += S.weight[k] * (x[i] - (j >= 0 ? x[j] : 0.0));
      }
      out[i] = sum;
    }
  };
  // Preconditioned conjugate gradients from q = 0, to a relative residual of 1e-4 (the step
  // is first order: the solve needs to be far more accurate than the step, not exact).
  S.q.assign(n, 0.0);
  S.res = S.rhs;
  S.z.resize(n);
  S.Ap.resize(n);
  double rr0 = 0.0;
  for (int32_t i = 0; i < n; ++i) rr0 += S.rhs[i] * S.rhs[i];
  if (rr0 > 0.0) {
    for (int32_t i = 0; i < n; ++i) S.z[i] = S.res[i] / S.diag[i];
    S.p = S.z;
    double rz = 0.0;
    for (int32_t i = 0; i < n; ++i) rz += S.res[i] * S.z[i];
    for (int it = 0; it < 10 * n + 100; ++it) {
      apply(S.p, S.Ap);
      double pAp = 0.0;
      for (int32_t i = 0; i < n; ++i) pAp += S.p[i] * S.Ap[i];
      if (!(pAp > 0.0)) break;
      const double alpha = rz / pAp;
      double rr = 0.0;
      for (int32_t i = 0; i < n; ++i) {
        S.q[i] += alpha * S.p[i];
        S.res[i] -= alpha * S.Ap[i];
        rr += S.res[i] * S.res[i];
      }
      ++S.iterations;
      if (rr <= 1e-8 * rr0) break;
      double rz_new = 0.0;
      for (int32_t i = 0; i < n; ++i) {
        S.z[i] = S.res[i] / S.diag[i];
        rz_new += S.res[i] * S.z[i];
      }
      const double beta = rz_new / rz;
      rz = rz_new;
      for (int32_t i = 0; i < n; ++i) S.p[i] = S.z[i] + beta * S.p[i];
    }
  }
  stats_.solver_iterations = S.iterations;
  // The films of stiff bubbles: y_e = (f_e - h Gamma (q_l - q_r)) / c.
  const double inv_c = 1.0 / c;
  for (int32_t e = 0; e < E; ++e) {
    const int32_t jl = S.index[f.he_bubble[2 * e]], jr = S.index[f.he_bubble[2 * e + 1]];
    if (jl < 0 && jr < 0) continue;
    dk_[e] = (r.dkappa[e] - hG * ((jl >= 0 ? S.q[jl] : 0.0) - (jr >= 0 ? S.q[jr] : 0.0))) * inv_c;
  }
  for (int32_t b : S.bubbles) S.index[b] = -1;
}

void MultirateEuler::restore(Froth& f) const {
  f.x = x0_;
  f.y = y0_;
  f.kappa = kappa0_;
  f.gas = gas0_;
}

void MultirateEuler::step_back(Froth& f, const Rates&, double) { restore(f); }

StepResult MultirateEuler::advance(Froth& f, const Rates& r, RateEvaluator& eval, double dt) {
  x0_ = f.x;  // kept buffers: no allocation once sized
  y0_ = f.y;
  kappa0_ = f.kappa;
  gas0_ = f.gas;
  double h = dt;
  for (int tries = 0; tries < 30 && h >= a_.dt_min; ++tries) {
    double taken = 0.0;
    if (attempt(f, r, eval, h, taken)) return {true, 0.0, dt_, taken};
    restore(f);
    h *= 0.25;
  }
  return {false, 0.0, h, h};
}

bool MultirateEuler::attempt(Froth& f, const Rates& r, const RateEvaluator& eval, double h, double& taken) {
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  const double gs = m_.gamma * m_.sigma, rc = m_.rc, floor = 0.25 * m_.rc, t2_area = 10.0 * rc * rc;
  const bool curv = r.kappa_rule == KappaRule::Rate;
  const Box box = f.box;
  stats_ = {};
  if (film_mark_.size() != static_cast<size_t>(E)) film_mark_.assign(E, 0);
  if (bubble_mark_.size() != static_cast<size_t>(F)) bubble_mark_.assign(F, 0);
  if (vertex_mark_.size() != static_cast<size_t>(V)) vertex_mark_.assign(V, 0);
  fast_.clear();
  near_.clear();
  fast_films_.clear();
  near_films_.clear();
  watched_.clear();
  fast_d_.clear();
  // Marks: vertex 1 fast, 2 near (a slow vertex whose position the substeps need); film 1 fast,
  // 2 near (its curvature moves on with the substeps); bubble 1 watched.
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
  // The fast films: short now, or by the end of the step at their present rate. On the way,
  // each film's dS/dkappa (for the curvature damping).
  const double fast_length = a_.fast_factor * gs * h;
  if (curv) sprime_.resize(E);
  chord0_.resize(E);
  perimeter_.assign(F, 0.0);
  const double hLx = 0.5 * box.Lx, hLy = 0.5 * box.Ly;
  for (int32_t e = 0; e < E; ++e) {
    const int32_t a = f.he_origin[2 * e], b = f.he_origin[2 * e + 1];
    Vec2 c{f.x[b] - f.x[a], f.y[b] - f.y[a]};  // the minimum image, as in the film pass
    if (c.x > hLx) c.x -= box.Lx;
    else if (c.x < -hLx) c.x += box.Lx;
    if (c.y > hLy) c.y -= box.Ly;
    else if (c.y < -hLy) c.y += box.Ly;
    const double d = std::sqrt(dot(c, c));
    chord0_[e] = d;
    perimeter_[f.he_bubble[2 * e]] += d;
    perimeter_[f.he_bubble[2 * e + 1]] += d;
    if (curv) {
      // S = (d^2 / 4) x area(x), x = kappa d / 2: dS/dkappa = (d^3 / 4) (1 / cos(alpha) - area(x)),
      // = (d^3 / 4) (1/3 + 3 x^2 / 10 + O(x^4)): the series below |x| = 0.3 (within 1%, which
      // is plenty for a Jacobian), the closed form above.
      const double x = std::clamp(0.5 * kappa0_[e] * d, -1.0, 1.0), u = x * x;
      const double shape = u < 0.09 ? 1.0 / 3.0 + 0.3 * u
                                    : 1.0 / std::max(1e-6, std::sqrt(1.0 - u)) - arc_ratios(x).area;
      sprime_[e] = 0.25 * d * d * d * shape;
    }
    if (d >= fast_length) {
      const double rate_d = c.x * (r.vx[b] - r.vx[a]) + c.y * (r.vy[b] - r.vy[a]);  // = d * dd/dt
      if (!(d * d + h * rate_d < fast_length * d)) continue;
    }
    film_mark_[e] = 1;
    fast_films_.push_back(e);
    fast_d_.push_back(d);
    for (int32_t v : {a, b})
      if (!vertex_mark_[v]) {  // (no vertex is near yet)
        vertex_mark_[v] = 1;
        fast_.push_back(v);
      }
  }
  // The watched bubbles: small enough that their area could reach the T2 trigger within the
  // step (every boundary point moves at most 3 gamma sigma; perimeter_ is pi / 2 times the
  // chords', at least the arcs' for arcs up to a semicircle).
  const std::vector<double>& area = eval.area();
  for (int32_t b = 0; b < F; ++b) perimeter_[b] *= 0.5 * std::numbers::pi;
  if (curv) curvature_steps(f, r, eval, h);
  watch_area_.clear();
  watch_low_.clear();
  for (int32_t b = 0; b < F; ++b)
    if (area[b] < t2_area + 3.0 * gs * h * perimeter_[b] && area[b] >= t2_area) {
      bubble_mark_[b] = 1;
      watched_.push_back(b);
      watch_area_.push_back(area[b]);
      watch_low_.push_back(area[b]);
      const int32_t start = f.bubble_he[b];
      int32_t k = start;
      do {
        near_vertex(f.he_origin[k]);
        near_film(Froth::film_of(k));
        k = f.he_next[k];
      } while (k != start);
    }
  for (int32_t v : fast_)
    for (int j = 0; j < 3; ++j) {
      const int32_t k = f.vertex_he[3 * v + j];
      near_film(Froth::film_of(k));
      near_vertex(f.head(k));
    }
  stats_.fast_vertices = static_cast<int64_t>(fast_.size());
  stats_.watched = static_cast<int64_t>(watched_.size());

  auto wrapped = [&](double x, double y) {
    if (x < 0.0 || x >= box.Lx || y < 0.0 || y >= box.Ly) return box.wrap({x, y});
    return Vec2{x, y};
  };
  VertexMotion* m = motion_ && motion_->path.size() == static_cast<size_t>(V) &&
                            motion_->block_over.size() == VertexMotion::blocks(V)
                        ? motion_
                        : nullptr;
  const double rounding = 1e-15 * std::max(box.Lx, box.Ly);
  bool ok = true, stop = false;
  double tau = 0.0;
  fvx_.resize(fast_.size());
  fvy_.resize(fast_.size());
  if (fast_.empty() && watched_.empty()) tau = h;  // forward Euler
  else {
    for (int64_t sub = 0; tau < h; ++sub) {
      if (sub > 1000000) {  // the fast films can no longer be followed
        ok = false;
        break;
      }
      // Velocities of the fast vertices from their three films, and the shortest of those.
      double lmin = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < fast_.size(); ++i) {
        const int32_t v = fast_[i];
        double sx = 0.0, sy = 0.0;
        for (int j = 0; j < 3; ++j) {
          const int32_t k = f.vertex_he[3 * v + j];
          const Vec2 c = f.chord(k);
          const double d = std::sqrt(dot(c, c));
          const double x = 0.5 * f.kappa_of(k) * d;
          if (!(d > 0.0) || !(std::fabs(x) <= 1.0)) {
            ok = false;
            break;
          }
          lmin = std::min(lmin, d);
          const double ux = c.x / d, uy = c.y / d, cosa = std::sqrt(1.0 - x * x);
          sx += cosa * ux + x * uy;
          sy += cosa * uy - x * ux;
        }
        fvx_[i] = gs * sx;
        fvy_[i] = gs * sy;
      }
      if (!ok) break;
      double delta = h - tau;
      if (!fast_.empty()) delta = std::min(delta, a_.substep * std::max(lmin, floor) / gs);
      // A watched bubble's area changes at most at 3 gamma sigma times its perimeter: it may
      // lose a substep's fraction of its way to the T2 area (at least of half that area).
      for (size_t i = 0; i < watched_.size(); ++i)
        delta = std::min(delta, a_.substep * std::max(watch_low_[i] - t2_area, 0.5 * t2_area) /
                                    (3.0 * gs * perimeter_[watched_[i]]));
      const bool last = delta >= h - tau;
      for (size_t i = 0; i < fast_.size(); ++i) {
        const int32_t v = fast_[i];
        const Vec2 w = wrapped(f.x[v] + delta * fvx_[i], f.y[v] + delta * fvy_[i]);
        f.x[v] = w.x;
        f.y[v] = w.y;
        if (m) m->path[v] += delta * (1.0 + 1e-14) * (std::fabs(fvx_[i]) + std::fabs(fvy_[i])) + rounding;
      }
      tau = last ? h : tau + delta;
      ++stats_.substeps;
      for (int32_t v : near_) {
        const Vec2 w = wrapped(x0_[v] + tau * r.vx[v], y0_[v] + tau * r.vy[v]);
        f.x[v] = w.x;
        f.y[v] = w.y;
      }
      if (curv)
        for (int32_t e : near_films_) f.kappa[e] = kappa0_[e] + tau * dk_[e];
      // Triggers crossed in this substep end the step here.
      for (size_t i = 0; i < fast_films_.size(); ++i) {
        const Vec2 c = f.chord(2 * fast_films_[i]);
        const double d = std::sqrt(dot(c, c));
        if (!std::isfinite(d)) ok = false;
        if ((d < rc && fast_d_[i] >= rc) || (d < floor && fast_d_[i] >= floor)) stop = true;
        fast_d_[i] = d;
      }
      // A watched bubble's area is measured once its lower bound (the last measured area less
      // 3 gamma sigma S a substep) has lost half its way to the T2 area: until then it cannot
      // have crossed.
      for (size_t i = 0; i < watched_.size(); ++i) {
        watch_low_[i] -= 3.0 * gs * perimeter_[watched_[i]] * delta;
        if (watch_low_[i] - t2_area > 0.5 * (watch_area_[i] - t2_area)) continue;
        const double A = bubble_area(f, watched_[i]);
        if (!(A > 0.0)) ok = false;
        if (A < t2_area && watch_area_[i] >= t2_area) stop = true;
        watch_area_[i] = watch_low_[i] = A;
      }
      if (!ok || stop) break;
    }
  }
  stats_.stopped_early = stop && tau < h;
  if (ok) {
    taken = tau;
    // The slow part: one Euler step of tau from the rates at the start.
    const double step = tau * (1.0 + 1e-14);
    int64_t over = 0;
    for (int32_t v = 0; v < V; ++v) {
      if (vertex_mark_[v] != 1) {
        const Vec2 w = wrapped(x0_[v] + tau * r.vx[v], y0_[v] + tau * r.vy[v]);
        f.x[v] = w.x;
        f.y[v] = w.y;
        if (m) m->path[v] += step * (std::fabs(r.vx[v]) + std::fabs(r.vy[v])) + rounding;
      }
      if (m && m->path[v] > static_cast<double>(m->limit[v])) {
        m->block_over[v / VertexMotion::kBlock] = 1;
        ++over;
      }
    }
    if (m) m->over += over;
    if (curv) {
      // No film may end beyond a semicircle: its chord is at most its first one plus
      // 2 * 3 gamma sigma tau, and only a film that could be is measured.
      const double grow = 6.0 * gs * tau;
      for (int32_t e = 0; e < E; ++e) {
        const double k = kappa0_[e] + tau * dk_[e];
        f.kappa[e] = k;
        if (std::fabs(k) * (chord0_[e] + grow) > 2.0) {
          const Vec2 c = f.chord(2 * e);
          if (!(std::fabs(k) * std::sqrt(dot(c, c)) <= 2.0)) ok = false;
        }
      }
    }
  }
  if (ok) {
    if (r.gas_flows) {
      // The Euler step, then for the films between bubbles whose gas is stiff at this step
      // (tau D (S_l / A_l + S_r / A_r) > 1, S the perimeter, here its bound) the flux is cut
      // by that factor: the linearly implicit step with the diagonal of the gas Jacobian,
      // which keeps a tiny bubble's gas from overshooting. Each film still moves as much gas
      // out of one bubble as into the other.
      const std::vector<double>& P = eval.pressure();
      const double D = m_.D;
      for (int32_t b = 0; b < F; ++b) {
        f.gas[b] = gas0_[b] + tau * r.dgas[b];
        perimeter_[b] = area[b] > 0.0 ? tau * D * perimeter_[b] / area[b] : 0.0;  // now the stiffness
      }
      for (int32_t e = 0; e < E; ++e) {
        const int32_t left = f.he_bubble[2 * e], right = f.he_bubble[2 * e + 1];
        const double stiff = perimeter_[left] + perimeter_[right];
        if (!(stiff > 1.0)) continue;
        const double q = tau * D * eval.arc_length(e) * (P[right] - P[left]) * (1.0 / stiff - 1.0);
        f.gas[left] += q;
        f.gas[right] -= q;
      }
    }
  }
  for (int32_t v : fast_) vertex_mark_[v] = 0;
  for (int32_t v : near_) vertex_mark_[v] = 0;
  for (int32_t e : fast_films_) film_mark_[e] = 0;
  for (int32_t e : near_films_) film_mark_[e] = 0;
  for (int32_t b : watched_) bubble_mark_[b] = 0;
  return ok;
}

}  // namespace froth
