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
// exact-predicate checks (geometry/exact/exact_checks.hpp), which assume the structure is
// sound.
void check_structure(const Froth& f, ValidationReport& r);
void check_geometry(const Froth& f, const ValidateOptions& opt, ValidationReport& r);
// Adds a problem, listing at most kMaxListed of each kind.
void add_problem(ValidationReport& r, const std::string& kind, const std::string& message,
                 std::vector<int64_t> ids);

}  // namespace froth
