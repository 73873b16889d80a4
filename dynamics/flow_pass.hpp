// The vertex pass of an imposed shear's affine flow (MODEL.md §8; AffineFlow in motion.hpp):
// each vertex of a block moved by x -> x + d y and put back into [0, Lx) by at most one period,
// and, with a path array, its path for the contact screen grown by the flow's bound (the same
// for every vertex), counting the vertices then past their limit. Vectorised with Highway for
// the best target of the machine (like the film pass); every lane rounds as the scalar
// reference does (no fused multiply-adds), so both give the same bits.
#pragma once

#include <cstdint>

namespace froth::flow_pass {

struct Block {
  double* x = nullptr;
  const double* y = nullptr;
  double* path = nullptr;         // null: no paths kept
  const float* limit = nullptr;   // with path
  int32_t begin = 0, end = 0;     // vertices [begin, end)
  double d = 0.0, Lx = 0.0;       // the strain step (|d| Ly < Lx) and the box's period along x
  double gain = 0.0;              // what each path gains
  bool move = true;               // false: the vertices were moved already, only the paths grow
};

struct Result {
  int64_t over = 0;   // vertices past their limit
  bool edge = false;  // a vertex that rounding left outside [0, Lx): the caller wraps it
};

Result run(const Block& b);
Result run_scalar(const Block& b);  // the reference

}  // namespace froth::flow_pass
