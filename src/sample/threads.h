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

/// The number of threads to use: `requested`, or every core when it is 0. For 0 the OpenMP
/// runtime may also use fewer threads when the machine is busy (omp_set_dynamic): a parallel
/// region waits for its slowest thread, and a thread that shares its core with another
/// process made sweeps several times slower than one thread (measured on fandisk). The
/// result does not depend on the thread count, so this changes only the speed.
inline int resolve_threads(int requested) {
#ifdef _OPENMP
  if (requested > 0) return requested;
  omp_set_dynamic(1);
  return omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

}  // namespace mrfmesh::sample
