// `mrfmesh ridges`: outputs, truth scoring and option checking (issue 4).
#include <gtest/gtest.h>

#include <sstream>

#include "cli_helpers.h"
#include "mrfmesh/edge_labels.h"

using namespace mrfmesh::test;
namespace fs = std::filesystem;

namespace {

struct ObjCounts {
  int v = 0, l = 0;
  bool indices_valid = true;
};

ObjCounts count_obj(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  ObjCounts c;
  std::vector<std::string> edges;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++c.v;
    if (line.rfind("l ", 0) == 0) {
      ++c.l;
      std::istringstream s(line.substr(2));
      int a = 0, b = 0;
      s >> a >> b;
      c.indices_valid &= a >= 1 && b >= 1 && a <= c.v && b <= c.v && a != b;
    }
  }
  return c;
}

struct Cube {
  TempDir d;
  std::string mesh = d / "cube.off", truth = d / "truth.csv", noisy = d / "noisy.off";
  Cube() {
    EXPECT_EQ(run_mrfmesh("generate cube -q -o " + mesh + " --labels " + truth).code, 0);
    EXPECT_EQ(run_mrfmesh("noise -q " + mesh + " -o " + noisy + " --sigma 0.1 --seed 3").code, 0);
  }
};

}  // namespace

TEST(RidgesCli, WritesObjLabelsAndTrace) {
  Cube c;
  const auto r = run_mrfmesh("ridges -q " + c.mesh + " -o " + (c.d / "r.obj") + " --labels " + (c.d / "l.csv") +
                             " --trace " + (c.d / "t.csv") + " --method linear --phi0 60 --seed 4");
  ASSERT_EQ(r.code, 0) << r.err;
  const ObjCounts obj = count_obj(c.d / "r.obj");
  EXPECT_EQ(obj.v, 602);
  EXPECT_EQ(obj.l, 120);
  EXPECT_TRUE(obj.indices_valid);
  // The labels CSV: header, one row per edge (v0 < v1), as many detected rows as 'l' lines.
  EXPECT_EQ(slurp(c.d / "l.csv").rfind("v0,v1,label\n", 0), 0u);
  const mrfmesh::EdgeLabels labels = mrfmesh::read_edge_labels(c.d / "l.csv");
  EXPECT_EQ(labels.edges.size(), 1800u);
  int detected = 0;
  for (size_t i = 0; i < labels.edges.size(); ++i) {
    EXPECT_LT(labels.edges[i][0], labels.edges[i][1]);
    detected += labels.labels[i] < 0.5;
  }
  EXPECT_EQ(detected, obj.l);
  const std::string trace = slurp(c.d / "t.csv");
  EXPECT_EQ(trace.rfind("sweep,temperature,sharpness,support,total,changed,flipped,detected\n", 0), 0u);
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 1 + 1 + 10);  // header, initial state, 10 sweeps
}

TEST(RidgesCli, ObjLinesMatchDetectedEdgesOnNoisyMesh) {
  Cube c;
  for (const char* method : {"threshold", "linear-binary", "support", "quadratic-difference"}) {
    const auto r = run_mrfmesh(std::string("ridges -q ") + c.noisy + " -o " + (c.d / "r.obj") + " --labels " +
                               (c.d / "l.csv") + " --method " + method + " --phi0 70");
    ASSERT_EQ(r.code, 0) << method << ": " << r.err;
    const mrfmesh::EdgeLabels labels = mrfmesh::read_edge_labels(c.d / "l.csv");
    int detected = 0;
    for (double x : labels.labels) detected += x < 0.5;
    EXPECT_EQ(count_obj(c.d / "r.obj").l, detected) << method;
  }
}

TEST(RidgesCli, TruthFromCleanMeshOrLabels) {
  Cube c;
  auto r = run_mrfmesh("ridges -q " + c.mesh + " -o " + (c.d / "r.obj") + " --method threshold --phi0 60 --truth " +
                       c.mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("precision 1.0000 recall 1.0000 F1 1.0000"), std::string::npos) << r.out;
  r = run_mrfmesh("ridges -q " + c.noisy + " -o " + (c.d / "r.obj") + " --method linear --phi0 80 --truth " + c.truth);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("truth 120"), std::string::npos) << r.out;
  // --truth-phi0 thresholds the clean mesh independently of --phi0: above 90 nothing is a ridge.
  r = run_mrfmesh("ridges -q " + c.mesh + " -o " + (c.d / "r.obj") + " --truth " + c.mesh + " --truth-phi0 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("truth 0,"), std::string::npos) << r.out;
}

TEST(RidgesCli, BadParametersExitWith2AndWriteNothing) {
  Cube c;
  const std::string base = "ridges -q " + c.mesh + " -o " + (c.d / "r.obj") + " --labels " + (c.d / "l.csv");
  for (const char* bad : {"--phi0 -5", "--phi0 0", "--phi0 nan", "--phi0 200", "--theta0 -1", "--theta0 181",
                          "--beta -1", "--beta inf", "--s 0", "--gamma -2", "--temperature -0.1", "--k 0", "--k 1.5",
                          "--iterations -1", "--step 0", "--method cubic", "--method"}) {
    const auto r = run_mrfmesh(base + " " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(c.d / "r.obj")) << bad;
    EXPECT_FALSE(fs::exists(c.d / "l.csv")) << bad;
  }
  EXPECT_EQ(run_mrfmesh("ridges -q " + c.mesh).code, 2);  // -o is required
}

TEST(RidgesCli, TruthOfAnotherMeshExitsWith1AndWritesNothing) {
  Cube c;
  const std::string small = c.d / "small.off";
  ASSERT_EQ(run_mrfmesh("generate cube -q --n 3 -o " + small).code, 0);
  const auto r = run_mrfmesh("ridges -q " + c.mesh + " -o " + (c.d / "r.obj") + " --truth " + small);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("small.off"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(c.d / "r.obj"));
  EXPECT_NE(run_mrfmesh("--help").out.find("ridges"), std::string::npos);
}
