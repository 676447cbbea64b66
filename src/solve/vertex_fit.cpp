// The vertex step of the piecewise-flat model (vertex_fit.h).
#include "solve/vertex_fit.h"

#include <cmath>

#include "mrfmesh/geometry.h"

namespace mrfmesh::vertex_fit {

void fit_vertices(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                  const Positions& V0, double alpha, int threads, Positions& V, Eigen::Map<Positions> next, Positions& centroid) {
  centroid.resize(F.rows(), 3);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    centroid.row(f) = ((Vec3(V.row(F(f, 0))) + Vec3(V.row(F(f, 1))) + Vec3(V.row(F(f, 2)))) / 3.0).transpose();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < t.num_vertices; ++v) {
    const auto faces = t.vertex_faces.row(v);
    if (!movable[v] || faces.empty()) {
      next.row(v) = V.row(v);
      continue;
    }
    Vec3 d = Vec3::Zero();
    const Vec3 p = V.row(v);
    for (int f : faces) {
      const Vec3 c = centroid.row(f);
      const Vec3 n = N.row(f);
      d += n * n.dot(c - p);
    }
    // With the likelihood of thesis 6.5: a gradient step on alpha |v0 - v|^2 as well.
    next.row(v) = (p + d / static_cast<double>(faces.size()) + alpha * (Vec3(V0.row(v)) - p)).transpose();
  }
  V = next;
}

int untangle_folds(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                   int threads, Positions& V, std::vector<std::uint8_t>& folded, std::vector<std::uint8_t>& face_folded,
                   Eigen::Map<Positions> before) {
  face_folded.resize(t.num_faces);
  int faces = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : faces)
  for (int f = 0; f < t.num_faces; ++f) {
    const Vec3 g = triangle_area_normal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
    face_folded[f] = g.dot(Vec3(N.row(f))) < 0;
    faces += face_folded[f];
  }
  folded.assign(t.num_vertices, 0);
  if (faces == 0) return 0;
  for (int f = 0; f < t.num_faces; ++f)
    if (face_folded[f])
      for (int k = 0; k < 3; ++k) folded[F(f, k)] = 1;
  before = V;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < t.num_vertices; ++v) {
    if (!folded[v] || !movable[v]) continue;
    Vec3 c = Vec3::Zero();
    for (int e : t.vertex_edges.row(v)) {
      const auto [a, b] = t.edge_vertices[e];
      c += Vec3(before.row(a == v ? b : a));
    }
    // Only the tangential part of the step: the offset along the surface normal is the
    // fit's business, and moving it here would pull the vertex off the target planes.
    Vec3 nv = Vec3::Zero();
    for (int f : t.vertex_faces.row(v)) nv += Vec3(N.row(f));
    const Vec3 p = before.row(v);
    Vec3 step = c / static_cast<double>(t.vertex_edges.row_size(v)) - p;
    if (nv.norm() > 0) step -= nv.normalized() * nv.normalized().dot(step);
    V.row(v) = (p + step).transpose();
  }
  return faces;
}

void clamp_moves(const Positions& V0, double radius, int threads, Positions& V) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Vec3 d = Vec3(V.row(v)) - Vec3(V0.row(v));
    const double len = d.norm();
    if (len > radius) V.row(v) = (Vec3(V0.row(v)) + d * (radius / len)).transpose();
  }
}

}  // namespace mrfmesh::vertex_fit
