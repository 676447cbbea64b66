#pragma once
// Geometric quantities of a mesh: normals, dihedral angles, lengths.
// Degenerate input (zero-area faces, zero-length edges) never produces NaN: the
// conventions are stated per function.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

/// Radians per degree: options and messages are in degrees, the code works in radians.
inline constexpr double kDeg = std::numbers::pi / 180.0;

/// Unnormalised normal (v1-v0) x (v2-v0) of a triangle: twice its area times its unit normal.
inline Vec3 triangle_area_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).cross(c - a);
}

/// Unit normal of a triangle, or the zero vector when its area is zero (thesis 6.3.1):
/// a zero-area face has no direction, and zero says so without producing NaN.
inline Vec3 triangle_unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = triangle_area_normal(a, b, c);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

/// Angle in [0, pi] between two vectors, and 0 when either is the zero vector.
/// atan2(|a x b|, a.b) keeps full precision near 0 and pi, where acos(a.b) loses half the
/// digits, and needs no normalisation.
inline double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }


/// Corner angle at p of the triangle (p, q, r), in [0, pi]; 0 when degenerate.
inline double corner_angle(const Vec3& p, const Vec3& q, const Vec3& r) { return angle_between(q - p, r - p); }

/// N: #F by 3 unit face normals (zero rows for zero-area faces).
Positions face_normals(const Positions& V, const Triangles& F);

/// N: #V by 3 angle-weighted vertex normals n_v = sum_f phi_f n_f / |...| (thesis 6.7.1),
/// phi_f the corner angle of face f at v. Zero row when the sum vanishes.
Positions vertex_normals(const Positions& V, const Triangles& F);

/// Dihedral angle phi_e in [0, pi] of every edge (0 = flat; 0 on boundary edges and
/// next to a zero-area face), thesis 6.3.1.
std::vector<double> dihedral_angles(const Topology& topo, const Positions& V);

/// The same for edge e alone.
double edge_dihedral_angle(const Topology& topo, const Positions& V, int e);

/// Length of every edge.
std::vector<double> edge_lengths(const Topology& topo, const Positions& V);

/// Mean edge length l, the unit of every length parameter (docs/thesis-notes.md, conventions).
double mean_edge_length(const Topology& topo, const Positions& V);

/// Mean edge length of a mesh without a prebuilt topology (each undirected edge once).
double mean_edge_length(const Mesh& mesh);

}  // namespace mrfmesh
