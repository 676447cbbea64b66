#pragma once
// Mesh distances of thesis Appendix B and the normal error.

#include <optional>

#include "mrfmesh/mesh.h"

namespace mrfmesh {

/// Vertex-to-surface distances from the vertices of one mesh to the surface of another.
struct OneSidedDistance {
  double hausdorff = 0;  ///< max over vertices v of d(v, S')
  double mean = 0;       ///< mean of d(v, S')
  double rms = 0;        ///< sqrt of the mean of d(v, S')^2
};

/// \brief Vertex-to-surface Hausdorff, mean and RMS distance, App. B: each vertex of `from`
/// to its closest point on the triangles of `to` (exact, AABB tree).
/// Every row of from.V counts. Zero-area faces of `to` count as the segment or point they
/// cover. All zeros when `from` has no vertices; throws InputError when `to` has no faces.
OneSidedDistance vertex_to_surface(const Mesh& from, const Mesh& to);

struct Comparison {
  OneSidedDistance result_to_reference;
  OneSidedDistance reference_to_result;
  OneSidedDistance symmetric;          ///< each value the max of the two directions (App. B)
  double reference_mean_edge = 0;      ///< l of the reference, the unit of the *_l values
  std::optional<double> normal_error_deg;  ///< when both share F: mean angle between face normals
  std::optional<int> flipped_faces;        ///< when both share F: faces turned by more than 90 degrees
};

/// \brief Compares a result with a reference mesh (distances both ways, normal error).
/// normal_error_deg is set when both have the same vertex count and identical F.
Comparison compare_meshes(const Mesh& reference, const Mesh& result);

/// Mean angle in degrees between corresponding face normals of two meshes with the same F.
/// A face of zero area in either mesh counts with angle 0 (it has no normal); 0 when F is
/// empty; throws InputError when V_a and V_b differ in size.
double mean_normal_error_deg(const Positions& V_a, const Positions& V_b, const Triangles& F);

/// Faces whose normal turned by more than 90 degrees between two meshes with the same F
/// (folded-over triangles); zero-area faces do not count.
int count_flipped_faces(const Positions& V_a, const Positions& V_b, const Triangles& F);

}  // namespace mrfmesh
