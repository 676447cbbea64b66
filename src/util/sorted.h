#pragma once
// Sorted lists of distinct values (ids, cell keys, ranks), the form the block code keeps its
// lists in so that a binary search finds a member.

#include <algorithm>

namespace mrfmesh::util {

/// v sorted, each value once.
template <class List>
void sort_unique(List& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace mrfmesh::util
