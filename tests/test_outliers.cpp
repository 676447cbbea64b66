// Step 0 of the default (src/mesh/outliers.h): a vertex thrown off the surface is found and put
// back onto its two-ring's surface; Gaussian noise, creases and corners are not outliers; and
// the default does better on impulsive noise with the step than without it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh/outliers.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/distance.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"

using namespace mrfmesh;

namespace {

Mesh noisy(const Mesh& clean, double sigma, std::uint64_t seed) {
  Mesh m = clean;
  m.V = add_gaussian_noise(clean, sigma, seed);
  return m;
}

// Every `every`-th vertex moved `height` mean edge lengths along its normal (alternating sign).
Mesh with_spikes(Mesh m, int every, double height) {
  const Topology t = build_topology(m.F, m.num_vertices());
  const double l = mean_edge_length(t, m.V);
  const Positions n = vertex_normals(m.V, m.F);
  for (int v = 0; v < m.num_vertices(); v += every) m.V.row(v) += ((v / every) % 2 ? 1.0 : -1.0) * height * l * n.row(v);
  return m;
}

std::vector<outliers::Replacement> find_outliers(const Mesh& m, double sigma) {
  const Topology t = build_topology(m.F, m.num_vertices());
  return outliers::find(m, t, sigma, mean_edge_length(t, m.V), {}, 1);
}

}  // namespace

// z for p = 0.01 / n, two-sided: 3.29 for n = 1 / 0.01 (the 0.1% point), 5.33 for n = 10^6.
TEST(Outliers, FamilyWiseQuantile) {
  EXPECT_NEAR(outliers::family_wise_z(10), 3.2905, 1e-4);
  EXPECT_NEAR(outliers::family_wise_z(1000000), 5.7307, 1e-4);
  EXPECT_NEAR(std::erfc(outliers::family_wise_z(5000) / std::sqrt(2.0)), 0.01 / 5000, 1e-18);
}

// One vertex of a noisy sphere thrown 1 l outwards: found, and put back within the noise of the
// clean surface; no other vertex moves.
TEST(Outliers, ASpikeIsFoundAndPutBack) {
  const Shape sphere = make_sphere(4);  // radius 10
  Mesh m = noisy(sphere.mesh, 0.05, 3);
  const Topology t = build_topology(m.F, m.num_vertices());
  const double l = mean_edge_length(t, m.V);
  const int spike = 1234;
  m.V.row(spike) *= (10.0 + l) / m.V.row(spike).norm();
  const auto found = find_outliers(m, 0.05);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].vertex, spike);
  EXPECT_LT(std::abs(found[0].position.norm() - 10.0), 4 * 0.05 * l);
}

// Gaussian noise, the cube's creases and corners, a 60-degree ridge: no outliers (the test is
// family-wise at 1%).
TEST(Outliers, GaussianNoiseAndFeaturesAreNotOutliers) {
  for (double sigma : {0.1, 0.3}) {
    EXPECT_TRUE(find_outliers(noisy(make_sphere(5).mesh, sigma, 8), sigma).empty()) << "sphere " << sigma;
    EXPECT_TRUE(find_outliers(noisy(make_cube(10).mesh, sigma, 8), sigma).empty()) << "cube " << sigma;
  }
  EXPECT_TRUE(find_outliers(noisy(make_ridge(60.0, 8, 16).mesh, 0.05, 2), 0.05).empty());
}

// Impulsive noise (a vertex in 20 thrown 1 l, Gaussian noise 0.05 l elsewhere): the default with
// step 0 does no harm and beats itself without it on both metrics.
TEST(Outliers, TheDefaultRemovesImpulsiveNoise) {
  const Shape sphere = make_sphere(5);
  const Mesh input = with_spikes(noisy(sphere.mesh, 0.05, 4), 20, 1.0);
  const Topology t = build_topology(input.F, input.num_vertices());
  DenoiseOptions without;
  without.replace_outliers = false;
  const DenoiseResult with_step = denoise(input, t), plain = denoise(input, t, without);
  EXPECT_GT(with_step.outliers, input.num_vertices() / 40);
  EXPECT_EQ(plain.outliers, 0);
  const Comparison in = compare_meshes(sphere.mesh, input), a = compare_meshes(sphere.mesh, Mesh{with_step.V, input.F}),
                   b = compare_meshes(sphere.mesh, Mesh{plain.V, input.F});
  std::printf("input %.2f deg / %.4f, with step 0 (%d outliers) %.2f / %.4f, without %.2f / %.4f\n", *in.normal_error_deg,
              in.symmetric.mean, with_step.outliers, *a.normal_error_deg, a.symmetric.mean, *b.normal_error_deg,
              b.symmetric.mean);
  EXPECT_LT(*a.normal_error_deg, *in.normal_error_deg);
  EXPECT_LT(a.symmetric.mean, in.symmetric.mean);
  EXPECT_LT(*a.normal_error_deg, *b.normal_error_deg);
  EXPECT_LT(a.symmetric.mean, b.symmetric.mean);
}

// Pinned vertices never move, outliers or not.
TEST(Outliers, PinnedOutliersStay) {
  const Mesh input = with_spikes(noisy(make_sphere(4).mesh, 0.05, 4), 20, 1.0);
  const Topology t = build_topology(input.F, input.num_vertices());
  const auto found = outliers::find(input, t, 0.05, mean_edge_length(t, input.V), {0, 20, 40}, 1);
  ASSERT_FALSE(found.empty());
  for (const auto& r : found) EXPECT_TRUE(r.vertex != 0 && r.vertex != 20 && r.vertex != 40);
  DenoiseOptions o;
  o.pinned = {0, 20};
  const DenoiseResult r = denoise(input, t, o);
  EXPECT_EQ(r.V.row(0), input.V.row(0));
  EXPECT_EQ(r.V.row(20), input.V.row(20));
}
