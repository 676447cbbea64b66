// Discrepancy of a result along its normals (discrepancy.h).
#include "model/discrepancy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mrfmesh/geometry.h"
#include "util/exact_sum.h"

namespace mrfmesh::model {

double normal_residual_rms(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                           Positions& face_scratch) {
  if (t.num_vertices == 0) return 0;
  return std::sqrt(normal_residual_sum(t, F, X, X0, threads, face_scratch, {}).value() / t.num_vertices);
}

util::ExactSum normal_residual_sum(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                                   Positions& face_scratch, const Ownership& owned) {
  // The area normal of each face once (each was computed three times, once per corner).
  Positions& face = face_scratch;
  face.resize(t.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    face.row(f) = triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))).transpose();
  // Summed exactly (util::exact_sum): the same bits for any thread count and any split of
  // the mesh into blocks, without an array of one term per vertex.
  return util::exact_sum_of(
      t.num_vertices,
      [&](long long i) {
        const int v = static_cast<int>(i);
        if (!owned.vertex(v)) return 0.0;
        Vec3 n = Vec3::Zero();
        for (int f : t.vertex_faces.row(v)) n += Vec3(face.row(f));
        const Vec3 d = Vec3(X.row(v)) - Vec3(X0.row(v));
        const double len = n.norm();
        const double along = len > 0 ? d.dot(n / len) : 0;
        return len > 0 ? along * along : d.squaredNorm();
      },
      threads);
}

}  // namespace mrfmesh::model
