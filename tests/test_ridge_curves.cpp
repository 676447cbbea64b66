// Whether a normal-field result's ridges form curves (model/ridge_curves.h), the rule of the
// default's step 3a, on meshes whose ridges are known.
#include <gtest/gtest.h>

#include <vector>

#include "model/ridge_curves.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;

namespace {

// Every edge labelled a ridge (label 0).
std::vector<double> all_ridges(const Topology& t) { return std::vector<double>(t.num_edges, 0.0); }

}  // namespace

// The clean n-cube: its only edges that bend are the 12 n edges along the cube's edges, so
// labelling every edge leaves exactly those as ridges (the bend condition). Their 12 (n - 1)
// inner vertices lie inside a ridge curve; the 8 corners have three ridge edges.
TEST(RidgeCurves, CubeEdgesAreCurvesWithCornersBetween) {
  const int n = 6;
  const Shape cube = make_cube(n);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  const model::RidgeVertexCounts c = model::ridge_vertex_counts(t, cube.mesh.V, all_ridges(t), 0.5, Ownership{});
  EXPECT_EQ(c.ridge, 12 * (n - 1) + 8);
  EXPECT_EQ(c.curve, 12 * (n - 1));
  EXPECT_TRUE(model::ridges_form_curves(c));
  // Labels above 0.5 are no ridges, whatever the bend.
  const model::RidgeVertexCounts none =
      model::ridge_vertex_counts(t, cube.mesh.V, std::vector<double>(t.num_edges, 0.6), 0.5, Ownership{});
  EXPECT_EQ(none.ridge, 0);
  EXPECT_TRUE(model::ridges_form_curves(none)) << "no ridge: nothing to reject";
}

// Every edge of a sphere a ridge (threshold 0, so every bend counts): a web whose vertices
// all branch, as a field that labels curvature or noise makes.
TEST(RidgeCurves, AWebOfRidgesIsNotCurves) {
  const Shape sphere = make_sphere(3);
  const Topology t = build_topology(sphere.mesh.F, sphere.mesh.num_vertices());
  const model::RidgeVertexCounts c = model::ridge_vertex_counts(t, sphere.mesh.V, all_ridges(t), 0.0, Ownership{});
  EXPECT_EQ(c.ridge, sphere.mesh.num_vertices());
  EXPECT_EQ(c.curve, 0);
  EXPECT_FALSE(model::ridges_form_curves(c));
  // Counted only where owned (a block counts its own vertices).
  std::vector<std::uint8_t> own(sphere.mesh.num_vertices(), 0);
  own[0] = own[1] = 1;
  const model::RidgeVertexCounts part = model::ridge_vertex_counts(t, sphere.mesh.V, all_ridges(t), 0.0, Ownership{own, {}, {}});
  EXPECT_EQ(part.ridge, 2);
}

// A few short ridge fragments are no evidence of a web: one cube edge's unit segment is two
// ridge vertices, neither inside a curve, and the ridges still pass. Thousands of ridge
// vertices a third of which lie inside a curve (the blade's field) do not.
TEST(RidgeCurves, AFewFragmentsAreNoEvidenceOfAWeb) {
  EXPECT_TRUE(model::ridges_form_curves({2, 0}));
  EXPECT_TRUE(model::ridges_form_curves({8, 2}));
  EXPECT_FALSE(model::ridges_form_curves({2007, 623}));
  EXPECT_FALSE(model::ridges_form_curves({100, 39}));  // 2 x 39 = 78 < 100 - 2 x 10
  EXPECT_TRUE(model::ridges_form_curves({100, 40}));
}
