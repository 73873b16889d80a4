// The exact-predicate checks of a froth (CGAL's exact circular kernel behind plain types):
// the cyclic order of the films at a vertex, films that meet away from a shared end, and the
// local check of a topological process's neighbourhood.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/froth.hpp"
#include "geometry/validate.hpp"

namespace froth {

// CGAL exact predicates: the cyclic order of the three films at each vertex
// matches the geometry, and no two films cross or overlap, periodic images included.
void check_vertex_order_exact(const Froth& f, ValidationReport& r);
void check_crossings_exact(const Froth& f, ValidationReport& r);

// A spatial index of a froth's films for check_local: a uniform grid of the films' bounding
// boxes built for one state of the froth; a film changed since (touch()) is entered again
// with its new box (its old entries stay: candidates are a superset). Built once for the processes of a step (they move only the
// films they touch), it makes a local check cost what the neighbourhood holds rather than
// the froth's size. Whoever edits the froth outside touch() must invalidate() it.
class LocalCheckIndex {
 public:
  // persistent: each film is registered with a box that still holds it after its vertices
  // have moved by up to margin() / 2 and its curvature changed in any way that keeps it within
  // a semicircle (such an arc lies in the disc on its chord: the disc's box, widened by the
  // margin), so that the index can serve the processes of later steps; otherwise the film's
  // own box, good for the state it was built for.
  void build(const Froth& f, bool persistent = false);
  double margin() const { return margin_; }
  bool built() const { return built_; }
  void invalidate() { built_ = false; }
  // Film e of f changed (moved, curved, or its id given to another film) since build().
  void touch(const Froth& f, int32_t e);
  // Calls visit(o) once for every film o whose box, as built or touched, reaches into the
  // box [x0, x1] x [y0, y1] (any periodic image).
  template <class F>
  void candidates(double x0, double x1, double y0, double y1, int32_t films, F&& visit);
  // The same as a list (tests).
  std::vector<int32_t> candidate_list(double x0, double x1, double y0, double y1, int32_t films);

 private:
  bool built_ = false;
  double margin_ = 0.0;
  PeriodicGrid grid_;
  struct Rect {  // a film's box (with the margin), in its tail's frame
    double x0, x1, y0, y1;
  };
  // Buffers kept from build to build (no fresh memory for each step's index).
  std::vector<Rect> rects_;
  std::vector<int32_t> start_, members_, fill_;
  std::vector<std::vector<int32_t>> extra_;  // per cell: films entered by touch()
  std::vector<uint32_t> seen_;
  uint32_t query_ = 0;
  Rect rect_of(const Froth& f, int32_t e) const;
};

// The checks of a topological process's neighbourhood, for use after every
// process: around the given vertices, the network is three-fold and consistent, every film
// separates two different bubbles, every bubble there has at least three sides and a
// positive area, the films leave each vertex in the cyclic order of the network, and no film
// at these vertices crosses any other film of the froth (exact predicates).
// With an index built for this froth, only the films near the neighbourhood are tested for
// crossings (same result as without: the index is conservative).
void check_local(const Froth& f, const std::vector<int32_t>& vertices, ValidationReport& r,
                 LocalCheckIndex* index = nullptr);

// Exact test of one pair of films: true if films e1 and e2 meet anywhere
// other than at an end they share. e1 is drawn from its stored tail position; e2 from its
// stored tail shifted by (sx Lx, sy Ly), so that the caller chooses the periodic images
// (the contact screen passes the images that make up one bubble's boundary).
bool films_meet_exact(const Froth& f, int32_t e1, int32_t e2, int sx, int sy);
// Exact: the three films leave vertex v in distinct directions, in the cyclic order of the
// network (the test check_vertex_order_exact makes at every vertex).
bool vertex_order_exact(const Froth& f, int32_t v);

}  // namespace froth
