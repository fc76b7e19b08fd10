#pragma once
// The calling thread's place in its OpenMP team, for passes that give each thread its own share of a result
// (1 thread, index 0, where OpenMP is off or outside a parallel region).
#ifdef _OPENMP
#include <omp.h>
#endif

namespace basin::detail {

#ifdef _OPENMP
inline int thread_count() { return omp_get_num_threads(); }
inline int thread_index() { return omp_get_thread_num(); }
#else
inline int thread_count() { return 1; }
inline int thread_index() { return 0; }
#endif

}  // namespace basin::detail
