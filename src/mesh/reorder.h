#pragma once
// Vertex orders that keep neighbours close in memory. Mesh files often list vertices in scan
// or shuffled order (bunny00: the median index distance across an edge is 8687 of 37706), so
// every gather of a neighbour's position misses the cache; in breadth-first order most
// neighbours are a few rows away. Used inside solvers whose cost is such gathers; results
// are returned in the caller's order.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::reorder {

/// order[new] = old: a breadth-first order over the vertex adjacency (Cuthill-McKee without
/// the degree sort), each connected component from its lowest-numbered vertex; isolated
/// vertices keep their place in the sequence. Deterministic.
std::vector<int> breadth_first_order(const Topology& t);

/// The same order from any adjacency of n vertices: neighbours(v, visit) calls visit(u) for
/// every neighbour u of v in increasing u (the order of a topology's vertex_edges rows).
template <class Neighbours>
std::vector<int> breadth_first_order(int n, Neighbours&& neighbours) {
  std::vector<int> order;
  order.reserve(n);
  std::vector<std::uint8_t> seen(n, 0);
  for (int root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    const size_t first = order.size();
    order.push_back(root);
    for (size_t head = first; head < order.size(); ++head)
      neighbours(order[head], [&](int u) {
        if (!seen[u]) {
          seen[u] = 1;
          order.push_back(u);
        }
      });
  }
  return order;
}

/// rank[old] = new, the inverse of order.
std::vector<int> inverse(const std::vector<int>& order);

/// The mesh with vertex order[i] as vertex i: faces renumbered by rank = inverse(order) and
/// sorted (stably) by their lowest new vertex, so that the faces of a vertex are near each
/// other in memory too.
Mesh permuted(const Mesh& mesh, const std::vector<int>& order, const std::vector<int>& rank);

/// The order of the faces in permuted: face_order[new] = old, the faces sorted (stably) by
/// their lowest vertex in `rank`.
std::vector<int> permuted_face_order(const Triangles& F, const std::vector<int>& rank);

/// Row i of V as row order[i]: rows in `order` back in the caller's numbering.
Positions rows_back(const Positions& V, const std::vector<int>& order);

/// Values per edge of t, the topology of a mesh in `order`, -> per edge of the caller's
/// topology (build_topology's edges are sorted by their ends, so no caller's topology is
/// needed: the ends are renumbered and the values sorted by them).
std::vector<double> edge_values_back(const Topology& t, const std::vector<int>& order, std::vector<double> values);

/// permuted(mesh, order, rank) in the place of `mesh` (no second mesh beside it), and back:
/// `face_order` is permuted_face_order's. unpermute_in_place(permute_in_place(m)) is m.
void permute_in_place(Mesh& mesh, const std::vector<int>& order, const std::vector<int>& rank,
                      const std::vector<int>& face_order);
void unpermute_in_place(Mesh& mesh, const std::vector<int>& order, const std::vector<int>& face_order);

/// The median over the edges of |a - b|, the index distance of their two vertices in
/// `rank` (rank[v] = v's position; empty: the identity).
double median_edge_span(const Topology& t, const std::vector<int>& rank = {});

/// The same from any list of edges: for_each_edge(visit) calls visit(a, b) once per edge, and
/// must visit the same edges when called again. The median is the element at index m / 2 of
/// the m sorted spans, found by counting in two passes (the high bits of the spans, then the
/// low bits within the bucket that holds it): no list of spans is held, which a run in blocks
/// of a mesh larger than memory could not afford (3 edges per vertex).
template <class ForEachEdge>
double median_edge_span(ForEachEdge&& for_each_edge, const std::vector<int>& rank) {
  constexpr int kLowBits = 15;
  const auto span_of = [&](int a, int b) -> std::uint32_t {
    return static_cast<std::uint32_t>(rank.empty() ? std::abs(a - b) : std::abs(rank[a] - rank[b]));
  };
  std::vector<long long> high(std::size_t{1} << (31 - kLowBits), 0);
  long long m = 0;
  for_each_edge([&](int a, int b) {
    ++high[span_of(a, b) >> kLowBits];
    ++m;
  });
  if (m == 0) return 0;
  long long below = 0;  // spans in the buckets before the median's
  std::uint32_t bucket = 0;
  while (below + high[bucket] <= m / 2) below += high[bucket++];
  std::vector<long long> low(std::size_t{1} << kLowBits, 0);
  for_each_edge([&](int a, int b) {
    if (const std::uint32_t s = span_of(a, b); s >> kLowBits == bucket) ++low[s & ((1u << kLowBits) - 1)];
  });
  std::uint32_t i = 0;
  while (below + low[i] <= m / 2) below += low[i++];
  return static_cast<double>(bucket << kLowBits | i);
}

/// Whether breadth-first order is worth a copy: the order's median edge span is more than
/// 2 sqrt(n). A breadth-first order of a surface has a span about its front, which on a surface of
/// n vertices is of order sqrt(n) (on the 90 CGAL data meshes of >= 200 vertices: median 1.27
/// sqrt(n), 10% and 90% quantiles 0.67 and 1.67), so a file above twice that is one breadth-first
/// order would about halve. The rule needs no breadth-first search: a mesh in blocks (or on
/// several processes) decides it from its own edges' spans and n alone. It replaced the measured
/// comparison (breadth-first span below half the file's, docs/defaults.md): on those meshes the
/// file span over sqrt(n) is at most 1.59 where that rule kept the order (fandisk) and at least
/// 2.44 where it reordered (patch-30), so the two agree on every one of them.
inline double scattered_span(long long num_vertices) { return 2 * std::sqrt(static_cast<double>(num_vertices)); }
inline bool worth_reordering(double span_in_file_order, long long num_vertices) {
  return span_in_file_order > scattered_span(num_vertices);
}

/// worth_reordering from counts, for edges spread over blocks: `within` of the `edges` edges
/// span at most scattered_span(#V). The median (the element at index edges / 2 of the sorted
/// spans) is above it exactly when at most edges / 2 of them are within it.
inline bool worth_reordering_counted(long long within, long long edges) { return edges > 0 && within <= edges / 2; }

/// breadth_first_order(t) when worth_reordering says it is worth a copy (Reordered), else empty
/// (and no search is made).
std::vector<int> breadth_first_if_worth(const Topology& t);

/// The caller's mesh in breadth_first_order, with everything a solver needs to run on it and
/// hand its results back in the caller's numbering. The order is kept (nothing is copied) when
/// the median edge span is at most 2 sqrt(n) (worth_reordering): small files and generated
/// grids are already local (fandisk 128 against 161, the generated 1M cube 99 against 2000),
/// bunny00 is not (8687 against 388). Not copyable: it may refer to the caller's mesh and topology.
class Reordered {
 public:
  Reordered(const Mesh& mesh, const Topology& t, const std::vector<int>& pinned);
  /// The caller's order kept without asking (a mesh the caller has put in order itself).
  struct KeepOrder {};
  Reordered(const Mesh& mesh, const Topology& t, const std::vector<int>& pinned, KeepOrder)
      : caller_mesh_(&mesh), caller_topology_(&t), pinned_(pinned) {}
  Reordered(const Reordered&) = delete;
  Reordered& operator=(const Reordered&) = delete;

  bool kept_order() const { return order_.empty(); }
  const Mesh& mesh() const { return kept_order() ? *caller_mesh_ : mesh_; }
  const Topology& topology() const { return kept_order() ? *caller_topology_ : topology_; }
  const std::vector<int>& pinned() const { return pinned_; }  ///< the caller's pins, renumbered

  /// #V by 3 rows in this order -> the caller's order.
  Positions to_caller(const Positions& V) const;
  /// Values per edge of topology() -> per edge of the caller's topology.
  std::vector<double> edges_to_caller(const std::vector<double>& values) const;

 private:
  const Mesh* caller_mesh_;
  const Topology* caller_topology_;
  std::vector<int> order_, rank_;  // order_[new] = old; both empty when the order is kept
  Mesh mesh_;
  Topology topology_;
  std::vector<int> pinned_;
};

}  // namespace mrfmesh::reorder
