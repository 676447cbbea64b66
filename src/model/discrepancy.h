#pragma once
// The discrepancy of a result (Morozov's principle, the data term's limit): how far the
// surface moved from the data along its normals. Noise of standard deviation sigma along the
// normal is removed by moving about sigma; a result that moved further removed shape too.
// The default (denoise.h) accepts the normal field only within this bound; the low-pass's risk
// (low_pass.h) counts the same move.

#include "mesh/ownership.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"
#include "util/exact_sum.h"

namespace mrfmesh::model {

/// The sum over the vertices `owned` reports of ((x_v - x0_v) . n_v)^2, with n_v the
/// area-weighted unit vertex normal of X (a vertex without one counts its whole move), in the
/// units of X, summed exactly: the same for any thread count, and the parts of a mesh split
/// into blocks add up to the whole mesh's (its RMS is the discrepancy). X, X0: #V by 3; F: the
/// faces t was built from. `face_scratch` (#F by 3, resized) holds the area normals of the
/// faces: the normal field passes its sweep scratch, which is free at the end of a round, so
/// no memory is added. X may be a view of the first three columns of a wider row-major array
/// (the low-pass keeps positions and probe side by side).
using PositionsView = Eigen::Ref<const Positions, 0, Eigen::OuterStride<>>;
util::ExactSum normal_residual_sum(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                                   Positions& face_scratch, const Ownership& owned);

/// The pieces of that sum, for a caller that needs more than the sum (the low-pass's standard
/// error): the area normal of every face of X into `face` (#F by 3, resized), and then vertex
/// v's term ((x_v - x0_v) . n_v)^2 (its whole move squared when it has no normal).
void face_area_normals(const Topology& t, const Triangles& F, PositionsView X, int threads, Positions& face);
/// The same into `face` as it is (#F by 3 rows of a buffer the caller lends, e.g. a solver's
/// scratch that is free at that moment).
void face_area_normals(const Topology& t, const Triangles& F, PositionsView X, int threads, Eigen::Map<Positions> face);

/// Vertex v's term from the faces' area normals `face` (face_area_normals: an array, or a map
/// of a lent buffer).
template <class FaceNormals>
[[gnu::always_inline]] inline double normal_residual_term(const Topology& t, const FaceNormals& face, PositionsView X,
                                                          PositionsView X0, int v) {
  Vec3 n = Vec3::Zero();
  for (int f : t.vertex_faces.row(v)) n += Vec3(face.row(f));
  const Vec3 d = Vec3(X.row(v)) - Vec3(X0.row(v));
  const double n2 = n.squaredNorm();
  const double along = d.dot(n);
  return n2 > 0 ? along * along / n2 : d.squaredNorm();
}

}  // namespace mrfmesh::model
