#pragma once
// Thread count and index, with or without OpenMP.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace mrfmesh::sample {

/// Index of the calling thread inside a parallel region (0 outside one).
inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

/// The number of threads to use: `requested`, or every core when it is 0.
inline int resolve_threads(int requested) {
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

}  // namespace mrfmesh::sample
