#pragma once
// Thread count and index, with or without OpenMP: a leaf utility below every layer.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace mrfmesh::util {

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

/// The number of threads to use: `requested`, or every core when it is 0. Every parallel
/// region passes it in a num_threads clause, so no process-wide OpenMP setting is changed.
inline int resolve_threads(int requested) {
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

/// For the lifetime of a solver call with `requested` = 0 (all cores): lets the OpenMP
/// runtime use fewer threads than asked when the machine is busy (omp_set_dynamic), and
/// restores the caller's setting afterwards. A parallel region waits for its slowest thread,
/// and a thread sharing its core with another process made fandisk sweeps 2-50x slower than
/// one thread. Results do not depend on the thread count, so this changes only the speed.
class AdaptiveThreads {
 public:
  explicit AdaptiveThreads(int requested) {
#ifdef _OPENMP
    saved_ = omp_get_dynamic();
    if (requested == 0) omp_set_dynamic(1);
#else
    (void)requested;
#endif
  }
  ~AdaptiveThreads() {
#ifdef _OPENMP
    omp_set_dynamic(saved_);
#endif
  }
  AdaptiveThreads(const AdaptiveThreads&) = delete;
  AdaptiveThreads& operator=(const AdaptiveThreads&) = delete;

 private:
  int saved_ = 0;
};

}  // namespace mrfmesh::util
