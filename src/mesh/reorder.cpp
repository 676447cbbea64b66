// Cache-friendly vertex orders (reorder.h).
#include "mesh/reorder.h"

#include <cstdint>

namespace mrfmesh::reorder {

std::vector<int> breadth_first_order(const Topology& t) {
  const int n = t.num_vertices;
  std::vector<int> order;
  order.reserve(n);
  std::vector<std::uint8_t> seen(n, 0);
  for (int root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    const size_t first = order.size();
    order.push_back(root);
    for (size_t head = first; head < order.size(); ++head) {
      const int v = order[head];
      for (int e : t.vertex_edges.row(v)) {
        const int u = t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0];
        if (!seen[u]) {
          seen[u] = 1;
          order.push_back(u);
        }
      }
    }
  }
  return order;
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
  out.F.resize(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = rank[mesh.F(f, k)];
  return out;
}

}  // namespace mrfmesh::reorder
