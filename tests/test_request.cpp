// The request layer (request.h): what the command line and Python both run. It must give
// exactly what the solvers give when called directly, and refuse bad requests by name.
#include <gtest/gtest.h>

#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/request.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"

using namespace mrfmesh;

namespace {

Mesh noisy_cube() {
  Shape s = make_cube(6);
  s.mesh.V = add_gaussian_noise(s.mesh, 0.2, 3);
  return s.mesh;
}

}  // namespace

TEST(Request, RunsWhatTheSolversRun) {
  const Mesh mesh = noisy_cube();
  const Topology t = build_topology(mesh.F, mesh.num_vertices());

  SmoothRequest q;  // auto
  const SmoothOutcome a = run_smooth(mesh, t, q);
  const DenoiseResult d = denoise(mesh, t);
  EXPECT_TRUE(a.V == d.V);
  EXPECT_EQ(a.labels, d.labels);
  EXPECT_NE(a.summary.find("normal-field"), std::string::npos) << a.summary;

  q.method = "normal-field";
  q.phi0_deg = 50;
  q.pin = {0, 7};
  const SmoothOutcome n = run_smooth(mesh, t, q);
  NormalMrfOptions no;
  no.phi0 = 50 * kDeg;
  no.pinned = {0, 7};
  const NormalMrfResult nr = smooth_normal_mrf(mesh, t, no);
  EXPECT_TRUE(n.V == nr.V);
  EXPECT_EQ(n.normal_field_trace.size(), nr.trace.size());
  EXPECT_TRUE(n.V.row(7) == mesh.V.row(7));

  SmoothRequest m;
  m.method = "metropolis";
  m.prior = "quadratic";
  m.vertex.iterations = 3;
  const SmoothOutcome mo = run_smooth(mesh, t, m);
  SmoothOptions so;
  so.prior = {Prior::Quadratic, 60 * kDeg};
  so.iterations = 3;
  EXPECT_TRUE(mo.V == smooth(mesh, t, so).V);
  EXPECT_EQ(mo.vertex_trace.size(), 4u);  // the input and three sweeps
  EXPECT_TRUE(mo.labels.empty());
  m.edges = "linear";
  EXPECT_EQ(run_smooth(mesh, t, m).labels.size(), static_cast<size_t>(t.num_edges));
}

TEST(Request, RefusesBadRequestsByName) {
  const Mesh mesh = noisy_cube();
  const Topology t = build_topology(mesh.F, mesh.num_vertices());
  const auto message = [&](const SmoothRequest& q) {
    try {
      run_smooth(mesh, t, q);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SmoothRequest q;
  q.method = "magic";
  EXPECT_NE(message(q).find("unknown method 'magic'"), std::string::npos);
  q.method = "metropolis";
  q.prior = "cubic";
  EXPECT_NE(message(q).find("unknown prior 'cubic'"), std::string::npos);
  q.prior = "angle";
  q.edges = "zigzag";
  EXPECT_NE(message(q).find("zigzag"), std::string::npos);
  SmoothRequest p;
  p.pin = {mesh.num_vertices()};
  EXPECT_NE(message(p).find("does not exist"), std::string::npos);
}

// The one table of which option belongs to which method (both front ends word the message).
TEST(Request, MisplacedOptions) {
  EXPECT_FALSE(misplaced_option("auto", "none", {"rounds", "lambda_", "threads", "pin"}));
  const auto a = misplaced_option("auto", "none", {"rounds", "alpha"});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->option, "alpha");
  EXPECT_EQ(a->belongs_to, "metropolis");
  const auto b = misplaced_option("low-pass", "none", {"lambda_"});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->belongs_to, "auto or normal-field");
  const auto c = misplaced_option("metropolis", "none", {"alpha", "beta"});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->option, "beta");
  EXPECT_TRUE(c->belongs_to.empty());  // needs an edge process
  EXPECT_FALSE(misplaced_option("metropolis", "linear", {"alpha", "beta", "edge_k"}));
  // Another method's option is reported before a missing edge process.
  const auto d = misplaced_option("metropolis", "none", {"beta", "rounds"});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->option, "rounds");
}
