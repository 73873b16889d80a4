// The step's parallel regions. A region is entered only when it pays: with more than one
// thread allowed and enough work. Otherwise the body runs directly on the calling thread and
// its `omp for` loops are orphaned, which OpenMP runs as plain serial loops with the same
// reductions. (Measured on this machine, even a one-thread `#pragma omp parallel if (false)`
// makes a futex system call, about 2-4 us: over the 1e7-1e8 steps of a long run of a small
// froth that was a fifth of the run time.)
#pragma once

#include <cstdint>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace froth {

// Froths of more bubbles than this step on more than one thread; smaller ones on one, where a
// step's parallel regions (their barriers) cost more than they save. Measured here with
// BM_ThreadScaling (one thread and two stepping copies of a froth in alternating blocks), two
// threads against one: 0.69-0.85x at 1000 bubbles, 0.99x at 1500, 0.85-1.10x at 2000, 1.25x
// at 3000, 1.37x at 4000.
constexpr int32_t kParallelBubbles = 1500;

// Elements (films, bubbles, vertices) per block of the step's block-wise work: the sums taken
// per block and added in block order (so that totals do not depend on the thread count), the
// flag counts that let scans skip blocks without a trigger, and the contact screen's blocks of
// vertices past their check limit.
constexpr int32_t kElementBlock = 256;

template <class Body>
void maybe_parallel(bool enough_work, Body&& body) {
#ifdef _OPENMP
  if (enough_work && omp_get_max_threads() > 1) {
#pragma omp parallel
    body();
    return;
  }
#endif
  (void)enough_work;
  body();
}

}  // namespace froth
