// Discrepancy of a result along its normals (discrepancy.h).
#include "model/discrepancy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mrfmesh/geometry.h"

namespace mrfmesh::model {

double normal_residual_rms(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                           Positions& face_scratch) {
  if (t.num_vertices == 0) return 0;
  // The area normal of each face once (each was computed three times, once per corner).
  Positions& face = face_scratch;
  face.resize(t.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    face.row(f) = triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))).transpose();
  // The vertices' terms in chunks, each computed in parallel and then added serially: the
  // order of summation the sum always had, with a buffer of kChunk terms instead of one
  // per vertex (8 bytes per vertex of the default's peak).
  constexpr int kChunk = 1 << 16;
  std::vector<double> term(static_cast<size_t>(std::min(t.num_vertices, kChunk)));
  double sum = 0;
  for (int begin = 0; begin < t.num_vertices; begin += kChunk) {
    const int size = std::min(kChunk, t.num_vertices - begin);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int i = 0; i < size; ++i) {
      const int v = begin + i;
      Vec3 n = Vec3::Zero();
      for (int f : t.vertex_faces.row(v)) n += Vec3(face.row(f));
      const Vec3 d = Vec3(X.row(v)) - Vec3(X0.row(v));
      const double len = n.norm();
      const double along = len > 0 ? d.dot(n / len) : 0;
      term[i] = len > 0 ? along * along : d.squaredNorm();
    }
    for (int i = 0; i < size; ++i) sum += term[i];
  }
  return std::sqrt(sum / t.num_vertices);
}

}  // namespace mrfmesh::model
