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

/// Cores not busy with other processes right now (Linux: runnable tasks in /proc/loadavg
/// minus this process's own runnable threads, from /proc/self/task; elsewhere, or when they
/// cannot be read, every core). Read once per solver call (AdaptiveThreads).
int idle_cores();

/// For the lifetime of a solver call with `requested` = 0 (all cores): the call uses the
/// cores idle at its start instead of all of them. A parallel region waits for its slowest
/// thread, and a thread sharing its core with another process made fandisk sweeps 2-50x
/// slower than one thread. It replaces the OpenMP runtime's dynamic teams, which count the
/// 15-minute load average: on this 2-core machine one minute of our own earlier work (a batch
/// of meshes, a benchmark) halved every later call's threads for a quarter of an hour (bunny
/// 0.2 1.50 s instead of 1.05 s on a quiet machine). Results do not depend on the thread
/// count, so this changes only the speed. Nested calls keep the outermost call's count;
/// the count is per calling thread (thread_local), so no process-wide setting is changed.
class AdaptiveThreads {
 public:
  explicit AdaptiveThreads(int requested) : saved_(scoped()) {
    if (requested == 0 && saved_ == 0) scoped() = idle_cores();
  }
  ~AdaptiveThreads() { scoped() = saved_; }
  AdaptiveThreads(const AdaptiveThreads&) = delete;
  AdaptiveThreads& operator=(const AdaptiveThreads&) = delete;

  /// The count of the innermost live scope on this thread, 0 outside one.
  static int& scoped() {
    thread_local int count = 0;
    return count;
  }

 private:
  int saved_ = 0;
};

/// The number of threads to use: `requested`, or when it is 0 the cores an enclosing
/// AdaptiveThreads found idle (every core outside one). Every parallel region passes it in a
/// num_threads clause.
inline int resolve_threads(int requested) {
#ifdef _OPENMP
  if (requested > 0) return requested;
  return AdaptiveThreads::scoped() > 0 ? AdaptiveThreads::scoped() : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

}  // namespace mrfmesh::util
