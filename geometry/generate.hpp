// Making froths: random periodic Voronoi froths (CGAL's periodic Delaunay triangulation and
// its dual), optionally Lloyd-relaxed, and regular hexagonal froths.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/froth.hpp"

namespace froth {

enum class Lattice { Random, Hex };

struct GenerateParams {
  int64_t bubbles = 0;       // N0, number of bubbles (required, >= 1)
  double mean_area = 1e3;    // A0; the box side is sqrt(N0 A0) (square for random froths)
  uint64_t seed = 1;         // random seed (random lattice)
  double pressure = 1.0;     // P0: every bubble starts with gas P0 * A_b
  int lloyd = 0;             // Lloyd (centroidal Voronoi) iterations
  Lattice lattice = Lattice::Random;
};

// Checks the parameters (throws InputError with a message a user can act on) and makes the froth.
// Deterministic for given parameters. Records the parameters in Froth::meta.
Froth generate_froth(const GenerateParams& p);

// The generating points of a random froth of n bubbles in the box [0, L)^2 (before any Lloyd
// iteration), in bubble order: uniform from a 64-bit Mersenne twister seeded with `seed`, sorted
// along a Morton curve. Bubble b of generate_froth is the Voronoi cell of point b.
std::vector<Vec2> random_points(int64_t n, double L, uint64_t seed);

// The periodic Voronoi froth of the given points (the bubbles, in point order) in the square
// box [0, L)^2. Throws GeometryError for duplicate points, cocircular points (a four-fold
// Voronoi vertex), or too few points for a 1-sheeted periodic triangulation.
Froth voronoi_froth(double L, const std::vector<Vec2>& points);

// Regular hexagonal froth of nx * ny hexagons of area A0 (ny even, nx >= 2, ny >= 2) in the box
// nx a x ny a sqrt(3)/2, a = centre spacing.
Froth hex_froth(int32_t nx, int32_t ny, double mean_area);

// Chooses nx * ny = bubbles, ny even, for a box as close to square as possible.
// Throws InputError if there is no such factorisation.
void hex_shape(int64_t bubbles, int32_t& nx, int32_t& ny);

std::string lattice_name(Lattice l);

}  // namespace froth
