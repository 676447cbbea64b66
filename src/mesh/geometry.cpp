// Geometric quantities of a mesh (thesis 6.3.1 and 6.7.1).
#include "mrfmesh/geometry.h"

#include "util/exact_sum.h"

#include <cmath>

#include "mesh/fast_angle.h"

namespace mrfmesh {

Positions face_normals(const Positions& V, const Triangles& F) {
  Positions N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    N.row(f) = triangle_unit_normal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))).transpose();
  return N;
}

Positions vertex_normals(const Positions& V, const Triangles& F) {
  Positions N = Positions::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 n = triangle_unit_normal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = V.row(F(f, k));
      const Vec3 q = V.row(F(f, (k + 1) % 3));
      const Vec3 r = V.row(F(f, (k + 2) % 3));
      N.row(F(f, k)) += corner_angle(p, q, r) * n.transpose();  // weight phi_f (6.7.1)
    }
  }
  // The thesis divides by sum phi_f; normalising to unit length gives the same direction
  // and is what the proposal rotation needs.
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

double edge_dihedral_angle(const Topology& topo, const Positions& V, int e) {
  if (topo.is_boundary_edge(e)) return 0.0;  // phi_e = 0 on the border (6.3)
  const auto [v2, v3] = topo.edge_vertices[e];
  const auto [v1, v4] = topo.opposite_corners(e);
  return dihedral_angle(V.row(v1), V.row(v2), V.row(v3), V.row(v4));
}

std::vector<double> dihedral_angles(const Topology& topo, const Positions& V) {
  std::vector<double> phi(topo.num_edges);
  for (int e = 0; e < topo.num_edges; ++e) phi[e] = edge_dihedral_angle(topo, V, e);
  return phi;
}

std::vector<double> edge_lengths(const Topology& topo, const Positions& V) {
  std::vector<double> len(topo.num_edges);
  for (int e = 0; e < topo.num_edges; ++e) {
    const auto [a, b] = topo.edge_vertices[e];
    len[e] = (V.row(a) - V.row(b)).norm();
  }
  return len;
}

double mean_edge_length(const Topology& topo, const Positions& V) {
  if (topo.num_edges == 0) return 0.0;
  // Exact (util::exact_sum): the same bits when a mesh is split into blocks (issue 16).
  const double sum = util::exact_sum(
      topo.num_edges,
      [&](long long e) {
        const auto [a, b] = topo.edge_vertices[e];
        return (V.row(a) - V.row(b)).norm();
      },
      1);
  return sum / topo.num_edges;
}

}  // namespace mrfmesh

namespace mrfmesh {

double mean_edge_length(const Mesh& mesh) {
  const auto edges = unique_edges(mesh.F);
  if (edges.empty()) return 0.0;
  double sum = 0;
  for (const auto& [a, b] : edges) sum += (mesh.V.row(a) - mesh.V.row(b)).norm();
  return sum / static_cast<double>(edges.size());
}

}  // namespace mrfmesh
