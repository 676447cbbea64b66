// Command-line conventions (issue 2 item 7): help, version, exit codes, atomic outputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.h"

using namespace mrfmesh::test;
namespace fs = std::filesystem;

TEST(Cli, HelpAndVersion) {
  auto r = run_mrfmesh("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("noise"), std::string::npos);
  EXPECT_NE(r.out.find("compare"), std::string::npos);
  r = run_mrfmesh("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("0."), std::string::npos);
  for (const char* cmd : {"noise", "compare", "generate", "convert", "demo"}) {
    r = run_mrfmesh(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("--"), std::string::npos) << cmd;
  }
  r = run_mrfmesh("convert --help");
  EXPECT_NE(r.out.find("float32"), std::string::npos) << "binary STL precision is stated in the help";
}

TEST(Cli, UsageErrorsExitWith2) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off")).code, 0);
  EXPECT_EQ(run_mrfmesh("").code, 2);
  EXPECT_EQ(run_mrfmesh("frobnicate").code, 2);
  EXPECT_EQ(run_mrfmesh("noise " + (d / "c.off") + " -o " + (d / "n.off") + " --sigma -1").code, 2);
  EXPECT_EQ(run_mrfmesh("noise " + (d / "c.off") + " -o " + (d / "n.off") + " --sigma nan").code, 2);
  EXPECT_EQ(run_mrfmesh("noise " + (d / "c.off") + " -o " + (d / "n.off") + " --sigma 0.1 --direction up").code, 2);
  EXPECT_EQ(run_mrfmesh("noise " + (d / "c.off") + " -o " + (d / "n.off")).code, 2);  // --sigma is required
  EXPECT_EQ(run_mrfmesh("generate torus -o " + (d / "s.off")).code, 2);
  EXPECT_FALSE(fs::exists(d / "n.off"));
  const auto r = run_mrfmesh("noise " + (d / "missing.off") + " -o " + (d / "n.off") + " --sigma 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.off"), std::string::npos);
}

TEST(Cli, BadInputExitsWith1AndWritesNothing) {
  TempDir d;
  {
    std::ofstream(d / "bad.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";  // truncated
  }
  const std::string before = slurp(d / "bad.off");
  auto r = run_mrfmesh("noise " + (d / "bad.off") + " -o " + (d / "out.off") + " --sigma 0.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.off"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out.off"));
  EXPECT_EQ(slurp(d / "bad.off"), before);
  // Unknown output format: error, nothing written, no temporary left behind.
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off")).code, 0);
  r = run_mrfmesh("convert " + (d / "c.off") + " -o " + (d / "c.xyz"));
  EXPECT_EQ(r.code, 1);
  EXPECT_FALSE(fs::exists(d / "c.xyz"));
  // Unwritable output path.
  r = run_mrfmesh("convert " + (d / "c.off") + " -o " + (d / "no/such/dir/c.obj"));
  EXPECT_EQ(r.code, 1);
  int files = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(d.path)) ++files;
  EXPECT_EQ(files, 2);  // bad.off and c.off only
}

TEST(Cli, NoiseIsReproducibleAndKeepsConnectivity) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.obj")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.obj") + " -o " + (d / "a.obj") + " --sigma 0.3 --seed 5").code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.obj") + " -o " + (d / "b.obj") + " --sigma 0.3 --seed 5").code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.obj") + " -o " + (d / "c2.obj") + " --sigma 0.3 --seed 6").code, 0);
  EXPECT_EQ(slurp(d / "a.obj"), slurp(d / "b.obj"));
  EXPECT_NE(slurp(d / "a.obj"), slurp(d / "c2.obj"));
  const auto r = run_mrfmesh("compare " + (d / "c.obj") + " " + (d / "a.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"hausdorff", "mean", "rms", "hausdorff_l", "mean_l", "rms_l", "normal_error_deg"})
    EXPECT_TRUE(j.contains(key)) << key;
  // sigma = 0.3 l per coordinate: the mean vertex-to-surface distance is a fraction of l.
  EXPECT_GT(j["mean_l"].get<double>(), 0.05);
  EXPECT_LT(j["mean_l"].get<double>(), 0.5);
  EXPECT_GT(j["normal_error_deg"].get<double>(), 1.0);
}

TEST(Cli, CompareOfAMeshWithItselfIsZero) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate edgy -o " + (d / "e.ply")).code, 0);
  const auto r = run_mrfmesh("compare " + (d / "e.ply") + " " + (d / "e.ply") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hausdorff"].get<double>(), 0.0);
  EXPECT_EQ(j["normal_error_deg"].get<double>(), 0.0);
  EXPECT_EQ(j["flipped_faces"].get<int>(), 0);
}

TEST(Cli, GenerateWritesGroundTruthLabels) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off") + " --labels " + (d / "l.csv")).code, 0);
  const std::string csv = slurp(d / "l.csv");
  EXPECT_EQ(csv.rfind("v0,v1,label\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1801);
}

TEST(Cli, DemoRunsWithoutInput) {
  TempDir d;
  const auto r = run_mrfmesh("demo -q -o " + (d / "demo"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("symmetric"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "demo/cube_noisy.off"));
}

// An output that is the input (issue 15 item 5): refused by path, symbolic and hard link,
// the input's bytes unchanged; --in-place allows it for the mesh output; two outputs of one
// command naming one file are refused too.
TEST(Cli, OutputThatIsTheInputIsRefused) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "c.off") + " -o " + (d / "n.off") + " --sigma 0.2").code, 0);
  const std::string input = d / "n.off";
  const std::string bytes = slurp(input);
  fs::create_symlink(input, d / "soft.off");
  fs::create_hard_link(input, d / "hard.off");
  for (const std::string& out : {input, d / "soft.off", d / "hard.off", d / "./n.off"}) {
    for (const std::string& cmd : {"smooth " + input + " -o " + out, "convert " + input + " -o " + out,
                                   "noise " + input + " -o " + out + " --sigma 0.1"}) {
      const auto r = run_mrfmesh(cmd);
      EXPECT_EQ(r.code, 2) << cmd;
      EXPECT_NE(r.err.find("is the input file"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("--in-place"), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(run_mrfmesh("ridges " + input + " -o " + input).code, 2);
  EXPECT_EQ(run_mrfmesh("smooth " + input + " -o " + (d / "s.off") + " --labels " + input).code, 2);
  EXPECT_TRUE(slurp(input) == bytes);
  auto r = run_mrfmesh("smooth " + input + " -o " + (d / "s.off") + " --labels " + (d / "x.csv") + " --ridges " + (d / "x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("name the same file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.off"));
  r = run_mrfmesh("smooth " + input + " -o " + input + " --in-place");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(slurp(input) != bytes);  // replaced by the smoothed mesh
}
