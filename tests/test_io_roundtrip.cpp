// Writing and reading back meshes in every format and encoding, and the atomic write.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/io.h"

namespace fs = std::filesystem;
using mrfmesh::Encoding;
using mrfmesh::InputError;
using mrfmesh::Mesh;
using mrfmesh::ReadReport;

namespace {

// A fresh directory per test, removed afterwards.
class IoTempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    dir_ = fs::temp_directory_path() / ("mrfmesh_io_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// Doubles that are easy to get wrong in text: non-terminating binary fractions, extreme
// exponents, subnormals, negative zero, 17 significant digits.
std::vector<double> awkward_values(bool float_range) {
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                1e-300,
                                -123456.789012345678,
                                -0.0,
                                0.30000000000000004,
                                std::nextafter(1.0, 2.0),
                                3.141592653589793,
                                -1e-5,
                                6.02214076e23,
                                9007199254740992.0,
                                float_range ? 3.0e38 : 1e300,
                                float_range ? 1.5e-38 : 5e-324,
                                float_range ? -2.5e-40 : -2.2250738585072014e-308};
  // Random doubles with full mantissas; for float32 tests, random floats widened.
  std::mt19937_64 rng(12345);
  while (values.size() < 24) {
    const double x = float_range ? static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(rng())))
                                 : std::bit_cast<double>(rng());
    if (std::isfinite(x)) values.push_back(x);
  }
  return values;
}

// A 5 x 5 grid of vertices (x, y distinct by at least 0.75, so float rounding can neither
// merge vertices nor flatten a face), z from the awkward values, vertices numbered in the
// order the faces first use them (so STL welding reproduces the numbering).
Mesh awkward_mesh(bool float_range) {
  const int n = 5;
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      faces.push_back({a, b, d});
      faces.push_back({a, d, c});
    }
  std::vector<int> order(n * n, -1);
  int next = 0;
  for (auto& f : faces)
    for (int& v : f) {
      if (order[v] < 0) order[v] = next++;
      v = order[v];
    }
  const std::vector<double> z = awkward_values(float_range);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> jitter(0.0, 0.25);
  Mesh mesh;
  mesh.V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = order[j * n + i];
      mesh.V(v, 0) = i + jitter(rng);
      mesh.V(v, 1) = -j - jitter(rng);
      mesh.V(v, 2) = z[v % z.size()];
    }
  mesh.F.resize(static_cast<int>(faces.size()), 3);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) mesh.F(f, k) = faces[f][k];
  return mesh;
}

double to_float32(double x) { return static_cast<double>(static_cast<float>(x)); }

// Bitwise, so that -0.0 and 0.0 differ.
::testing::AssertionResult same_bits(double expected, double actual) {
  if (std::bit_cast<std::uint64_t>(expected) == std::bit_cast<std::uint64_t>(actual))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected " << std::hexfloat << expected << ", got " << actual;
}

struct FormatCase {
  const char* name;
  const char* file;
  Encoding encoding;
  bool float32;  // binary STL: positions are rounded to float32
};

class RoundTrip : public IoTempDir, public ::testing::WithParamInterface<FormatCase> {};

TEST_P(RoundTrip, ReproducesPositionsAndFacesExactly) {
  const FormatCase& c = GetParam();
  const bool stl = std::string(c.file).ends_with(".stl");
  const Mesh mesh = awkward_mesh(c.float32);
  mrfmesh::write_mesh(path(c.file), mesh, c.encoding);

  ReadReport report;
  const Mesh back = mrfmesh::read_mesh(path(c.file), &report);
  ASSERT_EQ(back.num_vertices(), mesh.num_vertices());
  ASSERT_EQ(back.num_faces(), mesh.num_faces());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double expected = c.float32 ? to_float32(mesh.V(v, k)) : mesh.V(v, k);
      EXPECT_TRUE(same_bits(expected, back.V(v, k))) << "vertex " << v << " coordinate " << k;
    }
  EXPECT_EQ(back.F, mesh.F);
  if (stl) {
    EXPECT_EQ(report.repairs, std::vector<std::string>{"merged 96 STL corners into 25 vertices"});
  } else {
    EXPECT_TRUE(report.repairs.empty()) << report.repairs.front();
  }
  EXPECT_FALSE(report.vertices_renumbered);
  EXPECT_EQ(listing(), std::vector<std::string>{c.file}) << "no temporary file may remain";
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RoundTrip,
                         ::testing::Values(FormatCase{"obj", "mesh.obj", Encoding::Default, false},
                                           FormatCase{"off", "mesh.off", Encoding::Ascii, false},
                                           FormatCase{"ply_ascii", "mesh.ply", Encoding::Ascii, false},
                                           FormatCase{"ply_binary", "mesh.ply", Encoding::Binary, false},
                                           FormatCase{"stl_ascii", "mesh.stl", Encoding::Ascii, false},
                                           FormatCase{"stl_binary", "mesh.stl", Encoding::Binary, true}),
                         [](const auto& info) { return std::string(info.param.name); });

Mesh one_triangle() {
  Mesh mesh;
  mesh.V.resize(3, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 0, 2, 0;
  mesh.F.resize(1, 3);
  mesh.F << 0, 1, 2;
  return mesh;
}

template <class T>
void append_le(std::string& out, T value) {
  const auto bits = std::bit_cast<std::conditional_t<sizeof(T) == 8, std::uint64_t,
                                                      std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint16_t>>>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
}

using IoWrite = IoTempDir;

TEST_F(IoWrite, BinaryPlyIsByteExactLittleEndian) {
  mrfmesh::write_mesh(path("t.ply"), one_triangle());  // Default: binary
  std::string expected =
      "ply\nformat binary_little_endian 1.0\ncomment written by mrfmesh\nelement vertex 3\n"
      "property double x\nproperty double y\nproperty double z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (double x : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0}) append_le(expected, x);
  expected.push_back('\x03');
  for (std::int32_t i : {0, 1, 2}) append_le(expected, i);
  EXPECT_EQ(slurp(path("t.ply")), expected);
}

TEST_F(IoWrite, BinaryStlIsByteExactLittleEndian) {
  mrfmesh::write_mesh(path("t.stl"), one_triangle());  // Default: binary
  std::string expected = "binary STL written by mrfmesh";
  expected.resize(80, '\0');
  append_le(expected, std::uint32_t{1});
  for (float x : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 2.f, 0.f}) append_le(expected, x);
  append_le(expected, std::uint16_t{0});
  EXPECT_EQ(slurp(path("t.stl")), expected);
}

TEST_F(IoWrite, TextFormatsLookAsDocumented) {
  mrfmesh::write_mesh(path("t.obj"), one_triangle());
  EXPECT_EQ(slurp(path("t.obj")), "v 0 0 0\nv 1 0 0\nv 0 2 0\nf 1 2 3\n");
  mrfmesh::write_mesh(path("t.off"), one_triangle());
  EXPECT_EQ(slurp(path("t.off")), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 2 0\n3 0 1 2\n");
  mrfmesh::write_mesh(path("t.stl"), one_triangle(), Encoding::Ascii);
  EXPECT_EQ(slurp(path("t.stl")),
            "solid mrfmesh\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
            "      vertex 0 2 0\n    endloop\n  endfacet\nendsolid mrfmesh\n");
}

TEST_F(IoWrite, ExtensionIsCaseInsensitive) {
  mrfmesh::write_mesh(path("UPPER.OBJ"), one_triangle());
  EXPECT_EQ(mrfmesh::read_mesh(path("UPPER.OBJ")).F, one_triangle().F);
  mrfmesh::write_mesh(path("Mixed.Ply"), one_triangle());
  EXPECT_EQ(mrfmesh::read_mesh(path("Mixed.Ply")).V, one_triangle().V);
}

TEST_F(IoWrite, UnknownExtensionIsRejected) {
  try {
    mrfmesh::write_mesh(path("mesh.xyz"), one_triangle());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path("mesh.xyz") + ": unknown mesh format '.xyz' (use .obj, .off, .ply or .stl)");
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(IoWrite, BinaryObjOrOffIsAUsageError) {
  EXPECT_THROW(mrfmesh::write_mesh(path("m.obj"), one_triangle(), Encoding::Binary), mrfmesh::UsageError);
  EXPECT_THROW(mrfmesh::write_mesh(path("m.off"), one_triangle(), Encoding::Binary), mrfmesh::UsageError);
  EXPECT_TRUE(listing().empty());
}

TEST_F(IoWrite, RefusesMeshesNoReaderWouldAccept) {
  Mesh nan = one_triangle();
  nan.V(1, 2) = std::nan("");
  EXPECT_THROW(mrfmesh::write_mesh(path("m.obj"), nan), InputError);
  Mesh bad_index = one_triangle();
  bad_index.F(0, 2) = 3;
  EXPECT_THROW(mrfmesh::write_mesh(path("m.ply"), bad_index), InputError);
  Mesh huge = one_triangle();
  huge.V(2, 0) = 1e300;
  try {
    mrfmesh::write_mesh(path("m.stl"), huge);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the float32 range"), std::string::npos) << e.what();
  }
  mrfmesh::write_mesh(path("m.ply"), huge);  // doubles: fine
  EXPECT_EQ(listing(), std::vector<std::string>{"m.ply"});
}

// ---- atomic writes ------------------------------------------------------------------------

TEST_F(IoWrite, MissingDirectoryThrowsAndLeavesNothing) {
  const std::string target = path("no/such/dir/mesh.obj");
  try {
    mrfmesh::write_mesh(target, one_triangle());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), target + ": cannot write: No such file or directory");
  }
  EXPECT_FALSE(fs::exists(path("no")));
  EXPECT_TRUE(listing().empty());
}

TEST_F(IoWrite, ExceptionDuringWriteLeavesExistingFileUntouched) {
  spit(path("keep.obj"), "old content\n");
  EXPECT_THROW(mrfmesh::io::write_file_atomically(path("keep.obj"),
                                                  [](std::ostream& out) {
                                                    out << std::string(200000, 'x');
                                                    throw std::runtime_error("interrupted");
                                                  }),
               std::runtime_error);
  EXPECT_EQ(slurp(path("keep.obj")), "old content\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.obj"});
}

TEST_F(IoWrite, StreamFailureIsReported) {
  try {
    mrfmesh::io::write_file_atomically(path("x.csv"), [](std::ostream& out) { out.setstate(std::ios::badbit); });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path("x.csv") + ": write failed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listing().empty());
}

// A real write error from the kernel (EFBIG: the same path as ENOSPC on a full disk).
TEST_F(IoWrite, FailedWriteLeavesExistingFileUntouched) {
  const Mesh mesh = awkward_mesh(false);
  mrfmesh::write_mesh(path("mesh.obj"), mesh);
  const std::string before = slurp(path("mesh.obj"));

  Mesh bigger = mesh;
  bigger.V.conservativeResize(20000, 3);
  for (int v = mesh.num_vertices(); v < 20000; ++v) bigger.V.row(v) = mesh.V.row(v % mesh.num_vertices());
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    mrfmesh::write_mesh(path("mesh.obj"), bigger);
  } catch (const InputError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_EQ(message, path("mesh.obj") + ": write failed: " + std::strerror(EFBIG));
  EXPECT_EQ(slurp(path("mesh.obj")), before);
  EXPECT_EQ(listing(), std::vector<std::string>{"mesh.obj"});
}

TEST_F(IoWrite, UnwritableDirectoryThrowsNamingThePath) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write anywhere";
  fs::create_directory(path("locked"));
  fs::permissions(path("locked"), fs::perms::owner_read | fs::perms::owner_exec);
  try {
    mrfmesh::write_mesh(path("locked/mesh.obj"), one_triangle());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path("locked/mesh.obj") + ": cannot write: Permission denied");
  }
  fs::permissions(path("locked"), fs::perms::owner_all);
}

// Runs as root too (unlike the permission test): a regular file where a directory should be.
TEST_F(IoWrite, ParentThatIsAFileThrowsNamingThePath) {
  spit(path("plain"), "not a directory\n");
  try {
    mrfmesh::write_mesh(path("plain/mesh.off"), one_triangle());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path("plain/mesh.off") + ": cannot write: Not a directory");
  }
  EXPECT_EQ(listing(), std::vector<std::string>{"plain"});
}

TEST_F(IoWrite, ReplacesContentAndKeepsPermissions) {
  spit(path("m.obj"), "old\n");
  fs::permissions(path("m.obj"), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  mrfmesh::write_mesh(path("m.obj"), one_triangle());
  EXPECT_EQ(slurp(path("m.obj")), "v 0 0 0\nv 1 0 0\nv 0 2 0\nf 1 2 3\n");
  EXPECT_EQ(fs::status(path("m.obj")).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(listing(), std::vector<std::string>{"m.obj"});
}

TEST_F(IoWrite, RelativePathWritesInTheWorkingDirectory) {
  const fs::path old_cwd = fs::current_path();
  fs::current_path(dir_);
  mrfmesh::io::write_file_atomically("plain.txt", [](std::ostream& out) { out << "hello"; });
  fs::current_path(old_cwd);
  EXPECT_EQ(slurp(path("plain.txt")), "hello");
  EXPECT_EQ(listing(), std::vector<std::string>{"plain.txt"});
}

}  // namespace
