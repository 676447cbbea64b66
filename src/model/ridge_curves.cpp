// The ridges of a normal-field result and whether they form curves (ridge_curves.h).
#include "model/ridge_curves.h"

#include <algorithm>
#include <cstdint>

#include "mrfmesh/geometry.h"

namespace mrfmesh::model {

RidgeVertexCounts ridge_vertex_counts(const Topology& t, const Positions& V, const std::vector<double>& labels, double phi0,
                                      const Ownership& owned) {
  // Ridge edges per vertex, saturated (only 0, 1, 2 and "more" matter).
  std::vector<std::uint8_t> degree(t.num_vertices, 0);
  for (int e = 0; e < t.num_edges; ++e) {
    if (!is_detected(labels[e])) continue;  // no ridge whatever its bend: not measured
    if (!is_result_ridge(labels[e], edge_dihedral_angle(t, V, e), phi0)) continue;
    for (int v : t.edge_vertices[e]) degree[v] = static_cast<std::uint8_t>(std::min(degree[v] + 1, 3));
  }
  RidgeVertexCounts c;
  for (int v = 0; v < t.num_vertices; ++v) {
    if (degree[v] == 0 || !owned.vertex(v)) continue;
    ++c.ridge;
    c.curve += degree[v] == 2;
  }
  return c;
}

}  // namespace mrfmesh::model
