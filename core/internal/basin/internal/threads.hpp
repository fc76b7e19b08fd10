#pragma once
// Threads of the per-element passes. The calling thread's place in its OpenMP team, for passes that give each
// thread its own share of a result (1 thread, index 0, where OpenMP is off or outside a parallel region).
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace basin {

/// Per-element passes run in parallel (OpenMP) only above this many elements: below it a parallel region
/// costs more than it saves.
constexpr int32_t kParallelMinElements = 20000;

namespace detail {

#ifdef _OPENMP
inline int thread_count() {
  return omp_get_num_threads();
}
inline int thread_index() {
  return omp_get_thread_num();
}
#else
inline int thread_count() {
  return 1;
}
inline int thread_index() {
  return 0;
}
#endif

/// The threads of a pass over `count` elements: one below kParallelMinElements, else `threads` (0: OpenMP's
/// default, every core unless OMP_NUM_THREADS says otherwise); always one without OpenMP.
inline int team_size(size_t count, int threads) {
#ifdef _OPENMP
  if (count < static_cast<size_t>(kParallelMinElements)) return 1;
  return threads > 0 ? threads : std::max(1, omp_get_max_threads());
#else
  (void)count;
  (void)threads;
  return 1;
#endif
}

}  // namespace detail
}  // namespace basin
