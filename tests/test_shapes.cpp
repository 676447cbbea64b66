// The synthetic models have the ridges they are designed with, and nothing else sharp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mrfmesh/edge_labels.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"

using namespace mrfmesh;

namespace {

// Dihedral angle (degrees) of each edge, and whether it is a designed ridge (its line or -1).
struct EdgeAngles {
  std::vector<double> deg;
  std::vector<int> line;
};

EdgeAngles angles(const Shape& s) {
  const Topology t = build_topology(s.mesh.F, s.mesh.num_vertices());
  const auto phi = dihedral_angles(t, s.mesh.V);
  EdgeAngles out;
  for (int e = 0; e < t.num_edges; ++e) {
    auto [a, b] = t.edge_vertices[e];
    const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
    const auto it = std::find(s.ridge_edges.begin(), s.ridge_edges.end(), key);
    out.deg.push_back(phi[e] / kDeg);
    out.line.push_back(it == s.ridge_edges.end() ? -1 : s.ridge_line[it - s.ridge_edges.begin()]);
  }
  return out;
}

void expect_ridges_as_designed(const Shape& s, double max_other_deg) {
  const EdgeAngles a = angles(s);
  size_t found = 0;
  for (size_t e = 0; e < a.deg.size(); ++e) {
    if (a.line[e] >= 0) {
      ++found;
      EXPECT_NEAR(a.deg[e], s.line_angle_deg[a.line[e]], 1e-9) << "ridge edge " << e;
    } else {
      EXPECT_LE(a.deg[e], max_other_deg) << "non-ridge edge " << e;
    }
  }
  EXPECT_EQ(found, s.ridge_edges.size());
}
}  // namespace

TEST(Shapes, CubeIsTheThesisCube) {
  const Shape s = make_cube(10);
  EXPECT_EQ(s.mesh.num_vertices(), 602);
  EXPECT_EQ(s.mesh.num_faces(), 1200);
  EXPECT_EQ(s.ridge_edges.size(), 120u);
  expect_ridges_as_designed(s, 1e-9);
  EXPECT_EQ(make_cube(4).mesh.num_vertices(), 6 * 16 + 2);
  // Closed and outward: the signed volume is the cube's, n^3.
  double vol = 0;
  for (int f = 0; f < s.mesh.num_faces(); ++f)
    vol += s.mesh.vertex(s.mesh.F(f, 0)).dot(s.mesh.vertex(s.mesh.F(f, 1)).cross(s.mesh.vertex(s.mesh.F(f, 2)))) / 6;
  EXPECT_NEAR(vol, 1000.0, 1e-9);
}

TEST(Shapes, RidgeModelHasOneRidgeOfTheGivenAngle) {
  for (double angle : {30.0, 60.0, 90.0, 120.0}) {
    const Shape s = make_ridge(angle);
    expect_ridges_as_designed(s, 1e-9);
    EXPECT_EQ(s.ridge_edges.size(), 8u);
  }
}

TEST(Shapes, EdgyModelHasNineRidgesFrom68To108) {
  const Shape s = make_edgy();
  ASSERT_EQ(s.line_angle_deg.size(), 9u);
  for (int r = 0; r < 9; ++r) EXPECT_DOUBLE_EQ(s.line_angle_deg[r], 68.0 + 5 * r);
  expect_ridges_as_designed(s, 1e-9);
}

TEST(Shapes, ZigzagStraightRidgeIsLessSharpThanZigzag) {
  const Shape s = make_zigzag(55, 65);
  // Other creases (feet of the slopes, the notches of the zigzag: 48.5 deg at most) stay
  // below both ridges and below the phi_0 = 50 deg of the Fig. 9.3 experiment.
  expect_ridges_as_designed(s, 50.0);
  // A 60 degree threshold separates them: it selects the zigzag and not the straight ridge.
  const EdgeAngles a = angles(s);
  for (size_t e = 0; e < a.deg.size(); ++e) {
    EXPECT_EQ(a.deg[e] > 60, a.line[e] == 1) << "edge " << e;
  }
}

TEST(Shapes, RidgeTruthLabels) {
  const Shape s = make_cube(10);
  const EdgeLabels l = ridge_truth(s);
  EXPECT_EQ(l.edges.size(), 1800u);
  EXPECT_EQ(std::count(l.labels.begin(), l.labels.end(), 0.0), 120);
}
