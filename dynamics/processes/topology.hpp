// Topological processes (MODEL.md §4): T1 on a film shorter than rc, T2 on a bubble smaller
// than 10 rc^2 (and T2_3 on a three-sided bubble whose film is shorter than rc), each as a
// merge into an n-fold vertex followed by the centre-of-force resolution, one split at a time,
// each new film straight and of length rc.
//
// Every process is checked with exact predicates around the vertices it touched
// (check_local). A resolution that fails the check is handled by these rules, in order, each
// counted in the event's `repair`:
//   1. "other_split"  : the next best pair (by |F_i|) for the first split;
//   2. "short_film"   : new films of rc/4 instead of rc (best, then next best pair);
//   3. "triangle_first": for a T2 that would leave a neighbouring triangle with two sides,
//      that triangle vanishes first (its own T2, logged), then the process is retried.
//   4. "triangle_pair": a triangle beside another triangle cannot vanish alone (the other
//      would be left a two-sided lens between the same two bubbles P and Q, whose vertices
//      the tensions pull together). Both vanish at once: their four vertices and six films
//      go, the two films between P and Q at the lens's ends become one (their mean
//      curvature, else straight), P and Q lose three sides each. Both T2s are logged, the
//      second triangle's gas lost with it like any vanishing bubble's.
//   5. "at_vertex": a triangle whose merge at its centroid fails is merged at each of its
//      vertices in turn (the film leaving that vertex keeps its end: beside strongly curved
//      films the centroid's shift of an end can make two of them cross).
// If nothing works the froth is left exactly as it was and the process reports why; the run
// driver then stops with a diagnostic snapshot.
//
// Films made by a resolution are exempt from the T1 trigger for ModelParams::fresh_time of
// model time (unless they shrink below rc/4), so that a new film cannot flip back and forth.
// Every threshold is in triggers.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dynamics/model_params.hpp"
#include "dynamics/processes/events.hpp"
#include "geometry/edit.hpp"
#include "geometry/exact/exact_checks.hpp"
#include "geometry/froth.hpp"

namespace froth {

struct TopoEvent {
  EventKind kind = EventKind::T1;
  int32_t sides = 0;                 // T2: sides when it vanished
  int32_t sides_at_ell = 0;          // T2: sides when its area first fell below ell^2
  std::vector<int64_t> bubbles;      // stable ids: the T1's four, or the T2's bubble first
  std::vector<double> areas;         // their areas before the process
  // Their side numbers before and after the process (0 after: the bubble vanished). A T1
  // changes them by (-1, -1, +1, +1); a T2 of an n-sided bubble lowers its neighbours' total
  // by 6 - n (MODEL.md §9): geometry/bookkeeping.hpp checks it.
  std::vector<int32_t> sides_before, sides_after;
  std::vector<int32_t> index;        // their bubble indices before the process (internal)
  std::vector<int32_t> index_after;  // and after it, -1 for a bubble that vanished (internal)
  // The compaction moves already in the edit log when `index` was taken (internal): a T2 retried
  // after a neighbouring triangle's takes its indices after that triangle's removal. finished:
  // sides_after and index_after are those right after this event (a T2 that a later one of the
  // same process follows: the triangle that vanished first).
  size_t moves_at = 0;
  bool finished = false;
  bool macroscopic = false;          // T1: all four bubbles above ell^2
  Repair repair;                     // the rules that made it valid (none: !repair.any())
};

// Adds bubble b (its id, area, index and side number before the process) to event ev.
void add_event_bubble(const Froth& f, TopoEvent& ev, int32_t b);
// Fills the events' sides_after and index_after from the froth after the process, following
// the bubbles through the compaction moves the process logged (from `moves` on, or from the
// event's own moves_at if later; a removed bubble has 0 sides and index -1). Events already
// finished are left as they are.
void finish_event_sides(const Froth& f, const EditLog& log, size_t moves, TopoEvent* first, TopoEvent* last);

class TopologyEngine {
 public:
  // What the processes since the last changes().clear() changed (edit.hpp): the vertices
  // they moved or made, the compaction moves.
  EditLog& changes() { return edit_.log(); }
  // Keepers of per-element data beside the froth (the rate evaluator, the contact screen)
  // are told of every compaction move of a process that succeeded (edit.hpp). The engine's
  // own local-check index listens from the start.
  void listen(CompactionListener* l) { edit_.listen(l); }
  void unlisten(CompactionListener* l) { edit_.unlisten(l); }

  explicit TopologyEngine(const ModelParams& p) : p_(p) { edit_.listen(&index_listener_); }
  // Whether a T1 on film e would be blocked (model.t1 = microscopic, MODEL.md §9): neither side
  // of it is a triangle (whose short film is its T2) and its four bubbles, the film's two sides
  // and the two at its ends, all have areas above ell2 (processes/hold.hpp).
  bool t1_blocked(const Froth& f, int32_t e, double ell2) const;
  TopologyEngine(const TopologyEngine&) = delete;
  TopologyEngine& operator=(const TopologyEngine&) = delete;

  // Tests only: a veto on the local check of every try (kind T1 with the id of the film's
  // left bubble, or T2 with the bubble's id; true fails the try as a crossing would), to
  // drive each failure path and its undo.
  using Veto = std::function<bool(EventKind kind, int64_t bubble_id)>;
  void set_veto_for_tests(Veto v) { veto_ = std::move(v); }

  // The processes of one state of the froth (a step's), between these two calls, share a
  // spatial index of its films for their local checks (exact_checks.hpp), built at the first
  // check; the engine keeps it up to date with what the processes change. Nothing else may
  // edit the froth in between. Outside them every check scans the whole froth.
  void begin_processes() {
    if (!keep_index_) index_.invalidate();
    use_index_ = true;
  }
  void end_processes() {
    if (!keep_index_) index_.invalidate();
    use_index_ = false;
  }
  // A run keeps the index from one step's processes to the next (keep_index(true)): it is
  // then built with boxes that hold every film while no vertex has moved more than half its
  // margin (LocalCheckIndex::build, persistent), and whoever moves the vertices between
  // processes reports a bound of how far any of them went (moved; a step of dt moves a
  // vertex by at most 3 gamma sigma dt, three unit tensions). Past half the margin the index
  // is built again at the next process. Curvatures may change freely meanwhile; any other
  // edit of the froth outside the engine needs forget_index().
  void keep_index(bool on) {
    keep_index_ = on;
    index_.invalidate();
  }
  void moved(double d) {
    moved_ += d;
    if (!(moved_ <= 0.5 * index_.margin())) index_.invalidate();
  }
  void forget_index() { index_.invalidate(); }
  // check_local around `vertices` after a change of curvatures only (the driver flattening
  // two films on a contact), with the kept index when there is one (its boxes allow any
  // curvature), else scanning the froth.
  void check_curvatures(const Froth& f, const std::vector<int32_t>& vertices, ValidationReport& r) {
    if (keep_index_ && !index_.built()) {
      index_.build(f, true);
      moved_ = 0.0;
    }
    check_local(f, vertices, r, keep_index_ ? &index_ : nullptr);
  }

  // T1 on film e (a T2 on a three-sided side bubble instead, as MODEL.md §4 asks). Appends
  // the events it carried out. Returns false, with f unchanged and `why` set, if no rule gives
  // a valid froth.
  // A contact T1 (contact.hpp) passes the two walls that flank e and touch: the T1 must then
  // change the topology (the old one is no longer there to go back to), so only the two
  // splits that make the T1 are tried. Walls that converge (corner angles at e summing to less
  // than pi inside the bubble) meet at the new vertex with their tangents crossed: no
  // circular arcs with their present curvatures can join there. Their curvature is the slow
  // variable (relaxation time 1 / (Gamma sigma), against l / (gamma sigma) for the vertex),
  // so it is the one reset: if no split is valid, the walls' curvatures are scaled down the
  // curvature ladder of triggers.hpp (1/2, 1/4, 1/8, 1/16, 0) in turn (chords and gas kept;
  // areas change by the segment areas) until one is, logged in `repair` as "walls_x0.5" and so on. A T1 on a short film whose walls
  // converge meets the same geometry: when no repair rule gives a valid froth, the four films
  // at its ends are flattened the same way.
  bool t1(Froth& f, int32_t e, double ell2, std::vector<TopoEvent>& events, std::string& why,
          const std::array<int32_t, 2>* contact_walls = nullptr);
  // T2 of bubble b.
  bool t2(Froth& f, int32_t b, double ell2, std::vector<TopoEvent>& events, std::string& why);

 private:
  struct Split {
    int skip = 0;         // use the (skip+1)-th best admissible pair for the first split
    double length = 0.0;  // length of the new films
    bool switch_only = false;  // T1: only the pairs that change the topology (odd k)
    bool revert_only = false;  // T1: only the pairs that keep it (even k): a blocked T1
  };
  std::array<Split, 4> repair_rules() const;
  bool try_t1(Froth& f, int32_t e, const Split& s, bool& reverted, std::string& why);
  bool try_t2(Froth& f, int32_t b, const Split& s, std::string& why, int merge_at = -1);
  // Resolves the n-fold vertex M at m with spokes S (counter-clockwise) and faces Fc
  // (Fc[k] between S[k] and S[k+1]), taking new vertex and film ids from the pools. Returns
  // false if no admissible split exists. `first_pair` receives the first split's pair index.
  bool resolve(Froth& f, int32_t M, Vec2 m, std::vector<int32_t> S, std::vector<int32_t> Fc,
               std::vector<int32_t>& pool_v, std::vector<int32_t>& pool_e, const Split& s,
               std::vector<int32_t>& touched, int& first_pair);
  bool t1_impl(Froth& f, int32_t e, double ell2, std::vector<TopoEvent>& events, std::string& why,
               const std::array<int32_t, 2>* contact_walls);
  bool t2_impl(Froth& f, int32_t b, double ell2, std::vector<TopoEvent>& events, std::string& why,
               int depth);
  // Triangle T (the bubble of hT) and the triangle S across hT's film vanish together;
  // appends both events (T's first). False, with f unchanged and `why` set, if the two do not
  // form a lens between two bubbles P and Q, P or Q would be left with fewer than three sides,
  // or neither curvature of the joined film gives a valid froth.
  bool t2_pair(Froth& f, int32_t hT, std::vector<TopoEvent>& events, std::string& why);

  ModelParams p_;
  // Every edit of the process under way goes through edit_ (edit.hpp), and so through its undo
  // log: a failed try is rolled back to the mark its process took, at the cost of what it
  // changed; the undo log is cleared when t1() or t2() returns.
  FrothEditor edit_;
  UndoLog& undo() { return edit_.undo(); }
  Veto veto_;
  LocalCheckIndex index_;
  // The index follows the compaction: a film that took another's id is touched.
  struct IndexListener final : CompactionListener {
    explicit IndexListener(LocalCheckIndex& i) : index(i) {}
    void compacted(const Froth& f, Element kind, int32_t from, int32_t to) override;
    LocalCheckIndex& index;
  } index_listener_{index_};
  bool use_index_ = false;
  bool keep_index_ = false;
  double moved_ = 0.0;  // bound of the vertices' travel since the index was built
  bool local_valid(const Froth& f, const std::vector<int32_t>& touched, std::string& why);
  // After a process: the films at the vertices it changed go into the index (its moved films
  // follow through IndexListener).
  void touch_index(const Froth& f, EditLog::Mark from);
  // The end of every try: the edits logged, the test veto, the local exact check.
  bool finish_try(Froth& f, const std::vector<int32_t>& touched, EventKind kind, int64_t id,
                  std::string& why);
  // One public process: the index built for this state if due, impl() run, then committed
  // (the listeners told of its compaction moves) or not, the undo log cleared.
  template <class Impl>
  bool process(const Froth& f, std::vector<TopoEvent>& events, Impl&& impl);
};

}  // namespace froth
