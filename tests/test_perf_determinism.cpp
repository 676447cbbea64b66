// Thread-count independence and exactness of the fast paths of the sweeps (issue 6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mrfmesh/coupled.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"
#include "sample/fast_math.h"
#include "util/threads.h"

using namespace mrfmesh;

namespace {

CoupledResult run_coupled(const Mesh& m, const std::string& edges, int threads, int sweeps) {
  CoupledOptions c;
  c.vertex.threads = threads;
  c.vertex.iterations = sweeps;
  c.vertex.stop_fraction = 0;
  c.vertex.t0 = 0.02;  // some uphill moves, so the acceptance draws matter
  c.edge.formulation = parse_edge_method(edges);
  return smooth_coupled(m, c);
}

}  // namespace

// The proposals' cheap log, sincos and atan2 (fast_math.h) stay within their documented
// errors over their whole domains (they are only used for proposals; energies are exact).
TEST(PerfDeterminism, FastMathWithinStatedErrors) {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0, 1), sym(-1, 1);
  for (int i = 0; i < 200000; ++i) {
    const double x = u(g) * std::pow(10.0, 30 * sym(g)) + 1e-300;
    EXPECT_NEAR(sample::fast::log(x), std::log(x), 1e-9) << x;
    const double a = u(g);
    double c, s;
    sample::fast::sincos_2pi(a, c, s);
    EXPECT_NEAR(c, std::cos(2 * std::numbers::pi * a), 2e-9) << a;
    EXPECT_NEAR(s, std::sin(2 * std::numbers::pi * a), 2e-9) << a;
    const double y = u(g) * std::pow(10.0, 3 * sym(g)), z = sym(g) * std::pow(10.0, 3 * sym(g));
    EXPECT_NEAR(sample::fast::atan2_nonneg_approx(y, z), std::atan2(y, z), 2e-5) << y << " " << z;
  }
  EXPECT_EQ(sample::fast::atan2_nonneg_approx(0, 0), 0.0);
  EXPECT_NEAR(sample::fast::atan2_nonneg_approx(1, 0), std::numbers::pi / 2, 2e-5);
  EXPECT_NEAR(sample::fast::atan2_nonneg_approx(0, -1), std::numbers::pi, 2e-5);
}

// The coupled model with parallel vertex and edge sweeps (continuous Metropolis and binary
// Gibbs edge sweeps) gives bit-identical positions, labels and traces on 1 and 2 threads.
TEST(PerfDeterminism, CoupledOneAndTwoThreadsGiveIdenticalResults) {
  Shape s = make_cube(30);  // 5402 vertices, 16200 edges: the parallel loops split
  s.mesh.V = add_gaussian_noise(s.mesh, 0.2, 5);
  for (const char* edges : {"linear", "linear-binary"}) {
    const CoupledResult one = run_coupled(s.mesh, edges, 1, 6);
    const CoupledResult two = run_coupled(s.mesh, edges, 2, 6);
    EXPECT_TRUE(one.V == two.V) << edges;
    EXPECT_EQ(one.labels, two.labels) << edges;
    ASSERT_EQ(one.trace.size(), two.trace.size());
    for (std::size_t i = 0; i < one.trace.size(); ++i) {
      EXPECT_EQ(one.trace[i].total(), two.trace[i].total()) << edges << " sweep " << i;
      EXPECT_EQ(one.trace[i].changed_edges, two.trace[i].changed_edges);
      EXPECT_EQ(one.trace[i].detected, two.trace[i].detected);
    }
  }
}

// Parallel edge sweeps on their own: 1 and 2 threads, same labels and energies, and the
// incrementally tracked energy equals the full evaluation.
TEST(PerfDeterminism, EdgeSweepsOneAndTwoThreadsGiveIdenticalResults) {
  Shape s = make_cube(30);
  s.mesh.V = add_gaussian_noise(s.mesh, 0.2, 6);
  const Topology topo = build_topology(s.mesh.F, s.mesh.num_vertices());
  for (const char* method : {"linear", "linear-binary"}) {
    EdgeOptions o;
    o.formulation = parse_edge_method(method);
    std::vector<double> labels[2];
    double energy[2] = {0, 0};
    for (int t : {1, 2}) {
      o.threads = t;
      EdgeProcess ep(topo, o);
      ep.init(s.mesh.V);
      EdgeSweepStats last{};
      for (int i = 1; i <= 5; ++i) last = ep.sweep(i, 0.05);
      labels[t - 1] = ep.labels();
      energy[t - 1] = last.energy.total();
      EXPECT_NEAR(last.energy.total(), ep.energy().total(), 1e-9) << method;
    }
    EXPECT_EQ(labels[0], labels[1]) << method;
    EXPECT_EQ(energy[0], energy[1]) << method;
  }
}
