// Keeping freed memory in the heap (heap.h).
#include "util/heap.h"

#include <malloc.h>

#include <climits>
#include <mutex>

namespace mrfmesh::util {
namespace {

constexpr int kSmallArrayBytes = 16 << 20;  // heap.h: the SmallArrays limit
constexpr int kGlibcStatic = 128 * 1024;    // glibc's static mmap and trim thresholds

std::mutex policy_mutex;
HeapPolicy current = HeapPolicy::Default;

void apply(HeapPolicy p) {
  switch (p) {
    case HeapPolicy::Default:
      mallopt(M_MMAP_MAX, 65536);
      mallopt(M_MMAP_THRESHOLD, kGlibcStatic);
      mallopt(M_TRIM_THRESHOLD, kGlibcStatic);
      break;
    case HeapPolicy::SmallArrays:
      mallopt(M_MMAP_MAX, 65536);
      mallopt(M_MMAP_THRESHOLD, kSmallArrayBytes);
      mallopt(M_TRIM_THRESHOLD, INT_MAX);
      break;
    case HeapPolicy::AllArrays:
      mallopt(M_MMAP_MAX, 0);
      mallopt(M_TRIM_THRESHOLD, INT_MAX);
      break;
  }
}

}  // namespace

KeepFreedMemory::KeepFreedMemory(HeapPolicy policy) {
  const std::lock_guard lock(policy_mutex);
  previous_ = current;
  current = policy;
  apply(policy);
}

KeepFreedMemory::~KeepFreedMemory() {
  const std::lock_guard lock(policy_mutex);
  current = previous_;
  apply(previous_);
}

}  // namespace mrfmesh::util
