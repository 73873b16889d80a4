#include "dynamics/processes/contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/exact/exact_checks.hpp"
#include "geometry/numerics.hpp"
#include "geometry/validate.hpp"

namespace froth {
namespace {

// Signed sagitta per chord length of an arc with x = kappa d / 2: tan(asin(x) / 2) / 2.
double sagitta_ratio(double x) { return 0.5 * x / (1.0 + std::sqrt(std::max(0.0, 1.0 - x * x))); }

// x = kappa d / 2 of film e as the rate evaluation computes it (clamped to a semicircle).
double film_x(const Froth& f, int32_t e) {
  const Vec2 c = f.box.min_image_in_box(f.pos(f.he_origin[2 * e + 1]) - f.pos(f.he_origin[2 * e]));
  const double x = 0.5 * f.kappa[e] * std::sqrt(c.x * c.x + c.y * c.y);
  return std::clamp(x, -1.0, 1.0);
}

// Whether point q lies in the convex polygon P (counter-clockwise or clockwise, n >= 3).
bool inside_convex(const Vec2* P, int n, Vec2 q) {
  int pos = 0, neg = 0;
  for (int i = 0; i < n; ++i) {
    const double c = cross(P[(i + 1) % n] - P[i], q - P[i]);
    pos += c > 0.0;
    neg += c < 0.0;
  }
  return pos == 0 || neg == 0;
}

// Distance between two convex polygons (0 if they overlap), in double precision.
double polygon_distance(const Vec2* P, int np, const Vec2* Q, int nq) {
  if (inside_convex(P, np, Q[0]) || inside_convex(Q, nq, P[0])) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < np; ++i)
    for (int j = 0; j < nq; ++j)
      d = std::min(d, segment_distance(P[i], P[(i + 1) % np], Q[j], Q[(j + 1) % nq]));
  return d;
}

// Counter-clockwise angular gap from angle `from` to angle `to`, in [0, 2 pi).
double ccw_gap(double from, double to) {
  double g = to - from;
  g -= 2.0 * M_PI * std::floor(g / (2.0 * M_PI));
  return g;
}

}  // namespace

std::string Contact::describe() const {
  std::string s = "films " + std::to_string(film_a) + " and " + std::to_string(film_b) +
                  " of bubble " + std::to_string(bubble) + " touch away from a shared vertex";
  if (adjacent) s += " (they meet at a vertex and again elsewhere, or leave it out of order)";
  else if (between >= 0 && chain == 1) s += " (they flank film " + std::to_string(between) + ")";
  else if (between >= 0)
    s += " (across a chain of " + std::to_string(chain) + " films, the shortest " + std::to_string(between) + ")";
  else s += " (across " + std::to_string(chain) + " films: the bubble is pinched)";
  return s;
}

void ContactScreen::reset_envelope(const Froth& f, int32_t e) {
  center_[e] = static_cast<float>(film_x(f, e));  // within a float's rounding of x: inside
}

void ContactScreen::set_limit(int32_t v, double lim) {
  float l = static_cast<float>(lim);
  if (static_cast<double>(l) > lim) l = std::nextafter(l, -std::numeric_limits<float>::infinity());
  motion_.limit[v] = l;
}

// The region a film's arc stays in while its x is in [lo, hi] (seen along the half-edge with
// chord c from a): on each side where the arc can bulge, the triangle between the chord and
// the tangent lines at the envelope's largest turning, cut at the envelope's sagitta, a
// trapezoid. Vertices in order; returns their number (2 to 6).
int film_region(Vec2 a, Vec2 c, double lo, double hi, Vec2* out) {
  const Vec2 r{c.y, -c.x};  // the chord turned to the half-edge's right
  int n = 0;
  out[n++] = a;
  auto side = [&](double x, double sign) {
    // t = tan(alpha / 2); the cut at height K = t / 2 (of d) meets the tangent lines at
    // l = (1 - t^2) / 4 from either end.
    const double K = sagitta_ratio(x), t = 2.0 * K, l = 0.25 * (1.0 - t * t);
    return std::pair<Vec2, Vec2>{a + l * c + (sign * K) * r, a + (1.0 - l) * c + (sign * K) * r};
  };
  if (hi > 0.0) {
    const auto [p, q] = side(hi, 1.0);
    out[n++] = p;
    out[n++] = q;
  }
  out[n++] = a + c;
  if (lo < 0.0) {
    const auto [p, q] = side(-lo, -1.0);
    out[n++] = q;
    out[n++] = p;
  }
  return n;
}

// Long on purpose (~120 lines): the bound of docs/contact_screen.md in one place, the side
// table of the bubble built once and read by both kinds of pair (apart, and sharing a vertex)
// and by their exact fallbacks, so that the argument and the code can be read side by side.
double ContactScreen::bubble_budget(const Froth& f, int32_t b, Contact& c) {
  const Box& box = f.box;
  hs_.clear();
  {
    int32_t h = f.bubble_he[b];
    do {
      hs_.push_back(h);
      h = f.he_next[h];
    } while (h != f.bubble_he[b] && hs_.size() <= f.he_next.size());
  }
  const int n = static_cast<int>(hs_.size());
  side_.resize(n);
  Vec2 p = f.pos(f.he_origin[hs_[0]]);
  double K = 0.0;
  for (int k = 0; k < n; ++k) {
    const int32_t h = hs_[k], e = h >> 1;
    Side& s = side_[k];
    s.p = p;
    s.c = f.chord(h);
    s.d = norm(s.c);
    // The envelope seen along h: the odd half-edge runs against its film, x changes sign.
    const double ce = static_cast<double>(center_[e]);
    const double elo = std::max(-1.0, ce - width_), ehi = std::min(1.0, ce + width_);
    const double lo = (h & 1) ? -ehi : elo, hi = (h & 1) ? -elo : ehi;
    s.K = std::max(-std::min(0.0, sagitta_ratio(lo)), std::max(0.0, sagitta_ratio(hi)));
    s.H = s.K * s.d;
    s.lo = lo;
    s.hi = hi;
    s.alo = std::asin(lo);
    s.ahi = std::asin(hi);
    K = std::max(K, s.K);
    p = p + s.c;
  }
  const double L = box.scale(), margin = numerics::kDecisionMargin * L;
  double budget = std::numeric_limits<double>::infinity();
  // The periodic shift of film e's stored tail in this bubble's frame (side k starts at s.p).
  auto shift = [&](int k, int& sx, int& sy) {
    const int32_t h = hs_[k];
    const Vec2 at = (h & 1) ? side_[k].p + side_[k].c : side_[k].p;  // stored tail of the film
    const int32_t t = f.he_origin[h & ~1];
    box.image_shift(f.pos(t) - at, sx, sy);  // at = pos(t) + image_offset(sx, sy)
  };
  auto exact = [&](int i, int j) {
    ++stats_.exact_tests;
    int ix, iy, jx, jy;
    shift(i, ix, iy);
    shift(j, jx, jy);
    return films_meet_exact(f, hs_[i] >> 1, hs_[j] >> 1, jx - ix, jy - iy);
  };
  auto contact = [&](int i, int j, bool adjacent) {
    c = {};
    c.bubble = b;
    c.film_a = hs_[i] >> 1;
    c.film_b = hs_[j] >> 1;
    c.adjacent = adjacent;
    if (!adjacent) {
      // The films between them on the side with fewer (the shorter way round on a tie): one
      // film (they flank it: for a four-sided bubble both ways, the shorter film is the one
      // that was about to vanish), or a short chain of up to three, whose shortest film is
      // the one to go first.
      const int na = j - i - 1, nb = i + n - j - 1;
      double la = 0.0, lb = 0.0;
      for (int k = i + 1; k < j; ++k) la += side_[k].d;
      for (int k = j + 1; k < i + n; ++k) lb += side_[k % n].d;
      const bool first_way = na < nb || (na == nb && la <= lb);
      const int from = first_way ? i + 1 : j + 1, count = first_way ? na : nb;
      c.chain = count;
      if (count <= kMaxChain) {
        double best_d = 0.0;
        for (int k = from; k < from + count; ++k)
          if (c.between < 0 || side_[k % n].d < best_d) {
            c.between = hs_[k % n] >> 1;
            best_d = side_[k % n].d;
          }
      }
    }
    return -1.0;
  };
  // Films that share no vertex: distance of the chords less the sagitta envelopes.
  const double grow = 2.0 * (1.0 + 2.0 * K);
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours across the start
      const Side &a = side_[i], &q = side_[j];
      double g = segment_distance(a.p, a.p + a.c, q.p, q.p + q.c) - a.H - q.H;
      if (!(g > margin)) {  // closer look: the regions themselves
        Vec2 P[6], Q[6];
        const int np = film_region(a.p, a.c, a.lo, a.hi, P);
        const int nq = film_region(q.p, q.c, q.lo, q.hi, Q);
        g = (np >= 3 && nq >= 3) ? polygon_distance(P, np, Q, nq)
            : np >= 3            ? polygon_distance(P, np, Q, 2)  // a straight envelope
            : nq >= 3            ? polygon_distance(Q, nq, P, 2)
                                 : segment_distance(P[0], P[1], Q[0], Q[1]);
      }
      if (g > margin) {
        budget = std::min(budget, g / grow);
        continue;
      }
      if (exact(i, j)) return contact(i, j, false);
      budget = 0.0;
    }
  // Films that share a vertex: angular sectors seen from it.
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const Side &a = side_[i], &q = side_[j];
    // Side i seen from its head, about its reversed chord; side j from its tail.
    const double pa = std::atan2(-a.c.y, -a.c.x), pq = std::atan2(q.c.y, q.c.x);
    const double a0 = pa + std::min(0.0, a.alo), a1 = pa + std::max(0.0, a.ahi);
    const double q0 = pq + std::min(0.0, -q.ahi), q1 = pq + std::max(0.0, -q.alo);
    const double g1 = ccw_gap(a1, q0), g2 = ccw_gap(q1, a0);
    const double widths = (a1 - a0) + (q1 - q0);
    const double g = std::min(g1, g2);
    if (g > numerics::kAngleMargin && std::fabs(g1 + g2 + widths - 2.0 * M_PI) < numerics::kAngleMargin) {
      budget = std::min(budget, 0.5 * std::min(a.d, q.d) * std::sin(0.5 * g));
      continue;
    }
    // Sectors that overlap: decide exactly whether the films meet again, and whether the
    // films at the vertex are still in the network's cyclic order.
    if (exact(i, j) || !vertex_order_exact(f, f.he_origin[hs_[j]])) return contact(i, j, true);
    budget = 0.0;
  }
  // Round-off of the bounds and of the accumulated paths is far below this.
  return std::max(0.0, budget * (1.0 - 1e-9) - 1e-12 * L);
}

void ContactScreen::mark_checked(const Froth& f, int32_t b) {
  int32_t h = f.bubble_he[b];
  do {
    ref_[h] = motion_.path[f.he_origin[h]];
    h = f.he_next[h];
  } while (h != f.bubble_he[b]);
  checked_.push_back(b);
}

void ContactScreen::update_limits(const Froth& f, int32_t b) {
  int32_t h = f.bubble_he[b];
  do {
    const int32_t v = f.he_origin[h];
    double lim = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 3; ++j) {
      const int32_t s = f.vertex_he[3 * v + j];
      lim = std::min(lim, ref_[s] + budget_[f.he_bubble[s]]);
    }
    set_limit(v, lim);
    h = f.he_next[h];
  } while (h != f.bubble_he[b]);
}

bool ContactScreen::full_check(const Froth& f, Contact& c) {
  ++stats_.full_checks;
  const int32_t V = f.num_vertices(), E = f.num_films(), F = f.num_bubbles();
  center_.resize(E);
  budget_.assign(F, 0.0);
  ref_.assign(2 * static_cast<size_t>(E), 0.0);
  motion_.path.assign(V, 0.0);
  motion_.limit.assign(V, 0.0f);
  motion_.block_over.assign(VertexMotion::blocks(V), 0);
  motion_.over = 0;
  for (int32_t e = 0; e < E; ++e) reset_envelope(f, e);
  stamp_ = f.topology.value();
  for (int32_t b = 0; b < F; ++b) {
    const double B = bubble_budget(f, b, c);
    if (B < 0.0) {
      stamp_ = 0;  // check everything again next time
      return true;
    }
    budget_[b] = B;
  }
  for (int32_t v = 0; v < V; ++v) {
    double lim = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 3; ++j) lim = std::min(lim, budget_[f.he_bubble[f.vertex_he[3 * v + j]]]);
    set_limit(v, lim);
  }
  return false;
}

bool ContactScreen::sized_for(const Froth& f) const {
  return center_.size() == static_cast<size_t>(f.num_films()) &&
         ref_.size() == 2 * static_cast<size_t>(f.num_films()) &&
         budget_.size() == static_cast<size_t>(f.num_bubbles()) &&
         motion_.path.size() == static_cast<size_t>(f.num_vertices()) &&
         motion_.limit.size() == static_cast<size_t>(f.num_vertices()) &&
         motion_.block_over.size() == VertexMotion::blocks(f.num_vertices());
}

bool ContactScreen::recheck_todo(const Froth& f, Contact& c) {
  std::sort(todo_.begin(), todo_.end());
  todo_.erase(std::unique(todo_.begin(), todo_.end()), todo_.end());
  more_.clear();
  bool found = false;
  for (size_t i = 0; i < todo_.size(); ++i) {
    const int32_t b = todo_[i];
    ++stats_.bubble_checks;
    Contact here;
    const double B = bubble_budget(f, b, here);
    if (B < 0.0) {
      if (!collect_) {
        // The ones checked hold (their limits set now); the rest, this one first, wait.
        c = here;
        for (size_t j = 0; j < i; ++j) update_limits(f, todo_[j]);
        pending_.assign(todo_.begin() + static_cast<std::ptrdiff_t>(i), todo_.end());
        return true;
      }
      if (found) {
        more_.push_back(here);
      } else {
        c = here;
        found = true;
      }
      pending_.push_back(b);  // ascending, as todo_ is
      continue;
    }
    budget_[b] = B;
    mark_checked(f, b);
  }
  // The bubbles in contact wait (their vertices' limits are set when they are checked again).
  for (int32_t b : todo_)
    if (!found || !std::binary_search(pending_.begin(), pending_.end(), b)) update_limits(f, b);
  return found;
}

void ContactScreen::take_pending(const Froth& f) {
  for (int32_t b : pending_)
    if (b >= 0 && b < f.num_bubbles()) todo_.push_back(b);
  pending_.clear();
}

void ContactScreen::add_motion(const Froth& f, const std::vector<double>& x0, const std::vector<double>& y0) {
  const int32_t V = f.num_vertices();
  if (stamp_ == 0 || motion_.path.size() != static_cast<size_t>(V) || x0.size() != static_cast<size_t>(V) ||
      motion_.block_over.size() != VertexMotion::blocks(V))
    return;  // a full check is due anyway
  const double rounding = VertexMotion::rounding(f.box);
  for (int32_t v = 0; v < V; ++v) {
    const Vec2 d = f.box.min_image(f.pos(v) - Vec2{x0[v], y0[v]});
    const double p = motion_.path[v] + VertexMotion::travel(d.x, d.y) + rounding;
    motion_.path[v] = p;
    if (p > static_cast<double>(motion_.limit[v])) {
      motion_.block_over[v / VertexMotion::kBlock] = 1;
      ++motion_.over;
    }
  }
}

bool ContactScreen::can_take_back(const Froth& f) const {
  return local_update_ && stamp_ != 0 && stamp_ == f.topology.value() && sized_for(f);
}

void ContactScreen::took_step_back(const Froth& f, const std::vector<double>& x1, const std::vector<double>& y1) {
  const int32_t V = f.num_vertices();
  local_update_ = false;
  if (x1.size() != static_cast<size_t>(V) || y1.size() != static_cast<size_t>(V)) {
    stamp_ = 0;  // cannot happen from the driver; a full check is then the safe way
    return;
  }
  ++stats_.travel_taken_back;
  const double rounding = VertexMotion::rounding(f.box);
  for (int32_t b : checked_) {
    int32_t h = f.bubble_he[b];
    do {
      const int32_t v = f.he_origin[h];
      const Vec2 d = f.box.min_image(f.pos(v) - Vec2{x1[v], y1[v]});
      // path - ref >= |d| (rounded up, also for the subtraction's rounding at large paths).
      const double p = motion_.path[v];
      ref_[h] = std::min(ref_[h], p - (VertexMotion::travel(d.x, d.y) + rounding + 1e-15 * std::fabs(p)));
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
  }
  for (int32_t b : checked_) update_limits(f, b);
  checked_.clear();
  for (int32_t v = 0; v < V; ++v)
    if (motion_.path[v] > static_cast<double>(motion_.limit[v])) {
      motion_.block_over[v / VertexMotion::kBlock] = 1;
      ++motion_.over;
    }
}

void ContactScreen::compacted(const Froth&, Element kind, int32_t from_id, int32_t to_id) {
  if (stamp_ == 0) return;  // a full check is due anyway
  compacted_ = true;
  const size_t from = static_cast<size_t>(from_id), to = static_cast<size_t>(to_id);
  switch (kind) {
    case Element::Vertex:
      if (from >= motion_.path.size()) break;
      motion_.path[to] = motion_.path[from];
      motion_.limit[to] = motion_.limit[from];
      motion_.path.pop_back();
      motion_.limit.pop_back();
      break;
    case Element::Film:
      if (from >= center_.size()) break;
      center_[to] = center_[from];
      ref_[2 * to] = ref_[2 * from];
      ref_[2 * to + 1] = ref_[2 * from + 1];
      center_.pop_back();
      ref_.resize(ref_.size() - 2);
      break;
    case Element::Bubble:
      if (from < budget_.size()) {
        budget_[to] = budget_[from];
        budget_.pop_back();
      }
      for (int32_t& b : pending_)  // the bubbles still to check, by their ids after the move
        if (b == from_id) b = to_id;
      break;
  }
}

bool ContactScreen::after_processes(const Froth& f, const EditLog& changes, Contact& c) {
  local_update_ = false;
  const bool compacted = compacted_;
  compacted_ = false;
  if (stamp_ == 0) return false;  // a full check is due anyway
  if (changes.vertices.empty() && !compacted && pending_.empty()) return false;
  // Fewer vertices may mean fewer blocks; a flag kept on a block is only a look too many.
  motion_.block_over.resize(VertexMotion::blocks(motion_.path.size()));
  if (!sized_for(f)) {
    stamp_ = 0;
    return false;
  }
  todo_.clear();
  take_pending(f);
  for (int32_t v : changes.vertices) {
    if (v < 0 || v >= f.num_vertices()) continue;
    for (int j = 0; j < 3; ++j) {
      const int32_t h = f.vertex_he[3 * v + j];
      reset_envelope(f, h >> 1);
      todo_.push_back(f.he_bubble[h]);
    }
  }
  stamp_ = f.topology.value();
  ++stats_.local_checks;
  return recheck_todo(f, c);
}

bool ContactScreen::update(const Froth& f, const RateEvaluator& eval, Contact& c) {
  checked_.clear();
  local_update_ = false;
  if (stamp_ == 0 || stamp_ != f.topology.value() || !sized_for(f)) {
    pending_.clear();
    return full_check(f, c);
  }
  local_update_ = true;
  todo_.clear();
  take_pending(f);
  if (eval.flags().envelope > 0)
    for (int32_t e : eval.envelope_films()) {
      reset_envelope(f, e);
      todo_.push_back(f.he_bubble[2 * e]);
      todo_.push_back(f.he_bubble[2 * e + 1]);
    }
  if (motion_.over > 0) {
    // Only the blocks the integrator flagged hold vertices past their limit.
    const int32_t V = f.num_vertices(), K = VertexMotion::kBlock;
    for (size_t blk = 0; blk < motion_.block_over.size(); ++blk) {
      if (!motion_.block_over[blk]) continue;
      motion_.block_over[blk] = 0;
      const int32_t end = std::min<int32_t>(V, static_cast<int32_t>(blk + 1) * K);
      for (int32_t v = static_cast<int32_t>(blk) * K; v < end; ++v)
        if (motion_.path[v] > static_cast<double>(motion_.limit[v]))
          for (int j = 0; j < 3; ++j) todo_.push_back(f.he_bubble[f.vertex_he[3 * v + j]]);
    }
    motion_.over = 0;
  }
  if (todo_.empty()) return false;
  return recheck_todo(f, c);
}

}  // namespace froth
