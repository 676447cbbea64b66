// Blocks of a mesh with halos (blocks.h).
#include "block/blocks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

#include "mrfmesh/errors.h"

namespace mrfmesh::block {
namespace {

// How a check's message names a vertex or a face: by its global number when the check runs
// on a part in local numbers.
struct Names {
  std::span<const int> vertices, faces;
  std::string vertex(int v) const { return std::to_string(vertices.empty() ? v : vertices[v]); }
  std::string face(int f) const { return std::to_string(faces.empty() ? f : faces[f]); }
};

// "(a, b)". Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on
// "(" + std::string&& here.
std::string fmt_edge(const std::string& a, const std::string& b) {
  std::string edge = "(";
  edge.append(a).append(", ").append(b).append(")");
  return edge;
}

}  // namespace

Csr checked_vertex_faces(const Triangles& F, int num_vertices, std::span<const int> vertex_ids, std::span<const int> face_ids) {
  const Names name{vertex_ids, face_ids};
  for (int f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const auto bad = [num_vertices](int v) { return v < 0 || v >= num_vertices; };
    if (bad(a) || bad(b) || bad(c) || a == b || b == c || a == c)
      throw InputError("face " + name.face(f) + " has an invalid or repeated corner");
  }
  Csr vf = build_csr(num_vertices, [&](auto&& emit) {
    for (int f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) emit(F(f, k), f);
  });
  // Per vertex v, its edges to higher vertices u with the faces holding them and whether
  // each face runs v -> u: the checks build_topology makes, in its words.
  struct Side {
    int u, face;
    bool forward;
  };
  std::vector<Side> sides;
  for (int v = 0; v < num_vertices; ++v) {
    sides.clear();
    for (int f : vf.row(v))
      for (int k = 0; k < 3; ++k)
        if (F(f, k) == v) {
          if (const int next = F(f, (k + 1) % 3); next > v) sides.push_back({next, f, true});
          if (const int prev = F(f, (k + 2) % 3); prev > v) sides.push_back({prev, f, false});
        }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) { return x.u != y.u ? x.u < y.u : x.face < y.face; });
    for (size_t i = 0; i < sides.size();) {
      size_t j = i + 1;
      while (j < sides.size() && sides[j].u == sides[i].u) ++j;
      const std::string edge = fmt_edge(name.vertex(v), name.vertex(sides[i].u));
      if (j - i > 2) throw InputError("non-manifold edge " + edge + " is shared by " + std::to_string(j - i) + " faces");
      if (j - i == 2 && sides[i].forward == sides[i + 1].forward)
        throw InconsistentOrientation("faces " + name.face(sides[i].face) + " and " + name.face(sides[i + 1].face) +
                                      " have opposite orientations across edge " + edge);
      i = j;
    }
  }
  return vf;
}

void check_needs_no_repair(const Triangles& F, const Csr& vf, int num_vertices, std::span<const std::uint8_t> checked,
                           std::span<const int> vertex_ids, std::span<const int> face_ids) {
  const Names name{vertex_ids, face_ids};
  std::vector<std::array<int, 4>> keyed;  // sorted corners and the face
  std::vector<int> fan;                   // per face around v, its fan (union-find parent)
  for (int v = 0; v < num_vertices; ++v) {
    if (!checked.empty() && !checked[v]) continue;
    const std::span<const int> faces = vf.row(v);
    if (faces.empty()) throw InputError("vertex " + name.vertex(v) + " is used by no face");
    keyed.clear();
    for (int f : faces) {
      std::array<int, 4> k{F(f, 0), F(f, 1), F(f, 2), f};
      std::sort(k.begin(), k.begin() + 3);
      if (k[0] == v) keyed.push_back(k);
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 1; i < keyed.size(); ++i)
      if (std::equal(keyed[i].begin(), keyed[i].begin() + 3, keyed[i - 1].begin()))
        throw InputError("faces " + name.face(keyed[i - 1][3]) + " and " + name.face(keyed[i][3]) +
                         " use the same three vertices");
    // Two faces at v are in one fan when they share an edge at v (another corner).
    fan.resize(faces.size());
    std::iota(fan.begin(), fan.end(), 0);
    const auto root = [&](int i) {
      while (fan[i] != i) i = fan[i] = fan[fan[i]];
      return i;
    };
    for (size_t i = 0; i < faces.size(); ++i)
      for (size_t j = i + 1; j < faces.size(); ++j)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            if (const int u = F(faces[i], a); u != v && u == F(faces[j], b)) fan[root(static_cast<int>(i))] = root(static_cast<int>(j));
    int fans = 0;
    for (size_t i = 0; i < faces.size(); ++i) fans += root(static_cast<int>(i)) == static_cast<int>(i);
    if (fans > 1)
      throw InputError("vertex " + name.vertex(v) + " joins " + std::to_string(fans) +
                       " fans of faces that share no edge (a pinch point)");
  }
}

void sorted_neighbours(const Csr& vf, const Triangles& F, int v, std::vector<int>& out) {
  out.clear();
  for (int f : vf.row(v))
    for (int k = 0; k < 3; ++k)
      if (F(f, k) != v) out.push_back(F(f, k));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

Block extract_block(const Mesh& mesh, const Csr& vf, const std::vector<int>& owner, int b, int halo,
                    ExtractScratch& scratch) {
  const int n = mesh.num_vertices();
  std::vector<int>& local = scratch.local;
  if (static_cast<int>(local.size()) != n) local.assign(n, -1);
  Block out;
  out.id = b;
  // Rings around the block's own vertices: local[] = 0 marks a vertex as taken.
  std::vector<int>& ids = out.vertex_ids;
  for (int v = 0; v < n; ++v)
    if (owner[v] == b) {
      local[v] = 0;
      ids.push_back(v);
    }
  size_t ring_begin = 0;
  for (int ring = 0; ring < halo; ++ring) {
    const size_t ring_end = ids.size();
    for (size_t i = ring_begin; i < ring_end; ++i)
      for (int f : vf.row(ids[i]))
        for (int k = 0; k < 3; ++k)
          if (const int u = mesh.F(f, k); local[u] < 0) {
            local[u] = 0;
            ids.push_back(u);
          }
    ring_begin = ring_end;
  }
  std::sort(ids.begin(), ids.end());
  for (size_t i = 0; i < ids.size(); ++i) local[ids[i]] = static_cast<int>(i);
  // The faces among them, each found from its lowest corner.
  for (int v : ids)
    for (int f : vf.row(v)) {
      const int a = mesh.F(f, 0), c1 = mesh.F(f, 1), c2 = mesh.F(f, 2);
      if (std::min({a, c1, c2}) == v && local[a] >= 0 && local[c1] >= 0 && local[c2] >= 0) out.face_ids.push_back(f);
    }
  std::sort(out.face_ids.begin(), out.face_ids.end());
  out.mesh.V.resize(static_cast<Eigen::Index>(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) out.mesh.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(ids[i]);
  out.mesh.F.resize(static_cast<Eigen::Index>(out.face_ids.size()), 3);
  for (size_t i = 0; i < out.face_ids.size(); ++i)
    for (int k = 0; k < 3; ++k) out.mesh.F(static_cast<Eigen::Index>(i), k) = local[mesh.F(out.face_ids[i], k)];
  out.owned_vertices.resize(ids.size());
  out.vertex_blocks.resize(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    out.vertex_blocks[i] = owner[ids[i]];
    out.owned_vertices[i] = owner[ids[i]] == b;
  }
  for (int v : ids) local[v] = -1;

  out.t = build_topology(out.mesh.F, out.mesh.num_vertices());
  // Local order is global order, so the lowest local corner is the lowest global one.
  out.owned_faces.resize(out.face_ids.size());
  for (size_t f = 0; f < out.face_ids.size(); ++f) {
    const auto row = out.mesh.F.row(static_cast<Eigen::Index>(f));
    out.owned_faces[f] = out.owned_vertices[row.minCoeff()];
  }
  out.owned_edges.resize(static_cast<size_t>(out.t.num_edges));
  for (int e = 0; e < out.t.num_edges; ++e) {
    const auto [a, c] = out.t.edge_vertices[e];
    out.owned_edges[e] = out.owned_vertices[std::min(a, c)];
  }
  return out;
}

int halo_rings(const NormalMrfOptions& o) {
  // begin_round: line continuations (1). weigh_and_unfold: the unfold and the angles (2).
  // Each label update: line averages, isolated faces, the sweeps, the angles (n + 3).
  // Bias correction: label_updates * n sweeps of the residual. Each vertex iteration: the
  // untangling and the fit (2). The record's vertex normals (1), and one ring to spare.
  const int n = o.normal_iterations;
  return 1 + 2 + o.label_updates * (n + 3) + (o.bias_correction ? o.label_updates * n : 0) + 2 * o.vertex_iterations + 1 + 1;
}

}  // namespace mrfmesh::block
