#include "sample/edge_coloring.h"

#include "sample/coloring.h"

namespace mrfmesh::sample {

Csr color_edges(const Topology& topo) {
  return greedy_coloring(topo.num_edges, [&](int e, auto&& visit) {
    for (int m : topo.edge_neighbors.row(e)) visit(m);
  });
}

}  // namespace mrfmesh::sample
