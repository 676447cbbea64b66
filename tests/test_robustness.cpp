// Issue 7: mrfmesh is safe on any file. Bad input through the CLI (exit 1, a message naming
// the file, no output, input untouched), repairs, fuzz regressions, degenerate geometry,
// scale invariance, signals, failed writes, absurd parameters and the memory limit.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_helpers.h"
#include "io/atomic_file.h"
#include "io/memory_limit.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/io.h"

namespace fs = std::filesystem;
using mrfmesh::InputError;
using mrfmesh::Mesh;
using mrfmesh::test::run_mrfmesh;
using mrfmesh::test::slurp;
using mrfmesh::test::TempDir;

namespace {

std::string data(const std::string& rel) { return std::string(MRFMESH_TEST_DATA) + "/" + rel; }

std::vector<std::string> dir_entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

// Runs `command INPUT -o OUT extra` on a copy of `file` in a fresh directory, and checks the
// refusal: exit 1, "error: <path>: ..." on stderr with `phrase`, nothing new in the
// directory (no output, no temporary file) and the input bytes unchanged.
void expect_refused(const std::string& rel, const std::string& phrase, const std::string& command,
                    const std::string& extra = "") {
  SCOPED_TRACE(rel + " / " + command);
  TempDir d;
  const std::string name = fs::path(rel).filename().string();
  const std::string input = d / name;
  fs::copy_file(data(rel), input);
  const std::string before = slurp(input);
  const std::string out_ext = command == "ridges" ? ".obj" : fs::path(rel).extension().string();
  const auto r = run_mrfmesh(command + " " + input + " -o " + (d / ("out" + out_ext)) + " " + extra);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("error: " + input + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(phrase), std::string::npos) << r.err;
  EXPECT_EQ(dir_entries(d.path), std::vector<std::string>{name});
  EXPECT_EQ(slurp(input), before);
}

struct BadFile {
  const char* rel;
  const char* phrase;
};

const BadFile kRejected[] = {
    {"io/empty.obj", "the file is empty"},
    {"robust/empty.off", "the file is empty"},
    {"robust/empty.ply", "the file is empty"},
    {"robust/empty.stl", "the file is empty"},
    {"io/garbage.obj", "not a text file"},
    {"robust/garbage.off", "not a text file"},
    {"io/garbage.ply", "not a PLY file"},
    {"robust/garbage.stl", "STL"},
    {"io/truncated.obj", "truncated"},
    {"io/truncated.off", "truncated"},
    {"io/truncated_ascii.ply", "truncated"},
    {"io/truncated_binary.ply", "truncated"},
    {"io/truncated_ascii.stl", "truncated"},
    {"io/truncated_binary.stl", "holds"},
    {"io/huge_count.ply", "1000000000000 vertices"},
    {"robust/huge_count_binary.ply", "1000000000000 vertices"},
    {"robust/huge_count.off", "1000000000000"},
    {"robust/huge_count.stl", "4294967295 triangles"},
    {"io/index_out_of_range.off", "refers to vertex"},
    {"robust/index_out_of_range.ply", "refers to vertex"},
    {"io/negative_index.obj", "refers to vertex"},
    {"robust/negative_index.off", "vertex -1"},
    {"io/nan.obj", "NaN"},
    {"robust/nan.ply", "NaN"},
    {"robust/nan_binary.stl", "NaN"},
    {"io/inf.off", "infinite"},
    {"robust/inf.stl", "infinite"},
    {"io/nonmanifold_edge.obj", "non-manifold edge"},
    {"robust/nonmanifold_edge.off", "non-manifold edge"},
    {"io/mobius.obj", "not orientable"},
    {"io/unknown_format.xyz", "unknown mesh format"},
};

}  // namespace

TEST(Robustness, BadInputIsRefusedByConvert) {
  for (const auto& b : kRejected) expect_refused(b.rel, b.phrase, "convert");
}

TEST(Robustness, BadInputIsRefusedBySmoothNoiseAndRidges) {
  // The reading path is shared; a sample per format and kind through the other commands.
  for (const char* rel : {"io/truncated_binary.ply", "robust/huge_count.stl", "robust/negative_index.off",
                          "io/nan.obj", "io/nonmanifold_edge.obj"}) {
    std::string phrase;
    for (const auto& b : kRejected)
      if (rel == std::string(b.rel)) phrase = b.phrase;
    expect_refused(rel, phrase, "smooth");
    expect_refused(rel, phrase, "smooth", "--method metropolis --iterations 2");
    expect_refused(rel, phrase, "noise", "--sigma 0.1");
    expect_refused(rel, phrase, "ridges");
  }
}

TEST(Robustness, RepairableInputIsRepairedAndReported) {
  struct Repair {
    const char* rel;
    const char* phrase;  // the repair listed on stderr
  };
  const Repair repairs[] = {
      {"io/bowtie.obj", "split"},
      {"io/inconsistent_orientation.obj", "reoriented"},
      {"io/zero_area.obj", "zero area"},
      {"io/repeated_corner.obj", "repeated vertex"},
      {"io/duplicate_face.obj", "duplicate"},
      {"io/unreferenced.off", "unreferenced"},
      {"io/quads.obj", "triangulated"},
      {"robust/polygons.off", "triangulated"},
  };
  for (const auto& rp : repairs) {
    SCOPED_TRACE(rp.rel);
    TempDir d;
    const std::string input = d / fs::path(rp.rel).filename().string();
    fs::copy_file(data(rp.rel), input);
    const std::string before = slurp(input);
    const auto r = run_mrfmesh("convert " + input + " -o " + (d / "out.obj"));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(rp.phrase), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(d / "out.obj"));
    EXPECT_EQ(slurp(input), before);
  }
}

// Valid but unusual meshes: every command either works (finite output) or refuses clearly.
TEST(Robustness, UnusualButValidMeshesWorkWithEveryCommand) {
  for (const char* rel : {"robust/single_triangle.obj", "robust/boundary_strip.obj", "robust/two_components.off",
                          "robust/polygons.off", "io/bowtie.obj"}) {
    SCOPED_TRACE(rel);
    TempDir d;
    const std::string input = d / fs::path(rel).filename().string();
    fs::copy_file(data(rel), input);
    const std::string before = slurp(input);
    for (const std::string& cmd : {std::string("smooth"), std::string("smooth --method metropolis --iterations 3"),
                                   std::string("noise --sigma 0.1"), std::string("convert")}) {
      SCOPED_TRACE(cmd);
      const std::string out = d / "out.obj";
      fs::remove(out);
      const std::string verb = cmd.substr(0, cmd.find(' '));
      const std::string rest = cmd.size() > verb.size() ? cmd.substr(verb.size()) : "";
      const auto r = run_mrfmesh(verb + " " + input + " -o " + out + rest);
      if (r.code == 0) {
        const Mesh m = mrfmesh::read_mesh(out);  // read_mesh refuses NaN / Inf
        EXPECT_TRUE(m.V.allFinite());
      } else {
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_NE(r.err.find(input), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out));
      }
    }
    const auto r = run_mrfmesh("ridges " + input + " -o " + (d / "ridges.obj"));
    EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
    EXPECT_EQ(slurp(input), before);
  }
}

TEST(Robustness, FuzzRegressionsAreRejectedOrRead) {
  const fs::path dir = data("robust/fuzz");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".md") continue;
    SCOPED_TRACE(e.path().string());
    try {
      const Mesh m = mrfmesh::read_mesh(e.path().string());
      EXPECT_TRUE(m.V.allFinite());
    } catch (const InputError& err) {
      EXPECT_EQ(std::string(err.what()).rfind(e.path().string() + ": ", 0), 0u) << err.what();
    }
  }
}

namespace {

// The 10x10 cube (602 vertices), with degenerate geometry put inside its flat sides.
Mesh degenerate_cube(const TempDir& d) {
  EXPECT_EQ(run_mrfmesh("generate cube -o " + (d / "cube.off")).code, 0);
  Mesh m = mrfmesh::read_mesh(d / "cube.off");
  // Vertices inside a side (not on a cube edge): all coordinates strictly inside (-1,1)
  // except one, which is at +-1 (the cube spans [-1,1] or [0,1]: use the bounding box).
  const Eigen::Vector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  auto interior = [&](int v) {
    int on_face = 0;
    for (int c = 0; c < 3; ++c) {
      const double x = m.V(v, c);
      if (x == lo[c] || x == hi[c]) ++on_face;
    }
    return on_face == 1;
  };
  std::vector<int> picked;
  std::vector<bool> touched(m.V.rows(), false);
  for (int f = 0; f < m.F.rows() && picked.size() < 4; ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    if (!interior(a) || !interior(b) || !interior(c) || touched[a] || touched[b] || touched[c]) continue;
    picked.push_back(f);
    for (int v : {a, b, c}) touched[v] = true;
    f += 40;  // far apart
  }
  EXPECT_EQ(picked.size(), 4u);
  if (picked.size() < 4) return m;
  // Zero-length edge: a onto b.
  m.V.row(m.F(picked[0], 0)) = m.V.row(m.F(picked[0], 1));
  // Collinear corners (zero-area face): c onto the midpoint of a and b.
  m.V.row(m.F(picked[1], 2)) = 0.5 * (m.V.row(m.F(picked[1], 0)) + m.V.row(m.F(picked[1], 1)));
  // Sliver: c a hair (1e-9 of an edge) off the midpoint of a and b.
  {
    const Eigen::RowVector3d a = m.V.row(m.F(picked[2], 0)), b = m.V.row(m.F(picked[2], 1)),
                             c = m.V.row(m.F(picked[2], 2));
    const Eigen::RowVector3d mid = 0.5 * (a + b);
    m.V.row(m.F(picked[2], 2)) = mid + 1e-9 * (c - mid);
  }
  // Near-zero area: all three corners within 1e-12 of one point.
  {
    const Eigen::RowVector3d a = m.V.row(m.F(picked[3], 0));
    for (int k = 1; k < 3; ++k) m.V.row(m.F(picked[3], k)) = a + 1e-12 * (m.V.row(m.F(picked[3], k)) - a);
  }
  return m;
}

bool all_finite_numbers_in_obj(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int seen = 0;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream s(line.substr(2));
    double x;
    while (s >> x) {
      if (!std::isfinite(x)) return false;
      ++seen;
    }
    if (!s.eof()) return false;  // "nan" / "inf" fail to parse as a double here
  }
  return seen > 0;
}

}  // namespace

TEST(Robustness, DegenerateTrianglesInsideAGoodMeshGiveFiniteOutput) {
  TempDir d;
  mrfmesh::write_mesh(d / "bad.obj", degenerate_cube(d));
  ASSERT_EQ(run_mrfmesh("noise " + (d / "bad.obj") + " -o " + (d / "noisy.obj") + " --sigma 0.2 --seed 1").code, 0);
  for (const std::string in : {d / "bad.obj", d / "noisy.obj"}) {
    SCOPED_TRACE(in);
    for (const std::string opts : {std::string(""), std::string(" --method metropolis --iterations 5 --seed 2")}) {
      SCOPED_TRACE(opts);
      fs::remove(d / "s.obj");
      const auto r = run_mrfmesh("smooth " + in + " -o " + (d / "s.obj") + opts);
      ASSERT_EQ(r.code, 0) << r.err;
      EXPECT_TRUE(all_finite_numbers_in_obj(d / "s.obj"));
      EXPECT_TRUE(mrfmesh::read_mesh(d / "s.obj").V.allFinite());
    }
    auto r = run_mrfmesh("ridges " + in + " -o " + (d / "r.obj"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(all_finite_numbers_in_obj(d / "r.obj"));
    r = run_mrfmesh("compare " + (d / "bad.obj") + " " + in + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  }
  const auto r = run_mrfmesh("noise " + (d / "bad.obj") + " -o " + (d / "n2.obj") + " --sigma 0.5 --seed 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(all_finite_numbers_in_obj(d / "n2.obj"));
}

// Smoothing commutes with scaling: smooth(s * M) == s * smooth(M) up to round-off, for
// s = 1e-6 and 1e6 (PLY: binary float64, exact).
TEST(Robustness, SmoothingIsScaleInvariant) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate edgy -o " + (d / "e.ply")).code, 0);
  ASSERT_EQ(run_mrfmesh("noise " + (d / "e.ply") + " -o " + (d / "m.ply") + " --sigma 0.2 --seed 4").code, 0);
  const Mesh base = mrfmesh::read_mesh(d / "m.ply");
  for (const std::string opts : {std::string(""), std::string(" --method metropolis --iterations 8 --seed 5")}) {
    SCOPED_TRACE(opts);
    ASSERT_EQ(run_mrfmesh("smooth " + (d / "m.ply") + " -o " + (d / "s1.ply") + opts).code, 0);
    const Mesh ref = mrfmesh::read_mesh(d / "s1.ply");
    const double size = (ref.V.colwise().maxCoeff() - ref.V.colwise().minCoeff()).norm();
    for (double s : {1e-6, 1e6}) {
      SCOPED_TRACE(s);
      Mesh scaled = base;
      scaled.V *= s;
      mrfmesh::write_mesh(d / "ms.ply", scaled);
      const auto r = run_mrfmesh("smooth " + (d / "ms.ply") + " -o " + (d / "ss.ply") + opts);
      ASSERT_EQ(r.code, 0) << r.err;
      const Mesh out = mrfmesh::read_mesh(d / "ss.ply");
      ASSERT_EQ(out.V.rows(), ref.V.rows());
      ASSERT_TRUE(out.V.allFinite());
      const double err = (out.V / s - ref.V).cwiseAbs().maxCoeff();
      EXPECT_LE(err, 1e-9 * size) << "max deviation " << err << " of a mesh of size " << size;
    }
  }
}

namespace {

// Starts mrfmesh ARGS with stderr to `err_path`; SIGINT/SIGTERM at their default action.
pid_t spawn(const std::vector<std::string>& args, const std::string& err_path) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    std::FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    (void)err;
    std::vector<char*> argv{const_cast<char*>(MRFMESH_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(MRFMESH_EXE, argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace

TEST(Robustness, SignalDuringSmoothLeavesNoOutput) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube --n 60 -o " + (d / "big.off")).code, 0);
  const std::string before = slurp(d / "big.off");
  for (int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    const pid_t pid = spawn({"smooth", d / "big.off", "-o", d / "out.off", "--method", "metropolis", "--iterations",
                             "100000", "--no-early-stop"},
                            d.path.string() + "/../" + d.path.filename().string() + ".err");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const std::string err_file = d.path.string() + "/../" + d.path.filename().string() + ".err";
    const std::string err = slurp(err_file);
    fs::remove(err_file);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_NE(err.find(sig == SIGINT ? "interrupted" : "terminated"), std::string::npos) << err;
    EXPECT_EQ(dir_entries(d.path), std::vector<std::string>{"big.off"});
    EXPECT_EQ(slurp(d / "big.off"), before);
  }
}

TEST(Robustness, SignalHandlerRemovesTheTemporaryFileOfAWriteInProgress) {
  TempDir d;
  bool checked = false;
  EXPECT_THROW(mrfmesh::io::write_file_atomically(d / "x.txt",
                                                  [&](std::ostream& out) {
                                                    out << "partial";
                                                    EXPECT_EQ(dir_entries(d.path).size(), 1u);  // the temporary
                                                    mrfmesh::io::remove_pending_temporary_file();
                                                    EXPECT_TRUE(dir_entries(d.path).empty());
                                                    checked = true;
                                                  }),
               InputError);
  EXPECT_TRUE(checked);
  EXPECT_TRUE(dir_entries(d.path).empty());
  // After a completed write there is nothing pending: the output stays.
  mrfmesh::io::write_file_atomically(d / "y.txt", [](std::ostream& out) { out << "ok"; });
  mrfmesh::io::remove_pending_temporary_file();
  EXPECT_EQ(slurp(d / "y.txt"), "ok");
}

TEST(Robustness, FullDiskAndUnwritablePathsGiveAClearError) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off")).code, 0);
  // A full disk: the file size limit makes write(2) fail with EFBIG, as ENOSPC would.
  const std::string cmd = "bash -c 'ulimit -f 1; trap \"\" XFSZ; exec " + std::string(MRFMESH_EXE) + " convert " +
                          (d / "c.off") + " -o " + (d / "out.obj") + "' 2>" + (d / "err");
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = slurp(d / "err");
  EXPECT_NE(err.find(d / "out.obj"), std::string::npos) << err;
  EXPECT_NE(err.find("write failed"), std::string::npos) << err;
  fs::remove(d / "err");
  EXPECT_EQ(dir_entries(d.path), std::vector<std::string>{"c.off"});
  // A directory that does not exist, and a regular file used as a directory.
  for (const std::string out : {d / "no/such/dir/x.obj", d / "c.off/x.obj"}) {
    const auto r = run_mrfmesh("smooth " + (d / "c.off") + " -o " + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(out + ": cannot write"), std::string::npos) << r.err;
  }
  EXPECT_EQ(dir_entries(d.path), std::vector<std::string>{"c.off"});
}

TEST(Robustness, AbsurdParametersAreUsageErrors) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off")).code, 0);
  const std::string io = (d / "c.off") + " -o " + (d / "o.off");
  for (const std::string args :
       {"noise " + io + " --sigma -1", "noise " + io + " --sigma nan", "noise " + io + " --sigma inf",
        "smooth " + io + " --method metropolis --alpha nan", "smooth " + io + " --method metropolis --alpha -1",
        "smooth " + io + " --method metropolis --iterations 0", "smooth " + io + " --method metropolis --iterations -3",
        "smooth " + io + " --method metropolis --prior nonsense", "smooth " + io + " --method nonsense",
        "smooth " + io + " --rounds 0", "smooth " + io + " --lambda nan", "ridges " + (d / "c.off") + " -o " + (d / "r.obj") + " --beta nan",
        "generate cube --n 0 -o " + (d / "g.off"), "generate cube --n -5 -o " + (d / "g.off")}) {
    SCOPED_TRACE(args);
    const auto r = run_mrfmesh(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  EXPECT_EQ(dir_entries(d.path), std::vector<std::string>{"c.off"});
}

TEST(Robustness, InputThatWouldNotFitInMemoryIsRefused) {
  TempDir d;
  ASSERT_EQ(run_mrfmesh("generate cube -o " + (d / "c.off")).code, 0);  // 602 vertices, 1200 faces
  const std::string before = slurp(d / "c.off");
  // (run_mrfmesh puts the executable first; the environment assignment must come before it.)
  const std::string cmd = "MRFMESH_MEMORY_LIMIT=100000 " + std::string(MRFMESH_EXE) + " smooth " + (d / "c.off") +
                          " -o " + (d / "o.off") + " 2>" + (d / "err");
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = slurp(d / "err");
  EXPECT_NE(err.find((d / "c.off") + ": too large for the memory available"), std::string::npos) << err;
  EXPECT_NE(err.find("602 vertices"), std::string::npos) << err;
  fs::remove(d / "err");
  EXPECT_EQ(dir_entries(d.path), std::vector<std::string>{"c.off"});
  EXPECT_EQ(slurp(d / "c.off"), before);
  // With the real limit, the same mesh is fine, and a 10^12-vertex claim is refused without
  // reserving memory (by the reader, before the memory check).
  EXPECT_GT(mrfmesh::io::available_memory_bytes(), 1000000u);
  EXPECT_NO_THROW(mrfmesh::io::check_fits_in_memory("m.off", 1000, 2000));
  try {
    mrfmesh::io::check_fits_in_memory("m.off", 1000000000000ull, 2000000000000ull);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.off: too large for the memory available"), std::string::npos) << e.what();
  }
}
