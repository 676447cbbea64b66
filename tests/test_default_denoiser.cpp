// The default denoiser (normal_mrf.h): feature preservation, no invented ridges, robustness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "mrfmesh/distance.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;

namespace {
struct Outcome {
  Mesh noisy;
  NormalMrfResult result;
  Comparison noisy_vs_clean, result_vs_clean;
};

Outcome denoise(const Shape& s, double sigma, std::uint64_t seed, const NormalMrfOptions& o = {}) {
  Outcome r;
  r.noisy = s.mesh;
  r.noisy.V = add_gaussian_noise(s.mesh, sigma, seed);
  r.result = smooth_normal_mrf(r.noisy, build_topology(r.noisy.F, r.noisy.num_vertices()), o);
  r.noisy_vs_clean = compare_meshes(s.mesh, r.noisy);
  r.result_vs_clean = compare_meshes(s.mesh, Mesh{r.result.V, s.mesh.F});
  return r;
}
}  // namespace

// A smooth surface has no ridges: the default must not invent any (issue 5). Measured: 0
// ridge labels at every sigma (also for noise seeds 1, 2, 3, 6, 7 and the 642-vertex sphere;
// the 10242-vertex sphere at sigma 0.3 gets 0-5, docs/defaults.md).
TEST(DefaultDenoiser, NoisySphereGetsNoRidges) {
  const Shape sphere = make_sphere(4);  // 2562 vertices, mean edge ~0.6 of radius 10
  for (double sigma : {0.1, 0.2, 0.3}) {
    const Outcome r = denoise(sphere, sigma, 5);
    const int ridges = static_cast<int>(std::count_if(r.result.labels.begin(), r.result.labels.end(), [](double e) { return e < 0.5; }));
    EXPECT_EQ(ridges, 0) << "sigma " << sigma;
    const auto phi = dihedral_angles(build_topology(sphere.mesh.F, sphere.mesh.num_vertices()), r.result.V);
    const auto creases = std::count_if(phi.begin(), phi.end(), [](double p) { return p > 30 * kDeg; });
    std::printf("sphere sigma %.1f: %d ridge labels, %d of %zu edges above 30 deg, max %.1f deg\n", sigma, ridges,
                static_cast<int>(creases), phi.size(), *std::max_element(phi.begin(), phi.end()) / kDeg);
    EXPECT_LE(creases, static_cast<long>(phi.size() / 200)) << "sigma " << sigma;  // 0.5% of the edges
    EXPECT_LT(*r.result_vs_clean.normal_error_deg, 0.5 * *r.noisy_vs_clean.normal_error_deg);
    EXPECT_EQ(*r.result_vs_clean.flipped_faces, 0);
  }
}

// The cube keeps its ridges and gets far closer to the clean cube, at every noise level.
TEST(DefaultDenoiser, CubeDenoisedWithRidgesKept) {
  const Shape cube = make_cube(10);
  for (double sigma : {0.1, 0.2, 0.3}) {
    const Outcome r = denoise(cube, sigma, 7);
    EXPECT_LT(r.result_vs_clean.symmetric.mean, 0.4 * r.noisy_vs_clean.symmetric.mean) << sigma;
    EXPECT_LT(*r.result_vs_clean.normal_error_deg, 0.2 * *r.noisy_vs_clean.normal_error_deg) << sigma;
    EXPECT_EQ(*r.result_vs_clean.flipped_faces, 0) << sigma;
    const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
    const auto phi = dihedral_angles(t, r.result.V);
    int sharp = 0;
    for (int e = 0; e < t.num_edges; ++e) sharp += phi[e] > 60 * kDeg;
    EXPECT_GE(sharp, 110) << sigma;  // of the 120 ridge edges (a corner may cut one)
    EXPECT_LE(sharp, 130) << sigma;
  }
}

// Deterministic for any thread count; pinned vertices stay.
TEST(DefaultDenoiser, ThreadsDoNotChangeTheResultAndPinsHold) {
  const Shape cube = make_cube(20);
  NormalMrfOptions o;
  o.threads = 1;
  const Outcome one = denoise(cube, 0.2, 3, o);
  o.threads = 2;
  const Outcome two = denoise(cube, 0.2, 3, o);
  EXPECT_TRUE(one.result.V == two.result.V);
  EXPECT_EQ(one.result.labels, two.result.labels);
  o.pinned = {0, 10, 100};
  const Outcome pinned = denoise(cube, 0.2, 3, o);
  for (int v : o.pinned) EXPECT_TRUE(pinned.result.V.row(v) == pinned.noisy.V.row(v));
}

// Fig. 11.8's sharpness control on the noisy edgy model (ridges of 68..108 degrees): with
// a fixed phi_0, every ridge sharper than phi_0 keeps its angle within a few degrees and
// every ridge below it is rounded; an assertion per ridge, for phi_0 = 85, 95 and 105.
TEST(DefaultDenoiser, FixedThresholdKeepsRidgesAboveAndRoundsRidgesBelow) {
  const Shape edgy = make_edgy();
  Mesh noisy = edgy.mesh;
  noisy.V = add_gaussian_noise(edgy.mesh, 0.1, 1);
  const Topology t = build_topology(noisy.F, noisy.num_vertices());
  for (double phi0_deg : {85.0, 95.0, 105.0}) {
    NormalMrfOptions o;
    o.phi0 = phi0_deg * kDeg;
    const auto phi = dihedral_angles(t, smooth_normal_mrf(noisy, t, o).V);
    std::vector<double> sum(9, 0);
    std::vector<int> count(9, 0);
    for (int e = 0; e < t.num_edges; ++e) {
      const auto [a, b] = t.edge_vertices[e];
      const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
      const auto it = std::find(edgy.ridge_edges.begin(), edgy.ridge_edges.end(), key);
      if (it == edgy.ridge_edges.end()) continue;
      const int line = edgy.ridge_line[it - edgy.ridge_edges.begin()];
      sum[line] += phi[e] / kDeg;
      ++count[line];
    }
    for (int line = 0; line < 9; ++line) {
      const double designed = edgy.line_angle_deg[line], kept = sum[line] / count[line];
      if (designed > phi0_deg + 2) EXPECT_NEAR(kept, designed, 5.0) << "ridge " << designed << ", phi0 " << phi0_deg;
      if (designed < phi0_deg - 2) EXPECT_LT(kept, 0.5 * designed) << "ridge " << designed << ", phi0 " << phi0_deg;
    }
  }
}

TEST(DefaultDenoiser, RejectsBadOptions) {
  const Shape cube = make_cube(2);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  NormalMrfOptions o;
  o.rounds = 0;
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
  o = {};
  o.lambda = std::nan("");
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
  o = {};
  o.phi0 = 0.0;
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
  o = {};
  o.pinned = {99};
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
  o = {};
  o.bias_gate = -1;
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
  o = {};
  o.line_straightness = 0;
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
  o = {};
  o.bias_gain = std::nan("");
  EXPECT_THROW(smooth_normal_mrf(cube.mesh, t, o), UsageError);
}

// The corner defect of the sigma 0.1 cube, noise seed 1: noise pushed the corner (5,5,-5)
// 0.26 l out of one face, so a corner triangle's normal disagreed with all three
// neighbours and, labelled off on every edge, kept its noisy normal; the fit pulled the
// corner 0.3-0.4 l off. Joining such isolated faces to their nearest neighbour: mean distance
// 0.0221 -> 0.0199 l, Hausdorff 0.45 -> 0.25 l (0.0193 l and 0.116 l with the unfold undone,
// the next test).
TEST(DefaultDenoiser, IsolatedFacesAreJoinedAtTheCubeCorner) {
  const Shape cube = make_cube(10);
  NormalMrfOptions without;
  without.connect_isolated_faces = false;
  const Outcome joined = denoise(cube, 0.1, 1), alone = denoise(cube, 0.1, 1, without);
  const double l = joined.result_vs_clean.reference_mean_edge;
  std::printf("cube 0.1 seed 1: mean %.4f l, Hausdorff %.3f l joined; %.4f l, %.3f l without\n",
              joined.result_vs_clean.symmetric.mean / l, joined.result_vs_clean.symmetric.hausdorff / l,
              alone.result_vs_clean.symmetric.mean / l, alone.result_vs_clean.symmetric.hausdorff / l);
  EXPECT_LT(joined.result_vs_clean.symmetric.mean, 0.95 * alone.result_vs_clean.symmetric.mean);
  EXPECT_LT(joined.result_vs_clean.symmetric.hausdorff, 0.8 * alone.result_vs_clean.symmetric.hausdorff);
  EXPECT_EQ(*joined.result_vs_clean.flipped_faces, 0);
}

// The rest of that corner defect: the raw normal of the corner face (4,5,-5)(5,5,-4)(5,5,-5)
// was 35 degrees off its plane y = 5, but pointed against the sum of its three neighbours'
// normals (on the planes x = 5, y = 5 and z = -5), so the unfold turned it to 145 degrees off;
// it then agreed with no neighbour and was joined to the bottom face, and the corner was cut.
// Turning such a face back before joining it: 0.718 -> 0.563 deg, Hausdorff 0.246 -> 0.116 l.
TEST(DefaultDenoiser, IsolatedUnfoldedFaceIsTurnedBackAtTheCubeCorner) {
  const Shape cube = make_cube(10);
  NormalMrfOptions keep_unfold;
  keep_unfold.undo_isolated_unfolds = false;
  const Outcome undone = denoise(cube, 0.1, 1), kept = denoise(cube, 0.1, 1, keep_unfold);
  const double l = undone.result_vs_clean.reference_mean_edge;
  std::printf("cube 0.1 seed 1: %.3f deg, Hausdorff %.3f l undone; %.3f deg, %.3f l kept\n",
              *undone.result_vs_clean.normal_error_deg, undone.result_vs_clean.symmetric.hausdorff / l,
              *kept.result_vs_clean.normal_error_deg, kept.result_vs_clean.symmetric.hausdorff / l);
  EXPECT_LT(*undone.result_vs_clean.normal_error_deg, 0.85 * *kept.result_vs_clean.normal_error_deg);
  EXPECT_LT(undone.result_vs_clean.symmetric.hausdorff, 0.6 * kept.result_vs_clean.symmetric.hausdorff);
  EXPECT_LT(undone.result_vs_clean.symmetric.mean, kept.result_vs_clean.symmetric.mean);
  EXPECT_EQ(*undone.result_vs_clean.flipped_faces, 0);
}

// The border of an open mesh is not a feature: only the ridge model's ridge is labeled.
TEST(DefaultDenoiser, BoundaryIsNotReportedAsRidge) {
  const Shape ridge = make_ridge(60);
  const Outcome r = denoise(ridge, 0.1, 2);
  const Topology t = build_topology(ridge.mesh.F, ridge.mesh.num_vertices());
  int detected = 0, on_ridge = 0;
  for (int e = 0; e < t.num_edges; ++e) {
    if (r.result.labels[e] >= 0.5) continue;
    ++detected;
    EXPECT_FALSE(t.is_boundary_edge(e)) << "edge " << e;
    const auto [a, b] = t.edge_vertices[e];
    const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
    on_ridge += std::find(ridge.ridge_edges.begin(), ridge.ridge_edges.end(), key) != ridge.ridge_edges.end();
  }
  EXPECT_EQ(detected, 8);
  EXPECT_EQ(on_ridge, 8);
}
