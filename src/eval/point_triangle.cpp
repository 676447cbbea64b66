#include "eval/point_triangle.h"

#include <algorithm>

namespace mrfmesh {
namespace {

// |sin| of the corner angle below which a triangle is handled as its three edges. Near
// sqrt(machine epsilon) the two ways of being wrong balance: the edges miss the face by at
// most the height (<= sin * longest edge), the plane normal from a cross product is off by
// about eps / sin radians.
constexpr double kDegenerateSin = 1e-8;

ClosestPoint at(const Vec3& p, const Vec3& point) { return {point, (p - point).squaredNorm()}; }

ClosestPoint nearer(const ClosestPoint& x, const ClosestPoint& y) {
  return y.squared_distance < x.squared_distance ? y : x;
}

// A zero-area triangle is the union of its edges (two of them cover it when collinear,
// all three collapse to a point when coincident): the nearest of the three is exact.
ClosestPoint closest_on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return nearer(nearer(closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c)),
                closest_point_on_segment(p, c, a));
}

// Point a + t (b - a) with t = num / (num + rest), both >= 0 by the region test; the
// division is guarded since both may round to 0 on a very short edge.
Vec3 along(const Vec3& a, const Vec3& b, double num, double rest) {
  const double den = num + rest;
  const double t = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
  return a + t * (b - a);
}

// Ericson's Voronoi-region walk on a triangle whose corner a is not degenerate. The
// dot products d1..d6 place p against the corner regions; the edge regions need the
// sign of the barycentric numerators, taken here as n . (x cross y) (Binet-Cauchy
// identity, equal to Ericson's d1 d4 - d3 d2 etc.), which keeps the rounding error
// proportional to |n| instead of |ab| |ac| on thin triangles.
ClosestPoint voronoi_walk(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                          const Vec3& n) {
  const Vec3 ab = b - a, ac = c - a;

  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return at(p, a);  // corner a

  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return at(p, b);  // corner b

  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return at(p, c);  // corner c

  const double vc = n.dot(ap.cross(bp));
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return at(p, along(a, b, d1, -d3));  // edge ab

  const double vb = n.dot(cp.cross(ap));
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return at(p, along(a, c, d2, -d6));  // edge ac

  const double va = n.dot(bp.cross(cp));
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return at(p, along(b, c, d4 - d3, d5 - d6));

  // Face: the orthogonal projection onto the plane lies inside the triangle.
  return at(p, p - (n.dot(ap) / n.squaredNorm()) * n);
}

}  // namespace

ClosestPoint closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return at(p, a);  // coincident end points
  const double t = std::clamp(ab.dot(p - a) / len2, 0.0, 1.0);
  return at(p, a + t * ab);
}

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                       const Vec3& c) {
  // Relabel cyclically so that the first corner faces the longest edge: it has the largest
  // angle, so the normal taken there is accurate on needles (one short edge) and only
  // caps (an angle near pi) and truly flat triangles fall below kDegenerateSin.
  const double lab = (b - a).squaredNorm(), lbc = (c - b).squaredNorm(),
               lca = (a - c).squaredNorm();
  const Vec3* q0 = &a;
  const Vec3* q1 = &b;
  const Vec3* q2 = &c;
  if (lca >= lab && lca >= lbc) {  // longest edge ca: corner b faces it
    q0 = &b, q1 = &c, q2 = &a;
  } else if (lab >= lbc && lab >= lca) {  // longest edge ab: corner c
    q0 = &c, q1 = &a, q2 = &b;
  }
  const Vec3 e1 = *q1 - *q0, e2 = *q2 - *q0;
  const Vec3 n = e1.cross(e2);
  // |n| = |e1| |e2| |sin|; the comparison also catches e1 or e2 of length 0 (0 <= 0).
  const double bound = kDegenerateSin * kDegenerateSin * e1.squaredNorm() * e2.squaredNorm();
  if (!(n.squaredNorm() > bound)) return closest_on_edges(p, a, b, c);
  return voronoi_walk(p, *q0, *q1, *q2, n);
}

}  // namespace mrfmesh
