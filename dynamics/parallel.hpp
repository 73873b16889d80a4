// The step's parallel regions. A region is entered only when it pays: with more than one
// thread allowed and enough work. Otherwise the body runs directly on the calling thread and
// its `omp for` loops are orphaned, which OpenMP runs as plain serial loops with the same
// reductions. (Measured on this machine, even a one-thread `#pragma omp parallel if (false)`
// makes a futex system call, about 2-4 us: over the 1e7-1e8 steps of a long run of a small
// froth that was a fifth of the run time.)
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

namespace froth {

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
