// The froth: a half-edge network on a periodic box, stored as flat arrays of int32 ids.
//
// Films: film e owns half-edges 2e and 2e+1, twin(h) = h ^ 1. Half-edge 2e runs from the
// film's tail to its head; its bubble is the film's left bubble, bubble(2e+1) the right one.
// Half-edge h: origin vertex he_origin[h], next half-edge counter-clockwise around its bubble
// he_next[h], bubble he_bubble[h] (the bubble on the left of h).
// Vertices: positions x[v], y[v] in [0, Lx) x [0, Ly); outgoing half-edges in the fixed slots
// vertex_he[3v + j], j = 0..2, ordered clockwise (vertex_he[3v+j+1] == next(twin(vertex_he[3v+j]))).
// Film kappa[e] is the signed curvature (MODEL.md §2); chords are minimum images.
// Bubbles: gas[b] (amount N_b, so P_b = N_b / A_b), one boundary half-edge bubble_he[b] where
// area walks start, and a stable id bubble_id[b] that is never reused.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "geometry/arc.hpp"
#include "geometry/assert.hpp"
#include "geometry/box.hpp"

namespace froth {

// A value that changes whenever the network's connectivity may have changed: every copy,
// assignment and construction draws a fresh one, and code that edits the connectivity in
// place calls renew(). Caches of derived connectivity (RateEvaluator's boundary lists) key
// on it.
class TopologyStamp {
 public:
  TopologyStamp() : value_(fresh()) {}
  TopologyStamp(const TopologyStamp&) : value_(fresh()) {}
  TopologyStamp& operator=(const TopologyStamp&) {
    value_ = fresh();
    return *this;
  }
  void renew() { value_ = fresh(); }
  uint64_t value() const { return value_; }

 private:
  static uint64_t fresh();
  uint64_t value_;
};

struct Froth {
  Box box;
  TopologyStamp topology;  // renew() after editing he_next, he_origin, he_bubble, vertex_he
  double time = 0.0;  // model time t
  // Shear strain applied so far (MODEL.md §8): box.tilt is strain * Ly, reduced.
  double strain = 0.0;

  std::vector<double> x, y;          // per vertex
  std::vector<int32_t> vertex_he;    // 3 per vertex
  std::vector<int32_t> he_origin;    // per half-edge
  std::vector<int32_t> he_next;      // per half-edge
  std::vector<int32_t> he_bubble;    // per half-edge
  std::vector<double> kappa;         // per film
  std::vector<double> gas;           // per bubble
  std::vector<int32_t> bubble_he;    // per bubble
  std::vector<int64_t> bubble_id;    // per bubble
  int64_t next_bubble_id = 0;
  // Bookkeeping of topological processes, kept with the froth so that a checkpoint holds it:
  // the side number a bubble had when its area first fell below ell^2 = rc L(t) (0: not yet),
  // and the model time until which a film made by a resolution is exempt from the T1 trigger.
  std::vector<int32_t> bubble_sides_at_ell;  // per bubble
  std::vector<double> film_fresh_until;      // per film
  // Bookkeeping of the area rates measured along the trajectory (structure.csv's dadt_track),
  // kept with the froth so that a resumed run measures what the whole run would: each bubble's
  // area at the last series row, 0 where it is not tracked (a topological process touched it
  // since, or there was no row), and the model time of that row (-1: none yet).
  std::vector<double> bubble_row_area;  // per bubble
  double row_time = -1.0;

  // How the froth was made and with which parameters (key -> value as text), kept in snapshots.
  std::map<std::string, std::string> meta;

  int32_t num_vertices() const { return static_cast<int32_t>(x.size()); }
  int32_t num_films() const { return static_cast<int32_t>(kappa.size()); }
  int32_t num_halfedges() const { return static_cast<int32_t>(he_origin.size()); }
  int32_t num_bubbles() const { return static_cast<int32_t>(gas.size()); }

  static int32_t twin(int32_t h) { return h ^ 1; }
  static int32_t film_of(int32_t h) { return h >> 1; }
  int32_t head(int32_t h) const {
    FROTH_ASSERT(h >= 0 && h < num_halfedges(), "half-edge id out of range");
    return he_origin[twin(h)];
  }
  Vec2 pos(int32_t v) const {
    FROTH_ASSERT(v >= 0 && v < num_vertices(), "vertex id out of range");
    return {x[v], y[v]};
  }
  // Minimum-image chord of half-edge h, from its origin to its head.
  Vec2 chord(int32_t h) const { return box.min_image(pos(head(h)) - pos(he_origin[h])); }
  // Curvature as seen from half-edge h: kappa of its film, negated for the odd half-edge
  // (the arc bulges to the right of h when positive, away from he_bubble[h]).
  double kappa_of(int32_t h) const {
    FROTH_ASSERT(h >= 0 && h < num_halfedges(), "half-edge id out of range");
    return (h & 1) ? -kappa[film_of(h)] : kappa[film_of(h)];
  }
  ArcGeometry arc(int32_t h) const { return arc_geometry(chord(h), kappa_of(h)); }
  int32_t sides(int32_t b) const;
};

// Whether the per-element arrays are in step: 3 vertex slots per vertex, 2 half-edges per film
// (origin, next, bubble), one curvature and fresh time per film, one gas, start, id and side
// record per bubble, and the counts of a three-fold network (3V = 2E). Cheap: FROTH_ASSERT it
// where an edit or a stage ends.
bool sizes_in_step(const Froth& f);

// Area of bubble b: the polygon of its minimum-image chords walked from bubble_he[b], plus
// the segment areas of its films (+S on the left of a film, -S on the right).
double bubble_area(const Froth& f, int32_t b);
// Area-weighted centroid of the polygon of bubble b (segments ignored), wrapped into the box.
Vec2 bubble_centroid(const Froth& f, int32_t b);

// Builds a froth from vertex positions and bubble boundaries. cycles[offsets[b] ..
// offsets[b+1]) lists the vertices of bubble b counter-clockwise. Films are found by matching
// the directed boundary edge u->v of one bubble with v->u of another. Every vertex must be
// three-fold. Films start straight, gas is zero. Throws GeometryError naming what is wrong.
Froth build_froth(const Box& box, std::vector<double> x, std::vector<double> y,
                  const std::vector<int32_t>& offsets, const std::vector<int32_t>& cycles);

// Sets every bubble's gas to P0 * A_b.
void fill_gas(Froth& f, double P0);

// Model time back to 0 for a run that starts from a snapshot: every film keeps what is left
// of its T1 exemption (film_fresh_until is an absolute time; one that has passed becomes 0),
// and no bubble is tracked from the rows of the run before.
void restart_clock(Froth& f);

}  // namespace froth
