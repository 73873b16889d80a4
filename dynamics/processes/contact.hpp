// Contacts (MODEL.md §4, "Contacts"): two films that touch or cross away from a vertex they
// share. With finite vertex mobility the corner angles next to a fast-shrinking film can
// deviate far from 120 degrees and the two walls of a bubble that flank the film can meet while
// it is still longer than rc. The screen below finds every such contact in the state at the
// end of the step in which it appears, deciding each candidate with exact predicates
// (films_meet_exact), at a cost of a few percent of the step.
//
// Why this finds every contact (only films of one bubble can be the first to touch; the budget
// of a bubble bounds how far its vertices may travel before two of its films could meet; the
// exact decision of the pairs the bounds cannot clear; what the path bounds cover between
// step ends) is written out in docs/contact_screen.md. In short: every film keeps an envelope
// of x = kappa d / 2 (enforced by the rate evaluation), every bubble a budget (the least
// clearance of its pairs of films over (1 + 2K), or for films at one vertex the angular gap
// of their sectors), every vertex a path travelled (rounded up, motion.hpp) and a limit; a
// vertex past its limit or a film out of its envelope sends its bubbles to be checked again,
// and every pair the double-precision bounds cannot clear (below numerics::kDecisionMargin of
// the box) is decided with exact predicates.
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
  // collect(true): a recheck goes on past the first contact it finds, so that one update
  // returns every contact of the step (the first in c, the others in more_contacts(), in the
  // order found) and the driver handles them with one retake of the step, not one each: in
  // a large froth a long step holds contacts in proportion to the bubbles. The bubbles in
  // contact are checked again first at the next after_processes or update. A full check
  // still stops at its first contact. Off (one contact per update) by default.
  void collect(bool on) { collect_ = on; }
  bool collecting() const { return collect_; }
  const std::vector<Contact>& more_contacts() const { return more_; }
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
  bool collect_ = false;
  std::vector<Contact> more_;  // collect(true): the contacts after the first of the last recheck
  struct Side {
    Vec2 p, c;       // start in the bubble's frame, chord
    double d, H, K;  // chord length, sagitta envelope (distance), its ratio to d
    double lo, hi;   // envelope of x in this half-edge's orientation
    double alo, ahi; // the same as half turning angles
  };
  std::vector<Side> side_;
};

}  // namespace froth
