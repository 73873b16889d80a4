// validate(froth): every invariant a froth must satisfy (DESIGN.md "Invariants and checks"),
// each broken one reported with the ids of the elements involved.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/froth.hpp"

namespace froth {

struct Problem {
  std::string kind;            // short machine-readable name, e.g. "films_cross"
  std::string message;         // what is wrong, for a person
  std::vector<int64_t> ids;    // the elements involved (vertex, film, half-edge or bubble ids)
};

struct ValidationReport {
  std::vector<Problem> problems;
  int64_t problems_total = 0;  // including those not listed (at most kMaxListed per kind)
  bool valid() const { return problems_total == 0; }
};

constexpr int kMaxListed = 50;

struct ValidateOptions {
  bool exact = true;             // run the exact-predicate checks (vertex order, crossings)
  double area_tolerance = 1e-9;  // relative tolerance of sum(A_b) = Lx Ly
};

ValidationReport validate(const Froth& f, const ValidateOptions& opt = {});

// The parts of validate(): structure first (indices, cycles, three-fold vertices, Euler),
// then geometry (finite values, chords below half the box, semicircles, areas), then the
// exact-predicate checks, which assume the structure is sound.
void check_structure(const Froth& f, ValidationReport& r);
void check_geometry(const Froth& f, const ValidateOptions& opt, ValidationReport& r);
// CGAL exact predicates (exact_checks.cpp): the cyclic order of the three films at each vertex
// matches the geometry, and no two films cross or overlap, periodic images included.
void check_vertex_order_exact(const Froth& f, ValidationReport& r);
void check_crossings_exact(const Froth& f, ValidationReport& r);

// The checks of a topological process's neighbourhood (exact_checks.cpp), for use after every
// process: around the given vertices, the network is three-fold and consistent, every film
// separates two different bubbles, every bubble there has at least three sides and a
// positive area, the films leave each vertex in the cyclic order of the network, and no film
// at these vertices crosses any other film of the froth (exact predicates).
void check_local(const Froth& f, const std::vector<int32_t>& vertices, ValidationReport& r);

// Exact test of one pair of films (exact_checks.cpp): true if films e1 and e2 meet anywhere
// other than at an end they share. e1 is drawn from its stored tail position; e2 from its
// stored tail shifted by (sx Lx, sy Ly), so that the caller chooses the periodic images
// (the contact screen passes the images that make up one bubble's boundary).
bool films_meet_exact(const Froth& f, int32_t e1, int32_t e2, int sx, int sy);
// Exact: the three films leave vertex v in distinct directions, in the cyclic order of the
// network (the test check_vertex_order_exact makes at every vertex).
bool vertex_order_exact(const Froth& f, int32_t v);

// Adds a problem, listing at most kMaxListed of each kind.
void add_problem(ValidationReport& r, const std::string& kind, const std::string& message,
                 std::vector<int64_t> ids);

}  // namespace froth
