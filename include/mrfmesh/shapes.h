#pragma once
// The thesis's synthetic test models, each with its known ridge edges (ground truth).

#include <array>
#include <string>
#include <vector>

#include "mrfmesh/mesh.h"

namespace mrfmesh {

/// A test model and its ground-truth ridges: ridge edge k joins ridge_edges[k] (lo < hi)
/// and lies on ridge line ridge_line[k], whose designed dihedral angle is line_angle_deg.
struct Shape {
  Mesh mesh;
  std::vector<std::array<int, 2>> ridge_edges;
  std::vector<int> ridge_line;
  std::vector<double> line_angle_deg;
};

/// The n x n x n cube of thesis Fig. 7.1 (edge length n, unit grid, centred at the origin):
/// 6n^2+2 vertices, 12n^2 faces; its 12n edges along the cube's 12 edges are 90-degree ridges.
Shape make_cube(int n = 10);

/// The ridge model of Figs. 7.13/7.14: two planar strips of `half_width` unit cells each,
/// `length` cells long, meeting in a straight ridge of dihedral angle `angle_deg`.
Shape make_ridge(double angle_deg = 60.0, int half_width = 4, int length = 8);

/// The "edgy" model of Fig. 11.8: a folded strip (a staircase profile extruded along y)
/// with nine ridges of 68, 73, ..., 108 degrees, alternately convex and concave.
Shape make_edgy();

/// The model of Fig. 9.3: on a flat grid, a straight ridge of `straight_deg` and a zigzag
/// ridge (turning 90 degrees at every vertex) of `zigzag_deg`, sharper than the straight one.
Shape make_zigzag(double straight_deg = 55.0, double zigzag_deg = 65.0);

/// A smooth closed surface without ridges: the unit icosahedron subdivided `levels` times
/// (10 * 4^levels + 2 vertices), projected onto the sphere of radius `radius`.
Shape make_sphere(int levels = 4, double radius = 10.0);

/// Shape by name: "cube", "ridge", "edgy", "zigzag", "sphere". Throws UsageError for another name.
Shape make_shape(const std::string& name, int n = 10, double angle_deg = 60.0);

}  // namespace mrfmesh
