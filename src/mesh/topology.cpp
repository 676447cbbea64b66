// Connectivity built once as flat arrays (thesis 5.1; stencils of Figs. 6.2, 6.3, 8.3).
#include "mrfmesh/topology.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"

namespace mrfmesh {
namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (std::uint64_t{lo} << 32) | hi;
}

// One directed half-edge a -> b of face f, corner pair k (corners k and k+1).
struct HalfEdge {
  std::uint64_t key;
  int face;
  int corner;
};

// vertex_boundary, vertex_faces and vertex_edges from the edges (build_topology,
// complete_topology).
void finish_vertex_arrays(Topology& t, const Triangles& F);

std::string edge_name(std::uint64_t key) {
  return "(" + std::to_string(key >> 32) + ", " + std::to_string(key & 0xffffffffu) + ")";
}

}  // namespace

std::vector<std::array<int, 2>> unique_edges(const Triangles& F) {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) keys.push_back(edge_key(F(f, k), F(f, (k + 1) % 3)));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::array<int, 2>> edges(keys.size());
  for (size_t i = 0; i < keys.size(); ++i)
    edges[i] = {static_cast<int>(keys[i] >> 32), static_cast<int>(keys[i] & 0xffffffffu)};
  return edges;
}

Topology build_topology(const Triangles& F, int num_vertices) {
  Topology t;
  t.num_vertices = num_vertices;
  t.num_faces = static_cast<int>(F.rows());

  std::vector<HalfEdge> half;
  half.reserve(3 * F.rows());
  for (int f = 0; f < t.num_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a < 0 || a >= num_vertices || b < 0 || b >= num_vertices || a == b)
        throw InputError("face " + std::to_string(f) + " has an invalid or repeated corner");
      half.push_back({edge_key(a, b), f, k});
    }
  // Sorting by (key, face) groups the one or two half-edges of each edge deterministically.
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });

  // Exact sizes (push_back's doubling left up to half of each edge array unused: 40 bytes
  // per vertex of the 1M-vertex cube).
  size_t edges = 0;
  for (size_t i = 0; i < half.size(); ++i) edges += i == 0 || half[i].key != half[i - 1].key;
  t.edge_vertices.reserve(edges);
  t.edge_faces.reserve(edges);
  t.face_edges.assign(t.num_faces, {-1, -1, -1});
  auto corner = [&](int f, int k) { return F(f, k % 3); };
  for (size_t i = 0; i < half.size();) {
    size_t j = i + 1;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    if (j - i > 2)
      throw InputError("non-manifold edge " + edge_name(half[i].key) + " is shared by " +
                       std::to_string(j - i) + " faces");
    // Face 0 is the face that runs v2 -> v3; with two faces pick the one running lo -> hi.
    HalfEdge h0 = half[i];
    if (j - i == 2) {
      const HalfEdge h1 = half[i + 1];
      const bool d0 = corner(h0.face, h0.corner) < corner(h0.face, h0.corner + 1);
      const bool d1 = corner(h1.face, h1.corner) < corner(h1.face, h1.corner + 1);
      if (d0 == d1)
        throw InputError("faces " + std::to_string(h0.face) + " and " + std::to_string(h1.face) +
                         " have opposite orientations across edge " + edge_name(h0.key));
      if (!d0) std::swap(h0, half[i + 1]);
    }
    const int e = t.num_edges++;
    const int v2 = corner(h0.face, h0.corner), v3 = corner(h0.face, h0.corner + 1);
    t.edge_vertices.push_back({v2, v3});
    t.face_edges[h0.face][h0.corner] = e;
    if (j - i == 2) {
      const HalfEdge& h1 = half[i + 1];
      t.edge_faces.push_back({h0.face, h1.face});
      t.face_edges[h1.face][h1.corner] = e;
    } else {
      t.edge_faces.push_back({h0.face, -1});
    }
    i = j;
  }

  half = std::vector<HalfEdge>();  // 16 bytes per corner, not needed by the rest
  finish_vertex_arrays(t, F);
  return t;
}

void complete_topology(Topology& t, const Triangles& F) {
  // Corner pair k of face f holds edge e when its two corners are e's ends.
  t.face_edges.assign(t.num_faces, {-1, -1, -1});
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [a, b] = t.edge_vertices[e];
    for (int f : t.edge_faces[e]) {
      if (f < 0) continue;
      for (int k = 0; k < 3; ++k) {
        const int x = F(f, k), y = F(f, (k + 1) % 3);
        if ((x == a && y == b) || (x == b && y == a)) t.face_edges[f][k] = e;
      }
    }
  }
  finish_vertex_arrays(t, F);
}

namespace {

void finish_vertex_arrays(Topology& t, const Triangles& F) {
  const int num_vertices = t.num_vertices;
  t.vertex_boundary.assign(num_vertices, 0);
  for (int e = 0; e < t.num_edges; ++e)
    if (t.is_boundary_edge(e)) t.vertex_boundary[t.edge_vertices[e][0]] = t.vertex_boundary[t.edge_vertices[e][1]] = 1;

  t.vertex_faces = build_csr(num_vertices, [&](auto&& emit) {
    for (int f = 0; f < t.num_faces; ++f)
      for (int k = 0; k < 3; ++k) emit(F(f, k), f);
  });
  t.vertex_edges = build_csr(num_vertices, [&](auto&& emit) {
    for (int e = 0; e < t.num_edges; ++e) {
      emit(t.edge_vertices[e][0], e);
      emit(t.edge_vertices[e][1], e);
    }
  });
}

}  // namespace

std::vector<std::array<int, 2>> all_opposite_corners(const Topology& t) {
  std::vector<std::array<int, 2>> out(t.num_edges);
  for (int e = 0; e < t.num_edges; ++e) out[e] = t.opposite_corners(e);
  return out;
}

Csr build_vertex_stencils(const Topology& t, const Triangles& F) {
  return build_csr(t.num_vertices, [&](auto&& emit) {
    for (int v = 0; v < t.num_vertices; ++v) for_each_stencil_edge(t, F, v, [&](int e) { emit(v, e); });
  });
}

Csr build_edge_neighbors(const Topology& t) {
  return build_csr(t.num_edges, [&](auto&& emit) {
    for (int e = 0; e < t.num_edges; ++e)
      for (int v : t.edge_vertices[e])
        for (int n : t.vertex_edges.row(v))
          if (n != e) emit(e, n);
  });
}

std::vector<int> edges_sharper_than(const Topology& topo, const Positions& V, double min_angle) {
  const std::vector<double> phi = dihedral_angles(topo, V);
  std::vector<int> out;
  for (int e = 0; e < topo.num_edges; ++e)
    if (phi[e] > min_angle) out.push_back(e);
  return out;
}

}  // namespace mrfmesh
