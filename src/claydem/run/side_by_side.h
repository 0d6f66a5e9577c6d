// claydem::run::side_by_side -- n independent runs (a study's grid points, a back-analysis'
// seeds) spread over the threads, each run's engine on one thread (the engine gives the
// same bits on any thread count); one after the other, each on every thread, when there is
// one run or one thread. `run(k)` must not throw: it records its own failure.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace claydem::run {

template <class Run>
void side_by_side(size_t n, Run&& run) {
  const int outer = std::max(1, std::min<int>(static_cast<int>(n), omp_get_max_threads()));
  if (outer > 1) {
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);  // each run's engine on one thread
#pragma omp parallel for num_threads(outer) schedule(dynamic, 1)
    for (size_t k = 0; k < n; ++k) run(k);
    omp_set_max_active_levels(levels);
  } else {
    for (size_t k = 0; k < n; ++k) run(k);
  }
}

}  // namespace claydem::run
