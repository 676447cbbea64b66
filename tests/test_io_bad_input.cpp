// Reading: bad input is rejected with a message naming the file and the problem, repairable
// input is repaired with an exact report, and the readers accept the variants of each format.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/polygon_soup.h"
#include "io/validate.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/io.h"

namespace fs = std::filesystem;
using mrfmesh::InputError;
using mrfmesh::Mesh;
using mrfmesh::ReadReport;
using Strings = std::vector<std::string>;

namespace {

std::string data(const std::string& name) { return std::string(MRFMESH_TEST_DATA) + "/io/" + name; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message of the InputError that reading `path` throws ("" if none is thrown).
std::string read_error(const std::string& path) {
  try {
    mrfmesh::read_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Reading data/io/<name> fails with a message that starts with the path and contains `phrase`.
void expect_rejected(const std::string& name, const std::string& phrase) {
  SCOPED_TRACE(name);
  const std::string message = read_error(data(name));
  ASSERT_FALSE(message.empty()) << "no InputError";
  EXPECT_EQ(message.rfind(data(name) + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(phrase), std::string::npos) << message;
}

// A file written to a temporary directory, for in-memory variants of the data files.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& bytes)
      : path_((fs::temp_directory_path() / ("mrfmesh_io_in_" + std::to_string(::getpid()) + "_" + name)).string()) {
    std::ofstream(path_, std::ios::binary) << bytes;
  }
  ~TempFile() { fs::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

Mesh read_bytes(const std::string& name, const std::string& bytes, ReadReport* report = nullptr) {
  TempFile file(name, bytes);
  return mrfmesh::read_mesh(file.path(), report);
}

std::string bytes_error(const std::string& name, const std::string& bytes) {
  TempFile file(name, bytes);
  return read_error(file.path());
}

mrfmesh::Triangles triangles(std::initializer_list<std::array<int, 3>> rows) {
  mrfmesh::Triangles F(static_cast<int>(rows.size()), 3);
  int f = 0;
  for (const auto& r : rows) F.row(f++) << r[0], r[1], r[2];
  return F;
}

// ---- rejected input -------------------------------------------------------------------------

TEST(IoReject, EmptyFile) { expect_rejected("empty.obj", "the file is empty"); }
TEST(IoReject, MissingFile) { expect_rejected("does_not_exist.obj", "cannot open: No such file or directory"); }
TEST(IoReject, BinaryGarbageAsObj) { expect_rejected("garbage.obj", "line 1: byte 0x00 cannot occur here: not a text file"); }
TEST(IoReject, BinaryGarbageAsPly) { expect_rejected("garbage.ply", "not a PLY file"); }
TEST(IoReject, TruncatedObj) {
  expect_rejected("truncated.obj", "line 7: face has 2 corners (at least 3 needed) (the file may be truncated)");
}
TEST(IoReject, TruncatedOff) { expect_rejected("truncated.off", "truncated: header announces 4 faces, found 3"); }
TEST(IoReject, TruncatedPlyAscii) { expect_rejected("truncated_ascii.ply", "truncated: header announces 4 faces, found 2"); }
TEST(IoReject, TruncatedPlyBinary) { expect_rejected("truncated_binary.ply", "truncated: header announces 4 faces, found 2"); }
TEST(IoReject, TruncatedStlAscii) {
  expect_rejected("truncated_ascii.stl", "truncated: the file ends where a coordinate should follow (line 12)");
}
TEST(IoReject, TruncatedStlBinary) {
  expect_rejected("truncated_binary.stl", "binary STL announces 12 triangles but the file holds 7");
}
TEST(IoReject, PlyHeaderClaimingATrillionVertices) {
  expect_rejected("huge_count.ply", "header announces 1000000000000 vertices, more than the 26 bytes of data can hold");
}
TEST(IoReject, IndexOutOfRange) {
  expect_rejected("index_out_of_range.off", "line 9: face refers to vertex 4 but the file has 4 vertices");
}
TEST(IoReject, NegativeObjIndexOutOfRange) {
  expect_rejected("negative_index.obj", "line 7: face refers to vertex -5 but only 4 vertices precede it");
}
TEST(IoReject, NaNCoordinate) { expect_rejected("nan.obj", "line 3: vertex 3 has a NaN coordinate"); }
TEST(IoReject, InfCoordinate) { expect_rejected("inf.off", "line 4: vertex 1 has an infinite coordinate"); }
TEST(IoReject, NonManifoldEdge) {
  expect_rejected("nonmanifold_edge.obj",
                  "non-manifold edge (1, 2) is shared by 3 faces (1 non-manifold edge in total; it runs from (0, 0, 0) "
                  "to (1, 0, 0))");
}
TEST(IoReject, MoebiusStripIsNotOrientable) { expect_rejected("mobius.obj", "the mesh is not orientable"); }
TEST(IoReject, FaceWithTwoCorners) { expect_rejected("two_corners.off", "line 7: face has 2 corners (at least 3 needed)"); }
TEST(IoReject, UnknownExtension) {
  EXPECT_EQ(read_error(data("unknown_format.xyz")),
            data("unknown_format.xyz") + ": unknown mesh format '.xyz' (use .obj, .off, .ply or .stl)");
}

TEST(IoReject, MessagesOfOtherMalformedContent) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_NE(bytes_error("a.obj", tri + "f 1 2 0\n").find("line 4: face refers to vertex 0, but OBJ numbers vertices from 1"),
            std::string::npos);
  EXPECT_NE(bytes_error("b.obj", tri + "f 1 2 4\n").find("line 4: face refers to vertex 4 but the file has 3 vertices"),
            std::string::npos);
  EXPECT_NE(bytes_error("c.obj", "v 0 0 1e400\n").find("line 1: number '1e400' is too large for a double"),
            std::string::npos);
  EXPECT_NE(bytes_error("d.obj", "v 0 zero 0\n").find("line 1: cannot read 'zero' as a number"), std::string::npos);
  EXPECT_NE(bytes_error("e.obj", "v 0 0\n").find("line 1: vertex 1 has 2 coordinates (3 needed)"), std::string::npos);
  EXPECT_NE(bytes_error("f.obj", tri).find("the mesh has no faces"), std::string::npos);
  EXPECT_NE(bytes_error("g.obj", tri + "f 1 1 2\n").find("the mesh has no faces left"), std::string::npos);
  EXPECT_NE(bytes_error("h.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n").find("face announces 4 corners but lists 3"),
            std::string::npos);
  EXPECT_NE(bytes_error("i.off", "OFF\n1000000000 1\n0 0 0\n")
                .find("header announces 1000000000 vertices, more than the remaining 6 bytes can hold"),
            std::string::npos);
  EXPECT_NE(bytes_error("j.off", "4OFF\n1 1\n").find("unsupported OFF variant '4OFF'"), std::string::npos);
  EXPECT_NE(bytes_error("k.stl", "hello").find("not an STL file"), std::string::npos);
  EXPECT_NE(bytes_error("l.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n")
                .find("the vertex element has no 'y' property"),
            std::string::npos);
  EXPECT_NE(bytes_error("m.ply", "ply\nformat ascii 1.0\nelement vertex 3\n").find("no 'end_header' line"),
            std::string::npos);
  EXPECT_NE(bytes_error("n.stl", "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n"
                                 "endsolid x\n")
                .find("line 6: facet has 2 vertices (3 needed)"),
            std::string::npos);
}

// A binary PLY whose face list announces four billion indices must fail on the size, not
// try to read or allocate them.
TEST(IoReject, BinaryPlyListLengthBeyondTheFile) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty uchar x\nproperty uchar y\nproperty uchar z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  ply += std::string("\0\0\0\1\0\0\0\1\0", 9);
  ply += std::string("\xff\xff\xff\xff", 4);
  EXPECT_NE(bytes_error("big_list.ply", ply).find("truncated: header announces 1 face, found 0"), std::string::npos);
}

// ---- repairs --------------------------------------------------------------------------------

struct Repaired {
  Mesh mesh;
  ReadReport report;
};

Repaired read_repaired(const std::string& name) {
  Repaired r;
  r.mesh = mrfmesh::read_mesh(data(name), &r.report);
  return r;
}

TEST(IoRepair, NonManifoldVertexIsSplit) {
  const Repaired r = read_repaired("bowtie.obj");
  EXPECT_EQ(r.report.repairs, Strings{"split 1 non-manifold vertex into 2 (copy appended as vertex 6)"});
  EXPECT_TRUE(r.report.vertices_renumbered);
  ASSERT_EQ(r.mesh.num_vertices(), 6);
  EXPECT_EQ(r.mesh.vertex(5), r.mesh.vertex(2));
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {5, 3, 4}}));
}

TEST(IoRepair, InconsistentOrientationIsFixed) {
  const Repaired r = read_repaired("inconsistent_orientation.obj");
  EXPECT_EQ(r.report.repairs, Strings{"reoriented 1 face"});
  EXPECT_FALSE(r.report.vertices_renumbered);
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 4}, {0, 4, 3}, {1, 2, 4}, {2, 5, 4}}));
}

TEST(IoRepair, RepeatedCornerFaceIsRemoved) {
  const Repaired r = read_repaired("repeated_corner.obj");
  EXPECT_EQ(r.report.repairs, Strings{"removed 1 face with a repeated vertex"});
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}}));
}

TEST(IoRepair, DuplicateFacesAreRemoved) {
  const Repaired r = read_repaired("duplicate_face.obj");
  EXPECT_EQ(r.report.repairs, Strings{"removed 2 duplicate faces"});
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}}));
}

TEST(IoRepair, UnreferencedVerticesAreRemovedInOrder) {
  const Repaired r = read_repaired("unreferenced.off");
  EXPECT_EQ(r.report.repairs, Strings{"removed 2 unreferenced vertices"});
  EXPECT_TRUE(r.report.vertices_renumbered);
  mrfmesh::Positions expected(4, 3);
  expected << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  EXPECT_EQ(r.mesh.V, expected);
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}}));
}

TEST(IoRepair, PolygonsAreTriangulated) {
  const Repaired r = read_repaired("quads.obj");
  EXPECT_EQ(r.report.repairs, Strings{"triangulated 3 polygons with 4+ corners into 7 triangles"});
  EXPECT_FALSE(r.report.vertices_renumbered);
  // Square: equal diagonals, split along 0-2. Rhombus: short diagonal 5-7. Pentagon: fan.
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}, {4, 5, 7}, {5, 6, 7}, {8, 9, 10}, {8, 10, 11}, {8, 11, 12}}));
}

TEST(IoRepair, ZeroAreaFaceIsKeptWithANote) {
  const Repaired r = read_repaired("zero_area.obj");
  EXPECT_EQ(r.report.repairs, Strings{"1 face has zero area (kept)"});
  EXPECT_EQ(r.mesh.num_faces(), 3);
}

TEST(IoRepair, SeveralRepairsAreListedInOrder) {
  const Repaired r = read_repaired("several_repairs.obj");
  EXPECT_EQ(r.report.repairs, (Strings{"triangulated 1 polygon with 4+ corners into 2 triangles", "removed 1 duplicate face",
                                       "reoriented 1 face", "removed 1 unreferenced vertex"}));
  EXPECT_TRUE(r.report.vertices_renumbered);
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}));
  EXPECT_EQ(r.mesh.vertex(4), mrfmesh::Vec3(2, 0, 0));
}

TEST(IoRepair, StlCornersAreWelded) {
  const Repaired r = read_repaired("cube_ascii.stl");
  EXPECT_EQ(r.report.repairs, Strings{"merged 36 STL corners into 8 vertices"});
  EXPECT_FALSE(r.report.vertices_renumbered);
  EXPECT_EQ(r.mesh.num_vertices(), 8);
  EXPECT_EQ(r.mesh.num_faces(), 12);
}

TEST(IoRepair, NullReportStillRepairs) {
  const Mesh mesh = mrfmesh::read_mesh(data("bowtie.obj"));
  EXPECT_EQ(mesh.num_vertices(), 6);
}

TEST(IoRepair, ValidFileKeepsItsVertexOrder) {
  const Repaired r = read_repaired("valid_order.obj");
  EXPECT_TRUE(r.report.repairs.empty());
  EXPECT_FALSE(r.report.vertices_renumbered);
  mrfmesh::Positions expected(4, 3);
  expected << 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, 0;
  EXPECT_EQ(r.mesh.V, expected);
  EXPECT_EQ(r.mesh.F, triangles({{3, 2, 1}, {3, 1, 0}, {3, 0, 2}, {0, 1, 2}}));
}

TEST(IoRepair, MajorityOrientationWins) {
  // Two of three faces disagree with the first (the seed): the first is flipped.
  ReadReport report;
  const Mesh mesh =
      read_bytes("majority.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 4 3\nf 2 3 5\n", &report);
  EXPECT_EQ(report.repairs, Strings{"reoriented 1 face"});
  EXPECT_EQ(mesh.F, triangles({{0, 2, 1}, {0, 3, 2}, {1, 2, 4}}));
}

TEST(IoRepair, SplitNamesTheFinalVertexNumbers) {
  // Vertex 3 joins three fans and vertex 7 two (0-based), and an unused vertex comes
  // first: the copies are named by their numbers after the unused one is removed.
  const std::string off =
      "OFF\n10 4 0\n9 9 9\n0 0 0\n1 0 0\n1 1 0\n2 1 0\n2 2 0\n3 0 0\n4 0 0\n3 1 0\n4 1 0\n"
      "3 1 2 3\n3 3 4 5\n3 6 7 3\n3 7 8 9\n";
  ReadReport report;
  const Mesh mesh = read_bytes("two_pinches.off", off, &report);
  EXPECT_EQ(report.repairs, (Strings{"split 2 non-manifold vertices into 5 (copies appended as vertices 9-11)",
                                     "removed 1 unreferenced vertex"}));
  EXPECT_EQ(mesh.num_vertices(), 12);
}

// ---- format variants ------------------------------------------------------------------------

TEST(IoFormats, ObjFaceFormsAndIgnoredStatements) {
  const Repaired r = read_repaired("obj_forms.obj");
  EXPECT_TRUE(r.report.repairs.empty());
  EXPECT_EQ(r.mesh.num_vertices(), 4);
  EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}}));
}

TEST(IoFormats, ObjFacesMayReferToVerticesDefinedLater) {
  const Mesh mesh = read_bytes("forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(mesh.F, triangles({{0, 1, 2}}));
}

TEST(IoFormats, OffVariants) {
  for (const char* name : {"off_forms.off", "off_headerless.off"}) {
    SCOPED_TRACE(name);
    const Repaired r = read_repaired(name);
    EXPECT_TRUE(r.report.repairs.empty());
    EXPECT_EQ(r.mesh.num_vertices(), 4);
    EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}}));
  }
}

TEST(IoFormats, PlySkipsOtherPropertiesAndElementsInAllEncodings) {
  mrfmesh::Positions expected(4, 3);
  expected << 0, 0, 0, 1, 0.1, 0, 1, 1, 1, 0, 1, -2;
  for (const char* name : {"ply_extras_ascii.ply", "ply_extras_le.ply", "ply_extras_be.ply"}) {
    SCOPED_TRACE(name);
    const Repaired r = read_repaired(name);
    EXPECT_TRUE(r.report.repairs.empty());
    EXPECT_EQ(r.mesh.V, expected);
    EXPECT_EQ(r.mesh.F, triangles({{0, 1, 2}, {0, 2, 3}}));
  }
}

// Every scalar type name for x, y, z and every integer type for the face list.
TEST(IoFormats, PlyAcceptsEveryScalarType) {
  struct Type {
    const char* names[2];
    int size;
    bool is_float;
    bool is_signed;
  };
  const Type types[] = {{{"char", "int8"}, 1, false, true},     {{"uchar", "uint8"}, 1, false, false},
                        {{"short", "int16"}, 2, false, true},   {{"ushort", "uint16"}, 2, false, false},
                        {{"int", "int32"}, 4, false, true},     {{"uint", "uint32"}, 4, false, false},
                        {{"float", "float32"}, 4, true, true},  {{"double", "float64"}, 8, true, true}};
  // Encodes a small integer value as `type` in the given byte order.
  auto encode = [](const Type& t, int value, bool big_endian) {
    unsigned char raw[8] = {};
    if (t.is_float && t.size == 4) {
      const float f = static_cast<float>(value);
      std::memcpy(raw, &f, 4);
    } else if (t.is_float) {
      const double d = value;
      std::memcpy(raw, &d, 8);
    } else {
      const auto bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(value));
      for (int i = 0; i < t.size; ++i) raw[i] = static_cast<unsigned char>(bits >> (8 * i));
    }
    std::string out(reinterpret_cast<char*>(raw), static_cast<std::size_t>(t.size));
    if (big_endian) std::reverse(out.begin(), out.end());
    return out;
  };
  const int coords[3][3] = {{0, 0, 0}, {2, 0, 1}, {0, 3, 1}};
  for (const Type& t : types) {
    for (const char* name : t.names) {
      for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(std::string(name) + " " + format);
        const Type& index_type = t.is_float ? types[5] : t;  // lists need an integer type
        const std::string index_name = t.is_float ? "uint" : name;
        std::string ply = std::string("ply\nformat ") + format + " 1.0\nelement vertex 3\nproperty " + name +
                          " x\nproperty " + name + " y\nproperty " + name + " z\nelement face 1\nproperty list " +
                          index_name + " " + index_name + " vertex_indices\nend_header\n";
        const bool ascii = std::string(format) == "ascii";
        const bool big = std::string(format) == "binary_big_endian";
        for (const auto& p : coords)
          for (int c : p) ply += ascii ? std::to_string(c) + " " : encode(t, c, big);
        for (int value : {3, 0, 1, 2}) ply += ascii ? std::to_string(value) + " " : encode(index_type, value, big);
        const Mesh mesh = read_bytes("types.ply", ply);
        ASSERT_EQ(mesh.num_vertices(), 3);
        EXPECT_EQ(mesh.vertex(1), mrfmesh::Vec3(2, 0, 1));
        EXPECT_EQ(mesh.vertex(2), mrfmesh::Vec3(0, 3, 1));
        EXPECT_EQ(mesh.F, triangles({{0, 1, 2}}));
      }
    }
  }
}

TEST(IoFormats, BinaryStlStartingWithSolid) {
  const Repaired r = read_repaired("binary_solid_header.stl");
  EXPECT_EQ(r.report.repairs, Strings{"merged 36 STL corners into 8 vertices"});
  EXPECT_EQ(r.mesh.num_faces(), 12);
}

TEST(IoFormats, AsciiStlVariants) {
  // Upper-case keywords, a NaN normal (degenerate facets often have one), names with spaces,
  // two solids in one file, CRLF line ends.
  const std::string stl =
      "SOLID my part\r\nFACET NORMAL nan nan nan\r\nOUTER LOOP\r\nVERTEX 0 0 0\r\nVERTEX 1 0 0\r\nVERTEX 0 1 0\r\n"
      "ENDLOOP\r\nENDFACET\r\nENDSOLID my part\r\nsolid second\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\n"
      "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid second\n";
  ReadReport report;
  const Mesh mesh = read_bytes("variants.stl", stl, &report);
  EXPECT_EQ(report.repairs, Strings{"merged 6 STL corners into 4 vertices"});
  EXPECT_EQ(mesh.F, triangles({{0, 1, 2}, {1, 3, 2}}));
}

TEST(IoFormats, NumbersAreReadExactly) {
  const Mesh mesh =
      read_bytes("numbers.obj", "v +0.1 -0.0 1e-400\nv 4.9406564584124654e-324 1.7976931348623157e308 0.30000000000000004\n"
                                "v 1 1 1E5\nf 1 2 3\n");
  EXPECT_EQ(mesh.V(0, 0), 0.1);
  EXPECT_TRUE(std::signbit(mesh.V(0, 1)));
  EXPECT_EQ(mesh.V(0, 2), 0.0);  // underflow rounds to zero
  EXPECT_EQ(mesh.V(1, 0), 4.9406564584124654e-324);
  EXPECT_EQ(mesh.V(1, 1), 1.7976931348623157e308);
  EXPECT_EQ(mesh.V(1, 2), 0.30000000000000004);
  EXPECT_EQ(mesh.V(2, 2), 1e5);
}

// ---- robustness: damaged copies of valid files fail cleanly ---------------------------------

// Parses and validates bytes as the given format: success or InputError, nothing else.
void parse_any(const std::string& name, const std::string& bytes) {
  using namespace mrfmesh::io;
  const std::string ext = fs::path(name).extension().string();
  try {
    PolygonSoup soup = ext == ".obj"   ? parse_obj(name, bytes)
                       : ext == ".off" ? parse_off(name, bytes)
                       : ext == ".ply" ? parse_ply(name, bytes)
                                       : parse_stl(name, bytes);
    soup_to_mesh(std::move(soup), name, 0, nullptr);
  } catch (const InputError&) {
  }
}

const char* const kValidFiles[] = {"obj_forms.obj",     "off_forms.off",          "ply_extras_ascii.ply",
                                   "ply_extras_le.ply", "ply_extras_be.ply",      "cube_ascii.stl",
                                   "quads.obj",         "binary_solid_header.stl", "several_repairs.obj"};

TEST(IoRobustness, EveryPrefixFailsCleanly) {
  for (const char* name : kValidFiles) {
    const std::string bytes = slurp(data(name));
    ASSERT_FALSE(bytes.empty()) << name;
    for (std::size_t n = 0; n < bytes.size(); ++n) parse_any(name, bytes.substr(0, n));
  }
}

TEST(IoRobustness, RandomByteChangesFailCleanly) {
  std::mt19937 rng(7);
  for (const char* name : kValidFiles) {
    const std::string original = slurp(data(name));
    for (int trial = 0; trial < 300; ++trial) {
      std::string bytes = original;
      const int changes = 1 + static_cast<int>(rng() % 4);
      for (int c = 0; c < changes; ++c) {
        // Mostly bytes that matter to parsers: digits, signs, separators, or anything.
        static const char kInteresting[] = "0123456789-+. \n\xff\x00eEnN";
        const char b = (rng() % 2) ? kInteresting[rng() % (sizeof kInteresting - 1)] : static_cast<char>(rng());
        bytes[rng() % bytes.size()] = b;
      }
      parse_any(name, bytes);
    }
  }
}

}  // namespace
