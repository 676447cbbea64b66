#include "sample/coloring.h"

#include <algorithm>

namespace mrfmesh::sample {

Csr color_vertices(const Topology& topo) {
  const int n = topo.num_vertices;
  std::vector<int> color(n, -1);
  std::vector<int> seen;  // seen[c] == v: colour c is taken by a conflicting vertex of v
  for (int v = 0; v < n; ++v) {
    // u conflicts with v when an edge in v's stencil has u in its 4-clique (then that edge
    // is in u's stencil too).
    for (int e : topo.vertex_stencil.row(v)) {
      const int clique[4] = {topo.edge_vertices[e][0], topo.edge_vertices[e][1], topo.edge_opposite[e][0],
                             topo.edge_opposite[e][1]};
      for (int u : clique)
        if (u >= 0 && u != v && color[u] >= 0) {
          if (color[u] >= static_cast<int>(seen.size())) seen.resize(color[u] + 1, -1);
          seen[color[u]] = v;
        }
    }
    int c = 0;
    while (c < static_cast<int>(seen.size()) && seen[c] == v) ++c;
    color[v] = c;
  }
  const int colors = n ? 1 + *std::max_element(color.begin(), color.end()) : 0;
  return build_csr(colors, [&](auto&& emit) {
    for (int v = 0; v < n; ++v) emit(color[v], v);
  });
}

}  // namespace mrfmesh::sample
