// mrfmesh smooth on the command line: outputs, trace, reproducibility, usage errors.
#include <gtest/gtest.h>

#include "cli_helpers.h"

using namespace mrfmesh::test;
namespace fs = std::filesystem;

TEST(SmoothCli, WritesMeshAndTraceReproducibly) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.obj")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.obj") + " -o " + (d / "n.obj") + " --sigma 0.3").code, 0);
  const std::string base = "smooth " + (d / "n.obj") + " --iterations 12 --no-early-stop --seed 3 ";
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
  const std::string base = "smooth " + (d / "c.obj") + " -o " + (d / "o.obj") + " ";
  for (const char* bad : {"--iterations 0", "--alpha nan", "--alpha -1", "--prior foo", "--k 0", "--k 2",
                          "--sigma-n 0", "--sigma-n inf", "--p0 1", "--t0 -1", "--t0 1 --p0 0.5", "--phi0 0",
                          "--proposal gauss", "--sweep random", "--stop-fraction 1"}) {
    const auto r = run_mrfmesh(base + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "o.obj"));
}
