#pragma once
// The crease test of the smooth model (denoise.h): an edge is a ridge when its dihedral
// angle is larger than the measured noise can explain. Vertex noise of sigma along the normal
// tilts a face by about delta_k / h_k per corner k (h_k its altitude over the opposite edge),
// so the angle of a face has spread sigma sqrt(sum_k 1 / h_k^2), and the dihedral angle of two
// faces sqrt of the sum of both (the shared corners' correlation neglected). Long thin
// triangles have a large spread: their angles are mostly noise and are rarely called ridges.

#include <cmath>

#include "mrfmesh/geometry.h"

namespace mrfmesh::model {

/// sum_k 1 / h_k^2 of the triangle (a, b, c): the squared angular spread of its normal per
/// unit of vertex noise along the normal. Infinity for a zero-area triangle.
inline double tilt_variance_factor(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double twice_area = (b - a).cross(c - a).norm();
  if (!(twice_area > 0)) return INFINITY;
  // h_k = 2A / |opposite edge|, so 1 / h_k^2 = |opposite edge|^2 / (2A)^2.
  return ((b - c).squaredNorm() + (c - a).squaredNorm() + (a - b).squaredNorm()) / (twice_area * twice_area);
}

/// Whether a dihedral angle phi is a crease at level z: phi > z sigma sqrt(t1 + t2), t1 and t2
/// the tilt_variance_factor of the two faces, sigma the noise in the units of the positions.
inline bool is_significant_crease(double phi, double sigma, double t1, double t2, double z) {
  return phi > z * sigma * std::sqrt(t1 + t2);
}

}  // namespace mrfmesh::model
