// Cache-friendly vertex orders (reorder.h).
#include "mesh/reorder.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <numeric>

namespace mrfmesh::reorder {

std::vector<int> breadth_first_order(const Topology& t) {
  return breadth_first_order(t.num_vertices, [&t](int v, auto&& visit) {
    for (int e : t.vertex_edges.row(v)) visit(t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
  });
}

std::vector<int> inverse(const std::vector<int>& order) {
  std::vector<int> rank(order.size());
  for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  return rank;
}

Mesh permuted(const Mesh& mesh, const std::vector<int>& order, const std::vector<int>& rank) {
  Mesh out;
  out.V.resize(mesh.V.rows(), 3);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) out.V.row(i) = mesh.V.row(order[i]);
  const auto lowest = [&](Eigen::Index f) { return std::min({rank[mesh.F(f, 0)], rank[mesh.F(f, 1)], rank[mesh.F(f, 2)]}); };
  std::vector<Eigen::Index> faces(static_cast<size_t>(mesh.F.rows()));
  std::iota(faces.begin(), faces.end(), Eigen::Index{0});
  std::stable_sort(faces.begin(), faces.end(), [&](Eigen::Index a, Eigen::Index b) { return lowest(a) < lowest(b); });
  out.F.resize(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = rank[mesh.F(faces[f], k)];
  return out;
}

double median_edge_span(const Topology& t, const std::vector<int>& rank) {
  return median_edge_span(
      [&t](auto&& visit) {
        for (const auto& [a, b] : t.edge_vertices) visit(a, b);
      },
      rank);
}

Reordered::Reordered(const Mesh& mesh, const Topology& t, const std::vector<int>& pinned)
    : caller_mesh_(&mesh), caller_topology_(&t), pinned_(pinned) {
  std::vector<int> order = breadth_first_order(t);
  std::vector<int> rank = inverse(order);
  if (!worth_reordering(median_edge_span(t), median_edge_span(t, rank))) return;  // already local enough
  order_ = std::move(order);
  rank_ = std::move(rank);
  mesh_ = permuted(mesh, order_, rank_);
  topology_ = build_topology(mesh_.F, mesh_.num_vertices());
  for (int& v : pinned_) v = rank_[v];
}

Positions Reordered::to_caller(const Positions& V) const {
  if (kept_order()) return V;
  Positions out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) out.row(order_[i]) = V.row(i);
  return out;
}

std::vector<double> Reordered::edges_to_caller(const std::vector<double>& values) const {
  if (kept_order()) return values;
  const Topology& t = *caller_topology_;
  std::vector<double> out(values.size());
  for (int e = 0; e < t.num_edges; ++e) {
    const int a = rank_[t.edge_vertices[e][0]], b = rank_[t.edge_vertices[e][1]];
    for (int g : topology_.vertex_edges.row(a))
      if (topology_.edge_vertices[g][0] == b || topology_.edge_vertices[g][1] == b) {
        out[e] = values[g];
        break;
      }
  }
  return out;
}

}  // namespace mrfmesh::reorder
