// Keeping freed memory in the heap (heap.h).
#include "util/heap.h"

#include <malloc.h>

#include <atomic>
#include <climits>

namespace mrfmesh::util {
namespace {

// Guards alive; only the first sets and only the last restores.
std::atomic<int> guards{0};

}  // namespace

KeepFreedMemory::KeepFreedMemory() {
  if (guards.fetch_add(1) == 0) {
    mallopt(M_MMAP_MAX, 0);              // large arrays from the heap, not fresh mappings
    mallopt(M_TRIM_THRESHOLD, INT_MAX);  // and the heap never handed back
  }
}

KeepFreedMemory::~KeepFreedMemory() {
  if (guards.fetch_sub(1) == 1) {
    mallopt(M_MMAP_MAX, 65536);
    mallopt(M_TRIM_THRESHOLD, 128 * 1024);
  }
}

}  // namespace mrfmesh::util
