#include "dynamics/rates.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "dynamics/film_pass.hpp"
#include "dynamics/parallel.hpp"
#include "dynamics/processes/hold.hpp"
#include "dynamics/processes/triggers.hpp"
#include "geometry/arc.hpp"

namespace froth {
namespace {

using film_pass::kBadArea;
using film_pass::kBeyond;
using film_pass::kEnvelope;
using film_pass::kNotFinite;
using film_pass::kShort;
using film_pass::kSmall;

// A half-edge's sign: +1 for a film's even half-edge, -1 for its odd one (exact negatives).
constexpr double kSign[2] = {1.0, -1.0};

}  // namespace

void Rates::resize(const Froth& f) {
  vx.resize(f.num_vertices());
  vy.resize(f.num_vertices());
  dkappa.resize(f.num_films());
  dgas.resize(f.num_bubbles());
}

void RateEvaluator::resize(const Froth& f) {
  const size_t E = f.num_films(), F = f.num_bubbles(), V = f.num_vertices();
  chord_.resize(3 * E);
  length_.resize(E);
  tangent_.resize(4 * E);  // 2 per vertex slot
  slot_he_.resize(2 * E);
  flux_.resize(E);
  film_flag_.resize(E);
  area_.resize(F);
  pressure_.resize(F);
  sides_.resize(F);
  bubble_flag_.resize(F);
  const size_t film_blocks = (E + kSumBlock - 1) / kSumBlock, bubble_blocks = (F + kSumBlock - 1) / kSumBlock,
               vertex_blocks = (V + kSumBlock - 1) / kSumBlock;
  block_length_.resize(film_blocks);
  film_counts_.resize(film_blocks);
  block_area_.resize(bubble_blocks);
  block_height_.resize(track_heights_ ? bubble_blocks : 0);
  block_gas_.resize(bubble_blocks);
  bubble_counts_.resize(bubble_blocks);
  block_vmax2_.resize(vertex_blocks);
}

void RateEvaluator::build_boundaries(const Froth& f) {
  const size_t H = f.he_origin.size();
  // Room for the bubbles update() moves to the end (a froth of 1e6 bubbles has 200 MB of
  // layout: growing it in place of a process would copy it all).
  pos_he_.reserve(H + H / 8 + 64);
  pos_he_.resize(H);
  for (int32_t k = 0; k < 3 * f.num_vertices(); ++k) slot_he_[f.vertex_he[k]] = k;
  offset_.resize(f.num_bubbles());
  len_.resize(f.num_bubbles());
  cap_.resize(f.num_bubbles());
  int32_t k = 0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    offset_[b] = k;
    int32_t h = f.bubble_he[b];
    do {
      pos_he_[k] = h;
      ++k;
      h = f.he_next[h];
    } while (h != f.bubble_he[b] && k < static_cast<int32_t>(H));
    len_[b] = cap_[b] = k - offset_[b];
  }
  garbage_ = 0;
  stamp_ = f.topology.value();
}

film_pass::Input RateEvaluator::film_input(const Froth& f) {
  // The contact screen's curvature envelopes (contact.hpp), when they fit this froth.
  const bool envelope = env_center_ && env_center_->size() == static_cast<size_t>(f.num_films());
  return {f.x.data(),        f.y.data(),
          f.he_origin.data(), f.kappa.data(),
          envelope ? env_center_->data() : nullptr,
          env_width_,         Thresholds(p_).t1_length,
          f.box,
          chord_.data(),      length_.data(),
          slot_he_.data(),    tangent_.data(),
          film_flag_.data()};
}

// Pass 2 on one block of bubbles: area by walking the boundary (polygon of chords +
// segments), pressure, side number, flags, and the block's sums.
void RateEvaluator::bubble_block(const Froth& f, int32_t blk) {
  if (track_heights_) bubble_block_walk<true>(f, blk);
  else bubble_block_walk<false>(f, blk);
}

template <bool kHeights>
void RateEvaluator::bubble_block_walk(const Froth& f, int32_t blk) {
  const Thresholds th(p_);
  const double small_area = th.t2_area, ell2 = ell2_;
  const int32_t* recorded = f.bubble_sides_at_ell.data();
  const int32_t* pos_he = pos_he_.data();
  const double* chord = chord_.data();
  const int32_t b_end = std::min(f.num_bubbles(), (blk + 1) * kSumBlock);
  double total_area = 0.0, total_gas = 0.0, height = 0.0;
  BubbleCounts c;
  c.unrecorded_min = std::numeric_limits<double>::infinity();
  for (int32_t bub = blk * kSumBlock; bub < b_end; ++bub) {
    const int32_t lo = offset_[bub], n = len_[bub], hi = lo + n;
    double px = 0.0, py = 0.0, poly = 0.0, seg = 0.0;
    [[maybe_unused]] double climb = 0.0;  // sum of |chord_y|: twice the height of a convex bubble, more otherwise
    for (int32_t k = lo; k < hi; ++k) {
      // The film's chord and segment as this bubble goes round it: the even half-edge's, or
      // their exact negatives.
      const int32_t h = pos_he[k];
      const double* ch = chord + 3 * static_cast<int64_t>(h >> 1);
      const double sign = kSign[h & 1];
      const double qx = px + sign * ch[0], qy = py + sign * ch[1];
      poly += px * qy - qx * py;
      seg += sign * ch[2];
      px = qx;
      py = qy;
      if constexpr (kHeights) climb += std::fabs(ch[1]);
    }
    if constexpr (kHeights) height = std::max(height, 0.5 * climb);
    const double A = 0.5 * poly + seg;
    const double N = f.gas[bub];
    uint8_t flag = 0;
    if (!(A > 0.0) || !std::isfinite(A)) flag |= kBadArea;
    if (!std::isfinite(N)) flag |= kNotFinite;
    // A bubble that has lost all its gas vanishes as a T2 too: explicit steps can empty a
    // small high-pressure bubble before its area falls below 10 rc^2.
    if (A < small_area || !(N > 0.0)) flag |= kSmall;
    area_[bub] = A;
    pressure_[bub] = N / A;
    sides_[bub] = n;
    bubble_flag_[bub] = flag;
    c.small += (flag & kSmall) != 0;
    c.ell += (A < ell2 && recorded[bub] == 0);
    if (recorded[bub] == 0) c.unrecorded_min = std::min(c.unrecorded_min, A);
    c.bad += (flag & (kBadArea | kNotFinite)) != 0;
    total_area += A;
    total_gas += N;
  }
  block_area_[blk] = total_area;
  block_gas_[blk] = total_gas;
  if constexpr (kHeights) block_height_[blk] = height;
  bubble_counts_[blk] = c;
}

// Pass 4 on one block of vertices: the vector sum of the tensions of the three films.
void RateEvaluator::vertex_block(const Froth& f, Rates& r, int32_t blk) {
  const double gs = p_.gamma * p_.sigma;
  const int32_t v_end = std::min(f.num_vertices(), (blk + 1) * kSumBlock);
  const double* tangent = tangent_.data();
  double vmax2 = 0.0;
  for (int32_t v = blk * kSumBlock; v < v_end; ++v) {
    double sx = 0.0, sy = 0.0;
    for (int j = 0; j < 3; ++j) {
      sx += tangent[2 * (3 * v + j)];
      sy += tangent[2 * (3 * v + j) + 1];
    }
    const double vx = gs * sx, vy = gs * sy;
    r.vx[v] = vx;
    r.vy[v] = vy;
    vmax2 = std::max(vmax2, vx * vx + vy * vy);
  }
  block_vmax2_[blk] = vmax2;
}

void RateEvaluator::add_up() const {
  total_length_ = total_area_ = total_gas_ = 0.0;
  for (double l : block_length_) total_length_ += l;
  for (size_t blk = 0; blk < block_area_.size(); ++blk) {
    total_area_ += block_area_[blk];
    total_gas_ += block_gas_[blk];
  }
  double vmax2 = 0.0;
  for (double m : block_vmax2_) vmax2 = std::max(vmax2, m);
  max_speed_ = std::sqrt(vmax2);
  sums_stale_ = false;
}

void RateEvaluator::count_film_block(int32_t blk, int sign) {
  const FilmCounts& c = film_counts_[blk];
  flags_.short_films += sign * c.short_films;
  flags_.beyond_semicircle += sign * c.beyond;
  flags_.not_finite += sign * c.not_finite;
  flags_.envelope += sign * c.envelope;
}

void RateEvaluator::count_bubble_block(int32_t blk, int sign) {
  const BubbleCounts& c = bubble_counts_[blk];
  flags_.small_bubbles += sign * c.small;
  flags_.bad_area += sign * c.bad;
  flags_.newly_below_ell += sign * c.ell;
}

namespace {

// Pass 5 for one bubble: gas through every film, in proportion to its length and pressure
// jump: (P_other - P_b) s_e, which is the film's flux (P_right - P_left) s_e or its exact
// negative. Each film's flux enters its two bubbles as exact negatives: total gas is conserved.
inline double gas_rate(const int32_t* pos_he, const double* flux, int32_t lo, int32_t hi, double D) {
  double sum = 0.0;
  for (int32_t k = lo; k < hi; ++k) {
    const int32_t h = pos_he[k];
    sum += kSign[h & 1] * flux[h >> 1];
  }
  return D * sum;
}

// Pass 3 on films [e0, e1): the curvature rates (toward the Laplace value; the Laplace
// residual itself when equilibrated) and the gas fluxes, streaming in film order.
template <KappaRule rule, bool gas>
void film_rates(const int32_t* left_right, const double* pressure, const double* kappa, const double* length,
                double* dkappa, double* flux, double Gamma, double sigma, int32_t e0, int32_t e1) {
  for (int32_t e = e0; e < e1; ++e) {
    const double pl = pressure[left_right[2 * e]], pr = pressure[left_right[2 * e + 1]];
    if constexpr (rule == KappaRule::Rate) dkappa[e] = Gamma * ((pl - pr) - sigma * kappa[e]);
    if constexpr (rule == KappaRule::Laplace) dkappa[e] = (pl - pr) - sigma * kappa[e];
    if constexpr (gas) flux[e] = (pr - pl) * length[e];
  }
}

using FilmRates = void (*)(const int32_t*, const double*, const double*, const double*, double*, double*,
                           double, double, int32_t, int32_t);

// Pass 3's code for this physics, or null when it has nothing to do.
FilmRates film_rates_for(KappaRule rule, bool gas) {
  switch (rule) {
    case KappaRule::Rate: return gas ? film_rates<KappaRule::Rate, true> : film_rates<KappaRule::Rate, false>;
    case KappaRule::Laplace:
      return gas ? film_rates<KappaRule::Laplace, true> : film_rates<KappaRule::Laplace, false>;
    case KappaRule::Fixed: return gas ? film_rates<KappaRule::Fixed, true> : nullptr;
  }
  return nullptr;
}

}  // namespace

void RateEvaluator::evaluate(const Froth& f, Rates& r) {
  compactions_.clear();  // a layout of this froth as it is now
  const int32_t E = f.num_films(), F = f.num_bubbles(), V = f.num_vertices();
  const bool sized = film_flag_.size() == static_cast<size_t>(E) && area_.size() == static_cast<size_t>(F) &&
                     block_vmax2_.size() == static_cast<size_t>((V + kSumBlock - 1) / kSumBlock);
  if (!sized) resize(f);
  if (!sized || stamp_ != f.topology.value() || offset_.size() != static_cast<size_t>(F) ||
      16 * garbage_ > static_cast<int64_t>(pos_he_.size()))
    build_boundaries(f);
  const CurvatureLevel level = p_.curvature;
  const bool gas_flows = p_.D != 0.0;
  const KappaRule rule = kappa_rule(level);
  const bool fresh = r.dkappa.size() != static_cast<size_t>(E) ||
                     r.dgas.size() != static_cast<size_t>(F) || r.kappa_rule != rule ||
                     r.gas_flows != gas_flows;
  r.resize(f);
  r.kappa_rule = rule;
  r.gas_flows = gas_flows;
  // The rates of switched-off physics are zero: set when this Rates is first used for them,
  // then kept (resizing keeps zeros and adds zeros), not rewritten every step.
  if (fresh) {
    if (rule == KappaRule::Fixed) std::fill(r.dkappa.begin(), r.dkappa.end(), 0.0);
    if (!gas_flows) std::fill(r.dgas.begin(), r.dgas.end(), 0.0);
  }
  const double sigma = p_.sigma, Gamma = p_.Gamma, D = p_.D;
  const double* kappa = f.kappa.data();
  const int32_t film_blocks = static_cast<int32_t>(block_length_.size());
  const int32_t bubble_blocks = static_cast<int32_t>(block_area_.size());
  const int32_t vertex_blocks = static_cast<int32_t>(block_vmax2_.size());
  const FilmRates film_rates = film_rates_for(rule, gas_flows);
  const film_pass::Input films = film_input(f);

  maybe_parallel(F > kParallelBubbles, [&] {
    // Pass 1, films: chord, arc, tangents, length, segment area (film_pass.hpp: vectorised).
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < film_blocks; ++blk) {
      const film_pass::Result res = film_pass::run(films, blk * kSumBlock, std::min(E, (blk + 1) * kSumBlock));
      film_counts_[blk] = {res.short_films, res.beyond, res.not_finite, res.envelope};
      block_length_[blk] = res.length;
    }

    // Pass 2, bubbles: area, pressure, sides, flags.
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < bubble_blocks; ++blk) bubble_block(f, blk);

    // Pass 3, films: curvature rates and gas fluxes, streaming in film order (not done
    // for straight films without gas: the rates are zero, set once above).
    const int32_t* left_right = f.he_bubble.data();
    if (film_rates) {
#pragma omp for schedule(static) nowait
      for (int32_t blk = 0; blk < film_blocks; ++blk)
        film_rates(left_right, pressure_.data(), kappa, length_.data(), r.dkappa.data(), flux_.data(), Gamma,
                   sigma, blk * kSumBlock, std::min(E, (blk + 1) * kSumBlock));
    }

    // Pass 4, vertices. It needs only pass 1, so it runs beside pass 3.
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < vertex_blocks; ++blk) vertex_block(f, r, blk);

    // Pass 5, bubbles: the fluxes of their films summed (needs every flux of pass 3).
#pragma omp for schedule(static) nowait
    for (int32_t bub = 0; bub < (gas_flows ? F : 0); ++bub)
      r.dgas[bub] = gas_rate(pos_he_.data(), flux_.data(), offset_[bub], offset_[bub] + len_[bub], D);
  });
  // A non-finite position or curvature shows up as a non-finite chord or arc in pass 1, a
  // non-finite gas in pass 2 (counted there with the bad areas).
  flags_ = {};
  for (int32_t blk = 0; blk < film_blocks; ++blk) count_film_block(blk, 1);
  for (int32_t blk = 0; blk < bubble_blocks; ++blk) count_bubble_block(blk, 1);
  hold_films(f, r);
  add_up();
}

void RateEvaluator::hold_films(const Froth& f, Rates& r) {
  r.held.clear();
  if (p_.t1 != T1Rule::Microscopic) return;
  const int32_t E = f.num_films();
  const double hold2 = kHoldLength * p_.rc * kHoldLength * p_.rc;
  for (int32_t e = 0; e < E; ++e) {
    const double cx = chord_[3 * e], cy = chord_[3 * e + 1];
    if (!(cx * cx + cy * cy < hold2) || !t1_would_be_blocked(p_, f, e, [&](int32_t b) { return area_[b]; }, ell2_)) continue;
    r.held.push_back(e);
  }
  hold_all(r.held.size(), p_.gamma * p_.sigma, [&](size_t i) {
    const int32_t e = r.held[i], u = f.he_origin[2 * e], v = f.he_origin[2 * e + 1];
    return hold_film(chord_[3 * e], chord_[3 * e + 1], r.vx[u], r.vy[u], r.vx[v], r.vy[v]);
  });
  for (int32_t e : r.held)
    for (int32_t w : {f.he_origin[2 * e], f.he_origin[2 * e + 1]}) {  // the blocks' largest speeds stay bounds
      double& m = block_vmax2_[w / kSumBlock];
      m = std::max(m, r.vx[w] * r.vx[w] + r.vy[w] * r.vy[w]);
    }
}

void RateEvaluator::place_bubble(const Froth& f, int32_t b) {
  const int32_t start = f.bubble_he[b], H = static_cast<int32_t>(f.he_origin.size());
  int32_t n = 0, h = start;
  do {
    ++n;
    h = f.he_next[h];
  } while (h != start && n < H);
  // garbage_ = positions in the layout minus the bubbles' lengths.
  if (n > cap_[b]) {  // grown past its range: a new one at the end
    garbage_ += len_[b];
    offset_[b] = static_cast<int32_t>(pos_he_.size());
    cap_[b] = n;
    pos_he_.resize(pos_he_.size() + n);
  } else {
    garbage_ += len_[b] - n;
  }
  len_[b] = n;
  int32_t k = offset_[b];
  h = start;
  for (int32_t i = 0; i < n; ++i, ++k) {
    pos_he_[k] = h;
    const int32_t v = f.he_origin[h];
    for (int j = 0; j < 3; ++j) slot_he_[f.vertex_he[3 * v + j]] = 3 * v + j;
    h = f.he_next[h];
  }
}

void RateEvaluator::compacted(const Froth&, Element kind, int32_t from, int32_t to) {
  compactions_.push_back({kind, from, to});
}

void RateEvaluator::update(const Froth& f, Rates& r, const std::vector<int32_t>& vertices,
                           size_t vertices_from) {
  FROTH_ASSERT(vertices_from <= vertices.size(), "update: a mark past the changed vertices");
  const int32_t E = f.num_films(), F = f.num_bubbles(), V = f.num_vertices();
  const int32_t F0 = static_cast<int32_t>(offset_.size());
  // Without a layout of the froth before the processes, or with held films: all of it.
  if (stamp_ == 0 || p_.t1 == T1Rule::Microscopic || static_cast<int32_t>(area_.size()) != F0 ||
      r.dgas.size() != static_cast<size_t>(F0)) {
    evaluate(f, r);
    return;
  }
  // The compaction moves, in order, on the bubbles' ranges (a moved bubble keeps its range;
  // the removed one's is garbage).
  for (const EditLog::Move& m : compactions_) {
    if (m.kind != Element::Bubble) continue;
    const size_t from = static_cast<size_t>(m.from), to = static_cast<size_t>(m.to);
    if (from + 1 != offset_.size() || to > from) {  // not the compaction this layout knows
      evaluate(f, r);
      return;
    }
    garbage_ += len_[to];
    offset_[to] = offset_[from];
    len_[to] = len_[from];
    cap_[to] = cap_[from];
    offset_.pop_back();
    len_.pop_back();
    cap_.pop_back();
  }
  if (offset_.size() != static_cast<size_t>(F) || 2 * static_cast<size_t>(E) != f.he_origin.size()) {
    evaluate(f, r);
    return;
  }
  // The counts of blocks the froth no longer reaches (it shrank) out of the froth's.
  for (int32_t blk = (E + kSumBlock - 1) / kSumBlock; blk < static_cast<int32_t>(film_counts_.size()); ++blk)
    count_film_block(blk, -1);
  for (int32_t blk = (F + kSumBlock - 1) / kSumBlock; blk < static_cast<int32_t>(bubble_counts_.size()); ++blk)
    count_bubble_block(blk, -1);
  resize(f);
  r.resize(f);
  const int32_t film_blocks = static_cast<int32_t>(block_length_.size());
  const int32_t bubble_blocks = static_cast<int32_t>(block_area_.size());
  const int32_t vertex_blocks = static_cast<int32_t>(block_vmax2_.size());
  bubble_mark_.resize(F, 0);
  film_block_mark_.resize(film_blocks, 0);
  bubble_block_mark_.resize(bubble_blocks, 0);
  vertex_block_mark_.resize(vertex_blocks, 0);
  if (mark_ >= 0xfffffff0u) {
    std::fill(bubble_mark_.begin(), bubble_mark_.end(), 0);
    std::fill(film_block_mark_.begin(), film_block_mark_.end(), 0);
    std::fill(bubble_block_mark_.begin(), bubble_block_mark_.end(), 0);
    std::fill(vertex_block_mark_.begin(), vertex_block_mark_.end(), 0);
    mark_ = 0;
  }
  mark_ += 2;
  const uint32_t dirty_mark = mark_, ring_mark = mark_ + 1;  // ring: a neighbour of a dirty bubble
  dirty_.clear();
  ring_.clear();
  auto add = [&](int32_t b) {
    if (b >= 0 && b < F && bubble_mark_[b] != dirty_mark) {
      bubble_mark_[b] = dirty_mark;
      dirty_.push_back(b);
    }
  };
  auto add_around = [&](int32_t v) {
    if (v >= 0 && v < V)
      for (int j = 0; j < 3; ++j) add(f.he_bubble[f.vertex_he[3 * v + j]]);
  };
  // The bubbles whose boundary or gas changed: around every vertex the processes moved or
  // made; on both sides of every film and around every vertex that took another's id; every
  // bubble that did, and its neighbours (their boundaries name it).
  for (size_t i = vertices_from; i < vertices.size(); ++i) add_around(vertices[i]);
  for (const EditLog::Move& m : compactions_) {
    if (m.kind == Element::Vertex) {
      add_around(m.to);
    } else if (m.kind == Element::Film && m.to < E) {
      add(f.he_bubble[2 * m.to]);
      add(f.he_bubble[2 * m.to + 1]);
    } else if (m.kind == Element::Bubble && m.to < F) {
      add(m.to);
      const int32_t start = f.bubble_he[m.to];
      int32_t h = start, n = 0;
      do {
        add(f.he_bubble[h ^ 1]);
        h = f.he_next[h];
      } while (h != start && ++n < 2 * E);
    }
  }
  compactions_.clear();  // all taken into the layout and the dirty bubbles
  for (int32_t b : dirty_) place_bubble(f, b);
  // What depends on them: the blocks of their films, of themselves and of their vertices,
  // the gas rates of their neighbours, the curvature rates of their films. The last block of
  // each kind too (its sums change when the froth shrinks).
  auto mark_block = [&](std::vector<uint32_t>& marks, int32_t blk) {
    if (marks[blk] == dirty_mark) return false;
    marks[blk] = dirty_mark;
    return true;
  };
  std::vector<int32_t>& fblocks = film_blocks_todo_;
  std::vector<int32_t>& bblocks = bubble_blocks_todo_;
  std::vector<int32_t>& vblocks = vertex_blocks_todo_;
  fblocks.clear();
  bblocks.clear();
  vblocks.clear();
  films_todo_.clear();
  for (int32_t b : dirty_) {
    if (mark_block(bubble_block_mark_, b / kSumBlock)) bblocks.push_back(b / kSumBlock);
    int32_t h = f.bubble_he[b];
    for (int32_t i = 0; i < len_[b]; ++i) {
      const int32_t e = h >> 1, v = f.he_origin[h];
      films_todo_.push_back(e);
      if (mark_block(film_block_mark_, e / kSumBlock)) fblocks.push_back(e / kSumBlock);
      if (mark_block(vertex_block_mark_, v / kSumBlock)) vblocks.push_back(v / kSumBlock);
      const int32_t o = f.he_bubble[h ^ 1];
      if (bubble_mark_[o] != dirty_mark && bubble_mark_[o] != ring_mark) {
        bubble_mark_[o] = ring_mark;
        ring_.push_back(o);
      }
      h = f.he_next[h];
    }
  }
  if (film_blocks > 0 && mark_block(film_block_mark_, film_blocks - 1)) fblocks.push_back(film_blocks - 1);
  if (bubble_blocks > 0 && mark_block(bubble_block_mark_, bubble_blocks - 1)) bblocks.push_back(bubble_blocks - 1);
  if (vertex_blocks > 0 && mark_block(vertex_block_mark_, vertex_blocks - 1)) vblocks.push_back(vertex_blocks - 1);

  const film_pass::Input films = film_input(f);
  for (int32_t blk : fblocks) {
    count_film_block(blk, -1);
    const film_pass::Result res = film_pass::run(films, blk * kSumBlock, std::min(E, (blk + 1) * kSumBlock));
    film_counts_[blk] = {res.short_films, res.beyond, res.not_finite, res.envelope};
    block_length_[blk] = res.length;
    count_film_block(blk, 1);
  }
  for (int32_t blk : bblocks) {
    count_bubble_block(blk, -1);
    bubble_block(f, blk);
    count_bubble_block(blk, 1);
  }
  // The films of the dirty bubbles: their curvature rates and fluxes (every other film keeps
  // its length and the pressures on its sides), then the gas rates of those bubbles and of
  // their neighbours.
  const FilmRates film_rates = film_rates_for(r.kappa_rule, r.gas_flows);
  if (film_rates)
    for (int32_t e : films_todo_)
      film_rates(f.he_bubble.data(), pressure_.data(), f.kappa.data(), length_.data(), r.dkappa.data(),
                 flux_.data(), p_.Gamma, p_.sigma, e, e + 1);
  if (r.gas_flows) {
    for (const std::vector<int32_t>* list : {&dirty_, &ring_})
      for (int32_t b : *list)
        r.dgas[b] = gas_rate(pos_he_.data(), flux_.data(), offset_[b], offset_[b] + len_[b], p_.D);
  }
  for (int32_t blk : vblocks) vertex_block(f, r, blk);
  stamp_ = f.topology.value();
  sums_stale_ = true;
}

std::string RateEvaluator::compare(const RateEvaluator& o, const Rates& mine, const Rates& theirs) const {
  auto same = [](const auto& a, const auto& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
  };
  if (!same(mine.vx, theirs.vx) || !same(mine.vy, theirs.vy)) return "vertex velocities";
  if (!same(mine.dkappa, theirs.dkappa)) return "curvature rates";
  if (!same(mine.dgas, theirs.dgas)) return "gas rates";
  if (!same(area_, o.area_)) return "areas";
  if (!same(pressure_, o.pressure_)) return "pressures";
  if (!same(sides_, o.sides_)) return "side numbers";
  if (!same(bubble_flag_, o.bubble_flag_)) return "bubble flags";
  if (film_flag_.size() != o.film_flag_.size()) return "film flags";
  for (size_t e = 0; e < film_flag_.size(); ++e)
    if ((film_flag_[e] ^ o.film_flag_[e]) & ~kEnvelope) return "film flags";
  const EvalFlags &a = flags_, &b = o.flags_;
  if (a.short_films != b.short_films || a.small_bubbles != b.small_bubbles ||
      a.beyond_semicircle != b.beyond_semicircle || a.bad_area != b.bad_area || a.not_finite != b.not_finite)
    return "flag counts";
  auto bits = [](double x) {
    uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  };
  if (bits(total_area()) != bits(o.total_area()) || bits(total_gas()) != bits(o.total_gas()) ||
      bits(total_length()) != bits(o.total_length()))
    return "totals";
  if (bits(max_speed()) != bits(o.max_speed())) return "maximum speed";
  // What the block scans read (short_films, small_bubbles, unrecorded_below).
  if (film_counts_.size() != o.film_counts_.size() || bubble_counts_.size() != o.bubble_counts_.size())
    return "block counts";
  for (size_t blk = 0; blk < film_counts_.size(); ++blk)
    if (film_counts_[blk].short_films != o.film_counts_[blk].short_films) return "block counts of short films";
  for (size_t blk = 0; blk < bubble_counts_.size(); ++blk)
    if (bubble_counts_[blk].small != o.bubble_counts_[blk].small ||
        bits(bubble_counts_[blk].unrecorded_min) != bits(o.bubble_counts_[blk].unrecorded_min))
      return "block counts of small bubbles or unrecorded areas";
  return "";
}

namespace {

std::vector<int32_t> scan(const std::vector<uint8_t>& flags, uint8_t mask) {
  std::vector<int32_t> out;
  for (size_t i = 0; i < flags.size(); ++i)
    if (flags[i] & mask) out.push_back(static_cast<int32_t>(i));
  return out;
}

// The flagged elements of the blocks of kSumBlock that `in_block` names.
template <class InBlock>
std::vector<int32_t> scan_blocks(const std::vector<uint8_t>& flags, uint8_t mask, int32_t block, size_t blocks,
                                 InBlock in_block) {
  std::vector<int32_t> out;
  const int32_t n = static_cast<int32_t>(flags.size());
  for (size_t blk = 0; blk < blocks; ++blk) {
    if (!in_block(blk)) continue;
    const int32_t end = std::min(n, static_cast<int32_t>(blk + 1) * block);
    for (int32_t i = static_cast<int32_t>(blk) * block; i < end; ++i)
      if (flags[i] & mask) out.push_back(i);
  }
  return out;
}

}  // namespace

std::vector<int32_t> RateEvaluator::short_films() const {
  return scan_blocks(film_flag_, kShort, kSumBlock, film_counts_.size(),
                     [&](size_t blk) { return film_counts_[blk].short_films > 0; });
}
std::vector<int32_t> RateEvaluator::small_bubbles() const {
  return scan_blocks(bubble_flag_, kSmall, kSumBlock, bubble_counts_.size(),
                     [&](size_t blk) { return bubble_counts_[blk].small > 0; });
}
void RateEvaluator::recorded(const Froth& f, int32_t b) {
  const int32_t blk = b / kSumBlock, end = std::min(f.num_bubbles(), (blk + 1) * kSumBlock);
  double least = std::numeric_limits<double>::infinity();
  for (int32_t k = blk * kSumBlock; k < end; ++k)
    if (f.bubble_sides_at_ell[k] == 0) least = std::min(least, area_[k]);
  bubble_counts_[static_cast<size_t>(blk)].unrecorded_min = least;
}

std::vector<int32_t> RateEvaluator::unrecorded_below(const Froth& f, double ell2) const {
  std::vector<int32_t> out;
  const int32_t F = std::min(f.num_bubbles(), static_cast<int32_t>(area_.size()));
  for (size_t blk = 0; blk < bubble_counts_.size(); ++blk) {
    if (!(bubble_counts_[blk].unrecorded_min < ell2)) continue;
    const int32_t end = std::min(F, static_cast<int32_t>(blk + 1) * kSumBlock);
    for (int32_t b = static_cast<int32_t>(blk) * kSumBlock; b < end; ++b)
      if (f.bubble_sides_at_ell[b] == 0 && area_[b] < ell2) out.push_back(b);
  }
  return out;
}

std::vector<int32_t> RateEvaluator::envelope_films() const { return scan(film_flag_, kEnvelope); }
std::vector<int32_t> RateEvaluator::failing_films() const {
  return scan(film_flag_, kBeyond | kNotFinite);
}
std::vector<int32_t> RateEvaluator::failing_bubbles() const {
  return scan(bubble_flag_, kBadArea | kNotFinite);
}
std::vector<int32_t> RateEvaluator::failing_vertices(const Froth& f) const {
  std::vector<int32_t> out;
  for (int32_t v = 0; v < f.num_vertices(); ++v)
    if (!std::isfinite(f.x[v]) || !std::isfinite(f.y[v])) out.push_back(v);
  return out;
}

}  // namespace froth
