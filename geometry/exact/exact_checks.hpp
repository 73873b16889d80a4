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

// The checks of a topological process's neighbourhood, for use after every
// process: around the given vertices, the network is three-fold and consistent, every film
// separates two different bubbles, every bubble there has at least three sides and a
// positive area, the films leave each vertex in the cyclic order of the network, and no film
// at these vertices crosses any other film of the froth (exact predicates).
void check_local(const Froth& f, const std::vector<int32_t>& vertices, ValidationReport& r);

// Exact test of one pair of films: true if films e1 and e2 meet anywhere
// other than at an end they share. e1 is drawn from its stored tail position; e2 from its
// stored tail shifted by (sx Lx, sy Ly), so that the caller chooses the periodic images
// (the contact screen passes the images that make up one bubble's boundary).
bool films_meet_exact(const Froth& f, int32_t e1, int32_t e2, int sx, int sy);
// Exact: the three films leave vertex v in distinct directions, in the cyclic order of the
// network (the test check_vertex_order_exact makes at every vertex).
bool vertex_order_exact(const Froth& f, int32_t v);

}  // namespace froth
