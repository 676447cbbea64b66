// Vertex-to-surface distances of thesis App. B, with CGAL's AABB tree for the search.
//
// CGAL is included here and nowhere else: it is slow to compile and a private detail.
//
// Why the tree does not use CGAL's own point-triangle projection: in CGAL 5.5 the
// projection onto a zero-area triangle (Kernel Construct_projected_point_3) picks the
// segment it stands for by the largest *signed* coordinate difference, so for collinear
// corners it can pick a sub-segment and return a point that is too far: triangle
// (0,0,0) (-2,0,0) (-1,0,0), query (-0.5,1,0) gives squared distance 1.25 instead of 1.
// Such faces do occur (results of smoothing, STL input). The traits below keep CGAL's
// tree, boxes and pruning and only swap that projection for closest_point_on_triangle,
// which treats flat triangles as their edges. It also makes the tree's answer identical
// to a brute-force loop over the same function, which is what the tests check.

#include "mrfmesh/distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "eval/point_triangle.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"

namespace mrfmesh {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;

Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }
Point to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// AABB traits that project with closest_point_on_triangle (see the file comment).
/// AABB_tree only reaches the projection through closest_point_object(), so hiding the
/// base class's member is enough.
struct ExactProjectionTraits : CGAL::AABB_traits<Kernel, Primitive> {
  struct Closest_point {
    /// The closer of `bound` (best so far) and the closest point of the primitive;
    /// `bound` on a tie, as CGAL's version does, so the tree stops updating.
    Point operator()(const Point& query, const Primitive& primitive, const Point& bound) const {
      const Triangle& t = primitive.datum();
      const Vec3 q = to_vec(query);
      const ClosestPoint c = closest_point_on_triangle(q, to_vec(t[0]), to_vec(t[1]), to_vec(t[2]));
      return c.squared_distance < (q - to_vec(bound)).squaredNorm() ? to_point(c.point) : bound;
    }
  };
  Closest_point closest_point_object() const { return {}; }
};

using Tree = CGAL::AABB_tree<ExactProjectionTraits>;

std::vector<Triangle> cgal_triangles(const Mesh& mesh) {
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    triangles.emplace_back(to_point(mesh.vertex(mesh.F(f, 0))), to_point(mesh.vertex(mesh.F(f, 1))),
                           to_point(mesh.vertex(mesh.F(f, 2))));
  }
  return triangles;
}

OneSidedDistance max_of(const OneSidedDistance& x, const OneSidedDistance& y) {
  return {std::max(x.hausdorff, y.hausdorff), std::max(x.mean, y.mean), std::max(x.rms, y.rms)};
}

/// Same connectivity: then face f of one mesh corresponds to face f of the other.
bool same_connectivity(const Mesh& a, const Mesh& b) {
  return a.num_vertices() == b.num_vertices() && a.F.rows() == b.F.rows() && a.F == b.F;
}

}  // namespace

OneSidedDistance vertex_to_surface(const Mesh& from, const Mesh& to) {
  const int n = from.num_vertices();
  if (n == 0) return {};
  if (to.num_faces() == 0) {
    throw InputError("vertex-to-surface distance: the target mesh has no faces");
  }

  // One tree per target surface; the KD-tree on the primitives' reference points gives
  // each query a nearby first candidate, which shrinks the search sphere at once.
  const std::vector<Triangle> triangles = cgal_triangles(to);  // the tree points into it
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();

  // thesis App. B: d(v, S') for every vertex v, then max, mean and root mean square.
  double max_d = 0, sum_d = 0, sum_d2 = 0;
  for (int v = 0; v < n; ++v) {
    const Vec3 p = from.vertex(v);
    // The squared distance is taken from the closest point here rather than by
    // tree.squared_distance so that it is bit-identical to closest_point_on_triangle's.
    const double d2 = (p - to_vec(tree.closest_point(to_point(p)))).squaredNorm();
    const double d = std::sqrt(d2);
    max_d = std::max(max_d, d);
    sum_d += d;
    sum_d2 += d2;
  }
  return {max_d, sum_d / n, std::sqrt(sum_d2 / n)};
}

Comparison compare_meshes(const Mesh& reference, const Mesh& result) {
  Comparison c;
  c.result_to_reference = vertex_to_surface(result, reference);
  c.reference_to_result = vertex_to_surface(reference, result);
  // thesis App. B: the symmetric distance takes the worse direction, value by value.
  c.symmetric = max_of(c.result_to_reference, c.reference_to_result);
  c.reference_mean_edge = mean_edge_length(reference);
  if (same_connectivity(reference, result)) {
    c.normal_error_deg = mean_normal_error_deg(reference.V, result.V, reference.F);
    c.flipped_faces = count_flipped_faces(reference.V, result.V, reference.F);
  }
  return c;
}

}  // namespace mrfmesh
