#pragma once
// Geometric quantities of a mesh: normals, dihedral angles, lengths.
// Degenerate input (zero-area faces, zero-length edges) never produces NaN: the
// conventions are stated per function.

#include <cmath>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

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

/// Length of every edge.
std::vector<double> edge_lengths(const Topology& topo, const Positions& V);

/// Mean edge length l, the unit of every length parameter (DESIGN.md section 3).
double mean_edge_length(const Topology& topo, const Positions& V);

/// Mean edge length of a mesh without a prebuilt topology (each undirected edge once).
double mean_edge_length(const Mesh& mesh);

}  // namespace mrfmesh

namespace mrfmesh {

/// Dihedral angle of the 4-clique of thesis Fig. 6.3: edge (v2, v3) between faces
/// (v1, v2, v3) and (v2, v4, v3); phi = angle between n123 and n243, in [0, pi].
/// The one place this equation lives: the samplers call it too.
inline double dihedral_angle(const Vec3& v1, const Vec3& v2, const Vec3& v3, const Vec3& v4) {
  return angle_between(triangle_area_normal(v1, v2, v3), triangle_area_normal(v2, v4, v3));
}

}  // namespace mrfmesh
