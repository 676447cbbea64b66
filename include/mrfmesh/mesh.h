#pragma once
// Plain mesh data shared by every module: positions and triangles.
//
// Both are row-major so that the three coordinates of a vertex (and the three
// corners of a face) are contiguous: a vertex stencil then touches one cache
// line per vertex, and numpy's default C order maps onto them without a copy.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace mrfmesh {

/// V: #V by 3 vertex positions.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// F: #F by 3 vertex indices (0-based) of each triangle, counter-clockwise seen from outside.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

using Vec3 = Eigen::Vector3d;

/// A triangle mesh: positions and triangles, nothing derived.
struct Mesh {
  Positions V;
  Triangles F;

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  Vec3 vertex(int v) const { return V.row(v).transpose(); }
};

}  // namespace mrfmesh
