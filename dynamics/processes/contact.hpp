// Contacts (MODEL.md §4, "Contacts"): two films that touch or cross away from a vertex they
// share. With finite vertex mobility the corner angles next to a fast-shrinking film can
// deviate far from 120 degrees and the two walls of a bubble that flank the film can meet while
// it is still longer than rc. The screen below finds every such contact in the state at the
// end of the step in which it appears, deciding each candidate with exact predicates
// (films_meet_exact), at a cost of a few percent of the step.
//
// Why only films of one bubble are screened. A froth starts valid (validate) and its films
// move continuously. Two films that come to touch approach each other across the region
// between them, and just before they touch that region is the inside of one bubble (no other
// film is in the way: that would be an earlier contact). Both films are then on that bubble's
// boundary, drawn in the bubble's own frame (a bubble is a disk, it never wraps around the
// torus). So the first contact is always between two films of one bubble, and no crossing
// between films of different bubbles can arise without one.
//
// The budget of a bubble (why a contact cannot slip past the screen). For each film the screen
// keeps an envelope [lo, hi] of x = kappa d / 2 (the film's sine of half the turning angle),
// enforced every step by the rate evaluation, which flags a film whose x leaves it. While x is
// in its envelope the arc lies in the quadrilateral Q = {a + l c + m R(c) : l in [0, 1],
// m in [min(0, k(lo)), max(0, k(hi))]}, with c = b - a the chord, R(c) = (c_y, -c_x) the chord
// turned to the film's right and k(x) = h / d = tan(asin(x) / 2) / 2 the signed sagitta per
// chord length (an arc of at most a semicircle is a graph over its chord, at offsets between 0
// and its sagitta). Q's corners are linear in a and c; if a and b move by at most M, each
// corner moves by at most M + |m| 2M <= (1 + 2K) M, K = max |m|, so the quadrilateral stays
// within (1 + 2K) M of where it was (a convex set is the hull of its corners). Hence:
//  - two films of the bubble that share no vertex and whose quadrilaterals were at distance
//    g apart (lower bound: the distance of their chords minus the two sagitta envelopes, or,
//    where that is too coarse, the distance of the regions themselves, each cut down to the
//    triangle between its chord and the tangent lines at the envelope's largest turning,
//    inside which an arc of at most a semicircle lies; the corners of that trapezoid are
//    again linear in a and c with |m| <= K) cannot meet while every vertex of the bubble has moved less than g / (2 (1 + 2K));
//  - two films that share a vertex p lie, seen from p, in angular sectors between each chord
//    and the envelope of tangent directions asin(lo) .. asin(hi) (an arc of at most a semicircle
//    is seen from its end between its chord and its tangent). Sectors disjoint by an angle g
//    on both sides keep the arcs apart but for p; a chord of length d whose ends move by at
//    most M turns by at most asin(2M / d), so the sectors stay disjoint while
//    M < min(d1, d2) sin(g / 2) / 2. This covers the cyclic order at p too.
// The bubble's budget is the least of these bounds over its pairs of films. Each vertex
// accumulates a bound of the length of the path it travelled ((|vx| + |vy|) dt >= |v| dt per
// Euler step, rounded up; the path bounds the displacement) and carries a limit: the least, over its three bubbles, of
// the path it had when that bubble was last checked plus that bubble's budget. A vertex past
// its limit or a film out of its envelope sends its bubbles to be checked again: the bounds
// are recomputed from the present geometry, and every pair that the double-precision bounds
// cannot clear (bound below 1e-9 of the box) is decided with exact predicates. A bubble with
// such a pair has budget 0 and is checked again after any motion; for two films at one
// vertex the exact decision includes the cyclic order of the films there (an order that flips
// while the sectors overlap, without the films meeting elsewhere, is a contact too). So at every step's end each
// pair of films of a bubble is either certified apart by a bound that still holds or decided
// exactly. Between step ends the trajectory of forward Euler is the straight line of each
// coordinate; the path bound covers the vertices on it, the curvature envelope is enforced
// at the step ends only (mid-step excursions of x are second order in dt, below the
// resolution of a fixed step).
//
// After topological processes the screen catches up locally (after_processes): it repeats
// the compaction moves on its own arrays, resets the envelopes of the films at every vertex
// the processes moved or made, and checks the bubbles around them afresh; every other bubble
// kept its vertices and films, so its budget still holds. Any other change of topology or
// size, and invalidate(), make the next update check the whole froth. A contact found by an
// update leaves the rest of that update's bubbles pending; the driver takes the step back
// (with forward Euler the step's travel comes out of the paths again, and the bubbles that
// update checked have their refs moved down by the way back: took_step_back; with the other
// integrators the way back counts as travel: add_motion), handles the contact and calls
// after_processes, which checks them with the bubbles around the contact's process.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/processes/topology.hpp"
#include "dynamics/rates.hpp"
#include "geometry/froth.hpp"
#include "dynamics/motion.hpp"

namespace froth {

constexpr int kMaxChain = 3;

struct Contact {
  int32_t bubble = -1;         // the bubble whose two films touch
  int32_t film_a = -1, film_b = -1;
  // The films of `bubble` between film_a and film_b, the shorter way round: how many, and the
  // shortest of them when there are at most kMaxChain (the film a contact T1 removes), else -1.
  int32_t chain = 0;
  int32_t between = -1;
  bool adjacent = false;       // film_a and film_b share a vertex
  std::string describe() const;
};

struct ContactStats {
  int64_t full_checks = 0;     // whole-froth checks (start, after contacts)
  int64_t local_checks = 0;    // catching up after topological processes
  int64_t bubble_checks = 0;   // bubbles checked again because a budget or envelope ran out
  int64_t exact_tests = 0;     // pairs decided with exact predicates
  int64_t travel_taken_back = 0;  // steps taken back whose travel left the paths (took_step_back)
};

class ContactScreen final : public CompactionListener {
 public:
  // The default half-width of the envelope of x = kappa d / 2 given to a film when it is
  // (re)checked: a film whose x leaves it is checked again.
  static constexpr double kEnvelopeWidth = 0.05;
  // envelope_width: half-width of the x envelope given to a film when it is (re)checked.
  explicit ContactScreen(double envelope_width = kEnvelopeWidth) : width_(envelope_width) {}

  // Screens froth f in its present state; `eval` holds the evaluation at this state (its
  // envelope flags). A full check after any change of topology or size, otherwise only the
  // bubbles whose budget or film envelope the last step used up. Returns true and fills c
  // when two films touch away from a shared vertex.
  bool update(const Froth& f, const RateEvaluator& eval, Contact& c);
  // Forces a full check at the next update (after the state was changed by hand).
  void invalidate() { stamp_ = 0; }
  // Catches up with the topological processes logged in `changes` (before the next step):
  // their compaction moves have permuted the screen's per-element data already (compacted,
  // as a listener of the TopologyEngine), the bubbles around their vertices are checked.
  // Returns true and fills c if a bubble around them has films touching (the processes'
  // own exact checks make that a failure of theirs).
  bool after_processes(const Froth& f, const EditLog& changes, Contact& c);
  // A compaction move of a process (CompactionListener): the per-vertex paths and limits,
  // the per-film envelopes and refs, the per-bubble budgets and the pending bubbles follow.
  void compacted(const Froth& f, Element kind, int32_t from, int32_t to) override;

  // The vertices were moved outside the integrator (the driver taking a step back): adds
  // the travel from (x0, y0) to their present positions to their paths, so that every
  // budget still holds.
  void add_motion(const Froth& f, const std::vector<double>& x0, const std::vector<double>& y0);
  // The cheaper way for a step taken back right after the update that found its contact,
  // when the integrator took the step's travel back out of the paths (take_back_motion): the
  // paths then bound how far each vertex is from where it was before the step, which every
  // budget from before the step allows. Only the bubbles that update checked again were
  // checked after the step: their refs move down by the way back (x1, y1: where the vertices
  // were after the step), their vertices' limits follow. can_take_back: that update was the
  // last thing the screen did, and not a full check (a full check that finds a contact is
  // done again at the next update anyway).
  bool can_take_back(const Froth& f) const;
  void took_step_back(const Froth& f, const std::vector<double>& x1, const std::vector<double>& y1);

  VertexMotion& motion() { return motion_; }
  // The films' x envelopes: |x - center[e]| <= envelope_width() (within [-1, 1]).
  const std::vector<float>& envelope_center() const { return center_; }
  double envelope_width() const { return width_; }
  const std::vector<double>& budget() const { return budget_; }
  const ContactStats& stats() const { return stats_; }

 private:
  bool full_check(const Froth& f, Contact& c);
  bool recheck_todo(const Froth& f, Contact& c);
  bool sized_for(const Froth& f) const;
  // The budget of bubble b at f's present state (>= 0), or -1 with c filled on a contact.
  double bubble_budget(const Froth& f, int32_t b, Contact& c);
  void reset_envelope(const Froth& f, int32_t e);
  // Records bubble b as checked now: refs of its half-edges, limits of its vertices.
  void mark_checked(const Froth& f, int32_t b);
  void update_limits(const Froth& f, int32_t b);
  void set_limit(int32_t v, double lim);
  void take_pending(const Froth& f);

  double width_;
  uint64_t stamp_ = 0;
  std::vector<int32_t> checked_;  // bubbles checked since the last update() began
  bool local_update_ = false;     // the last call was an update() without a full check
  bool compacted_ = false;        // compaction moves since the last after_processes()
  std::vector<float> center_;      // per film, x envelope centre in the film's own orientation
  std::vector<double> budget_;     // per bubble
  std::vector<double> ref_;        // per half-edge: path of its origin when its bubble was checked
  VertexMotion motion_;
  ContactStats stats_;
  // Scratch, reused.
  std::vector<int32_t> todo_, hs_;
  // The bubbles of a recheck cut short by a contact: checked again first at the next update
  // or after_processes (the contact is handled in between), so that a contact costs what it
  // touches rather than a check of the whole froth.
  std::vector<int32_t> pending_;
  struct Side {
    Vec2 p, c;       // start in the bubble's frame, chord
    double d, H, K;  // chord length, sagitta envelope (distance), its ratio to d
    double lo, hi;   // envelope of x in this half-edge's orientation
    double alo, ahi; // the same as half turning angles
  };
  std::vector<Side> side_;
};

}  // namespace froth
