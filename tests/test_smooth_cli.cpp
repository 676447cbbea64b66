// mrfmesh smooth on the command line: outputs, trace, reproducibility, usage errors.
#include <gtest/gtest.h>

#include "cli_helpers.h"
#include "mrfmesh/edge_labels.h"

using namespace mrfmesh::test;
namespace fs = std::filesystem;

TEST(SmoothCli, WritesMeshAndTraceReproducibly) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.obj")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.obj") + " -o " + (d / "n.obj") + " --sigma 0.3").code, 0);
  const std::string base = "smooth " + (d / "n.obj") + " --method metropolis --iterations 12 --no-early-stop --seed 3 ";
  auto r = run_mrfmesh(base + "-o " + (d / "a.obj") + " --trace " + (d / "t.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_mrfmesh(base + "-o " + (d / "b.obj")).code, 0);
  EXPECT_EQ(slurp(d / "a.obj"), slurp(d / "b.obj"));
  const std::string trace = slurp(d / "t.csv");
  EXPECT_EQ(trace.rfind("sweep,temperature,likelihood,smoothness,total,accepted,accepted_fraction\n", 0), 0u);
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 1 + 13);  // header, input state, 12 sweeps
  for (const char* prior : {"angle", "quadratic", "sqrt", "thresholded"}) {
    r = run_mrfmesh(base + "-o " + (d / "p.ply") + " --prior " + prior + " --t0 0 --proposal face --sweep synchronous");
    EXPECT_EQ(r.code, 0) << prior << r.err;
  }
}

TEST(SmoothCli, AbsurdParametersAreUsageErrors) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube --n 3 -o " + (d / "c.obj")).code, 0);
  const std::string base = "smooth " + (d / "c.obj") + " -o " + (d / "o.obj") + " --method metropolis ";
  for (const char* bad : {"--iterations 0", "--alpha nan", "--alpha -1", "--prior foo", "--k 0", "--k 2",
                          "--sigma-n 0", "--sigma-n inf", "--p0 1", "--t0 -1", "--t0 1 --p0 0.5", "--phi0 0",
                          "--proposal gauss", "--sweep random", "--stop-fraction 1"}) {
    const auto r = run_mrfmesh(base + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "o.obj"));
}

TEST(SmoothCli, DefaultMethodWritesMeshLabelsAndRidges) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off") + " --labels " + (d / "truth.csv")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.off") + " -o " + (d / "n.off") + " --sigma 0.1").code, 0);
  const auto r = run_mrfmesh("smooth " + (d / "n.off") + " -o " + (d / "s.off") + " --labels " + (d / "l.csv") +
                             " --ridges " + (d / "r.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  const mrfmesh::EdgeLabels labels = mrfmesh::read_edge_labels(d / "l.csv");
  const mrfmesh::EdgeLabels truth = mrfmesh::read_edge_labels(d / "truth.csv");
  ASSERT_EQ(labels.edges, truth.edges);
  int found = 0, extra = 0;
  for (size_t e = 0; e < labels.edges.size(); ++e) {
    found += labels.labels[e] < 0.5 && truth.labels[e] < 0.5;
    extra += labels.labels[e] < 0.5 && truth.labels[e] >= 0.5;
  }
  EXPECT_GE(found, 118);  // recall >= 98% of the cube's 120 ridge edges at this noise level
  EXPECT_LE(extra, 3);
  const std::string ridges = slurp(d / "r.obj");
  size_t lines = 0;
  for (size_t p = ridges.find("\nl "); p != std::string::npos; p = ridges.find("\nl ", p + 1)) ++lines;
  EXPECT_EQ(lines, static_cast<size_t>(found + extra));
  // Options of the other method are refused rather than ignored.
  EXPECT_EQ(run_mrfmesh("smooth " + (d / "n.off") + " -o " + (d / "x.off") + " --prior sqrt").code, 2);
  EXPECT_EQ(run_mrfmesh("smooth " + (d / "n.off") + " -o " + (d / "x.off") + " --method metropolis --rounds 3").code, 2);
  EXPECT_EQ(run_mrfmesh("smooth " + (d / "n.off") + " -o " + (d / "x.off") + " --pin 5000").code, 2);
  EXPECT_FALSE(fs::exists(d / "x.off"));
}
