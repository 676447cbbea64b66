// Normal error: mean angle between corresponding face normals of two meshes with the same
// triangles, the orientation measure that complements the App. B distances (a smoothed
// mesh can be close in position and still have rippled normals).

#include <numbers>

#include "mrfmesh/distance.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"

namespace mrfmesh {
namespace {

Vec3 unit_normal(const Positions& V, const Triangles& F, Eigen::Index f) {
  return triangle_unit_normal(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                              V.row(F(f, 2)).transpose());
}

}  // namespace

double mean_normal_error_deg(const Positions& V_a, const Positions& V_b, const Triangles& F) {
  if (V_a.rows() != V_b.rows()) {
    throw InputError("normal error: the meshes have different vertex counts");
  }
  if (F.rows() == 0) return 0;

  // Every face counts in the mean, a zero-area face with angle 0: triangle_unit_normal
  // gives it the zero vector and angle_between of a zero vector is 0.
  double sum_rad = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    sum_rad += angle_between(unit_normal(V_a, F, f), unit_normal(V_b, F, f));
  }
  return sum_rad / static_cast<double>(F.rows()) * (180.0 / std::numbers::pi);
}

int count_flipped_faces(const Positions& V_a, const Positions& V_b, const Triangles& F) {
  if (V_a.rows() != V_b.rows()) throw InputError("flipped faces: the meshes have different vertex counts");
  int flipped = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) flipped += unit_normal(V_a, F, f).dot(unit_normal(V_b, F, f)) < 0;
  return flipped;
}

}  // namespace mrfmesh
