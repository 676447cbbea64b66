// The ridges of a normal-field result: whether they form curves and whether the data show
// them as creases (ridge_curves.h).
#include "model/ridge_curves.h"

#include "mesh/local_fit.h"
#include "mrfmesh/geometry.h"

namespace mrfmesh::model {
namespace {

// Calls ridge(u) for every result ridge edge (v, u) at v. Only labelled edges are
// measured (a bend costs a dihedral angle; labelled edges are a few percent).
template <class Ridge>
void for_each_ridge_edge(const Topology& t, const Positions& V, const std::vector<double>& labels, double phi0, int v,
                         Ridge&& ridge) {
  for (int e : t.vertex_edges.row(v)) {
    if (!is_detected(labels[e])) continue;  // no ridge whatever its bend: not measured
    if (!is_result_ridge(labels[e], edge_dihedral_angle(t, V, e), phi0)) continue;
    ridge(t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
  }
}

}  // namespace

RidgeVertexCounts ridge_vertex_counts(const Topology& t, const Positions& V, const std::vector<double>& labels, double phi0,
                                      const Ownership& owned) {
  // Vertex by vertex, without an array per vertex (the counts run on every round of the
  // 1M-vertex cube): a ridge edge's bend is measured from both its ends, and ridge edges
  // are few.
  RidgeVertexCounts c;
  for (int v = 0; v < t.num_vertices; ++v) {
    if (!owned.vertex(v)) continue;
    int degree = 0;
    for_each_ridge_edge(t, V, labels, phi0, v, [&](int) { ++degree; });
    c.ridge += degree > 0;
    c.curve += degree == 2;
  }
  return c;
}

RidgeCreaseSums ridge_crease_sums(const Topology& t, const Triangles& F, const Positions& data, const Positions& V,
                                  const std::vector<double>& labels, double phi0, const Ownership& owned, double scale) {
  RidgeCreaseSums s;
  std::vector<int> ring;
  for (int v = 0; v < t.num_vertices; ++v) {
    if (!owned.vertex(v)) continue;
    // The ridge's direction at v: its ridge edges' unit directions, each turned to agree
    // with the first (the two edges of a curve point away from v in opposite senses).
    Vec3 along = Vec3::Zero(), first = Vec3::Zero();
    for_each_ridge_edge(t, V, labels, phi0, v, [&](int u) {
      const Vec3 d = (V.row(u) - V.row(v)).transpose();
      if (!(d.norm() > 0)) return;
      const Vec3 unit = d.normalized();
      if (first.isZero()) first = unit;
      along += unit.dot(first) >= 0 ? unit : Vec3(-unit);
    });
    if (along.isZero()) continue;
    const std::optional<double> gain = local_fit::crease_gain(t, data, F, v, scale, along, ring);
    if (!gain) continue;
    ++s.vertices;
    s.gain.add(*gain);
    s.square.add(*gain * *gain);
  }
  return s;
}

}  // namespace mrfmesh::model
