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

/// Number of threads of the enclosing parallel region (1 outside one).
inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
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

/// Sets the thread count of parallel regions without a num_threads clause (the edge sweeps)
/// for its lifetime: `requested` threads, or the runtime's default for 0; restores it after.
class ScopedThreads {
 public:
  explicit ScopedThreads(int requested) {
#ifdef _OPENMP
    saved_ = omp_get_max_threads();
    if (requested > 0) omp_set_num_threads(requested);
#else
    (void)requested;
#endif
  }
  ~ScopedThreads() {
#ifdef _OPENMP
    omp_set_num_threads(saved_);
#endif
  }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_ = 1;
};

}  // namespace mrfmesh::sample
