#pragma once
// The data term of the vertex process (thesis 6.5): how far a vertex has moved from its
// observed position, weighted by alpha.

#include "mrfmesh/mesh.h"

namespace mrfmesh::model {

/// Likelihood potential of one vertex, alpha |v0 - v|^2 (thesis 6.5): the negative log of a
/// Gaussian noise model up to a constant, alpha = 1 / (2 sigma^2) on the mesh scaled to l = 1.
inline double likelihood(double alpha, const Vec3& v0, const Vec3& v) { return alpha * (v0 - v).squaredNorm(); }

}  // namespace mrfmesh::model
