// The coupled model of thesis ch. 10 on the noisy cube of Fig. 11.5, and `smooth --edges`.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "cli_helpers.h"
#include "mrfmesh/coupled.h"
#include "mrfmesh/distance.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/ridge_metrics.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;
using namespace mrfmesh::test;

namespace {

struct NoisyCube {
  Shape clean = make_cube(10);
  Mesh noisy = clean.mesh;
  Topology topo = build_topology(clean.mesh.F, clean.mesh.num_vertices());
  NoisyCube(double sigma, std::uint64_t seed) { noisy.V = add_gaussian_noise(clean.mesh, sigma, seed); }
};

// The run of Fig. 11.5 (the defaults of CoupledOptions), 60 sweeps to stay fast.
CoupledOptions fig_11_5() {
  CoupledOptions o;
  o.vertex.iterations = 60;
  o.vertex.seed = 7;
  o.edge.seed = 7;
  return o;
}

}  // namespace

// Fig. 11.5: the coupled model removes the noise and keeps the cube's ridges; the pure
// quadratic prior with the same vertex parameters rounds them.
TEST(Coupled, CubeBeatsPureQuadraticPriorAndFindsTheRidges) {
  const NoisyCube c(0.2, 11);
  const CoupledOptions o = fig_11_5();
  const CoupledResult r = smooth_coupled(c.noisy, c.topo, o);
  SmoothOptions pure = o.vertex;
  const SmoothResult q = smooth(c.noisy, c.topo, pure);

  const double err_noisy = mean_normal_error_deg(c.clean.mesh.V, c.noisy.V, c.clean.mesh.F);
  const double err_coupled = mean_normal_error_deg(c.clean.mesh.V, r.V, c.clean.mesh.F);
  const double err_pure = mean_normal_error_deg(c.clean.mesh.V, q.V, c.clean.mesh.F);
  const RidgeScore s = score_ridges(to_edge_labels(c.topo, r.labels), ridge_truth(c.clean));
  std::cout << "normal error (deg): noisy " << err_noisy << ", pure quadratic " << err_pure << ", coupled "
            << err_coupled << "; ridges: " << format_score(s) << "\n";
  EXPECT_LT(err_coupled, err_pure);
  EXPECT_LT(err_coupled, 0.5 * err_noisy);
  EXPECT_GE(s.recall, 0.9);
  EXPECT_GE(s.precision, 0.8);
  EXPECT_EQ(count_flipped_faces(c.clean.mesh.V, r.V, c.clean.mesh.F), 0);
}

// The trace's energies are those of the returned state, evaluated from scratch.
TEST(Coupled, TraceMatchesFullEnergyAndSchedule) {
  const NoisyCube c(0.2, 12);
  CoupledOptions o = fig_11_5();
  o.vertex.iterations = 12;
  o.vertex.stop_fraction = 0;
  o.vertex_only_sweeps = 3;
  o.edges_off_sweeps = 4;
  const CoupledResult r = smooth_coupled(c.noisy, c.topo, o);
  ASSERT_EQ(r.trace.size(), 13u);
  for (const CoupledSweepRecord& row : r.trace) {
    const bool edges_on = row.sweep >= 4 && row.sweep <= 8;
    EXPECT_EQ(row.edge_sweep, edges_on) << row.sweep;
    EXPECT_EQ(row.t_e, edges_on ? 0.05 : 0.0) << row.sweep;
    if (row.sweep <= 3) EXPECT_EQ(row.sharpness, 0.0);
    if (row.sweep > 8) EXPECT_EQ(row.changed_edges, 0);
  }
  // Full evaluation on the l = 1 scale.
  const double l = mean_edge_length(c.topo, c.noisy.V);
  const Eigen::RowVector3d centre = c.noisy.V.colwise().mean();
  const Positions W0 = (c.noisy.V.rowwise() - centre) / l, W = (r.V.rowwise() - centre) / l;
  const EnergyTerms full = vertex_energy(c.topo, c.noisy.F, W0, W, o.vertex.prior, o.vertex.alpha, r.labels);
  EXPECT_NEAR(r.trace.back().likelihood, full.likelihood, 1e-6 * (1 + full.likelihood));
  EXPECT_NEAR(r.trace.back().smoothness, full.smoothness, 1e-6 * (1 + full.smoothness));
  EdgeProcess ep(c.topo, o.edge);
  ep.set_geometry(r.V);
  ep.set_labels(r.labels);
  const EdgeEnergy ee = ep.energy();
  EXPECT_NEAR(r.trace.back().sharpness, ee.sharpness, 1e-6 * (1 + std::abs(ee.sharpness)));
  EXPECT_NEAR(r.trace.back().support, ee.support, 1e-6 * (1 + std::abs(ee.support)));
  // Same options, same result.
  const CoupledResult again = smooth_coupled(c.noisy, c.topo, o);
  EXPECT_EQ(again.V, r.V);
  EXPECT_EQ(again.labels, r.labels);
}

TEST(Coupled, BadOptionsAndAutoAlpha) {
  const NoisyCube c(0.2, 13);
  CoupledOptions o = fig_11_5();
  o.vertex_only_sweeps = 50;
  o.edges_off_sweeps = 20;
  EXPECT_THROW(smooth_coupled(c.noisy, c.topo, o), UsageError);
  o = fig_11_5();
  o.vertex.edge_weights.assign(c.topo.num_edges, 1.0);
  EXPECT_THROW(smooth_coupled(c.noisy, c.topo, o), UsageError);
  // 7.5's rule: the mean initial potential, larger for a noisier input, 0 for a flat one.
  const PriorParams quad{Prior::Quadratic, 1.0};
  const double a = auto_alpha(c.noisy, c.topo, quad);
  EXPECT_GT(a, 0.0);
  EXPECT_GT(a, auto_alpha(c.clean.mesh, c.topo, quad));
}

TEST(CoupledCli, EdgesPresetsAndUsageErrors) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube --n 4 -o " + (d / "c.obj")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.obj") + " -o " + (d / "n.obj") + " --sigma 0.2").code, 0);
  const std::string base = "smooth " + (d / "n.obj") + " -o " + (d / "o.obj") + " ";
  auto r = run_mrfmesh(base + "--method metropolis --edges linear --iterations 5 --no-early-stop --trace " +
                       (d / "t.csv") + " --labels " + (d / "l.csv") + " --ridges " + (d / "r.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string trace = slurp(d / "t.csv");
  EXPECT_EQ(trace.rfind("sweep,likelihood,smoothness,sharpness,support,total,updated_vertices,changed_edges", 0), 0u);
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 1 + 6);
  EXPECT_NO_THROW(read_edge_labels(d / "l.csv"));
  EXPECT_NE(slurp(d / "r.obj").find("\nl "), std::string::npos);
  // A preset implies metropolis; explicit options override it.
  r = run_mrfmesh(base + "--preset thesis-11.5 --iterations 3 --edge-phi0 70 --vertex-only-sweeps 1");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* bad : {"--edges linear", "--method normal-field --edges linear", "--preset thesis-9.9",
                          "--method normal-field --preset thesis-11.5", "--method metropolis --edges foo",
                          "--method metropolis --beta 1", "--method metropolis --edges none --edge-phi0 70",
                          "--method metropolis --edges linear --iterations 4 --vertex-only-sweeps 3 --edges-off-sweeps 2"}) {
    r = run_mrfmesh(base + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
  }
}
