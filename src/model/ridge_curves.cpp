// The ridges of a normal-field result and whether they form curves (ridge_curves.h).
#include "model/ridge_curves.h"

#include "mrfmesh/geometry.h"

namespace mrfmesh::model {

RidgeVertexCounts ridge_vertex_counts(const Topology& t, const Positions& V, const std::vector<double>& labels, double phi0,
                                      const Ownership& owned) {
  // Vertex by vertex, without an array per vertex (the counts run on every round of the
  // 1M-vertex cube): a ridge edge's bend is measured from both its ends, and ridge edges
  // are few.
  RidgeVertexCounts c;
  for (int v = 0; v < t.num_vertices; ++v) {
    if (!owned.vertex(v)) continue;
    int degree = 0;
    for (int e : t.vertex_edges.row(v)) {
      if (!is_detected(labels[e])) continue;  // no ridge whatever its bend: not measured
      degree += is_result_ridge(labels[e], edge_dihedral_angle(t, V, e), phi0);
    }
    c.ridge += degree > 0;
    c.curve += degree == 2;
  }
  return c;
}

}  // namespace mrfmesh::model
