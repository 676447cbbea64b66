#include "sample/coloring.h"

namespace mrfmesh::sample {

Csr color_vertices(const Topology& topo, const Triangles& F) {
  // u conflicts with v when an edge in v's stencil has u in its 4-clique (then that edge is
  // in u's stencil too).
  return greedy_coloring(topo.num_vertices, [&](int v, auto&& visit) {
    for_each_stencil_edge(topo, F, v, [&](int e) {
      visit(topo.edge_vertices[e][0]);
      visit(topo.edge_vertices[e][1]);
      const auto [v1, v4] = topo.opposite_corners(e);
      visit(v1);
      visit(v4);
    });
  });
}

}  // namespace mrfmesh::sample
