// Vertex-process potentials (thesis 6.3-6.6) on a hand-computed 4-vertex clique, and the
// local energy change against full evaluations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"
#include "sample/local_energy.h"
#include "sample/metropolis.h"
#include "sample/proposal.h"

using namespace mrfmesh;
constexpr double kPi = std::numbers::pi;

namespace {

// The 4-clique of Fig. 6.3: edge (v2, v3) of length 2 on the x axis, face (v1, v2, v3) in
// the z = 0 plane, face (v2, v4, v3) turned by `angle` about the edge.
Mesh hinge(double angle) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 1, -1, 0,                         // v1
      0, 0, 0,                             // v2
      2, 0, 0,                             // v3
      1, std::cos(angle), std::sin(angle);  // v4
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 1, 3, 2;
  return m;
}

double smoothness_of(const Mesh& m, Prior prior, double phi0 = kPi / 3) {
  const Topology t = build_topology(m.F, m.num_vertices());
  return vertex_energy(t, m.F, m.V, m.V, {prior, phi0}, 0.0, {}).smoothness;
}

}  // namespace

TEST(Potentials, HandComputedOnAFourClique) {
  // angle 90 deg: n123 = (0,0,-1), n243 = (0,1,0): |n1-n2|^2 = 2, |n1-n2| = sqrt 2.
  const Mesh m90 = hinge(kPi / 2);
  EXPECT_NEAR(smoothness_of(m90, Prior::Curvature), kPi / 2 * 2, 1e-14);  // phi |e|
  EXPECT_NEAR(smoothness_of(m90, Prior::Angle), kPi / 2, 1e-14);          // phi
  EXPECT_NEAR(smoothness_of(m90, Prior::Quadratic), 2.0, 1e-14);
  EXPECT_NEAR(smoothness_of(m90, Prior::Sqrt), std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(smoothness_of(m90, Prior::Thresholded, kPi / 3), kPi / 3 * 2, 1e-14);  // min(phi, phi0) |e|
  EXPECT_NEAR(smoothness_of(m90, Prior::Thresholded, kPi), kPi / 2 * 2, 1e-14);
  // angle 60 deg: |n1-n2|^2 = 2 - 2 cos 60 = 1.
  const Mesh m60 = hinge(kPi / 3);
  EXPECT_NEAR(smoothness_of(m60, Prior::Curvature), kPi / 3 * 2, 1e-14);
  EXPECT_NEAR(smoothness_of(m60, Prior::Quadratic), 1.0, 1e-14);
  EXPECT_NEAR(smoothness_of(m60, Prior::Sqrt), 1.0, 1e-14);
  EXPECT_NEAR(smoothness_of(m60, Prior::Thresholded, kPi / 4), kPi / 4 * 2, 1e-14);
  // Flat: every prior is zero.
  const Mesh flat = hinge(0);
  for (Prior p : {Prior::Curvature, Prior::Angle, Prior::Quadratic, Prior::Sqrt, Prior::Thresholded})
    EXPECT_NEAR(smoothness_of(flat, p), 0.0, 1e-15);
}

TEST(Potentials, LikelihoodAndEdgeWeights) {
  const Mesh m = hinge(kPi / 2);
  Positions V = m.V;
  V.row(0) += Eigen::RowVector3d(0.1, 0.2, 0.2);  // |d|^2 = 0.09
  V.row(3) += Eigen::RowVector3d(0, 0, 0.5);      // |d|^2 = 0.25
  const Topology t = build_topology(m.F, 4);
  const EnergyTerms e = vertex_energy(t, m.F, m.V, V, {Prior::Angle}, 2.0, {});
  EXPECT_NEAR(e.likelihood, 2.0 * (0.09 + 0.25), 1e-14);
  // eps_e weights the smoothness of edge e (the coupled model's U_V(V|E), thesis 10.1).
  std::vector<double> eps(t.num_edges, 1.0);
  const EnergyTerms full = vertex_energy(t, m.F, m.V, m.V, {Prior::Angle}, 0.0, eps);
  for (int i = 0; i < t.num_edges; ++i)
    if (!t.is_boundary_edge(i)) eps[i] = 0.25;
  EXPECT_NEAR(vertex_energy(t, m.F, m.V, m.V, {Prior::Angle}, 0.0, eps).smoothness, 0.25 * full.smoothness, 1e-15);
}

// The local energy change of random proposals equals the difference of two full energy
// evaluations, for every prior, on a closed mesh and on meshes with boundaries.
TEST(Potentials, LocalEnergyChangeEqualsFullDifference) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> unit(0, 1);
  const Shape shapes[] = {make_cube(4), make_ridge(70), make_edgy()};
  for (const Shape& s : shapes) {
    Mesh m = s.mesh;
    m.V = add_gaussian_noise(s.mesh, 0.2, 3);  // away from exact symmetry
    const Topology t = build_topology(m.F, m.num_vertices());
    const Positions V0 = add_gaussian_noise(s.mesh, 0.3, 4);
    std::vector<double> eps(t.num_edges);
    for (double& w : eps) w = unit(gen);
    for (Prior prior : {Prior::Curvature, Prior::Angle, Prior::Quadratic, Prior::Sqrt, Prior::Thresholded}) {
      const PriorParams pp{prior, 0.5};
      sample::LocalEnergy energy(t, m.F, V0, pp, 0.7, eps);
      Positions V = m.V;
      energy.reset(V);
      sample::Scratch scratch = energy.make_scratch();
      for (int trial = 0; trial < 200; ++trial) {
        const int v = static_cast<int>(unit(gen) * m.num_vertices());
        const Vec3 p = Vec3(V.row(v)) + 0.3 * Vec3(unit(gen) - 0.5, unit(gen) - 0.5, unit(gen) - 0.5);
        const double local = energy.delta(v, p, V, scratch);
        Positions V2 = V;
        V2.row(v) = p.transpose();
        const double before = vertex_energy(t, m.F, V0, V, pp, 0.7, eps).total();
        const double after = vertex_energy(t, m.F, V0, V2, pp, 0.7, eps).total();
        EXPECT_NEAR(local, after - before, 1e-9 * std::abs(after - before) + 1e-12 * std::abs(before))
            << "prior " << static_cast<int>(prior) << " vertex " << v;
        if (trial % 2 == 0) {  // accept half of them, so later trials start from moved states
          energy.commit(v, p, V, scratch);
          EXPECT_NEAR(energy.cached_energy(V).total(), after, 1e-10 * std::abs(after));
        }
      }
    }
  }
}

// The Metropolis test decides exactly as u < exp(-dU/T) (thesis 4.1), also right at the
// boundary, where the cheap rejection bound of metropolis.h must leave the decision to exp.
TEST(Potentials, MetropolisAcceptIsTheExactCriterion) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int boundary = 0;
  for (int i = 0; i < 200000; ++i) {
    const double T = i % 7 == 0 ? 0.0 : std::exp(-6 + 8 * unit(rng));
    const double dU = (unit(rng) - 0.1) * std::exp(-8 + 12 * unit(rng));
    double u = unit(rng);
    if (i % 3 == 0 && T > 0) {  // right next to exp(-dU/T)
      u = std::nextafter(std::exp(-dU / T), i % 2 ? 0.0 : 1.0);
      ++boundary;
    }
    const bool exact = dU < 0 || (T > 0 && u < std::exp(-dU / T));
    ASSERT_EQ(sample::metropolis_accept(dU, T, u), exact) << dU << " " << T << " " << u;
  }
  EXPECT_GT(boundary, 10000);
}
