// How far each vertex has moved since the contact screen last checked it (an upper bound),
// written by the integrators in their update pass (one fused pass over the vertices: no
// second pass in the step) and read by the contact screen (processes/contact.hpp), which
// checks a bubble again once its vertices have used up the budget it was given. The one
// thing the integrators and the screen share: integrators do not see the screen.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "dynamics/parallel.hpp"
#include "geometry/box.hpp"
#include "geometry/numerics.hpp"

namespace froth {

// Per-vertex motion, accumulated by the integrator in its update (one fused pass).
struct VertexMotion {
  std::vector<double> path;   // path length travelled since the last full check (upper bound)
  std::vector<float> limit;   // path at which a bubble at this vertex is due for a check
                              // (rounded down; a float is read faster than a double)
  int64_t over = 0;           // vertices past their limit after the last step
  // Blocks of kBlock vertices holding one past its limit (set by the integrator per block,
  // so the screen looks only there instead of scanning every vertex).
  static constexpr int32_t kBlock = kElementBlock;
  std::vector<uint8_t> block_over;
  static size_t blocks(size_t vertices) { return (vertices + kBlock - 1) / kBlock; }
  // What a path gains, rounded up, when its vertex moves by (dx, dy): travel() >= |d| with a
  // few roundings of relative size 1e-16 (|dx| + |dy|: no square root, which cost more than the
  // rechecks the looser bound adds), plus rounding() for up to two roundings of each
  // coordinate itself (an update and a wrap, each half an ulp of at most the box size).
  static double travel(double dx, double dy) {
    return (std::fabs(dx) + std::fabs(dy)) * (1.0 + numerics::kBoundRounding);
  }
  static double rounding(const Box& box) { return numerics::kCoordinateRounding * box.scale(); }
};

}  // namespace froth
