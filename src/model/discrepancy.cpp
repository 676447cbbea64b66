// Discrepancy of a result along its normals (discrepancy.h).
#include "model/discrepancy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mrfmesh/geometry.h"
#include "util/exact_sum.h"

namespace mrfmesh::model {
// The area normal of each face once (each was computed three times, once per corner).
void face_area_normals(const Topology& t, const Triangles& F, PositionsView X, int threads, Eigen::Map<Positions> face) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    face.row(f) = triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))).transpose();
}

void face_area_normals(const Topology& t, const Triangles& F, PositionsView X, int threads, Positions& face) {
  face.resize(t.num_faces, 3);
  face_area_normals(t, F, X, threads, Eigen::Map<Positions>(face.data(), face.rows(), 3));
}

util::ExactSum normal_residual_sum(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                                   Positions& face_scratch, const Ownership& owned) {
  face_area_normals(t, F, X, threads, face_scratch);
  // Exact: the same for any thread count and any split of the mesh into blocks.
  return util::exact_sum_of(
      t.num_vertices,
      [&](long long i) {
        const int v = static_cast<int>(i);
        return owned.vertex(v) ? normal_residual_term(t, face_scratch, X, X0, v) : 0.0;
      },
      threads);
}

}  // namespace mrfmesh::model
