#include "sample/edge_coloring.h"

#include "sample/coloring.h"

namespace mrfmesh::sample {

Csr color_edges(const Csr& neighbors) {
  return greedy_coloring(neighbors.rows(), [&](int e, auto&& visit) {
    for (int m : neighbors.row(e)) visit(m);
  });
}

}  // namespace mrfmesh::sample
