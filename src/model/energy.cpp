// Full posterior energy U_POST = U_L + U_V (thesis 6.6), evaluated from scratch.
#include "model/likelihood.h"
#include "model/smoothness.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

EnergyTerms vertex_energy(const Topology& topo, const Triangles& F, const Positions& V0, const Positions& V,
                          const PriorParams& prior, double alpha, const std::vector<double>& eps) {
  EnergyTerms t;
  for (int v = 0; v < topo.num_vertices; ++v) t.likelihood += model::likelihood(alpha, V0.row(v), V.row(v));
  const Positions N = face_normals(V, F);
  for (int e = 0; e < topo.num_edges; ++e) {
    if (topo.is_boundary_edge(e)) continue;
    const auto [a, b] = topo.edge_vertices[e];
    const auto [f0, f1] = topo.edge_faces[e];
    const double w = eps.empty() ? 1.0 : eps[e];
    t.smoothness += w * model::edge_potential(prior, N.row(f0), N.row(f1), (V.row(a) - V.row(b)).norm());
  }
  return t;
}

}  // namespace mrfmesh
