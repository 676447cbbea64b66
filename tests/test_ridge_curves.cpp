// Whether a normal-field result's ridges form curves (model/ridge_curves.h), the rule of the
// default's step 3a, on meshes whose ridges are known.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "model/ridge_curves.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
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

namespace {

// The mean crease gain (in squared mean edge lengths) of a result V's ridges against data.
struct Gains {
  long long vertices;
  double mean, error;
};
Gains crease_gains(const Mesh& data, const Positions& V, double phi0) {
  const Topology t = build_topology(data.F, data.num_vertices());
  const double l = mean_edge_length(t, data.V);
  const model::RidgeCreaseSums s = model::ridge_crease_sums(t, data.F, data.V, V, all_ridges(t), phi0, Ownership{}, 1.0 / l);
  const double n = static_cast<double>(s.vertices), mean = s.gain.value() / n;
  return {s.vertices, mean, std::sqrt((s.square.value() / n - mean * mean) / n)};
}

}  // namespace

// The data's evidence for ridges as creases (the default's step 3b). At the cube's edges a
// crease term explains what the cubic cannot, far above the 2 sigma^2 it must pay for; on a
// noisy sphere, where every edge is made a ridge (threshold 0), it explains noise alone: on
// average sigma^2 (one more parameter of a least-squares fit), so the ridges fail. The gain
// is scale-free.
TEST(RidgeCreases, CreasesPayForTheirTermAndNoiseDoesNot) {
  const Shape cube = make_cube(6);
  const Gains clean = crease_gains(cube.mesh, cube.mesh.V, 0.5);
  EXPECT_EQ(clean.vertices, 12 * 5) << "the corners' two-rings hold too few points for the crease's fit";
  Mesh noisy = cube.mesh;
  const double sigma = 0.1;
  noisy.V = add_gaussian_noise(cube.mesh, sigma, 4);
  const Gains cube_gains = crease_gains(noisy, cube.mesh.V, 0.5);
  std::printf("cube: clean mean gain %.4f l^2, with noise 0.1 %.4f +- %.4f\n", clean.mean, cube_gains.mean, cube_gains.error);
  EXPECT_GT(clean.mean, 0.1);
  EXPECT_TRUE(model::ridges_are_creases(cube_gains.vertices, cube_gains.mean, cube_gains.error, sigma));

  const Shape sphere = make_sphere(4);  // 2562 vertices
  Mesh data = sphere.mesh;
  data.V = add_gaussian_noise(sphere.mesh, sigma, 4);
  const Gains noise = crease_gains(data, sphere.mesh.V, 0.0);
  std::printf("sphere with noise 0.1: mean gain %.5f +- %.5f l^2 (sigma^2 = %.4f)\n", noise.mean, noise.error, sigma * sigma);
  EXPECT_EQ(noise.vertices, sphere.mesh.num_vertices());
  EXPECT_NEAR(noise.mean, sigma * sigma, 0.2 * sigma * sigma);
  EXPECT_FALSE(model::ridges_are_creases(noise.vertices, noise.mean, noise.error, sigma));
  // Clean, the sphere's two-rings are a smooth surface: nothing for a crease to explain.
  EXPECT_LT(crease_gains(sphere.mesh, sphere.mesh.V, 0.0).mean, 1e-3 * sigma * sigma);
  Mesh big = data;
  big.V *= 1000.0;
  const Gains scaled = crease_gains(big, sphere.mesh.V * 1000.0, 0.0);
  EXPECT_NEAR(scaled.mean, noise.mean, 1e-9 * noise.mean);
}

// The rule's margin: a few ridge vertices are no evidence either way, even when their gains
// agree (the standard error is at least noise's, sqrt(6) sigma^2 / sqrt(n)); many are.
TEST(RidgeCreases, AFewRidgeVerticesAreNoEvidence) {
  EXPECT_TRUE(model::ridges_are_creases(0, 0.0, 0.0, 0.2)) << "no ridge: nothing to test";
  EXPECT_TRUE(model::ridges_are_creases(7, 1.2 * 0.04, 0.5 * 0.04, 0.2));    // 1.2 sigma^2 +- 0.5
  EXPECT_TRUE(model::ridges_are_creases(4, 0.5 * 0.04, 0.01 * 0.04, 0.2));   // agreeing, but four
  EXPECT_FALSE(model::ridges_are_creases(100, 0.5 * 0.04, 0.01 * 0.04, 0.2));
  EXPECT_FALSE(model::ridges_are_creases(400, 1.25 * 0.04, 0.08 * 0.04, 0.2));
  EXPECT_TRUE(model::ridges_are_creases(1000, 2.35 * 0.04, 0.1 * 0.04, 0.2));
}
