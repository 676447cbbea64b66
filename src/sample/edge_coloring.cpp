#include "sample/edge_coloring.h"

#include <algorithm>

namespace mrfmesh::sample {

Csr color_edges(const Topology& topo) {
  const int n = topo.num_edges;
  std::vector<int> color(n, -1);
  std::vector<int> seen;  // seen[c] == e: colour c is taken by a neighbour of e
  for (int e = 0; e < n; ++e) {
    for (int m : topo.edge_neighbors.row(e))
      if (color[m] >= 0) {
        if (color[m] >= static_cast<int>(seen.size())) seen.resize(color[m] + 1, -1);
        seen[color[m]] = e;
      }
    int c = 0;
    while (c < static_cast<int>(seen.size()) && seen[c] == e) ++c;
    color[e] = c;
  }
  const int colors = n ? 1 + *std::max_element(color.begin(), color.end()) : 0;
  return build_csr(colors, [&](auto&& emit) {
    for (int e = 0; e < n; ++e) emit(color[e], e);
  });
}

}  // namespace mrfmesh::sample
