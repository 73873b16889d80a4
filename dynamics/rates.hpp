// One evaluation of the model's derivatives for the whole froth (MODEL.md §3):
//   vertex velocities  dx_v/dt    = gamma sigma sum_{films at v} t_v(e)
//   curvature rates    dkappa/dt  = Gamma ((P_left - P_right) - sigma kappa)
//   gas fluxes         dN_b/dt    = D sum_{films e of b} (P_other - P_b) s_e
// with areas from the geometry (polygon of chords + circular segments) and P_b = N_b / A_b.
//
// The evaluation is five flat passes, numbered so in rates.cpp: 1 films (chord, arc, tangents,
// length, segment: film_pass.hpp), 2 bubbles (area, pressure, sides), 3 films (curvature
// rates, gas fluxes), 4 vertices (velocities; beside pass 3), 5 bubbles (gas rates); each
// writes only its own outputs, so they run in parallel (OpenMP) without atomics. Every derivative is
// summed per element in a fixed order, so the trajectory is the same for any thread count;
// the froth-wide reductions (total area, gas, length) are deterministic for a given thread
// count. Scratch is sized once per froth size:
// no allocation in a step. Triggers of topological processes (MODEL.md §4) and numerical
// failures are flagged in the same passes, not by an extra scan.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/film_pass.hpp"
#include "dynamics/model_params.hpp"
#include "dynamics/parallel.hpp"
#include "geometry/edit.hpp"
#include "geometry/froth.hpp"

namespace froth {

// How a step changes curvatures (ModelParams::curvature).
enum class KappaRule : uint8_t {
  Rate,     // kappa += dt dkappa (dynamic)
  Fixed,    // kappa stays (straight: zero)
  Laplace,  // equilibrated: dkappa holds the Laplace residual (P_l - P_r) - sigma kappa, and
            // the integrator moves kappa by a Newton step to where it vanishes (laplace.hpp)
};

// The rule of a curvature level.
inline KappaRule kappa_rule(CurvatureLevel level) {
  return level == CurvatureLevel::Dynamic ? KappaRule::Rate
         : level == CurvatureLevel::Equilibrated ? KappaRule::Laplace
                                                 : KappaRule::Fixed;
}

// Derivatives of the integrated state, indexed like the froth's arrays.
struct Rates {
  std::vector<double> vx, vy;  // per vertex
  std::vector<double> dkappa;  // per film (zero when kappa_rule is Fixed)
  std::vector<double> dgas;    // per bubble (zero when gas does not flow)
  // model.t1 = microscopic: the films held at this state (processes/hold.hpp), in film order;
  // their vertices' velocities above are those of the hold.
  std::vector<int32_t> held;
  KappaRule kappa_rule = KappaRule::Rate;
  bool gas_flows = true;  // false: D = 0, gas stays where it is
  void resize(const Froth& f);
};

// What one evaluation found beyond the rates. Counts are exact; the element lists are filled
// only when a count is non-zero.
struct EvalFlags {
  int64_t short_films = 0;        // chord < rc: T1 trigger
  int64_t small_bubbles = 0;      // area < 10 rc^2, or no gas left: T2 trigger
  int64_t beyond_semicircle = 0;  // |kappa| d / 2 > 1
  int64_t bad_area = 0;           // area <= 0 or not finite
  int64_t not_finite = 0;         // NaN or infinite position, curvature or gas
  int64_t newly_below_ell = 0;    // bubbles below ell^2 with no side number recorded yet
  int64_t envelope = 0;           // films whose x = kappa d / 2 left the contact screen's envelope
  bool triggered() const { return short_films + small_bubbles > 0; }
  bool failed() const { return beyond_semicircle + bad_area + not_finite > 0; }
};

class RateEvaluator final : public CompactionListener {
 public:
  explicit RateEvaluator(const ModelParams& p) : p_(p) {}

  // Evaluates all derivatives of f into r (resized if the froth changed size).
  void evaluate(const Froth& f, Rates& r);
  // The same after topological processes, at the cost of what they changed: the last
  // evaluation (evaluate or update, into the same r) was of the froth just before them,
  // `vertices` from `vertices_from` are the vertices they moved or made (EditLog), and their
  // compaction moves have been told to this evaluator as a listener of the TopologyEngine
  // (compacted). Only the bubbles around those vertices and
  // elements are walked again, the films, bubbles and vertices next to them re-evaluated (a
  // block of 256 around each, so that the block sums are those of a full evaluation), the
  // totals added up again from the blocks. Everything the run reads before its next step is
  // then what evaluate() gives, bit for bit: the rates, areas, pressures, sides, totals, the
  // maximum speed, and every flag and count except two that are read only after the next
  // full evaluation: the envelope flags (the screen has not caught up with the processes yet)
  // and newly_below_ell (counted with ell^2 at the evaluation of each block; after a process,
  // scan the bubbles instead). Tested against evaluate() after every process of long runs
  // (RunParams::audit_local_rates). Under model.t1 = microscopic it evaluates in full (the
  // held films, processes/hold.hpp, couple the velocities of their two vertices).
  void update(const Froth& f, Rates& r, const std::vector<int32_t>& vertices, size_t vertices_from);
  // A compaction move of a process (CompactionListener): kept for the next update(), which
  // moves the bubble's place in the layout and re-evaluates around it; an evaluate() forgets
  // them.
  void compacted(const Froth& f, Element kind, int32_t from, int32_t to) override;

  const ModelParams& params() const { return p_; }
  // ell^2 = rc L(t) for the newly_below_ell count (0: not counted).
  void set_ell2(double ell2) { ell2_ = ell2; }
  double ell2() const { return ell2_; }
  // Per-film envelopes |x - center| <= width of x = kappa d / 2 kept by the contact screen
  // (contact.hpp); a film outside its envelope is flagged (EvalFlags::envelope). Ignored while
  // their size does not match the froth's films (after a topological process, until the screen
  // catches up). Centres are floats: the envelope is read every step, and 4 bytes a film
  // instead of 16 measured faster at 1e5 bubbles.
  void set_envelope(const std::vector<float>* center, double width) {
    env_center_ = center;
    env_width_ = width;
  }
  const EvalFlags& flags() const { return flags_; }
  // Per-element results of the last evaluation.
  const std::vector<double>& area() const { return area_; }
  const std::vector<double>& pressure() const { return pressure_; }
  double arc_length(int32_t e) const { return length_[e]; }
  const std::vector<int32_t>& sides() const { return sides_; }
  // Reductions of the last evaluation.
  // (After update() they are added up from the blocks when first asked for.)
  double total_area() const { return sums().total_area_; }
  double total_gas() const { return sums().total_gas_; }
  double total_length() const { return sums().total_length_; }
  double max_speed() const { return sums().max_speed_; }
  // With set_track_heights(true) (sheared runs: the contact screen's bound on the affine
  // flow, dynamics/run/stages.cpp): a bound on the largest extent along y of any bubble's
  // vertices, each bubble drawn in its own frame: half the sum of |y| of its films' chords
  // (which a closed walk round the bubble climbs at least twice its height; exactly twice for a
  // convex bubble), rounded up.
  // (Known after the next evaluate().)
  void set_track_heights(bool on) {
    track_heights_ = on;
    block_height_.assign(on ? block_area_.size() : 0, 0.0);
  }
  double max_bubble_height() const {
    double h = 0.0;
    for (double b : block_height_) h = std::max(h, b);
    return h * (1.0 + 1e-12);
  }
  // Tests and audits: "" if this evaluation (rates `mine`) gives what `other` (rates
  // `theirs`) gives, bit for bit, in everything update() promises; else what differs.
  std::string compare(const RateEvaluator& other, const Rates& mine, const Rates& theirs) const;
  // Elements behind the flags, scanned when asked for. Short films and small bubbles are
  // asked for at every process and every step that has one (most steps of a large froth), so
  // those two lists scan only the blocks whose counts are non-zero.
  std::vector<int32_t> short_films() const;
  std::vector<int32_t> small_bubbles() const;
  // Bubbles with an area below ell2 whose side number at ell^2 is not recorded yet
  // (bubble_sides_at_ell == 0), in index order; after processes, when the count is not kept.
  // Scans only the blocks whose smallest such area (of their last evaluation) is below ell2:
  // recording a side number only raises that smallest area, and every other change to it
  // (an area, a compaction move) re-evaluates the block.
  std::vector<int32_t> unrecorded_below(const Froth& f, double ell2) const;
  // Bubble b's side number at ell^2 was just recorded: its block's least unrecorded area
  // again, as an evaluation would find it now.
  void recorded(const Froth& f, int32_t b);
  std::vector<int32_t> envelope_films() const;
  std::vector<int32_t> failing_films() const;    // beyond a semicircle, or not finite
  std::vector<int32_t> failing_bubbles() const;  // bad area or gas
  std::vector<int32_t> failing_vertices(const Froth& f) const;  // non-finite position

 private:
  void resize(const Froth& f);
  void build_boundaries(const Froth& f);
  // Boundary positions of bubble b, from bubble_he[b] (appended at the end of the layout if
  // they no longer fit its range), and the vertex slots of its vertices.
  void place_bubble(const Froth& f, int32_t b);
  void bubble_block(const Froth& f, int32_t blk);
  template <bool kHeights>
  void bubble_block_walk(const Froth& f, int32_t blk);
  void vertex_block(const Froth& f, Rates& r, int32_t blk);
  // model.t1 = microscopic: finds the held films and holds them (processes/hold.hpp).
  void hold_films(const Froth& f, Rates& r);
  // The froth-wide sums and largest speed from the blocks, in block order.
  void add_up() const;
  const RateEvaluator& sums() const {
    if (sums_stale_) add_up();
    return *this;
  }
  // update(): the flag counts of a block about to be evaluated again (or dropped) out of the
  // froth's counts, and its new ones in.
  void count_film_block(int32_t blk, int sign);
  void count_bubble_block(int32_t blk, int sign);
  film_pass::Input film_input(const Froth& f);

  ModelParams p_;
  double ell2_ = 0.0;
  const std::vector<float>* env_center_ = nullptr;
  double env_width_ = 0.0;
  // What the film pass finds, per film in film order, so that it writes whole vectors: the
  // chord and segment area (signed for the film's even half-edge; its odd one is the
  // negative), the arc length, and, once pressures are known, the gas flux
  // (P_right - P_left) s through it. The bubble passes read them by half-edge (film h >> 1,
  // sign h & 1). The film's end tangents go to their vertex slots instead, so that the vertex
  // pass streams: gathering them there by half-edge measured slower than the scatter. (The
  // chords used to be scattered to the bubble-boundary positions too, so that the bubble
  // passes streamed: 64 bytes of scattered stores per film, which missed the cache at 1e5
  // bubbles and above and took most of the film pass's time.)
  std::vector<double> chord_;    // 3 per film
  std::vector<double> length_;   // per film
  std::vector<double> tangent_;  // 2 per vertex slot 3v + j
  std::vector<int32_t> slot_he_; // vertex slot of each half-edge
  std::vector<double> flux_;     // per film, when gas flows
  // Bubble boundaries as contiguous ranges of boundary positions (bubble b: offset_[b] ..
  // offset_[b] + len_[b]) holding their half-edges, so that the bubble passes stream instead
  // of chasing he_next. Laid out in bubble order when the froth's topology stamp changes;
  // after a process (update) a bubble whose boundary grew past its range (cap_) moves to the
  // end, and the layout is laid out afresh at the next evaluate() once such garbage exceeds
  // 1/16 of it.
  std::vector<int32_t> pos_he_;
  std::vector<int32_t> offset_, len_, cap_;
  int64_t garbage_ = 0;
  std::vector<EditLog::Move> compactions_;  // told since the last evaluation
  uint64_t stamp_ = 0;
  std::vector<uint8_t> film_flag_;
  // Bubbles.
  std::vector<double> area_, pressure_;
  // Sums of length, area and gas over fixed blocks of kSumBlock films or bubbles, added up in
  // block order after the passes: the totals do not depend on the number of threads.
  // Per block also its flag counts and (vertices) its largest speed squared, so that update()
  // re-evaluates blocks and adds up.
  static constexpr int32_t kSumBlock = kElementBlock;
  std::vector<double> block_length_, block_area_, block_gas_, block_vmax2_;
  bool track_heights_ = false;
  std::vector<double> block_height_;  // per bubble block, with track_heights_ (else empty)
  struct FilmCounts {
    int64_t short_films = 0, beyond = 0, not_finite = 0, envelope = 0;
  };
  struct BubbleCounts {
    int64_t small = 0, bad = 0, ell = 0;
    double unrecorded_min = 0.0;  // the smallest area without a recorded side number (inf: none)
  };
  std::vector<FilmCounts> film_counts_;
  std::vector<BubbleCounts> bubble_counts_;
  // update(): marks of the bubbles, blocks and vertices it visits.
  std::vector<uint32_t> bubble_mark_, film_block_mark_, bubble_block_mark_, vertex_block_mark_;
  uint32_t mark_ = 0;
  std::vector<int32_t> dirty_, ring_, films_todo_;
  std::vector<int32_t> film_blocks_todo_, bubble_blocks_todo_, vertex_blocks_todo_;
  std::vector<int32_t> sides_;
  std::vector<uint8_t> bubble_flag_;
  EvalFlags flags_;
  mutable double total_area_ = 0, total_gas_ = 0, total_length_ = 0, max_speed_ = 0;
  mutable bool sums_stale_ = false;
};

}  // namespace froth
