// Behaviour of the vertex process (thesis ch. 7) on the thesis's models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mrfmesh/distance.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"

using namespace mrfmesh;

namespace {

struct NoisyCube {
  Shape clean = make_cube(10);
  Mesh noisy = clean.mesh;
  NoisyCube(double sigma, std::uint64_t seed) { noisy.V = add_gaussian_noise(clean.mesh, sigma, seed); }
};

double mean_distance_l(const Mesh& reference, const Positions& V) {
  const Comparison c = compare_meshes(reference, Mesh{V, reference.F});
  return c.symmetric.mean / c.reference_mean_edge;
}

std::vector<double> dihedral_deg(const Mesh& m, const Positions& V) {
  auto phi = dihedral_angles(build_topology(m.F, m.num_vertices()), V);
  for (double& p : phi) p /= kDeg;
  return phi;
}

SmoothOptions with_prior(Prior prior) {
  SmoothOptions o;
  o.prior.prior = prior;
  return o;
}

}  // namespace

// Thesis 7.2.3 / Fig. 7.12: under the noisy data term, the clean cube has a lower posterior
// energy than the noisy cube itself, for every prior.
TEST(Smooth, CleanCubeHasLowerPosteriorThanNoisyCube) {
  const NoisyCube c(0.3, 1);
  const Topology t = build_topology(c.noisy.F, c.noisy.num_vertices());
  const double l = mean_edge_length(t, c.noisy.V);
  const Positions V0 = c.noisy.V / l, clean = c.clean.mesh.V / l;  // on the l = 1 scale
  for (Prior p : {Prior::Curvature, Prior::Angle, Prior::Quadratic, Prior::Sqrt, Prior::Thresholded}) {
    const PriorParams pp{p, 60 * kDeg};
    const EnergyTerms noisy = vertex_energy(t, c.noisy.F, V0, V0, pp, 0.5, {});
    const EnergyTerms smooth = vertex_energy(t, c.noisy.F, V0, clean, pp, 0.5, {});
    EXPECT_LT(smooth.total(), noisy.total()) << "prior " << static_cast<int>(p);
    EXPECT_GT(smooth.likelihood, 0.0);
  }
}

// Exact (coloured) sweeps at T = 0 only accept moves that lower the energy.
TEST(Smooth, ZeroTemperatureExactSweepNeverIncreasesEnergy) {
  const NoisyCube c(0.3, 2);
  for (Prior p : {Prior::Curvature, Prior::Quadratic, Prior::Sqrt}) {
    for (Proposal q : {Proposal::Normal, Proposal::Isotropic, Proposal::Face}) {
      SmoothOptions o = with_prior(p);
      o.proposal = q;
      o.t0 = 0.0;
      o.iterations = 30;
      o.stop_fraction = 0;
      const SmoothResult r = smooth(c.noisy, o);
      ASSERT_EQ(r.trace.size(), 31u);
      for (size_t i = 1; i < r.trace.size(); ++i)
        EXPECT_LE(r.trace[i].energy.total(), r.trace[i - 1].energy.total() * (1 + 1e-12)) << "sweep " << i;
      EXPECT_LT(r.trace.back().energy.total(), 0.5 * r.trace.front().energy.total());
    }
  }
}

TEST(Smooth, SameSeedSameOutput) {
  const NoisyCube c(0.3, 3);
  for (SweepOrder order : {SweepOrder::Colored, SweepOrder::Synchronous}) {
    SmoothOptions o;
    o.sweep = order;
    o.iterations = 20;
    const SmoothResult a = smooth(c.noisy, o), b = smooth(c.noisy, o);
    EXPECT_TRUE(a.V == b.V);
    o.seed = 2;
    EXPECT_FALSE(smooth(c.noisy, o).V == a.V);
  }
}

// Counter-based random numbers and colour classes: the thread count does not change a bit.
TEST(Smooth, OneAndTwoThreadsGiveIdenticalResults) {
  Shape s = make_cube(30);  // 5402 vertices: large enough for the parallel loops to split
  s.mesh.V = add_gaussian_noise(s.mesh, 0.2, 9);
  for (SweepOrder order : {SweepOrder::Colored, SweepOrder::Synchronous}) {
    SmoothOptions o;
    o.sweep = order;
    o.iterations = 15;
    o.threads = 1;
    const SmoothResult one = smooth(s.mesh, o);
    o.threads = 2;
    const SmoothResult two = smooth(s.mesh, o);
    EXPECT_TRUE(one.V == two.V);
    EXPECT_EQ(one.trace.back().energy.total(), two.trace.back().energy.total());
  }
}

// Thesis 7.1/7.2: the typical smoothing denoises the cube. With annealing from the
// dummy-sweep temperature the hot sweeps add noise back (7.2.1), so the zero-temperature
// run (Fig. 7.5) gets closer; with the per-face proposal of Fig. 6.8 it halves the distance.
// Ratios are means over four noise seeds (one run is a random draw). Measured over seeds
// 1-16, per seed: typical 0.63-0.80, T = 0 0.45-0.58, T = 0 with the face proposal 0.40-0.52.
TEST(Smooth, TypicalSmoothingDenoisesTheCube) {
  double typical = 0, cold = 0, cold_face = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const NoisyCube c(0.3, seed);
    const double before = mean_distance_l(c.clean.mesh, c.noisy.V);
    typical += mean_distance_l(c.clean.mesh, smooth(c.noisy, SmoothOptions{}).V) / before / 4;
    SmoothOptions greedy;
    greedy.t0 = 0.0;
    cold += mean_distance_l(c.clean.mesh, smooth(c.noisy, greedy).V) / before / 4;
    greedy.proposal = Proposal::Face;
    cold_face += mean_distance_l(c.clean.mesh, smooth(c.noisy, greedy).V) / before / 4;
  }
  EXPECT_LT(typical, 0.85);
  EXPECT_LT(cold, 0.65);
  EXPECT_LT(cold_face, 0.5);
}

// Fig. 11.1 / 6.4.1 / Fig. 7.15 (300 sweeps): the quadratic prior rounds every ridge of the
// noisy cube, the square-root prior keeps a large part of them sharp. (At sigma = 0.3 the
// noise itself leaves only 58-75% of the ridge edges above 75 degrees, and the hot sweeps of
// the annealing scramble more, so "all of them" is not what the model delivers; see
// bench/README.) A single run is one draw of a random process, so the test checks four noise
// and sampler seeds. Measured over seeds 1-16: the quadratic prior leaves at most one of the
// 1800 edges above 75 degrees (none in 12 of 16 runs; the exception is a single folded
// edge off the ridges), its median ridge angle is 24-28 degrees; the square-root prior keeps
// 36-65 of the 120 ridge edges above 75 degrees, median ridge angle 57-79.
TEST(Smooth, QuadraticRoundsRidgesSqrtKeepsThem) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const NoisyCube c(0.3, seed);
    const Topology t = build_topology(c.noisy.F, c.noisy.num_vertices());
    auto ridge_angles = [&](const Positions& V) {
      const auto phi = dihedral_angles(t, V);
      std::vector<double> out;
      for (int e = 0; e < t.num_edges; ++e) {
        const auto [a, b] = t.edge_vertices[e];
        const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
        if (std::find(c.clean.ridge_edges.begin(), c.clean.ridge_edges.end(), key) != c.clean.ridge_edges.end())
          out.push_back(phi[e] / kDeg);
      }
      std::sort(out.begin(), out.end());
      return out;
    };
    const auto above75 = [](const std::vector<double>& x) {
      return std::count_if(x.begin(), x.end(), [](double p) { return p > 75; });
    };
    SmoothOptions o = with_prior(Prior::Quadratic);
    o.iterations = 300;
    o.seed = seed;
    const Positions quad = smooth(c.noisy, o).V;
    EXPECT_LE(above75(dihedral_deg(c.noisy, quad)), 1);
    o.prior.prior = Prior::Sqrt;
    const auto sq = ridge_angles(smooth(c.noisy, o).V);
    const auto qu = ridge_angles(quad);
    ASSERT_EQ(sq.size(), 120u);
    EXPECT_LT(qu[60], 35.0);            // median ridge angle: rounded
    EXPECT_GE(above75(sq), 30);         // a quarter of the ridge edges stay sharp
    EXPECT_GT(sq[60], 2 * qu[60]);      // median ridge angle
  }
}

// Fig. 7.13: without a data term, the curvature prior (proportional to edge length) shrinks
// the ridge model; the angle prior, indifferent to scale, keeps its size. The thesis runs "a
// few quick sweeps"; here 100 sweeps from T0 = 0.5 (at T = 0 no single vertex move of a clean
// ridge lowers the energy, thesis 7.3, and the dummy-sweep T0 roughens the model for both
// priors). One run is a random draw, so the means of 8 sampler seeds are compared. Measured
// over 80 seeds: 8-seed means of the area ratio 0.961-0.976 (curvature) and 0.989-1.016
// (angle); the curvature run has the smaller area for the same seed in 78 of 80.
TEST(Smooth, CurvaturePriorShrinksTheRidgeAnglePriorDoesNot) {
  const Shape ridge = make_ridge(90);
  auto area = [&](const Positions& V) {
    double sum = 0;
    for (int f = 0; f < ridge.mesh.num_faces(); ++f)
      sum += 0.5 * triangle_area_normal(V.row(ridge.mesh.F(f, 0)), V.row(ridge.mesh.F(f, 1)), V.row(ridge.mesh.F(f, 2))).norm();
    return sum;
  };
  const double a0 = area(ridge.mesh.V);
  double curvature = 0, angle = 0;
  const int seeds = 8;
  for (int seed = 1; seed <= seeds; ++seed) {
    SmoothOptions o;
    o.alpha = 0;
    o.t0 = 0.5;
    o.iterations = 100;
    o.stop_fraction = 0;
    o.seed = seed;
    o.prior.prior = Prior::Curvature;
    curvature += area(smooth(ridge.mesh, o).V) / a0 / seeds;
    o.prior.prior = Prior::Angle;
    angle += area(smooth(ridge.mesh, o).V) / a0 / seeds;
  }
  EXPECT_LT(curvature, 0.985);
  EXPECT_NEAR(angle, 1.0, 0.03);
  EXPECT_LT(curvature, angle - 0.01);
}

TEST(Smooth, RejectsOptionsOutsideTheirDomain) {
  const Shape s = make_cube(2);
  auto bad = [&](auto change) {
    SmoothOptions o;
    change(o);
    EXPECT_THROW(smooth(s.mesh, o), UsageError);
  };
  bad([](SmoothOptions& o) { o.alpha = std::nan(""); });
  bad([](SmoothOptions& o) { o.alpha = -1; });
  bad([](SmoothOptions& o) { o.iterations = 0; });
  bad([](SmoothOptions& o) { o.k = 1.5; });
  bad([](SmoothOptions& o) { o.p0 = 1; });
  bad([](SmoothOptions& o) { o.sigma_n = 0; });
  bad([](SmoothOptions& o) { o.t0 = -1.0; });
  bad([](SmoothOptions& o) { o.pinned = {1000}; });
  bad([](SmoothOptions& o) { o.edge_weights = {1, 2}; });
}

TEST(Smooth, PinnedVerticesDoNotMove) {
  const NoisyCube c(0.3, 1);
  SmoothOptions o;
  o.iterations = 10;
  o.pinned = {0, 5, 17};
  const SmoothResult r = smooth(c.noisy, o);
  for (int v : o.pinned) EXPECT_TRUE(r.V.row(v) == c.noisy.V.row(v));
  EXPECT_FALSE(r.V == c.noisy.V);
}
