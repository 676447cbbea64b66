// Topology and geometry of the thesis cube (Fig. 7.1) and of small hand-made meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "mesh/fast_angle.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"

using namespace mrfmesh;

namespace {
constexpr double kPi = std::numbers::pi;

Mesh single_fan(int n) {  // a disc: vertex 0 in the middle, n triangles around it
  Mesh m;
  m.V.resize(n + 1, 3);
  m.V.row(0) << 0, 0, 0;
  for (int i = 0; i < n; ++i) m.V.row(i + 1) << std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n), 0;
  m.F.resize(n, 3);
  for (int i = 0; i < n; ++i) m.F.row(i) << 0, i + 1, (i + 1) % n + 1;
  return m;
}
}  // namespace

TEST(Topology, CubeCountsAndRidgeAngles) {
  const Shape cube = make_cube(10);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  EXPECT_EQ(t.num_vertices, 602);
  EXPECT_EQ(t.num_faces, 1200);
  EXPECT_EQ(t.num_edges, 1800);
  const auto phi = dihedral_angles(t, cube.mesh.V);
  int ridges = 0;
  for (double p : phi) {
    if (std::abs(p - kPi / 2) < 1e-12) {
      ++ridges;
    } else {
      EXPECT_NEAR(p, 0.0, 1e-12);
    }
  }
  EXPECT_EQ(ridges, 120);
  EXPECT_EQ(edges_sharper_than(t, cube.mesh.V, kPi / 4).size(), 120u);
  for (int e = 0; e < t.num_edges; ++e) EXPECT_FALSE(t.is_boundary_edge(e));
}

TEST(Topology, CubeStencilSizes) {
  const Shape cube = make_cube(10);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  // Closed mesh: each vertex's stencil = its valence (incident edges) + its faces
  // (one opposite edge each) and, on a closed fan, #faces = valence. Totals: 2E + 3F.
  const Csr stencil = build_vertex_stencils(t, cube.mesh.F), neighbors = build_edge_neighbors(t);
  long stencil_total = 0, neighbour_total = 0, sum_val_sq = 0;
  for (int v = 0; v < t.num_vertices; ++v) {
    const int val = t.vertex_edges.row_size(v);
    EXPECT_EQ(t.vertex_faces.row_size(v), val);
    EXPECT_EQ(stencil.row_size(v), 2 * val);
    stencil_total += stencil.row_size(v);
    sum_val_sq += long{val} * val;
  }
  EXPECT_EQ(stencil_total, 2 * 1800 + 3 * 1200);
  // Fig. 8.3: an edge (a, b) has val(a) - 1 + val(b) - 1 neighbours; summed: sum val^2 - 2E.
  for (int e = 0; e < t.num_edges; ++e) neighbour_total += neighbors.row_size(e);
  EXPECT_EQ(neighbour_total, sum_val_sq - 2 * 1800);
  // The grid's valences: an interior face vertex of the regular diagonal pattern has 6.
  // Worked out by hand for this triangulation: 6n^2+2 vertices, valence sum = 2E = 3600.
  long val_sum = 0;
  for (int v = 0; v < t.num_vertices; ++v) val_sum += t.vertex_edges.row_size(v);
  EXPECT_EQ(val_sum, 3600);
}

TEST(Topology, FourCliqueOrientationMatchesFaces) {
  const Shape cube = make_cube(3);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [v2, v3] = t.edge_vertices[e];
    const auto [v1, v4] = t.opposite_corners(e);
    const auto [f0, f1] = t.edge_faces[e];
    // face 0 is (v1, v2, v3) up to rotation, face 1 is (v2, v4, v3) up to rotation
    auto is_rotation = [&](int f, int a, int b, int c) {
      for (int k = 0; k < 3; ++k)
        if (cube.mesh.F(f, k) == a && cube.mesh.F(f, (k + 1) % 3) == b && cube.mesh.F(f, (k + 2) % 3) == c)
          return true;
      return false;
    };
    EXPECT_TRUE(is_rotation(f0, v1, v2, v3));
    EXPECT_TRUE(is_rotation(f1, v2, v4, v3));
  }
}

TEST(Topology, DiscWithBoundaryHandCounts) {
  // A hexagonal fan: 7 vertices, 6 faces, 12 edges (6 spokes interior, 6 rim on the boundary).
  const Mesh m = single_fan(6);
  const Topology t = build_topology(m.F, m.num_vertices());
  EXPECT_EQ(t.num_edges, 12);
  int boundary = 0;
  for (int e = 0; e < t.num_edges; ++e) {
    boundary += t.is_boundary_edge(e);
    if (t.is_boundary_edge(e)) {
      EXPECT_EQ(t.edge_faces[e][1], -1);
      EXPECT_EQ(t.opposite_corners(e)[1], -1);
    }
  }
  EXPECT_EQ(boundary, 6);
  EXPECT_EQ(t.vertex_boundary[0], 0);
  EXPECT_EQ(t.vertex_boundary[1], 1);
  // Centre: 6 spokes + 6 opposite rim edges. Rim vertex: 3 incident (2 rim + 1 spoke) and
  // 2 opposite edges (the spokes of its two faces that do not touch it).
  const Csr stencil = build_vertex_stencils(t, m.F);
  EXPECT_EQ(stencil.row_size(0), 12);
  EXPECT_EQ(stencil.row_size(1), 5);
  // A spoke (0, i): 5 other spokes + 2 rim edges at i -> 7 neighbours. A rim edge: 2 + 2 = 4... 
  // rim edge (i, i+1): at i: 1 spoke + 1 rim; at i+1: the same -> 4.
  const Csr neighbors = build_edge_neighbors(t);
  for (int e = 0; e < t.num_edges; ++e) EXPECT_EQ(neighbors.row_size(e), t.is_boundary_edge(e) ? 4 : 7);
  // Flat disc: every dihedral angle is 0 (boundary edges by convention).
  for (double p : dihedral_angles(t, m.V)) EXPECT_EQ(p, 0.0);
}

TEST(Topology, RejectsNonManifoldEdgeAndInconsistentOrientation) {
  Triangles three(3, 3);
  three << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  EXPECT_THROW(build_topology(three, 5), InputError);
  Triangles flipped(2, 3);
  flipped << 0, 1, 2, 0, 1, 3;  // both run 0 -> 1
  EXPECT_THROW(build_topology(flipped, 4), InputError);
}

TEST(Geometry, DegenerateFacesGiveNoNaN) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0;  // face (0,1,2) is collinear: zero area
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  const Topology t = build_topology(m.F, 4);
  for (double p : dihedral_angles(t, m.V)) EXPECT_TRUE(std::isfinite(p));
  const Positions fn = face_normals(m.V, m.F);
  EXPECT_EQ(fn.row(0).norm(), 0.0);
  EXPECT_NEAR(fn.row(1).norm(), 1.0, 1e-15);
  EXPECT_TRUE(vertex_normals(m.V, m.F).allFinite());
  // Zero-length edge: all corners at one point.
  m.V.setZero();
  EXPECT_TRUE(vertex_normals(m.V, m.F).allFinite());
  for (double p : dihedral_angles(t, m.V)) EXPECT_EQ(p, 0.0);
  EXPECT_EQ(mean_edge_length(t, m.V), 0.0);
}

TEST(Geometry, AngleWeightedVertexNormal) {
  // Corner of the cube: three faces meeting at right angles, equal corner angles ->
  // the normal is the diagonal direction (1,1,1)/sqrt(3) at a cube corner.
  const Shape cube = make_cube(2);
  const Positions N = vertex_normals(cube.mesh.V, cube.mesh.F);
  for (int v = 0; v < cube.mesh.num_vertices(); ++v) {
    const Vec3 p = cube.mesh.vertex(v);
    if (std::abs(p.x()) == 1 && std::abs(p.y()) == 1 && std::abs(p.z()) == 1) {
      // each corner has faces with corner angles 90 or 45 deg; by the cube's symmetry the
      // weighted normal points outward into the corner's octant
      EXPECT_GT(N.row(v).dot(p.transpose()), 0.0);
      EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-12);
    }
    if (std::abs(p.x()) < 1 && std::abs(p.y()) < 1) {  // centre of the z = +-1 face
      EXPECT_NEAR(std::abs(N(v, 2)), 1.0, 1e-12);
    }
  }
  // Exactness of the weighting on an asymmetric corner: faces with angles 90 and 45 deg.
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(2, 3);
  m.F << 0, 2, 1,  // z = 0 plane, normal -z, corner angle 90 deg at 0
      0, 1, 3;     // y = 0 plane, normal -y, corner angle 90 deg at 0
  const Positions N2 = vertex_normals(m.V, m.F);
  EXPECT_NEAR(N2(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(N2(0, 1), -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(N2(0, 2), -std::sqrt(0.5), 1e-15);
  // At vertex 1: face 0 has a 45 deg corner (normal -z), face 1 a 45 deg corner (normal -y).
  EXPECT_NEAR(N2(1, 1), -std::sqrt(0.5), 1e-15);
}

TEST(Geometry, DihedralAngleOfFourClique) {
  // Hinge along the x axis: face (v1,v2,v3) in the z = 0 plane, the other tilted by 60 deg.
  const Vec3 v2(0, 0, 0), v3(1, 0, 0), v1(0.5, -1, 0);
  const double a = kPi / 3;
  const Vec3 v4(0.5, std::cos(a), std::sin(a));
  EXPECT_NEAR(dihedral_angle(v1, v2, v3, v4), a, 1e-14);
  const Vec3 flat(0.5, 1, 0);
  EXPECT_NEAR(dihedral_angle(v1, v2, v3, flat), 0.0, 1e-15);
}

TEST(Geometry, MeanEdgeLengthOfCube) {
  const Shape cube = make_cube(10);
  // 1200 unit grid edges and 600 diagonals of sqrt(2)
  const double expected = (1200 + 600 * std::sqrt(2.0)) / 1800;
  EXPECT_NEAR(mean_edge_length(cube.mesh), expected, 1e-14);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  EXPECT_NEAR(mean_edge_length(t, cube.mesh.V), expected, 1e-14);
}

// atan2_nonneg (the edge process's angles) against libm's atan2: within 3 ulp everywhere
// (the worst case is a result just below 1/16, where the base atan(1/8) and the rest cancel),
// mostly the same bits, and libm's conventions on zeros and infinities.
TEST(Geometry, Atan2NonnegIsAccurate) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0;
  int same = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double angle = kPi * unit(rng), r = std::exp(-40 + 80 * unit(rng));
    double s = std::fabs(r * std::sin(angle)), c = r * std::cos(angle);
    if (i % 4 == 0) {  // min/max near a breakpoint (2j + 1) / 16 of the table, any quadrant
      const double t = (1 + 2 * (i / 4 % 8)) / 16.0 + (unit(rng) - 0.5) * 1e-6;
      const double sign = i % 8 == 0 ? -1.0 : 1.0;
      s = i % 3 == 0 ? 1.0 : t;
      c = sign * (i % 3 == 0 ? t : 1.0);
    }
    const double a = atan2_nonneg(s, c), b = std::atan2(s, c);
    worst = std::max(worst, std::fabs(a - b) / (std::nextafter(b, 4.0) - b));
    same += a == b;
  }
  EXPECT_LE(worst, 3.0);
  EXPECT_GT(same, 0.85 * n);
  for (double s : {0.0, 1.0, 1e-300, std::numeric_limits<double>::infinity()})
    for (double c : {0.0, -0.0, 1.0, -1.0, 1e300, -1e-300, std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()})
      EXPECT_EQ(atan2_nonneg(s, c), std::atan2(s, c)) << s << " " << c;
  EXPECT_TRUE(std::isnan(atan2_nonneg(std::nan(""), 1.0)));
}

// Blocks on disk keep only the edges; complete_topology must give back build_topology's arrays.
TEST(Topology, CompleteTopologyRebuildsWhatBuildTopologyMade) {
  for (const Mesh& m : {make_ridge(60.0, 4, 8).mesh, make_sphere(2).mesh, make_cube(3).mesh}) {
    const Topology full = build_topology(m.F, m.num_vertices());
    Topology t;
    t.num_vertices = full.num_vertices;
    t.num_faces = full.num_faces;
    t.num_edges = full.num_edges;
    t.edge_vertices = full.edge_vertices;
    t.edge_faces = full.edge_faces;
    complete_topology(t, m.F);
    EXPECT_EQ(t.face_edges, full.face_edges);
    EXPECT_EQ(t.vertex_boundary, full.vertex_boundary);
    EXPECT_EQ(t.vertex_faces.offsets, full.vertex_faces.offsets);
    EXPECT_EQ(t.vertex_faces.indices, full.vertex_faces.indices);
    EXPECT_EQ(t.vertex_edges.offsets, full.vertex_edges.offsets);
    EXPECT_EQ(t.vertex_edges.indices, full.vertex_edges.indices);
  }
}
