// Multirate forward Euler: the stiffness of the vertex model is local (a film of length l
// relaxes at a rate of order 2 gamma sigma / l, MODEL.md §7), so only what needs it takes
// small or implicit steps. Each step of size dt (the slow step):
//  - the films shorter than fast_factor gamma sigma dt now, or by the end of the step at
//    their present rate, are fast, and so are their ends (the fast vertices); they take Euler
//    substeps with velocities from their three films, whose other ends and curvatures move on
//    linearly from the start of the step. The fast vertices and the watched bubbles (below)
//    fall into clusters that read one another's state in a substep; each cluster takes its
//    own substeps, of at most substep l_min / (gamma sigma), l_min the shortest film of its
//    fast vertices then (not below the fresh-film floor rc / 4), so that one film near rc
//    makes only its own cluster take small substeps;
//  - the slow vertices take one Euler step from the rates at the start;
//  - the curvatures: the films of bubbles whose breathing mode Euler could not follow take a
//    linearly implicit step together, the others Euler's (laplace.hpp); at the equilibrated
//    level all take the Newton step to their Laplace values;
//  - the gas: Euler's step, with the flux across films between bubbles where the gas is stiff
//    at this step (dt D (S_l / A_l + S_r / A_r) > 1, S the perimeters) divided by that number
//    (the diagonal linearly implicit step); each film still moves as much gas out of one
//    bubble as into the other, so total gas is conserved as in Euler;
//  - the bubbles small enough to reach the T2 area within the step are watched: their area,
//    perimeter and pressure are measured every substep, and their films' gas fluxes and
//    curvatures follow in the substeps.
// The step stops at the end of the substep where a fast film falls below rc (or below the
// fresh floor) or a watched bubble below 10 rc^2, with the slow part advanced to that time:
// no trigger of MODEL.md §4 is stepped over. (With integrator.trigger_wait that cluster's
// fast vertices and watched films wait there instead, while its slow neighbours and the rest
// go on to the step's end, where the process comes.) A substep before the step's end that
// meets a film beyond a semicircle or a non-finite value, or a step that would end with a
// film beyond a semicircle, is taken again at a quarter. First order; with no fast film and no stiff or watched bubble it is
// forward Euler. StepResult::error is 0 (no estimate); dt_next is the slow step (slow_step).
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "dynamics/integrate/integrator.hpp"
#include "dynamics/integrate/laplace.hpp"

namespace froth {

class MultirateEuler final : public Integrator {
 public:
  // dt: the slow step (scene key integrator.dt), which every step tries again.
  MultirateEuler(const AdaptiveParams& a, const ModelParams& m, double dt);
  StepResult advance(Froth& f, const Rates& start, RateEvaluator& eval, double dt) override;
  // The slow step at f: dt, or with integrator.dt_area > 0, dt sqrt(<A> / dt_area) at the
  // froth's mean area <A>: above dt_area up to integrator.dt_max, below it down with the
  // froth's lengths (a froth within rounding of dt_area takes dt itself). dt_next of every
  // step, and the first step of a run.
  double slow_step(const Froth& f) const;
  double first_step(const Froth& f, double dt) const override { return std::min(dt, slow_step(f)); }
  // Exact: the state before the step is kept.
  void step_back(Froth& f, const Rates& start, double dt) override;
  // What the last accepted advance did (tests, reports).
  struct Stats {
    int64_t fast_vertices = 0, substeps = 0, watched = 0, stiff_bubbles = 0, solver_iterations = 0;
    int64_t waiting = 0;  // integrator.trigger_wait: the clusters that waited at a trigger
    int64_t clusters = 0, most_substeps = 0;  // the clusters, the most substeps one took
    bool stopped_early = false;
  };
  const Stats& stats() const { return stats_; }

 private:
  // What every stage of one try of the step reads.
  struct Try {
    const Rates& r;             // the rates at the step's start
    const RateEvaluator& eval;  // their evaluation (areas, pressures, arc lengths at the start)
    double h;                   // the step tried (model time)
    double gs;                  // gamma sigma (length / time per unit tension)
    double rc, floor, t2_area;  // the T1 length, the fresh-film floor rc / 4, the T2 area 10 rc^2
    bool curv;                  // curvatures move (dynamic or equilibrated)
    bool watch_curv;            // the watched films' curvatures follow the substeps (dynamic)
    bool gas;                   // gas flows
    VertexMotion* motion;       // the motion paths to add to, or null
  };
  // One try of the step at size h: false if a substep failed (the froth is then to be
  // restored); taken: the model time it advanced (h, or less where it stopped at a trigger).
  bool attempt(Froth& f, const Rates& r, const RateEvaluator& eval, double h, double& taken);
  // The stages of a try, in order.
  // The fast films and vertices, the chords at the start and the perimeter bounds.
  void choose_fast(const Froth& f, const Try& t);
  // The curvature increments per unit step dk_ for a step h (the stiff ones solved together).
  void curvature_steps(const Froth& f, const Rates& r, const RateEvaluator& eval, double h);
  // Per film h Gamma times the rate of its Laplace value from the vertices and the gas (drift_;
  // per bubble dP/dt in area_rate_).
  void laplace_drift(const Froth& f, const Rates& r, const RateEvaluator& eval, double hG);
  // The watched bubbles, and the near vertices and films (slow ones the substeps move on).
  void choose_watched(const Froth& f, const Try& t);
  // The watched bubbles' films and their state for the substeps.
  void watch_films(const Froth& f, const Try& t);
  // The substeps up to h or to the substep where a trigger is crossed (stop); tau: the time
  // reached. Each cluster of fast vertices and watched bubbles that read one another takes
  // its own (multirate.cpp). False if a substep met a state the model cannot evaluate.
  bool substeps(Froth& f, const Try& t, double& tau, bool& stop);
  void build_clusters(const Froth& f, const Try& t);
  bool cluster_substeps(Froth& f, const Try& t, int32_t k, double bound, double& reached, bool& stop);
  void restart_cluster(Froth& f, const Try& t, int32_t k);
  // The parts of one substep of cluster k.
  bool fast_velocities(const Froth& f, const Try& t, int32_t k, double& lmin);
  bool measure_watched(const Froth& f, const Try& t, int32_t k, bool& stop);
  double substep_size(const Try& t, int32_t k, double rest, double lmin) const;
  void watched_films_substep(Froth& f, const Try& t, int32_t k, double tau, double delta);
  double pressure_rate(const Froth& f, const Try& t, int32_t b);
  void move_fast(Froth& f, const Try& t, int32_t k, double delta);
  void follow_slow(Froth& f, const Try& t, int32_t k, double tau);
  bool fast_triggers(const Froth& f, const Try& t, int32_t k, bool& stop);
  // The slow part over tau: the slow vertices' Euler step and the motion paths, then every
  // curvature (false if a film could end beyond a semicircle), then the gas.
  void slow_vertices(Froth& f, const Try& t, double tau);
  bool slow_curvatures(Froth& f, const Try& t, double tau);
  void slow_gas(Froth& f, const Try& t, double tau);
  // The marks back to their rest state (all clear), for the next try.
  void clear_marks();

  LaplaceSolve laplace_;
  AdaptiveParams a_;
  ModelParams m_;
  double dt_;
  Stats stats_;
  SavedState start_;
  // Per film its chord at the step's start, per bubble the bound of its perimeter (pi / 2
  // times its chords'; in the slow gas step its stiffness instead), per film dk_ (the
  // curvature step per unit time).
  std::vector<double> chord0_, perimeter_, dk_, drift_, area_rate_;
  std::vector<uint8_t> bubble_need_;  // laplace_drift: 2 in the implicit system, 1 beside it
  // The fast vertices and films, the near ones, the watched bubbles.
  std::vector<int32_t> fast_, near_, fast_films_, near_films_, watched_;
  // Marks: vertex 1 fast, 2 near (a slow vertex whose position the substeps need); film 1
  // fast, 2 near (its curvature moves on with the substeps). 0 between tries.
  std::vector<uint8_t> film_mark_, vertex_mark_;
  std::vector<int32_t> fast_slot_;  // per vertex its index in fast_, or -1
  // Per fast vertex its velocity in the substep and its path; per fast film its chord after
  // the last substep; per watched bubble its area then.
  std::vector<double> fvx_, fvy_, fast_d_, watch_area_, fast_path_;
  // Per watched bubble the bound of its boundary's speed in the step and of its area's rate
  // from its films' curvatures.
  std::vector<double> watch_speed_, watch_curv_rate_;
  // The watched bubbles' films (wfilm_of_: per film its index, or -1) and their state in the
  // substeps; watch_of_: per bubble its index among the watched, or -1.
  std::vector<int32_t> wfilm_of_, wfilms_, watch_of_;
  // Per watched film the gas it moved in the substeps (to its left bubble), its flux at the
  // step's start and its arc length now; per watched bubble its gas, perimeter and pressure.
  std::vector<double> wq_, wflux0_, ws_, watch_gas_, watch_perim_, watch_P_;
  // Per watched film its left and right bubble's pressure rate over the step (0 for a watched
  // side), and pressure_rate's buffer of one bubble's film terms.
  std::vector<double> wrate_;
  std::vector<std::pair<int32_t, double>> side_terms_;
  double fast_reach_ = 0.0;  // the longest path of a fast vertex in the step
  // The clusters: per cluster where its part of each grouped list starts (the next
  // cluster's start ends it; one more entry ends the last). The c_ lists hold indices into
  // fast_, fast_films_, watched_, wfilms_ and held_fast_, and c_near_ and c_nfilm_ vertices
  // and films.
  struct Cluster {
    int32_t fast = 0, fast_films = 0, watched = 0, wfilms = 0, held = 0, near = 0, near_films = 0;
  };
  std::vector<Cluster> clusters_;
  std::vector<int32_t> uf_, cluster_of_, cursor_, held_fast_;
  std::vector<int32_t> c_fast_, c_ffilm_, c_watch_, c_wfilm_, c_held_, c_near_, c_nfilm_;
  std::vector<int32_t> vertex_seen_, film_seen_;  // -1, or the cluster listing it now
  std::vector<double> path0_, reached_;  // per fast vertex its motion path at the start; per cluster the time it reached
};

}  // namespace froth
