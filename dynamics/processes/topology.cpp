#include "dynamics/processes/topology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "dynamics/processes/hold.hpp"
#include "dynamics/processes/triggers.hpp"
#include "geometry/undo.hpp"
#include "geometry/exact/exact_checks.hpp"
#include "geometry/validate.hpp"

namespace froth {
namespace {

using H = int32_t;

H twin(H h) { return h ^ 1; }

Vec2 tangent_from(const Froth& f, Vec2 m, H s) {
  const Vec2 c = f.box.min_image(f.pos(f.head(s)) - m);
  double k = f.kappa_of(s);
  const double d = norm(c);
  if (std::fabs(k) * d > 2.0) k = std::copysign(2.0 / d, k);  // stays within a semicircle
  return arc_geometry(c, k).ta;
}

}  // namespace

// The exact local check of a process's neighbourhood; on failure `why` says what broke.
bool TopologyEngine::local_valid(const Froth& f, const std::vector<int32_t>& touched,
                                 std::string& why) {
  ValidationReport r;
  check_local(f, touched, r, use_index_ && index_.built() ? &index_ : nullptr);
  if (r.valid()) return true;
  why = r.problems.front().message;
  return false;
}

bool TopologyEngine::finish_try(Froth& f, const std::vector<int32_t>& touched, EventKind kind,
                                int64_t id, std::string& why) {
  f.topology.renew();
  edit_.log().vertices.insert(edit_.log().vertices.end(), touched.begin(), touched.end());
  if (veto_ && veto_(kind, id)) {
    why = "vetoed by a test";
    return false;
  }
  return local_valid(f, touched, why);
}

void add_event_bubble(const Froth& f, TopoEvent& ev, int32_t b) {
  ev.bubbles.push_back(f.bubble_id[b]);
  ev.areas.push_back(bubble_area(f, b));
  ev.index.push_back(b);
  ev.sides_before.push_back(f.sides(b));
}

void finish_event_sides(const Froth& f, const EditLog& log, size_t moves, TopoEvent* first, TopoEvent* last) {
  for (TopoEvent* ev = first; ev != last; ++ev) {
    if (ev->finished) continue;
    ev->sides_after.clear();
    ev->index_after.clear();
    for (int32_t b : ev->index) {
      for (size_t i = std::max(moves, ev->moves_at); i < log.moves.size() && b >= 0; ++i) {
        const EditLog::Move& m = log.moves[i];
        if (m.kind != Element::Bubble) continue;
        if (b == m.to) b = -1;  // removed (its slot takes the last bubble, or it was the last)
        else if (b == m.from) b = m.to;
      }
      ev->sides_after.push_back(b >= 0 ? f.sides(b) : 0);
      ev->index_after.push_back(b);
    }
  }
}

template <class Impl>
bool TopologyEngine::process(const Froth& f, std::vector<TopoEvent>& events, Impl&& impl) {
  if (use_index_ && !index_.built()) {  // before any edit of this state
    index_.build(f, keep_index_);
    moved_ = 0.0;
  }
  const EditLog::Mark from = edit_.log().mark();
  const size_t first = events.size();
  const bool ok = impl();
  if (ok) {
    finish_event_sides(f, edit_.log(), from.moves, events.data() + first, events.data() + events.size());
    touch_index(f, from);
    edit_.commit(f, from);  // the listeners told of its compaction moves (the index among them)
  } else {
    edit_.undo().clear();
  }
  return ok;
}

void TopologyEngine::touch_index(const Froth& f, EditLog::Mark from) {
  if (!index_.built()) return;
  const std::vector<int32_t>& vertices = edit_.log().vertices;
  for (size_t i = from.vertices; i < vertices.size(); ++i) {
    const int32_t v = vertices[i];
    if (v < 0 || v >= f.num_vertices()) continue;
    for (int j = 0; j < 3; ++j) index_.touch(f, f.vertex_he[3 * v + j] >> 1);
  }
}

void TopologyEngine::IndexListener::compacted(const Froth& f, Element kind, int32_t, int32_t to) {
  if (kind == Element::Film && index.built()) index.touch(f, to);
}

// The resolutions tried in turn (documented in topology.hpp), as the repair they are.
Repair split_repair(int i) {
  Repair r;
  r.other_split = (i & 1) != 0;
  r.short_film = (i & 2) != 0;
  return r;
}

std::array<TopologyEngine::Split, 4> TopologyEngine::repair_rules() const {
  const Thresholds th(p_);
  return {{{0, th.new_film}, {1, th.new_film}, {0, th.short_new_film}, {1, th.short_new_film}}};
}

bool TopologyEngine::resolve(Froth& f, int32_t M, Vec2 m, std::vector<int32_t> S,
                             std::vector<int32_t> Fc, std::vector<int32_t>& pool_v,
                             std::vector<int32_t>& pool_e, const Split& sp,
                             std::vector<int32_t>& touched, int& first_pair) {
  first_pair = -1;
  bool first = true;
  while (S.size() > 3) {
    const int n = static_cast<int>(S.size());
    std::vector<Vec2> t(n);
    Vec2 mean{0.0, 0.0};
    for (int k = 0; k < n; ++k) {
      t[k] = tangent_from(f, m, S[k]);
      mean = mean + (1.0 / n) * t[k];
    }
    // Adjacent pairs by |F_k| = |(t_k - f) + (t_k+1 - f)|, largest first; admissible when the
    // new vertex and the new film see three different bubbles.
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> size(n);
    std::vector<Vec2> F(n);
    for (int k = 0; k < n; ++k) {
      F[k] = t[k] + t[(k + 1) % n] - 2.0 * mean;
      size[k] = norm(F[k]);
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
    int chosen = -1, admissible = 0;
    for (int k : order) {
      const int32_t before = Fc[(k + n - 1) % n], inside = Fc[k], after = Fc[(k + 1) % n];
      if (before == after || before == inside || inside == after) continue;
      if (n == 4) {  // the remaining vertex must see three different bubbles too
        const int32_t other = Fc[(k + 2) % n];
        if (other == before || other == after) continue;
      }
      if (first && sp.switch_only && k % 2 == 0) continue;
      if (first && sp.revert_only && k % 2 != 0) continue;
      if (first && admissible++ < sp.skip) continue;
      chosen = k;
      break;
    }
    if (chosen < 0 || pool_v.empty() || pool_e.empty() || !(size[chosen] > 0.0)) return false;
    if (first) first_pair = chosen;
    first = false;
    const int k = chosen, kn = (k + 1) % n, kp = (k + n - 1) % n;
    const int32_t w = pool_v.back(), e = pool_e.back();
    pool_v.pop_back();
    pool_e.pop_back();
    const H g = 2 * e, g1 = 2 * e + 1;  // g: M -> w, g1: w -> M
    const Vec2 dir = (1.0 / size[k]) * F[k];
    const Vec2 pw = f.box.wrap(m + sp.length * dir);
    undo().set(f.x, w, pw.x);
    undo().set(f.y, w, pw.y);
    undo().set(f.kappa, e, 0.0);
    undo().set(f.film_fresh_until, e, f.time + p_.fresh_time);
    undo().set(f.he_bubble, g, Fc[kn]);
    undo().set(f.he_bubble, g1, Fc[kp]);
    edit_.set_vertex(f, w, S[k], S[kn], g1);
    touched.push_back(w);
    // M keeps the others, with g where the pair was; the face between the pair leaves M.
    std::vector<int32_t> S2, F2;
    for (int i = 0; i < n; ++i) {
      if (i == k) {
        S2.push_back(g);
        F2.push_back(Fc[kn]);
      } else if (i != kn) {
        S2.push_back(S[i]);
        F2.push_back(Fc[i]);
      }
    }
    // Rotate so that the list still starts where it did (only the cyclic order matters).
    S = S2;
    Fc = F2;
  }
  if (Fc[0] == Fc[1] || Fc[1] == Fc[2] || Fc[0] == Fc[2]) return false;
  const Vec2 pm = f.box.wrap(m);
  undo().set(f.x, M, pm.x);
  undo().set(f.y, M, pm.y);
  edit_.set_vertex(f, M, S[0], S[1], S[2]);
  touched.push_back(M);
  for (int32_t v : touched)
    for (int j = 0; j < 3; ++j) {
      const H s = f.vertex_he[3 * v + j];
      undo().set(f.bubble_he, f.he_bubble[s], s);
    }
  return true;
}

bool TopologyEngine::try_t1(Froth& f, int32_t e, const Split& sp, bool& reverted, std::string& why) {
  const int64_t id = f.bubble_id[f.he_bubble[2 * e]];
  const H h = 2 * e;
  const int32_t u = f.he_origin[h], v = f.he_origin[h ^ 1];
  H a2, a1, b2, b1;
  others_ccw(f, h, a2, a1);
  others_ccw(f, h ^ 1, b2, b1);
  const std::vector<int32_t> S = {a2, a1, b2, b1};
  std::vector<int32_t> Fc(4);
  for (int k = 0; k < 4; ++k) Fc[k] = f.he_bubble[S[k]];
  const Vec2 m = f.pos(u) + 0.5 * f.chord(h);
  std::vector<int32_t> pool_v = {v}, pool_e = {e}, touched;
  int pair = -1;
  if (!resolve(f, u, m, S, Fc, pool_v, pool_e, sp, touched, pair)) {
    why = "no admissible resolution of the four-fold vertex (the froth is too small here)";
    return false;
  }
  reverted = pair == 0 || pair == 2;  // the pair {a2, a1} or {b2, b1}: the old topology
  return finish_try(f, touched, EventKind::T1, id, why);
}

bool TopologyEngine::t1_blocked(const Froth& f, int32_t e, double ell2) const {
  return t1_would_be_blocked(p_, f, e, [&](int32_t b) { return bubble_area(f, b); }, ell2);
}

bool TopologyEngine::t1(Froth& f, int32_t e, double ell2, std::vector<TopoEvent>& events,
                        std::string& why, const std::array<int32_t, 2>* walls) {
  FROTH_ASSERT(e >= 0 && e < f.num_films(), "t1: film id out of range");
  return process(f, events, [&] { return t1_impl(f, e, ell2, events, why, walls); });
}

bool TopologyEngine::t1_impl(Froth& f, int32_t e, double ell2, std::vector<TopoEvent>& events,
                             std::string& why, const std::array<int32_t, 2>* walls) {
  const bool forced = walls != nullptr;
  const int32_t A = f.he_bubble[2 * e], B = f.he_bubble[2 * e + 1];
  const int32_t nA = f.sides(A), nB = f.sides(B);
  if (nA == 3 || nB == 3) {
    // A T1 would leave a two-sided bubble: the triangle vanishes instead (T2_3).
    int32_t tri = nA == 3 ? A : B;
    if (nA == 3 && nB == 3 && bubble_area(f, B) < bubble_area(f, A)) tri = B;
    return t2_impl(f, tri, ell2, events, why, 0);
  }
  TopoEvent ev;
  {
    const int32_t u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
    H a2, a1, b2, b1;
    others_ccw(f, 2 * e, a2, a1);
    others_ccw(f, 2 * e + 1, b2, b1);
    (void)u;
    (void)v;
    const int32_t C = f.he_bubble[a2], D = f.he_bubble[b2];
    ev.macroscopic = true;
    for (int32_t b : {A, B, C, D}) {
      add_event_bubble(f, ev, b);
      ev.macroscopic = ev.macroscopic && ev.areas.back() > ell2;
    }
  }
  // Walls to flatten if no split is valid: the contact's two, or for a T1 on a short film all
  // four films at its ends (any pair of them may be the converging one).
  std::vector<int32_t> flat;
  if (forced) {
    flat = {(*walls)[0], (*walls)[1]};
  } else {
    H a2, a1, b2, b1;
    others_ccw(f, 2 * e, a2, a1);
    others_ccw(f, 2 * e + 1, b2, b1);
    flat = {a2 >> 1, a1 >> 1, b2 >> 1, b1 >> 1};
  }
  const size_t entry = undo().mark();
  std::vector<double> k0;
  for (int32_t w : flat) k0.push_back(f.kappa[w]);
  // model.t1 = microscopic (MODEL.md §9): a macroscopic T1 on a short film is resolved back to
  // the topology it came from. (A contact's T1 is forced: the films touch; resolve_contact
  // flattens them instead where the T1 would be macroscopic.)
  const bool blocked = !forced && p_.t1 == T1Rule::Microscopic && ev.macroscopic;
  std::array<Split, 4> rules = repair_rules();
  for (Split& r : rules) {
    r.switch_only = forced;
    r.revert_only = blocked;
    if (blocked) r.length *= kBlockedLength;  // and then held there (hold.hpp)
  }
  const EditLog::Mark log = edit_.log().mark();
  for (size_t k = 0; k < kCurvatureLadder.size(); ++k) {
    for (int i = 0; i < 4; ++i) {
      if (k > 0)
        for (size_t j = 0; j < flat.size(); ++j) undo().set(f.kappa, flat[j], kCurvatureLadder[k] * k0[j]);
      bool reverted = false;
      std::string fail;
      edit_.log().truncate(log);
      if (try_t1(f, e, rules[i], reverted, fail)) {
        ev.kind = blocked ? EventKind::T1Blocked : reverted ? EventKind::T1Reverted : EventKind::T1;
        ev.repair = split_repair(i);
        ev.repair.scale = kCurvatureLadder[k];
        events.push_back(ev);
        return true;
      }
      undo().rollback(f, entry);
      if (i == 0 && k == 0) why = fail;
    }
  }
  edit_.log().truncate(log);
  why = "T1 on film " + std::to_string(e) + " gives no valid froth: " + why;
  return false;
}

bool TopologyEngine::try_t2(Froth& f, int32_t b, const Split& sp, std::string& why, int merge_at) {
  const int32_t n = f.sides(b);
  const int64_t id = f.bubble_id[b];
  std::vector<H> hb(n);
  {
    H h = f.bubble_he[b];
    for (int k = 0; k < n; ++k, h = f.he_next[h]) hb[k] = h;
  }
  std::vector<int32_t> vk(n), S(n), Fc(n);
  for (int k = 0; k < n; ++k) {
    vk[k] = f.he_origin[hb[k]];
    const H prev_twin = twin(hb[(k + n - 1) % n]);
    H o = -1;
    for (int j = 0; j < 3; ++j) {
      const H s = f.vertex_he[3 * vk[k] + j];
      if (s != hb[k] && s != prev_twin) o = s;
    }
    if (o < 0) {
      why = "bubble " + std::to_string(b) + " touches itself";
      return false;
    }
    S[k] = o;
    Fc[k] = f.he_bubble[o];
  }
  for (int k = 0; k < n; ++k)
    if (Fc[k] == b || (n > 1 && Fc[k] == Fc[(k + 1) % n])) {
      why = "bubble " + std::to_string(b) + " borders itself or one neighbour twice in a row";
      return false;
    }
  // The merged vertex at the bubble's centroid, or (repair at_vertex) at its vertex merge_at.
  const Vec2 m = merge_at < 0 ? bubble_centroid(f, b) : f.pos(vk[merge_at]);
  // Ids: M = v_0, new vertices v_1..v_{n-3}, new films from the first n-3 own films; the
  // rest (two vertices, three films, the bubble) are removed afterwards.
  std::vector<int32_t> pool_v, pool_e, dead_v, dead_e;
  for (int k = n - 3; k >= 1; --k) pool_v.push_back(vk[k]);
  for (int k = n - 4; k >= 0; --k) pool_e.push_back(hb[k] >> 1);
  dead_v = {vk[n - 2], vk[n - 1]};
  dead_e = {hb[n - 3] >> 1, hb[n - 2] >> 1, hb[n - 1] >> 1};
  std::vector<int32_t> touched;
  int pair = -1;
  if (!resolve(f, vk[0], m, S, Fc, pool_v, pool_e, sp, touched, pair)) {
    why = "no admissible resolution of the " + std::to_string(n) + "-fold vertex";
    return false;
  }
  // Compaction, highest ids first so that a moved element is never one still to go.
  auto renumber = [&](int32_t from, int32_t to) {
    for (int32_t& v : touched)
      if (v == from) v = to;
  };
  std::sort(dead_v.rbegin(), dead_v.rend());
  for (int32_t v : dead_v) {
    renumber(edit_.remove_vertex(f, v), v);  // (the logged vertices are renumbered too)
  }
  std::sort(dead_e.rbegin(), dead_e.rend());
  for (int32_t e : dead_e) edit_.remove_film(f, e);
  edit_.remove_bubble(f, b);
  return finish_try(f, touched, EventKind::T2, id, why);
}

bool TopologyEngine::t2(Froth& f, int32_t b, double ell2, std::vector<TopoEvent>& events,
                        std::string& why) {
  FROTH_ASSERT(b >= 0 && b < f.num_bubbles(), "t2: bubble id out of range");
  return process(f, events, [&] { return t2_impl(f, b, ell2, events, why, 0); });
}

namespace {

// The event of bubble b's T2, its bubbles and areas taken before the process.
TopoEvent t2_event(const Froth& f, int32_t b) {
  TopoEvent ev;
  ev.kind = EventKind::T2;
  ev.sides = f.sides(b);
  ev.sides_at_ell = f.bubble_sides_at_ell[b] > 0 ? f.bubble_sides_at_ell[b] : ev.sides;
  add_event_bubble(f, ev, b);
  H h = f.bubble_he[b];
  do {
    add_event_bubble(f, ev, f.he_bubble[h ^ 1]);
    h = f.he_next[h];
  } while (h != f.bubble_he[b]);
  return ev;
}

}  // namespace

bool TopologyEngine::t2_pair(Froth& f, H hT, std::vector<TopoEvent>& events, std::string& why) {
  // hT: u -> w on the film s that triangle T shares with triangle S. T is a -> w -> u, S is
  // w -> u -> b; P borders both along a - u - b, Q along a - w - b; the third films at a and
  // b (oa: a -> A', ob: b -> B') lie between P and Q.
  const int32_t T = f.he_bubble[hT], S = f.he_bubble[twin(hT)];
  const H h1 = f.he_next[hT], h2 = f.he_next[h1];                         // w -> a, a -> u
  const H g1 = f.he_next[twin(hT)], g2 = f.he_next[g1];                   // u -> b, b -> w
  const int32_t u = f.he_origin[hT], w = f.he_origin[twin(hT)];
  const int32_t a = f.he_origin[h2], b = f.he_origin[g2];
  const int32_t P = f.he_bubble[twin(h2)], Q = f.he_bubble[twin(h1)];
  H oa = -1, ob = -1;
  for (int j = 0; j < 3; ++j) {
    const H x = f.vertex_he[3 * a + j], y = f.vertex_he[3 * b + j];
    if (x != h2 && x != twin(h1)) oa = x;
    if (y != g2 && y != twin(g1)) ob = y;
  }
  const int32_t A2 = f.head(oa), B2 = f.head(ob);
  const std::string pair = "triangles " + std::to_string(T) + " and " + std::to_string(S);
  if (f.he_next[h2] != hT || f.he_next[g2] != twin(hT) || P == Q || f.he_bubble[twin(g1)] != P ||
      f.he_bubble[twin(g2)] != Q || oa < 0 || ob < 0 || twin(oa) == ob || A2 == B2) {
    why = pair + " do not form a lens between two bubbles joined at both ends";
    return false;
  }
  if (f.sides(P) < 6 || f.sides(Q) < 6) {
    why = pair + ": bubble " + std::to_string(f.sides(P) < 6 ? P : Q) +
          " would be left with fewer than three sides";
    return false;
  }
  // oa becomes the film B' -> A': its left bubble must be the one on the left of B' -> b.
  if (f.he_bubble[oa] != f.he_bubble[twin(ob)] || f.he_bubble[twin(oa)] != f.he_bubble[ob]) {
    why = pair + ": the films at their ends do not continue one another";
    return false;
  }
  TopoEvent et = t2_event(f, T), es = t2_event(f, S);
  et.repair.triangle_pair = es.repair.triangle_pair = true;
  const int64_t id = f.bubble_id[T];
  const size_t entry = undo().mark();
  const EditLog::Mark log = edit_.log().mark();
  const int32_t e = oa >> 1;
  // The joined film: the mean of the two curvatures it replaces (as seen along B' -> A'),
  // else straight.
  const double k_mean = 0.5 * (f.kappa_of(oa) + f.kappa_of(twin(ob)));
  const double curvatures[2] = {k_mean, 0.0};
  for (int t = 0; t < (k_mean == 0.0 ? 1 : 2); ++t) {  // (straight once when the mean is 0)
    const double k = curvatures[t];
    edit_.log().truncate(log);
    int32_t s0 = -1, s1 = -1;
    others_ccw(f, twin(ob), s0, s1);
    edit_.set_vertex(f, B2, oa, s0, s1);
    undo().set(f.kappa, e, (oa & 1) ? -k : k);
    undo().set(f.film_fresh_until, e, f.time + p_.fresh_time);
    undo().set(f.bubble_he, f.he_bubble[oa], oa);
    undo().set(f.bubble_he, f.he_bubble[twin(oa)], twin(oa));
    std::vector<int32_t> touched = {A2, B2};
    auto renumber = [&](int32_t from, int32_t to) {
      for (int32_t& v : touched)
        if (v == from) v = to;
    };
    std::vector<int32_t> dead_v = {a, b, u, w}, dead_e = {hT >> 1, h1 >> 1, h2 >> 1, g1 >> 1, g2 >> 1, ob >> 1};
    std::sort(dead_v.rbegin(), dead_v.rend());
    for (int32_t v : dead_v) renumber(edit_.remove_vertex(f, v), v);
    std::sort(dead_e.rbegin(), dead_e.rend());
    for (int32_t d : dead_e) edit_.remove_film(f, d);
    edit_.remove_bubble(f, std::max(T, S));
    edit_.remove_bubble(f, std::min(T, S));
    std::string fail;
    if (finish_try(f, touched, EventKind::T2, id, fail)) {
      events.push_back(et);
      events.push_back(es);
      return true;
    }
    undo().rollback(f, entry);
    if (t == 0) why = pair + " vanishing together give no valid froth: " + fail;
  }
  edit_.log().truncate(log);
  return false;
}

bool TopologyEngine::t2_impl(Froth& f, int32_t b, double ell2, std::vector<TopoEvent>& events,
                             std::string& why, int depth) {
  TopoEvent ev = t2_event(f, b);
  ev.moves_at = edit_.log().moves.size();
  (void)ell2;
  if (ev.sides == 3) {
    // A triangle beside another triangle: the T2 of either leaves the other with two sides
    // between the same two bubbles, a lens whose two vertices the three tensions pull
    // together. Both vanish at once (T2_pair in topology.hpp).
    H h = f.bubble_he[b];
    do {
      if (f.sides(f.he_bubble[h ^ 1]) == 3) return t2_pair(f, h, events, why);
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
  }
  const int64_t id = f.bubble_id[b];
  const size_t entry = undo().mark(), events_at = events.size();
  const std::array<Split, 4> rules = repair_rules();
  std::string first_fail;
  const EditLog::Mark log = edit_.log().mark();
  for (int i = 0; i < 4; ++i) {
    std::string fail;
    edit_.log().truncate(log);
    if (try_t2(f, b, rules[i], fail)) {
      ev.repair = split_repair(i);
      events.push_back(ev);
      return true;
    }
    undo().rollback(f, entry);
    edit_.log().truncate(log);
    if (i == 0) first_fail = fail;
    if (ev.sides == 3) break;  // a three-fold vertex has no other resolution
  }
  // A triangle merged at one of its vertices instead of its centroid: the film that leaves
  // that vertex keeps its end (beside strongly curved films the centroid's shift of an end
  // can make two of them cross).
  if (ev.sides == 3)
    for (int k = 0; k < 3; ++k) {
      std::string fail;
      edit_.log().truncate(log);
      if (try_t2(f, b, rules[0], fail, k)) {
        ev.repair = split_repair(0);
        ev.repair.at_vertex = true;
        events.push_back(ev);
        return true;
      }
      undo().rollback(f, entry);
      edit_.log().truncate(log);
    }
  // A neighbouring triangle would be left with two sides: it vanishes first.
  if (depth < 3) {
    H h = f.bubble_he[b];
    do {
      const int32_t nb = f.he_bubble[h ^ 1];
      if (f.sides(nb) == 3) {
        std::vector<TopoEvent> inner;
        std::string w;
        if (t2_impl(f, nb, ell2, inner, w, depth + 1)) {
          // The triangle's events end here: their sides after are the froth's now, before
          // bubble b's own T2 changes its neighbours again.
          finish_event_sides(f, edit_.log(), log.moves, inner.data(), inner.data() + inner.size());
          for (TopoEvent& x : inner) {
            ++x.repair.triangle_first;
            x.finished = true;
          }
          events.insert(events.end(), inner.begin(), inner.end());
          // Find the bubble again (ids moved in the compaction).
          for (int32_t k = 0; k < f.num_bubbles(); ++k) {
            if (f.bubble_id[k] != id) continue;
            if (t2_impl(f, k, ell2, events, why, depth + 1)) return true;
            // The retry failed too: the triangle comes back, with its events (the froth is
            // left exactly as it was, as topology.hpp promises).
            undo().rollback(f, entry);
            events.resize(events_at);
            edit_.log().truncate(log);
            return false;
          }
          return true;  // it went with the triangle
        }
        undo().rollback(f, entry);  // a failed inner T2 has rolled back to its own mark already
        break;
      }
      h = f.he_next[h];
    } while (h != f.bubble_he[b]);
  }
  why = "T2 of bubble " + std::to_string(b) + " (" + std::to_string(ev.sides) +
        " sides) gives no valid froth: " + first_fail;
  return false;
}

}  // namespace froth
