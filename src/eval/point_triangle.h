#pragma once
// Exact closest point from a point to a segment and to a triangle (thesis App. B needs
// d(v, S') = min over the triangles t of S' of d(v, t)).
//
// Internal to the library: distance.cpp runs it inside CGAL's AABB tree and the tests use
// it as the brute-force reference. Degenerate input is part of the contract: a zero-area
// triangle (collinear or coincident corners) is the segment or point it covers, and the
// result is always finite for finite input.

#include "mrfmesh/mesh.h"

namespace mrfmesh {

/// A closest point and its squared distance |p - point|^2 to the query point p.
struct ClosestPoint {
  Vec3 point;
  double squared_distance = 0;
};

/// Closest point of segment [a, b] to p; a when a == b.
ClosestPoint closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b);

/// \brief Closest point of the (filled) triangle abc to p, by the Voronoi regions of its
/// corners, edges and face (Ericson, Real-Time Collision Detection, 5.1.5).
/// A triangle whose largest corner angle has |sin| <= 1e-8 (collinear or coincident
/// corners, or so flat that its normal would be noise) is treated as its three edges: that
/// moves the answer by at most its height, <= 1e-8 times its longest edge. Just above the
/// threshold the normal comes from nearly opposite edges and carries about eps / sin of
/// error; measured worst case over both sides about 1e-9 (longest edge + distance). Other
/// triangles are exact to a few ulps.
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                       const Vec3& c);

/// Squared distance from p to triangle abc (see closest_point_on_triangle).
inline double point_triangle_squared_distance(const Vec3& p, const Vec3& a, const Vec3& b,
                                              const Vec3& c) {
  return closest_point_on_triangle(p, a, b, c).squared_distance;
}

}  // namespace mrfmesh
