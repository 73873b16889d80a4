// How far each vertex has moved since the contact screen last checked it (an upper bound),
// written by the integrators in their update pass (one fused pass over the vertices: no
// second pass in the step) and read by the contact screen (processes/contact.hpp), which
// checks a bubble again once its vertices have used up the budget it was given. The one
// thing the integrators and the screen share: integrators do not see the screen.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "dynamics/flow_pass.hpp"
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

// The affine flow of an imposed shear over one step (MODEL.md §8): a vertex at height y in
// [0, Ly) goes to x + d y, wrapped back into the box along x (y unchanged: no period crossed
// along y), and its path for the contact screen gains |d| times `reach`, a bound on how far
// along y any vertex is from a point of each of its bubbles (the same for every bubble
// during the step), rounded up: relative to that point's own flow, a translation of the
// whole bubble, no vertex of it moves further (why this is the bound the screen needs:
// shear_flow in dynamics/run/stages.cpp). The vertex pass itself is flow_pass.hpp (vectorised).
struct AffineFlow {
  double d = 0.0;
  Box box;
  AffineFlow(double strain_step, const Box& b, double reach)
      : d(strain_step), box(b),
        gain_(std::fabs(strain_step) * reach * (1.0 + numerics::kBoundRounding) + VertexMotion::rounding(b)),
        small_(std::fabs(strain_step) * b.Ly < b.Lx) {}
  // Vertices [begin, end) of the coordinate arrays moved by the flow; with `path`, their paths
  // gain the flow's share, and the count of those then past `limit` is returned.
  int64_t apply(double* x, const double* y, double* path, const float* limit, int32_t begin, int32_t end) const {
    flow_pass::Block b;
    b.x = x;
    b.y = y;
    b.path = path;
    b.limit = limit;
    b.begin = begin;
    b.end = end;
    b.d = d;
    b.Lx = box.Lx;
    b.gain = gain_;
    if (!small_) {  // more than a period along x (a strain step of order 1): the full wrap
      for (int32_t v = begin; v < end; ++v) x[v] = box.wrap({x[v] + d * y[v], y[v]}).x;
      b.move = false;
    }
    const flow_pass::Result r = flow_pass::run(b);
    if (r.edge)  // rounding left a vertex on the box's edge
      for (int32_t v = begin; v < end; ++v)
        if (!(x[v] >= 0.0 && x[v] < box.Lx)) x[v] = box.wrap({x[v], y[v]}).x;
    return r.over;
  }

 private:
  double gain_;
  bool small_;
};

}  // namespace froth
