#pragma once
// The discrepancy of a result (Morozov's principle, the data term's limit): how far the
// surface moved from the data along its normals. Noise of standard deviation sigma along the
// normal is removed by moving about sigma; a result that moved further removed shape too.
// The default (denoise.h) accepts a result only within this bound, the low-pass stops at it.

#include "mesh/ownership.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"
#include "util/exact_sum.h"

namespace mrfmesh::model {

/// RMS over the vertices of (x_v - x0_v) . n_v, with n_v the area-weighted unit vertex normal
/// of X (a vertex without one counts its whole move), in the units of X. X, X0: #V by 3;
/// F: the faces t was built from. Summed in vertex order: the same for any thread count.
/// `face_scratch` (#F by 3, resized) holds the area normals of the faces: the normal field
/// passes its sweep scratch, which is free at the end of a round, so no memory is added.
/// X may be a view of the first three columns of a wider row-major array (the low-pass keeps
/// positions and probe side by side).
using PositionsView = Eigen::Ref<const Positions, 0, Eigen::OuterStride<>>;
double normal_residual_rms(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                           Positions& face_scratch);

/// The sum of the squares behind normal_residual_rms over the vertices `owned` reports (a
/// part of a mesh split into blocks: the parts' sums add up to the whole mesh's).
util::ExactSum normal_residual_sum(const Topology& t, const Triangles& F, PositionsView X, PositionsView X0, int threads,
                                   Positions& face_scratch, const Ownership& owned);

}  // namespace mrfmesh::model
