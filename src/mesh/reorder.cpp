// Cache-friendly vertex orders (reorder.h).
#include "mesh/reorder.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <utility>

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

std::vector<int> permuted_face_order(const Triangles& F, const std::vector<int>& rank) {
  const auto lowest = [&](int f) { return std::min({rank[F(f, 0)], rank[F(f, 1)], rank[F(f, 2)]}); };
  std::vector<int> faces(static_cast<size_t>(F.rows()));
  std::iota(faces.begin(), faces.end(), 0);
  std::stable_sort(faces.begin(), faces.end(), [&](int a, int b) { return lowest(a) < lowest(b); });
  return faces;
}

namespace {

// Vertex order[i] as row i; face face_order[f] as face f, its corners renumbered by rank.
Positions rows_in_order(const Positions& V, const std::vector<int>& order) {
  Positions out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) out.row(i) = V.row(order[i]);
  return out;
}
Triangles faces_in_order(const Triangles& F, const std::vector<int>& rank, const std::vector<int>& face_order) {
  Triangles out(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out(f, k) = rank[F(face_order[f], k)];
  return out;
}

}  // namespace

Mesh permuted(const Mesh& mesh, const std::vector<int>& order, const std::vector<int>& rank) {
  return {rows_in_order(mesh.V, order), faces_in_order(mesh.F, rank, permuted_face_order(mesh.F, rank))};
}

Positions rows_back(const Positions& V, const std::vector<int>& order) {
  Positions out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) out.row(order[i]) = V.row(i);
  return out;
}

std::vector<double> edge_values_back(const Topology& t, const std::vector<int>& order, std::vector<double> values) {
  std::vector<std::pair<std::uint64_t, double>> keyed(values.size());
  for (int e = 0; e < t.num_edges; ++e) {
    const auto a = static_cast<std::uint32_t>(order[t.edge_vertices[e][0]]),
               b = static_cast<std::uint32_t>(order[t.edge_vertices[e][1]]);
    keyed[e] = {std::uint64_t{std::min(a, b)} << 32 | std::max(a, b), values[e]};
  }
  std::sort(keyed.begin(), keyed.end());
  for (size_t e = 0; e < keyed.size(); ++e) values[e] = keyed[e].second;
  return values;
}

// One array at a time: its new rows are built, then take the old ones' place.
void permute_in_place(Mesh& mesh, const std::vector<int>& order, const std::vector<int>& rank,
                      const std::vector<int>& face_order) {
  mesh.V = rows_in_order(mesh.V, order);
  mesh.F = faces_in_order(mesh.F, rank, face_order);
}

void unpermute_in_place(Mesh& mesh, const std::vector<int>& order, const std::vector<int>& face_order) {
  mesh.V = rows_back(mesh.V, order);
  Triangles F(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(face_order[f], k) = order[mesh.F(f, k)];
  mesh.F.swap(F);
}

double median_edge_span(const Topology& t, const std::vector<int>& rank) {
  return median_edge_span(
      [&t](auto&& visit) {
        for (const auto& [a, b] : t.edge_vertices) visit(a, b);
      },
      rank);
}

std::vector<int> breadth_first_if_worth(const Topology& t) {
  if (!worth_reordering(median_edge_span(t), t.num_vertices)) return {};  // already local enough
  return breadth_first_order(t);
}

Reordered::Reordered(const Mesh& mesh, const Topology& t, const std::vector<int>& pinned)
    : caller_mesh_(&mesh), caller_topology_(&t), pinned_(pinned) {
  order_ = breadth_first_if_worth(t);
  if (order_.empty()) return;
  rank_ = inverse(order_);
  mesh_ = permuted(mesh, order_, rank_);
  topology_ = build_topology(mesh_.F, mesh_.num_vertices());
  for (int& v : pinned_) v = rank_[v];
}

Positions Reordered::to_caller(const Positions& V) const { return kept_order() ? V : rows_back(V, order_); }

std::vector<double> Reordered::edges_to_caller(const std::vector<double>& values) const {
  return kept_order() ? values : edge_values_back(topology_, order_, values);
}

}  // namespace mrfmesh::reorder
