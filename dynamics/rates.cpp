#include "dynamics/rates.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/film_pass.hpp"
#include "dynamics/parallel.hpp"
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

}  // namespace

void Rates::resize(const Froth& f) {
  vx.resize(f.num_vertices());
  vy.resize(f.num_vertices());
  dkappa.resize(f.num_films());
  dgas.resize(f.num_bubbles());
}

void RateEvaluator::resize(const Froth& f) {
  const size_t E = f.num_films(), F = f.num_bubbles();
  walk_.resize(2 * E);
  tangent_.resize(2 * E);
  film_flag_.resize(E);
  area_.resize(F);
  pressure_.resize(F);
  sides_.resize(F);
  bubble_flag_.resize(F);
  block_length_.resize((E + kSumBlock - 1) / kSumBlock);
  block_area_.resize((F + kSumBlock - 1) / kSumBlock);
  block_gas_.resize(block_area_.size());
}

void RateEvaluator::build_boundaries(const Froth& f) {
  offset_.resize(static_cast<size_t>(f.num_bubbles()) + 1);
  across_.resize(f.he_origin.size());
  at_he_.resize(f.he_origin.size());
  slot_he_.resize(f.he_origin.size());
  for (int32_t k = 0; k < 3 * f.num_vertices(); ++k) slot_he_[f.vertex_he[k]] = k;
  int32_t k = 0;
  for (int32_t b = 0; b < f.num_bubbles(); ++b) {
    offset_[b] = k;
    int32_t h = f.bubble_he[b];
    do {
      across_[k] = f.he_bubble[h ^ 1];
      at_he_[h] = k;
      ++k;
      h = f.he_next[h];
    } while (h != f.bubble_he[b] && k < static_cast<int32_t>(across_.size()));
  }
  offset_[f.num_bubbles()] = k;
  stamp_ = f.topology.value();
}

void RateEvaluator::evaluate(const Froth& f, Rates& r) {
  if (walk_.size() != 2 * static_cast<size_t>(f.num_films()) ||
      area_.size() != static_cast<size_t>(f.num_bubbles()))
    resize(f);
  if (stamp_ != f.topology.value() || offset_.size() != static_cast<size_t>(f.num_bubbles()) + 1)
    build_boundaries(f);
  const CurvatureLevel level = p_.curvature;
  const bool gas_flows = p_.D != 0.0;
  const KappaRule rule = level == CurvatureLevel::Dynamic ? KappaRule::Rate : KappaRule::Fixed;
  const bool fresh = r.dkappa.size() != static_cast<size_t>(f.num_films()) ||
                     r.dgas.size() != static_cast<size_t>(f.num_bubbles()) || r.kappa_rule != rule ||
                     r.gas_flows != gas_flows;
  r.resize(f);
  r.kappa_rule = rule;
  r.gas_flows = gas_flows;
  // The rates of switched-off physics are zero: set when this Rates is first used for them,
  // then kept (resizing keeps zeros and adds zeros), not rewritten every step.
  if (fresh) {
    if (rule != KappaRule::Rate) std::fill(r.dkappa.begin(), r.dkappa.end(), 0.0);
    if (!gas_flows) std::fill(r.dgas.begin(), r.dgas.end(), 0.0);
  }
  const int32_t E = f.num_films(), F = f.num_bubbles(), V = f.num_vertices();
  const Box box = f.box;
  const Thresholds th(p_);
  const double rc = th.t1_length, small_area = th.t2_area;
  const double sigma = p_.sigma, gamma = p_.gamma, Gamma = p_.Gamma, D = p_.D;
  const double* X = f.x.data();
  const double* Y = f.y.data();
  const double* kappa = f.kappa.data();
  int64_t n_short = 0, n_small = 0, n_beyond = 0, n_bad = 0, n_nan = 0, n_ell = 0, n_env = 0;
  // The contact screen's curvature envelopes (contact.hpp), when they fit this froth.
  const bool envelope = env_center_ && env_center_->size() == static_cast<size_t>(E);
  const float* env_center = envelope ? env_center_->data() : nullptr;
  const double env_width = env_width_;
  const double ell2 = ell2_;
  const int32_t* recorded = f.bubble_sides_at_ell.data();
  double vmax2 = 0.0;
  const int32_t film_blocks = static_cast<int32_t>(block_length_.size());
  const int32_t bubble_blocks = static_cast<int32_t>(block_area_.size());
  double* block_length = block_length_.data();
  double* block_area = block_area_.data();
  double* block_gas = block_gas_.data();
  static_assert(sizeof(HalfWalk) == 4 * sizeof(double) && sizeof(Tangent) == 2 * sizeof(double));
  const film_pass::Input films{X, Y, f.he_origin.data(), kappa, env_center, env_width, rc, box.Lx, box.Ly,
                               at_he_.data(), slot_he_.data(), reinterpret_cast<double*>(walk_.data()),
                               reinterpret_cast<double*>(tangent_.data()), film_flag_.data()};

  // Threads cost more than they save on small froths.
  maybe_parallel(F > 256, [&] {
    // Pass 1, films: chord, arc, tangents, length, segment area (film_pass.hpp: vectorised).
#pragma omp for schedule(static) reduction(+ : n_short, n_beyond, n_nan, n_env)
    for (int32_t blk = 0; blk < film_blocks; ++blk) {
      const film_pass::Result res = film_pass::run(films, blk * kSumBlock, std::min(E, (blk + 1) * kSumBlock));
      n_short += res.short_films;
      n_beyond += res.beyond;
      n_nan += res.not_finite;
      n_env += res.envelope;
      block_length[blk] = res.length;
    }

    // Pass 2, bubbles: area by walking the boundary (polygon of chords + segments), pressure.
#pragma omp for schedule(static) reduction(+ : n_small, n_bad, n_ell)
    for (int32_t blk = 0; blk < bubble_blocks; ++blk) {
      const int32_t b_end = std::min(F, (blk + 1) * kSumBlock);
      double total_area = 0.0, total_gas = 0.0;
      for (int32_t bub = blk * kSumBlock; bub < b_end; ++bub) {
        const int32_t lo = offset_[bub], hi = offset_[bub + 1], n = hi - lo;
        double px = 0.0, py = 0.0, poly = 0.0, seg = 0.0;
        for (int32_t k = lo; k < hi; ++k) {
          const HalfWalk& w = walk_[k];
          const double qx = px + w.cx, qy = py + w.cy;
          poly += px * qy - qx * py;
          seg += w.S;
          px = qx;
          py = qy;
        }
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
        n_small += (flag & kSmall) != 0;
        n_ell += (A < ell2 && recorded[bub] == 0);
        n_bad += (flag & (kBadArea | kNotFinite)) != 0;
        total_area += A;
        total_gas += N;
      }
      block_area[blk] = total_area;
      block_gas[blk] = total_gas;
    }

    // Pass 3, bubbles: gas through every film, in proportion to its length and pressure jump.
    // Each film's flux enters its two bubbles as exact negatives: total gas is conserved.
    // (Not done at D = 0: the rates are zero, set once by the caller.)
#pragma omp for schedule(static) nowait
    for (int32_t bub = 0; bub < (gas_flows ? F : 0); ++bub) {
      const double P = pressure_[bub];
      double flux = 0.0;
      for (int32_t k = offset_[bub]; k < offset_[bub + 1]; ++k)
        flux += (pressure_[across_[k]] - P) * walk_[k].s;  // (P_other - P_b) s_e
      r.dgas[bub] = D * flux;
    }

    // Pass 3b, films: curvature relaxation toward the Laplace value, streaming in film order.
    // (Done inside pass 3 on each film's even half-edge it cost 15 ns per bubble more at 1e5,
    // likely from the parity branch, a coin flip for the predictor, and from gathering kappa
    // and scattering the rates.)
    // Straight films: nothing to do.
    const int32_t* left_right = f.he_bubble.data();
    if (level == CurvatureLevel::Dynamic) {
#pragma omp for schedule(static) nowait
      for (int32_t e = 0; e < E; ++e) {
        const double jump = pressure_[left_right[2 * e]] - pressure_[left_right[2 * e + 1]];
        r.dkappa[e] = Gamma * (jump - sigma * kappa[e]);
      }
    }

    // Pass 4, vertices: the vector sum of the tensions of the three films. It needs only
    // pass 1, so passes 3, 3b and 4 run without barriers between them.
    // (A non-finite position shows up as a non-finite chord in pass 1.)
#pragma omp for schedule(static) reduction(max : vmax2) nowait
    for (int32_t v = 0; v < V; ++v) {
      double sx = 0.0, sy = 0.0;
      for (int j = 0; j < 3; ++j) {
        sx += tangent_[3 * v + j].x;
        sy += tangent_[3 * v + j].y;
      }
      const double vx = gamma * sigma * sx, vy = gamma * sigma * sy;
      r.vx[v] = vx;
      r.vy[v] = vy;
      vmax2 = std::max(vmax2, vx * vx + vy * vy);
    }
  });
  flags_ = {n_short, n_small, n_beyond, n_bad, n_nan, n_ell, n_env};
  total_length_ = total_area_ = total_gas_ = 0.0;
  for (int32_t blk = 0; blk < film_blocks; ++blk) total_length_ += block_length[blk];
  for (int32_t blk = 0; blk < bubble_blocks; ++blk) {
    total_area_ += block_area[blk];
    total_gas_ += block_gas[blk];
  }
  max_speed_ = std::sqrt(vmax2);
}

namespace {

std::vector<int32_t> scan(const std::vector<uint8_t>& flags, uint8_t mask) {
  std::vector<int32_t> out;
  for (size_t i = 0; i < flags.size(); ++i)
    if (flags[i] & mask) out.push_back(static_cast<int32_t>(i));
  return out;
}

}  // namespace

std::vector<int32_t> RateEvaluator::short_films() const { return scan(film_flag_, kShort); }
std::vector<int32_t> RateEvaluator::envelope_films() const { return scan(film_flag_, kEnvelope); }
std::vector<int32_t> RateEvaluator::small_bubbles() const { return scan(bubble_flag_, kSmall); }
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
