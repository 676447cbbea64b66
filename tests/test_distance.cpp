// Distances of thesis App. B (vertex-to-surface Hausdorff, mean, RMS), compare_meshes and
// the normal error; the point-triangle kernel underneath them.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "eval/point_triangle.h"
#include "mrfmesh/distance.h"
#include "mrfmesh/errors.h"

namespace mrfmesh {
namespace {

// ---------------------------------------------------------------------------------------
// Helpers

/// Closed cube [-h, h]^3, each face an n x n grid of squares split into two triangles,
/// counter-clockwise seen from outside: 6 n^2 + 2 vertices, 12 n^2 faces. The surface is
/// exactly the boundary of the box, so distances to it have closed forms.
Mesh subdivided_cube(int n, double h) {
  std::map<std::array<int, 3>, int> index;  // integer grid coordinates -> vertex
  std::vector<Vec3> points;
  auto vertex = [&](std::array<int, 3> k) {
    auto [it, inserted] = index.try_emplace(k, static_cast<int>(points.size()));
    if (inserted) points.emplace_back(-h + 2 * h * k[0] / n, -h + 2 * h * k[1] / n, -h + 2 * h * k[2] / n);
    return it->second;
  };
  std::vector<std::array<int, 3>> faces;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;  // e_u x e_w = e_axis
    for (int side : {0, n}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto at = [&](int di, int dj) {
            std::array<int, 3> k{};
            k[axis] = side, k[u] = i + di, k[w] = j + dj;
            return vertex(k);
          };
          const int q00 = at(0, 0), q10 = at(1, 0), q11 = at(1, 1), q01 = at(0, 1);
          if (side == n) {  // outward normal +e_axis: (u, w) order is counter-clockwise
            faces.push_back({q00, q10, q11});
            faces.push_back({q00, q11, q01});
          } else {
            faces.push_back({q00, q11, q10});
            faces.push_back({q00, q01, q11});
          }
        }
      }
    }
  }
  Mesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) mesh.V.row(v) = points[v].transpose();
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) mesh.F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return mesh;
}

Mesh point_cloud(const std::vector<Vec3>& points) {
  Mesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) mesh.V.row(v) = points[v].transpose();
  mesh.F.resize(0, 3);
  return mesh;
}

/// Independent reference for the point-triangle distance, in long double and by another
/// method than the Voronoi walk: the plane projection when it falls inside the triangle
/// (signed sub-areas), and always the nearest of the three edges.
using LVec = Eigen::Matrix<long double, 3, 1>;

long double segment_sq(const LVec& p, const LVec& a, const LVec& b) {
  const LVec ab = b - a;
  const long double len2 = ab.squaredNorm();
  const long double t = len2 > 0 ? std::clamp(ab.dot(p - a) / len2, 0.0L, 1.0L) : 0.0L;
  return (p - (a + t * ab)).squaredNorm();
}

double reference_sq_distance(const Vec3& p64, const Vec3& a64, const Vec3& b64, const Vec3& c64) {
  const LVec p = p64.cast<long double>(), a = a64.cast<long double>(),
             b = b64.cast<long double>(), c = c64.cast<long double>();
  long double best = std::min({segment_sq(p, a, b), segment_sq(p, b, c), segment_sq(p, c, a)});
  const LVec n = (b - a).cross(c - a);
  const long double n2 = n.squaredNorm();
  if (n2 > 0) {
    const LVec q = p - (n.dot(p - a) / n2) * n;
    const bool inside = n.dot((b - q).cross(c - q)) >= 0 && n.dot((c - q).cross(a - q)) >= 0 &&
                        n.dot((a - q).cross(b - q)) >= 0;
    if (inside) best = std::min(best, (p - q).squaredNorm());
  }
  return static_cast<double>(best);
}

double brute_force_distance(const Vec3& p, const Mesh& to) {
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < to.num_faces(); ++f) {
    best = std::min(best, point_triangle_squared_distance(p, to.vertex(to.F(f, 0)),
                                                          to.vertex(to.F(f, 1)),
                                                          to.vertex(to.F(f, 2))));
  }
  return std::sqrt(best);
}

/// d(p, S) through the public API: a one-vertex mesh has Hausdorff distance d(p, S).
double tree_distance(const Vec3& p, const Mesh& to) {
  return vertex_to_surface(point_cloud({p}), to).hausdorff;
}

void expect_distances(const OneSidedDistance& got, double hausdorff, double mean, double rms,
                      double tol = 1e-14) {
  EXPECT_NEAR(got.hausdorff, hausdorff, tol);
  EXPECT_NEAR(got.mean, mean, tol);
  EXPECT_NEAR(got.rms, rms, tol);
}

// ---------------------------------------------------------------------------------------
// Point to triangle

struct RegionCase {
  const char* region;
  Vec3 p;
  Vec3 closest;
  double squared_distance;
};

TEST(PointTriangle, EveryVoronoiRegion) {
  // Right triangle in z = 0 with legs 2 on the axes; hypotenuse bc on x + y = 2.
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  const std::vector<RegionCase> cases = {
      {"face", {0.5, 0.5, 3}, {0.5, 0.5, 0}, 9},
      {"face, on the triangle", {0.5, 0.5, 0}, {0.5, 0.5, 0}, 0},
      {"edge ab", {1, -1, 1}, {1, 0, 0}, 1 + 1},
      {"edge ac", {-1, 1, -2}, {0, 1, 0}, 1 + 4},
      {"edge bc", {2, 2, 1}, {1, 1, 0}, 1 + 1 + 1},  // foot of (2,2) on x+y=2 is (1,1)
      {"corner a", {-1, -2, 1}, {0, 0, 0}, 1 + 4 + 1},
      // (p-b).(a-b) = -2 <= 0 and (p-b).(c-b) = -4 <= 0: the corner region of b.
      {"corner b", {3, -1, 0}, {2, 0, 0}, 1 + 1},
      // (p-c).(a-c) = -2 <= 0 and (p-c).(b-c) = -4 <= 0: the corner region of c.
      {"corner c", {-1, 3, 2}, {0, 2, 0}, 1 + 1 + 4},
  };
  for (const RegionCase& k : cases) {
    SCOPED_TRACE(k.region);
    // The labelling of the corners must not matter (the code relabels internally).
    for (const auto& [x, y, z] : {std::array{a, b, c}, std::array{b, c, a}, std::array{c, a, b},
                                  std::array{a, c, b}}) {
      const ClosestPoint r = closest_point_on_triangle(k.p, x, y, z);
      EXPECT_NEAR(r.squared_distance, k.squared_distance, 1e-14);
      EXPECT_NEAR((r.point - k.closest).norm(), 0, 1e-14);
    }
  }
}

TEST(PointTriangle, ObtuseTriangleEdgeRegions) {
  // Angle at c near 152 deg: the edge regions of ca and cb meet above c at a wedge.
  const Vec3 a(0, 0, 0), b(4, 0, 0), c(2, 0.5, 0);
  // Above edge ac (direction (4,1)/sqrt 17), foot of (1, 2) at t = (1*2 + 2*0.5)/4.25.
  const Vec3 p(1, 2, 0);
  const double t = 3.0 / 4.25;
  const Vec3 foot = a + t * (c - a);
  EXPECT_NEAR(point_triangle_squared_distance(p, a, b, c), (p - foot).squaredNorm(), 1e-14);
  // Straight above c, both edges slope away from it: c itself is closest.
  EXPECT_NEAR(point_triangle_squared_distance(Vec3(2, 3, 0), a, b, c), 2.5 * 2.5, 1e-14);
}

TEST(PointTriangle, CollinearCornersAreTheirSegment) {
  // c lies between a and b: the triangle is the segment [-2, 0] on the x axis. (CGAL 5.5's
  // own projection returns (-1,0,0) for the first query, squared distance 1.25.)
  const Vec3 a(0, 0, 0), b(-2, 0, 0), c(-1, 0, 0);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(-0.5, 1, 0), a, b, c), 1.0);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(1, 0, 0), a, b, c), 1.0);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(-3, 0, 2), a, b, c), 1.0 + 4.0);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(-1.5, 0, 0), a, b, c), 0.0);
  // Collinear off the axes, corners in every order.
  const Vec3 d(1, 1, 1), e(3, 3, 3), f(2, 2, 2);
  const Vec3 p = Vec3(2.5, 2.5, 2.5) + Vec3(1, -1, 0);  // foot (2.5,2.5,2.5), distance sqrt 2
  for (const auto& [x, y, z] : {std::array{d, e, f}, std::array{e, f, d}, std::array{f, d, e}}) {
    EXPECT_NEAR(point_triangle_squared_distance(p, x, y, z), 2.0, 1e-14);
  }
}

TEST(PointTriangle, CoincidentCornersAreTheirPoint) {
  const Vec3 a(1, 2, 3);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(1, 2, 5), a, a, a), 4.0);
  const ClosestPoint r = closest_point_on_triangle(Vec3(0, 0, 0), a, a, a);
  EXPECT_EQ(r.point, a);
  // Two corners equal: the segment between the two distinct ones.
  const Vec3 o(0, 0, 0), top(0, 0, 2);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(1, 0, 1), o, o, top), 1.0);
  EXPECT_EQ(point_triangle_squared_distance(Vec3(1, 0, 1), o, top, o), 1.0);
}

TEST(PointTriangle, NearlyFlatTriangleIsFinite) {
  // Height 1e-12 on a base of 2 (below the 1e-8 threshold: handled as edges) and 1e-6
  // (above it: the Voronoi walk). The point above the middle is at 1 from both.
  for (double height : {1e-12, 1e-6}) {
    const Vec3 a(0, 0, 0), b(2, 0, 0), c(1, height, 0);
    const double d2 = point_triangle_squared_distance(Vec3(1, 0, 1), a, b, c);
    EXPECT_TRUE(std::isfinite(d2));
    EXPECT_NEAR(d2, 1.0, 1e-12);
  }
}

TEST(PointTriangle, MatchesIndependentReferenceOnRandomTriangles) {
  std::mt19937_64 rng(20070101);
  std::uniform_real_distribution<double> coord(-1, 1), far(-3, 3);
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 a(coord(rng), coord(rng), coord(rng)), b(coord(rng), coord(rng), coord(rng));
    Vec3 c(coord(rng), coord(rng), coord(rng));
    if (trial % 4 == 1) c = a + 0.37 * (b - a) + 1e-7 * c;  // thin cap
    if (trial % 4 == 2) c = b + 1e-6 * c;                   // needle
    const Vec3 p(far(rng), far(rng), far(rng));
    const ClosestPoint r = closest_point_on_triangle(p, a, b, c);
    const double ref = reference_sq_distance(p, a, b, c);
    ASSERT_NEAR(r.squared_distance, ref, 1e-12 * std::max(1.0, ref)) << "trial " << trial;
    ASSERT_EQ(r.squared_distance, (p - r.point).squaredNorm());
  }
}

// ---------------------------------------------------------------------------------------
// Vertex to surface (App. B), analytic cases on the cube

TEST(VertexToSurface, CubeHelperIsClosed) {
  const Mesh cube = subdivided_cube(2, 1.0);
  EXPECT_EQ(cube.num_vertices(), 6 * 4 + 2);
  EXPECT_EQ(cube.num_faces(), 12 * 4);
}

TEST(VertexToSurface, IdenticalMeshesAreAtZero) {
  const Mesh cube = subdivided_cube(3, 0.7);
  expect_distances(vertex_to_surface(cube, cube), 0, 0, 0, 0);
  const Comparison c = compare_meshes(cube, cube);
  expect_distances(c.symmetric, 0, 0, 0, 0);
  ASSERT_TRUE(c.normal_error_deg.has_value());
  EXPECT_EQ(*c.normal_error_deg, 0.0);
}

TEST(VertexToSurface, TranslatedCube) {
  // Cube [-1,1]^3 with n = 2 (26 vertices, grid step 1) moved by (d,0,0), d = 0.25 < step.
  //  - the 9 vertices of face x = +1 leave the box along +x: distance d to that face;
  //  - the centre (-1,0,0) of face x = -1 moves inside to (-0.75,0,0): its nearest face is
  //    x = -1 at d (the others are at >= 1);
  //  - every other vertex has x + d <= 1 and stays in the plane of its face y or z = +-1,
  //    inside it: distance 0.
  // So 10 of 26 vertices at d: Hausdorff d, mean 10 d / 26 = 5 d / 13, RMS d sqrt(5/13).
  // The original seen from the moved cube is the same picture mirrored (move by -d).
  const double d = 0.25;
  const Mesh cube = subdivided_cube(2, 1.0);
  Mesh moved = cube;
  moved.V.col(0).array() += d;

  const double mean = 5 * d / 13, rms = d * std::sqrt(5.0 / 13);
  expect_distances(vertex_to_surface(moved, cube), d, mean, rms);
  expect_distances(vertex_to_surface(cube, moved), d, mean, rms);

  const Comparison c = compare_meshes(cube, moved);
  expect_distances(c.result_to_reference, d, mean, rms);
  expect_distances(c.reference_to_result, d, mean, rms);
  expect_distances(c.symmetric, d, mean, rms);
  // 72 edges: 48 grid edges of length 1 and 24 diagonals of length sqrt 2.
  EXPECT_NEAR(c.reference_mean_edge, (48 + 24 * std::numbers::sqrt2) / 72, 1e-14);
  // A translation turns no normal.
  ASSERT_TRUE(c.normal_error_deg.has_value());
  EXPECT_NEAR(*c.normal_error_deg, 0.0, 1e-12);
}

TEST(VertexToSurface, ScaledCubeAndSymmetricIsThePerValueMax) {
  // Cube of half side h = 1, n = 2, scaled by s = 1.5 about its centre; k = (s-1) h = 0.5.
  // Scaled -> original: every scaled vertex is outside the box [-1,1]^3, at distance
  // sqrt(sum over axes of max(|x_i| - 1, 0)^2), i.e. k per coordinate at +-s:
  //   6 face centres (s,0,0)...: k;  12 edge midpoints (s,s,0)...: sqrt2 k;
  //   8 corners (s,s,s)...: sqrt3 k.
  //   Hausdorff sqrt3 k, mean k (6 + 12 sqrt2 + 8 sqrt3) / 26, RMS k sqrt((6+24+24)/26).
  // Original -> scaled: each original vertex has a coordinate +-1 and lies inside the box
  // [-1.5,1.5]^3 at distance 1.5 - 1 = k from its nearest face: all three values k.
  const double s = 1.5, k = 0.5;
  const Mesh cube = subdivided_cube(2, 1.0);
  Mesh scaled = cube;
  scaled.V *= s;

  const double sqrt3 = std::numbers::sqrt3, sqrt2 = std::numbers::sqrt2;
  const double out_h = sqrt3 * k, out_mean = k * (6 + 12 * sqrt2 + 8 * sqrt3) / 26,
               out_rms = k * std::sqrt(54.0 / 26);
  const Comparison c = compare_meshes(cube, scaled);
  expect_distances(c.result_to_reference, out_h, out_mean, out_rms);
  expect_distances(c.reference_to_result, k, k, k);
  // Each value from the larger direction (all three from scaled -> original here, since
  // (6 + 12 sqrt2 + 8 sqrt3) / 26 = 1.417 > 1 and sqrt(54/26) = 1.441 > 1).
  expect_distances(c.symmetric, out_h, out_mean, out_rms);
  ASSERT_TRUE(c.normal_error_deg.has_value());
  EXPECT_NEAR(*c.normal_error_deg, 0.0, 1e-12);
}

TEST(VertexToSurface, SymmetricTakesEachValueFromItsOwnDirection) {
  // Reference A: the n = 2 cube [-1,1]^3. Result B: A scaled by 0.1 (inside, k = 0.9 from
  // A's faces) plus one far triangle (5,0,0) (6,0,0) (5,1,0), 29 vertices.
  //  A -> B: as in the scaled cube, but the box is now inside: A's vertices are outside the
  //    box [-0.1,0.1]^3 by k per coordinate at +-1 (the far triangle is >= 4 away):
  //    Hausdorff sqrt3 k, mean k (6 + 12 sqrt2 + 8 sqrt3) / 26 = 1.275, RMS k sqrt(54/26).
  //  B -> A: the 26 small-cube vertices are at k from A's nearest face; the far corners
  //    are at 4, 5, 4 from the box (y = 1 is within it): Hausdorff 5,
  //    mean (26 k + 13) / 29 = 1.255, RMS sqrt((26 k^2 + 16 + 25 + 16) / 29) = 1.641.
  // So the symmetric Hausdorff and RMS come from B -> A and the mean from A -> B.
  const double k = 0.9, sqrt2 = std::numbers::sqrt2, sqrt3 = std::numbers::sqrt3;
  const Mesh a = subdivided_cube(2, 1.0);
  Mesh b = a;
  b.V *= 0.1;
  b.V.conservativeResize(b.V.rows() + 3, 3);
  b.V.bottomRows(3) << 5, 0, 0, 6, 0, 0, 5, 1, 0;
  b.F.conservativeResize(b.F.rows() + 1, 3);
  b.F.bottomRows(1) << 26, 27, 28;

  const double ab_h = sqrt3 * k, ab_mean = k * (6 + 12 * sqrt2 + 8 * sqrt3) / 26,
               ab_rms = k * std::sqrt(54.0 / 26);
  const double ba_h = 5, ba_mean = (26 * k + 13) / 29, ba_rms = std::sqrt((26 * k * k + 57) / 29);
  const Comparison c = compare_meshes(a, b);
  expect_distances(c.reference_to_result, ab_h, ab_mean, ab_rms);
  expect_distances(c.result_to_reference, ba_h, ba_mean, ba_rms);
  expect_distances(c.symmetric, ba_h, ab_mean, ba_rms);
  EXPECT_FALSE(c.normal_error_deg.has_value());  // vertex counts and F differ
}

// ---------------------------------------------------------------------------------------
// The tree against brute force

/// A closed, bumpy, deterministic mesh: the n = 6 cube pushed onto a sphere of radius 1,
/// each vertex moved radially by a pseudo-random factor in [0.8, 1.2], plus three
/// degenerate faces on new vertices (collinear corners, two equal, all equal) that a
/// smoothed mesh can contain.
Mesh bumpy_sphere_with_degenerate_faces(std::mt19937_64& rng) {
  Mesh mesh = subdivided_cube(6, 1.0);
  std::uniform_real_distribution<double> radial(0.8, 1.2);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    mesh.V.row(v) = mesh.V.row(v).normalized() * radial(rng);
  }
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  mesh.V.conservativeResize(nv + 7, 3);
  // Collinear corners, exactly (dyadic coordinates), ordered so that the longest side a b
  // runs towards negative x, y, z: the order CGAL 5.5's own projection gets wrong.
  mesh.V.bottomRows(7) << 1.75, 0.25, 0.125,  1.5, 0, 0,  1.625, 0.125, 0.0625,
      0, 1.5, 0,  0, 1.8, 0.3,     // used as a, a, b
      0, 0, -1.6,  -0.4, 0.3, 0.2;  // all three corners; an unreferenced spare
  mesh.F.conservativeResize(nf + 3, 3);
  const int v0 = static_cast<int>(nv);
  mesh.F.bottomRows(3) << v0, v0 + 1, v0 + 2,  v0 + 3, v0 + 3, v0 + 4,  v0 + 5, v0 + 5, v0 + 5;
  return mesh;
}

TEST(VertexToSurface, TreeEqualsBruteForce) {
  std::mt19937_64 rng(12946);
  const Mesh target = bumpy_sphere_with_degenerate_faces(rng);

  // Queries: near the surface (another bumpy sphere), near the degenerate faces, far away.
  std::vector<Vec3> queries;
  {
    std::mt19937_64 rng2(6475);
    const Mesh other = bumpy_sphere_with_degenerate_faces(rng2);
    for (int v = 0; v < other.num_vertices(); ++v) queries.push_back(other.vertex(v));
  }
  std::uniform_real_distribution<double> box(-4, 4), small(-0.3, 0.3);
  for (int i = 0; i < 100; ++i) queries.emplace_back(box(rng), box(rng), box(rng));
  for (int i = 0; i < 100; ++i) {
    const Vec3 centre = target.vertex(target.num_vertices() - 7 + i % 6);
    queries.push_back(centre + Vec3(small(rng), small(rng), small(rng)));
  }

  const Mesh cloud = point_cloud(queries);
  double max_d = 0, sum_d = 0, sum_d2 = 0;
  for (const Vec3& q : queries) {
    const double expected = brute_force_distance(q, target);
    ASSERT_NEAR(tree_distance(q, target), expected, 1e-12 * std::max(1.0, expected));
    max_d = std::max(max_d, expected);
    sum_d += expected;
    sum_d2 += expected * expected;
  }
  const double n = static_cast<double>(queries.size());
  const OneSidedDistance all = vertex_to_surface(cloud, target);
  EXPECT_NEAR(all.hausdorff, max_d, 1e-12 * max_d);
  EXPECT_NEAR(all.mean, sum_d / n, 1e-12 * sum_d / n);
  EXPECT_NEAR(all.rms, std::sqrt(sum_d2 / n), 1e-12 * std::sqrt(sum_d2 / n));
}

TEST(VertexToSurface, CollinearFaceWhereCgalProjectionFails) {
  // CGAL 5.5's Construct_projected_point_3 maps this face to the segment [-2,-1] and
  // answers sqrt(1.25); the face covers [-2, 0], so the distance is 1.
  Mesh flat = point_cloud({{0, 0, 0}, {-2, 0, 0}, {-1, 0, 0}});
  flat.F.resize(1, 3);
  flat.F << 0, 1, 2;
  EXPECT_EQ(tree_distance(Vec3(-0.5, 1, 0), flat), 1.0);
}

TEST(VertexToSurface, EmptyInputs) {
  const Mesh cube = subdivided_cube(1, 1.0);
  expect_distances(vertex_to_surface(point_cloud({}), cube), 0, 0, 0, 0);
  EXPECT_THROW(vertex_to_surface(cube, point_cloud({{0, 0, 0}})), InputError);
}

// ---------------------------------------------------------------------------------------
// Normal error

/// Four disjoint right triangles in z = 0 (12 vertices), normals +z.
Mesh triangle_soup() {
  Mesh mesh;
  mesh.V.resize(12, 3);
  mesh.F.resize(4, 3);
  for (int f = 0; f < 4; ++f) {
    const double x = 3.0 * f;
    mesh.V.row(3 * f + 0) << x, 0, 0;
    mesh.V.row(3 * f + 1) << x + 1, 0, 0;
    mesh.V.row(3 * f + 2) << x, 1, 0;
    mesh.F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  }
  return mesh;
}

TEST(NormalError, ZeroAgainstItself) {
  const Mesh soup = triangle_soup();
  EXPECT_EQ(mean_normal_error_deg(soup.V, soup.V, soup.F), 0.0);
  const Mesh cube = subdivided_cube(3, 1.0);
  EXPECT_EQ(mean_normal_error_deg(cube.V, cube.V, cube.F), 0.0);
}

TEST(NormalError, OneFaceRotatedGivesItsAngleOverFaceCount) {
  // Rotate triangle 0 by 30 deg about its edge v0 v1 (the x axis): its corner (0,1,0) goes
  // to (0, cos 30, sin 30) and its normal turns by 30 deg; the three others keep theirs.
  const Mesh soup = triangle_soup();
  Mesh turned = soup;
  const double theta = std::numbers::pi / 6;
  turned.V.row(2) << 0, std::cos(theta), std::sin(theta);
  EXPECT_NEAR(mean_normal_error_deg(soup.V, turned.V, soup.F), 30.0 / 4, 1e-12);

  const Comparison c = compare_meshes(soup, turned);
  ASSERT_TRUE(c.normal_error_deg.has_value());
  EXPECT_NEAR(*c.normal_error_deg, 30.0 / 4, 1e-12);
}

TEST(NormalError, PresentOnlyWithTheSameTriangles) {
  const Mesh cube = subdivided_cube(2, 1.0);
  // Different F (one face flipped), same vertex count.
  Mesh flipped = cube;
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  EXPECT_FALSE(compare_meshes(cube, flipped).normal_error_deg.has_value());
  // Same F, one more (unreferenced) vertex.
  Mesh extra = cube;
  extra.V.conservativeResize(extra.V.rows() + 1, 3);
  extra.V.bottomRows(1) << 0, 0, 0;
  EXPECT_FALSE(compare_meshes(cube, extra).normal_error_deg.has_value());
  // Different resolution.
  EXPECT_FALSE(compare_meshes(cube, subdivided_cube(3, 1.0)).normal_error_deg.has_value());
}

TEST(NormalError, MismatchedVertexCountsThrow) {
  const Mesh soup = triangle_soup();
  const Positions fewer = soup.V.topRows(11);
  EXPECT_THROW(mean_normal_error_deg(soup.V, fewer, soup.F), InputError);
}

}  // namespace
}  // namespace mrfmesh

TEST(FlippedFaces, CountsFacesTurnedOverByMoreThanNinetyDegrees) {
  // Two triangles in the z = 0 plane sharing edge (1, 2); pushing vertex 0 across the edge
  // in the plane turns face 0 over (its normal reverses), face 1 is untouched.
  mrfmesh::Positions V(4, 3);
  V << 0, -1, 0, 0, 0, 0, 1, 0, 0, 0.5, 1, 0;
  mrfmesh::Triangles F(2, 3);
  F << 0, 2, 1, 1, 2, 3;
  mrfmesh::Positions moved = V;
  moved.row(0) << 0.5, 0.5, 0;
  EXPECT_EQ(mrfmesh::count_flipped_faces(V, V, F), 0);
  EXPECT_EQ(mrfmesh::count_flipped_faces(V, moved, F), 1);
  const auto c = mrfmesh::compare_meshes(mrfmesh::Mesh{V, F}, mrfmesh::Mesh{moved, F});
  ASSERT_TRUE(c.flipped_faces.has_value());
  EXPECT_EQ(*c.flipped_faces, 1);
}
