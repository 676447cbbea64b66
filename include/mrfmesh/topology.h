#pragma once
// Mesh connectivity, built once, as flat arrays (CSR for variable-length lists), so that
// parallel sweeps can share it read-only and a GPU port can copy it as it is.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mrfmesh/mesh.h"

namespace mrfmesh {

/// Compressed rows: row i is indices[offsets[i] .. offsets[i+1]).
struct Csr {
  std::vector<int> offsets{0};
  std::vector<int> indices;

  int rows() const { return static_cast<int>(offsets.size()) - 1; }
  std::span<const int> row(int i) const {
    return {indices.data() + offsets[i], static_cast<size_t>(offsets[i + 1] - offsets[i])};
  }
  int row_size(int i) const { return offsets[i + 1] - offsets[i]; }
};

/// Builds a CSR from (row, value) pairs produced by `for_each(emit)`, which calls
/// emit(row, value) for every item and must produce the same items when called twice.
/// Counting sort: values keep the order of emission within each row.
template <class ForEach>
Csr build_csr(int rows, ForEach&& for_each) {
  Csr csr;
  csr.offsets.assign(rows + 1, 0);
  for_each([&](int row, int) { ++csr.offsets[row + 1]; });
  for (int r = 0; r < rows; ++r) csr.offsets[r + 1] += csr.offsets[r];
  csr.indices.resize(csr.offsets[rows]);
  std::vector<int> fill(csr.offsets.begin(), csr.offsets.end() - 1);
  for_each([&](int row, int value) { csr.indices[fill[row]++] = value; });
  return csr;
}

/// Connectivity of an edge-manifold, consistently oriented triangle mesh.
///
/// Edge e = (v2, v3) with its 4-clique (thesis Fig. 6.3): face 0 = (v1, v2, v3) and
/// face 1 = (v2, v4, v3) in their stored orientation, i.e. face 0 runs v2 -> v3 and
/// face 1 runs v3 -> v2. On a boundary edge face 1 and v4 are -1.
struct Topology {
  int num_vertices = 0;
  int num_faces = 0;
  int num_edges = 0;

  std::vector<std::array<int, 2>> edge_vertices;  ///< (v2, v3), oriented as in face 0
  std::vector<std::array<int, 2>> edge_faces;     ///< (face 0, face 1 or -1)
  std::vector<std::array<int, 3>> face_edges;     ///< edge of corner pair (0,1), (1,2), (2,0)
  std::vector<std::uint8_t> vertex_boundary;      ///< 1 when the vertex lies on a boundary edge

  Csr vertex_faces;  ///< faces incident to each vertex
  Csr vertex_edges;  ///< edges incident to each vertex (valence = row size)
  // The vertex stencils (Fig. 6.2) and the edge neighbourhoods (Fig. 8.3) are not kept here:
  // together they took 184 of the 310 bytes per vertex of a closed mesh, and only the
  // vertex process (stencils, while it builds its own arrays) and the edge process
  // (neighbours) need them. See for_each_stencil_edge and build_edge_neighbors below.
  // The corners facing each edge and a per-edge boundary flag are derived, not stored
  // (27 bytes per vertex of the default's peak, docs/limits.md).

  /// 1 when the edge has one face.
  bool is_boundary_edge(int e) const { return edge_faces[e][1] < 0; }

  /// (v1, v4 or -1): the corners of face 0 and face 1 facing edge e (Fig. 6.3).
  std::array<int, 2> opposite_corners(int e) const {
    const auto [v2, v3] = edge_vertices[e];
    std::array<int, 2> out{-1, -1};
    for (int side = 0; side < 2; ++side) {
      const int f = edge_faces[e][side];
      if (f < 0) continue;
      // Of f's two other edges, the first has an end that is neither v2 nor v3.
      for (int k = 0; k < 3 && out[side] < 0; ++k) {
        const auto [a, b] = edge_vertices[face_edges[f][k]];
        if (a != v2 && a != v3) out[side] = a;
        else if (b != v2 && b != v3) out[side] = b;
      }
    }
    return out;
  }
};

/// opposite_corners of every edge, for the solvers that read them in every sweep.
std::vector<std::array<int, 2>> all_opposite_corners(const Topology& t);

/// \brief Builds the connectivity of F over `num_vertices` vertices.
/// Requires what read_mesh guarantees (edge-manifold, consistently oriented, indices in
/// range, no repeated corner); throws InputError naming the first edge that violates it.
Topology build_topology(const Triangles& F, int num_vertices);

/// \brief The rest of t from its edges: given F, num_vertices, num_faces, num_edges,
/// edge_vertices and edge_faces as build_topology made them, fills face_edges,
/// vertex_boundary, vertex_faces and vertex_edges exactly as build_topology does (in linear
/// time: no sort). Blocks on disk store only the edges (docs/scale.md).
void complete_topology(Topology& t, const Triangles& F);

/// Calls visit(e) for every edge whose dihedral angle moves with vertex v (thesis Fig. 6.2):
/// moving v changes the normals of its faces, hence the angle of every edge of those faces:
/// first the edges incident to v (in vertex_edges order), then the edge of each face of v
/// opposite to v (in vertex_faces order). F: the faces the topology was built from.
template <class Visit>
void for_each_stencil_edge(const Topology& t, const Triangles& F, int v, Visit&& visit) {
  for (int e : t.vertex_edges.row(v)) visit(e);
  for (int f : t.vertex_faces.row(v)) {
    const int k = F(f, 0) == v ? 0 : F(f, 1) == v ? 1 : 2;
    visit(t.face_edges[f][(k + 1) % 3]);  // face_edges[f][j] joins corners j and j + 1
  }
}

/// The stencils of every vertex as rows (for_each_stencil_edge order).
Csr build_vertex_stencils(const Topology& t, const Triangles& F);

/// Thesis Fig. 8.3: the neighbours of edge e are the other edges at either endpoint, those
/// at edge_vertices[e][0] first (vertex_edges order).
Csr build_edge_neighbors(const Topology& t);

/// Every undirected edge of F once, as (lo, hi) with lo < hi, sorted. Works on any
/// triangle list, manifold or not.
std::vector<std::array<int, 2>> unique_edges(const Triangles& F);

/// Edges of a topology whose dihedral angle exceeds `min_angle` radians (sorted).
std::vector<int> edges_sharper_than(const Topology& topo, const Positions& V, double min_angle);

}  // namespace mrfmesh
