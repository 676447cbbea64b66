#pragma once
// Graph colouring for exact parallel sweeps (docs/thesis-notes.md, erratum 7): sites whose updates
// interact get different colours, so the sites of one colour can move at the same time and
// the energy change is the sum of their local changes.

#include <algorithm>
#include <vector>

#include "mrfmesh/topology.h"
#include "sample/random.h"

namespace mrfmesh::sample {

/// Greedy colouring of sites 0..n-1 in index order: each site takes the smallest colour
/// that no already-coloured conflicting site has. `for_each_conflict(i, visit)` calls
/// visit(j) for the sites j that conflict with i (duplicates and i itself are harmless).
/// Returns the colour classes as CSR, row c listing its sites in increasing order.
template <class ForEachConflict>
Csr greedy_coloring(int n, ForEachConflict&& for_each_conflict) {
  std::vector<int> color(n, -1);
  std::vector<int> taken;  // taken[c] == i: colour c is used by a conflicting site of i
  for (int i = 0; i < n; ++i) {
    for_each_conflict(i, [&](int j) {
      if (j < 0 || j == i || color[j] < 0) return;
      if (color[j] >= static_cast<int>(taken.size())) taken.resize(color[j] + 1, -1);
      taken[color[j]] = i;
    });
    int c = 0;
    while (c < static_cast<int>(taken.size()) && taken[c] == i) ++c;
    color[i] = c;
  }
  const int colors = n ? 1 + *std::max_element(color.begin(), color.end()) : 0;
  return build_csr(colors, [&](auto&& emit) {
    for (int i = 0; i < n; ++i) emit(color[i], i);
  });
}

/// A random order of the colour classes for one sweep, so that no direction of propagation
/// is preferred (thesis 6.7.1: "not in some given order"): Fisher-Yates on counter-based
/// draws of (sweep, position, block). `order` is resized to `colors` and reused, so a sweep
/// allocates nothing after its first call.
inline void shuffle_color_order(std::vector<int>& order, int colors, const RandomStream& rng, std::uint64_t sweep,
                                std::uint64_t block) {
  order.resize(colors);
  for (int i = 0; i < colors; ++i) order[i] = i;
  for (int i = colors - 1; i > 0; --i) {
    const double u = rng.uniforms(sweep, static_cast<std::uint64_t>(i), block)[0];
    std::swap(order[i], order[std::min(i, static_cast<int>(u * (i + 1)))]);
  }
}

/// Vertex classes: u and v conflict when their energy stencils share an edge.
Csr color_vertices(const Topology& topo, const Triangles& F);

}  // namespace mrfmesh::sample
