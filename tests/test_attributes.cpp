// Attributes through I/O (issue 15 item 1): a PLY's other vertex and face properties come
// back from `smooth` (and `convert`, `noise`) with their names, types and values, normals
// recomputed from the new geometry, and they follow the repairs of validation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "cli_helpers.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;
using namespace mrfmesh::test;

namespace {

Attribute scalar(const std::string& name, const std::string& type, std::vector<double> values) {
  Attribute a;
  a.name = name;
  a.type = type;
  a.values = std::move(values);
  return a;
}

const Attribute* find(const std::vector<Attribute>& list, const std::string& name) {
  for (const Attribute& a : list)
    if (a.name == name) return &a;
  return nullptr;
}

// A noisy cube with colours, alpha, a float quality and stale normals per vertex, an int
// label and a per-face list per face.
MeshWithAttributes coloured_cube() {
  MeshWithAttributes m;
  m.mesh = make_cube(6).mesh;
  m.mesh.V = add_gaussian_noise(m.mesh, 0.2, 9);
  const int n = m.mesh.num_vertices(), nf = m.mesh.num_faces();
  std::vector<double> r, g, b, alpha, quality, stale;
  for (int v = 0; v < n; ++v) {
    r.push_back(v % 256), g.push_back((7 * v) % 256), b.push_back((13 * v + 5) % 256), alpha.push_back(200);
    quality.push_back(static_cast<double>(static_cast<float>(0.1 * v + 1.0 / 3.0)));  // a float value
    stale.push_back(0.5);
  }
  m.attributes.vertex = {scalar("nx", "float", stale), scalar("ny", "float", stale), scalar("nz", "float", stale),
                         scalar("red", "uchar", r), scalar("green", "uchar", g), scalar("blue", "uchar", b),
                         scalar("alpha", "uchar", alpha), scalar("quality", "float", quality)};
  std::vector<double> label;
  Attribute uv;
  uv.name = "texcoord";
  uv.type = "float";
  uv.count_type = "uchar";
  uv.offsets.push_back(0);
  for (int f = 0; f < nf; ++f) {
    label.push_back(f % 5 - 2);
    for (int k = 0; k < 6; ++k) uv.values.push_back(static_cast<double>(static_cast<float>(0.01 * (f + k))));
    uv.offsets.push_back(static_cast<int>(uv.values.size()));
  }
  m.attributes.face = {scalar("label", "int", label), uv};
  return m;
}

void expect_same_values(const Attribute& a, const Attribute& b) {
  EXPECT_EQ(a.type, b.type) << a.name;
  EXPECT_EQ(a.count_type, b.count_type) << a.name;
  EXPECT_EQ(a.offsets, b.offsets) << a.name;
  EXPECT_TRUE(a.values == b.values) << a.name;
}

}  // namespace

TEST(Attributes, PlyRoundTripInBothEncodings) {
  TempDir d;
  const MeshWithAttributes m = coloured_cube();
  for (Encoding e : {Encoding::Binary, Encoding::Ascii}) {
    write_mesh(d / "c.ply", m.mesh, e, m.attributes);
    const MeshWithAttributes back = read_mesh_with_attributes(d / "c.ply");
    ASSERT_EQ(back.attributes.vertex.size(), m.attributes.vertex.size());
    ASSERT_EQ(back.attributes.face.size(), m.attributes.face.size());
    for (size_t i = 3; i < m.attributes.vertex.size(); ++i) {
      EXPECT_EQ(back.attributes.vertex[i].name, m.attributes.vertex[i].name);
      expect_same_values(back.attributes.vertex[i], m.attributes.vertex[i]);
    }
    for (size_t i = 0; i < m.attributes.face.size(); ++i) expect_same_values(back.attributes.face[i], m.attributes.face[i]);
  }
}

// The done-means: a coloured, normal-carrying binary PLY through `smooth`.
TEST(Attributes, SmoothKeepsColoursAndRecomputesNormals) {
  TempDir d;
  const MeshWithAttributes m = coloured_cube();
  write_mesh(d / "in.ply", m.mesh, Encoding::Binary, m.attributes);
  for (const std::string& cmd : {"smooth " + (d / "in.ply") + " -o " + (d / "out.ply"),
                                 "noise " + (d / "in.ply") + " -o " + (d / "out.ply") + " --sigma 0.1",
                                 "convert " + (d / "in.ply") + " -o " + (d / "out.ply") + " --ascii"}) {
    const auto r = run_mrfmesh(cmd);
    ASSERT_EQ(r.code, 0) << cmd << r.err;
    const MeshWithAttributes out = read_mesh_with_attributes(d / "out.ply");
    ASSERT_EQ(out.mesh.num_vertices(), m.mesh.num_vertices());
    for (const char* name : {"red", "green", "blue", "alpha", "quality"})
      expect_same_values(*find(out.attributes.vertex, name), *find(m.attributes.vertex, name));
    for (const char* name : {"label", "texcoord"})
      expect_same_values(*find(out.attributes.face, name), *find(m.attributes.face, name));
    // Normals: of the written geometry (float precision), not the stale 0.5.
    const Positions N = vertex_normals(out.mesh.V, out.mesh.F);
    const Attribute* nx = find(out.attributes.vertex, "nx");
    const Attribute* nz = find(out.attributes.vertex, "nz");
    ASSERT_TRUE(nx && nz);
    for (int v = 0; v < out.mesh.num_vertices(); ++v) {
      EXPECT_NEAR(nx->values[v], N(v, 0), 1e-6) << cmd;
      EXPECT_NEAR(nz->values[v], N(v, 2), 1e-6) << cmd;
    }
  }
  // A format that cannot hold them says so.
  const auto r = run_mrfmesh("smooth " + (d / "in.ply") + " -o " + (d / "out.off"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(PLY holds every one): vertex quality; face label, texcoord"), std::string::npos) << r.err;
  // OFF holds the normals and colours (COFF/NOFF).
  const MeshWithAttributes off = read_mesh_with_attributes(d / "out.off");
  for (const char* name : {"red", "green", "blue", "alpha"})
    expect_same_values(*find(off.attributes.vertex, name), *find(m.attributes.vertex, name));
  ASSERT_NE(find(off.attributes.vertex, "nx"), nullptr);
  EXPECT_EQ(slurp(d / "out.off").rfind("CNOFF\n", 0), 0u);
}

// Attributes follow validation: a quad's two triangles both get its values, an unreferenced
// vertex takes its values along, a split non-manifold vertex gives its copy the values.
TEST(Attributes, FollowTheRepairs) {
  TempDir d;
  // Two triangle fans meeting only at vertex 0 (a bowtie: 0 is split), a quad, vertex 9 unused.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 10\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 5\nproperty list uchar int vertex_indices\nproperty int tag\nend_header\n"
      "0 0 0 10\n1 0 0 11\n1 1 0 12\n-1 0 0 13\n-1 -1 0 14\n0 1 0 15\n3 3 0 16\n4 3 0 17\n4 4 0 18\n9 9 9 19\n"
      "3 0 1 2 100\n3 0 2 5 101\n3 0 3 4 102\n4 6 7 8 2 103\n3 1 6 2 104\n";
  {
    std::ofstream(std::string(d / "r.ply")) << ply;
  }
  ReadReport report;
  const MeshWithAttributes m = read_mesh_with_attributes(d / "r.ply", &report);
  ASSERT_FALSE(report.repairs.empty());
  const Attribute& red = *find(m.attributes.vertex, "red");
  const Attribute& tag = *find(m.attributes.face, "tag");
  ASSERT_EQ(red.size(), m.mesh.num_vertices());
  ASSERT_EQ(tag.size(), m.mesh.num_faces());
  // Every vertex keeps the colour of the input vertex at its position; 9 (unused) is gone.
  const double inputs[10][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0},
                                {0, 1, 0}, {3, 3, 0}, {4, 3, 0}, {4, 4, 0}, {9, 9, 9}};
  int copies_of_0 = 0;
  for (int v = 0; v < m.mesh.num_vertices(); ++v) {
    int source = -1;
    for (int i = 0; i < 10; ++i)
      if (m.mesh.V(v, 0) == inputs[i][0] && m.mesh.V(v, 1) == inputs[i][1] && m.mesh.V(v, 2) == inputs[i][2]) source = i;
    ASSERT_GE(source, 0);
    EXPECT_NE(source, 9);
    EXPECT_EQ(red.values[v], 10 + source);
    copies_of_0 += source == 0;
  }
  EXPECT_EQ(copies_of_0, 2);  // the bowtie vertex and its copy, both red 10
  int from_quad = 0;
  for (double t : tag.values) from_quad += t == 103;
  EXPECT_EQ(from_quad, 2);
  EXPECT_EQ(m.mesh.num_faces(), 6);
}

TEST(Attributes, MismatchedSizesAreRefused) {
  TempDir d;
  MeshWithAttributes m = coloured_cube();
  m.attributes.vertex[3].values.pop_back();
  EXPECT_THROW(write_mesh(d / "x.ply", m.mesh, Encoding::Binary, m.attributes), InputError);
  EXPECT_FALSE(std::filesystem::exists(d / "x.ply"));
}

// A textured OBJ with a material through `smooth`: texture coordinates and the corners that
// use them come back bit for bit, mtllib / usemtl / g / s stay in their place, vn is
// recomputed, vertex colours are kept; a quad's corners keep their texture coordinates.
TEST(Attributes, TexturedObjThroughSmooth) {
  TempDir d;
  const Mesh cube = [] {
    Mesh m = make_cube(6).mesh;
    m.V = add_gaussian_noise(m, 0.2, 4);
    return m;
  }();
  std::string obj = "# a textured cube\nmtllib cube.mtl\no cube\n";
  for (int v = 0; v < cube.num_vertices(); ++v)
    obj += fmt::format("v {} {} {} {} {} {}\n", cube.V(v, 0), cube.V(v, 1), cube.V(v, 2), 0.25, 0.5, v % 2 ? 1.0 : 0.0);
  for (int v = 0; v < cube.num_vertices(); ++v) obj += fmt::format("vt {} {}\n", 0.001 * v + 1e-7, 1.0 / (v + 3));
  obj += "vn 0 0 1\nusemtl red\ns 1\n";
  for (int f = 0; f < cube.num_faces(); ++f) {
    if (f == cube.num_faces() / 2) obj += "usemtl blue\ng half\n";
    obj += fmt::format("f {0}/{0}/1 {1}/{1}/1 {2}/{2}/1\n", cube.F(f, 0) + 1, cube.F(f, 1) + 1, cube.F(f, 2) + 1);
  }
  {
    std::ofstream(std::string(d / "in.obj")) << obj;
  }
  const auto r = run_mrfmesh("smooth " + (d / "in.obj") + " -o " + (d / "out.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("not written"), std::string::npos) << r.err;
  const MeshWithAttributes in = read_mesh_with_attributes(d / "in.obj");
  const MeshWithAttributes out = read_mesh_with_attributes(d / "out.obj");
  EXPECT_TRUE(out.attributes.obj.texcoords == in.attributes.obj.texcoords);
  EXPECT_EQ(out.attributes.obj.corner_texcoord, in.attributes.obj.corner_texcoord);
  EXPECT_EQ(out.attributes.obj.statements, in.attributes.obj.statements);
  ASSERT_EQ(in.attributes.obj.statements.size(), 6u);
  EXPECT_EQ(in.attributes.obj.statements[4], std::make_pair(cube.num_faces() / 2, std::string("usemtl blue")));
  EXPECT_TRUE(out.attributes.obj.normals);
  for (const char* name : {"red", "green", "blue"}) expect_same_values(*find(out.attributes.vertex, name), *find(in.attributes.vertex, name));
  const std::string text = slurp(d / "out.obj");
  EXPECT_EQ(text.rfind("mtllib cube.mtl\no cube\n", 0), 0u);
  size_t normals = 0;
  for (size_t p = text.find("\nvn "); p != std::string::npos; p = text.find("\nvn ", p + 1)) ++normals;
  EXPECT_EQ(normals, static_cast<size_t>(cube.num_vertices()));  // one per vertex, of the new geometry

  // A quad: its two triangles keep the corners' texture coordinates.
  {
    std::ofstream(std::string(d / "q.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
  }
  const MeshWithAttributes q = read_mesh_with_attributes(d / "q.obj");
  ASSERT_EQ(q.mesh.num_faces(), 2);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(q.attributes.obj.corner_texcoord[c], q.mesh.F(c / 3, c % 3)) << c;
}

// OFF: COFF vertex colours (integers: uchar), NOFF normals, face colours; a header that
// announces columns a vertex lacks keeps the mesh and says the columns were dropped.
TEST(Attributes, OffColoursAndNormals) {
  TempDir d;
  {
    std::ofstream(std::string(d / "c.off")) << "CNOFF\n4 2 0\n0 0 0 0 0 1 255 0 0 255\n1 0 0 0 0 1 0 255 0 255\n"
                                                "1 1 0 0 0 1 0 0 255 128\n0 1 0 0 0 1 9 9 9 0\n3 0 1 2 0.5 0.25 1\n3 0 2 3 1 1 0\n";
  }
  const MeshWithAttributes m = read_mesh_with_attributes(d / "c.off");
  ASSERT_NE(find(m.attributes.vertex, "alpha"), nullptr);
  EXPECT_EQ(find(m.attributes.vertex, "red")->type, "uchar");
  EXPECT_EQ(find(m.attributes.vertex, "blue")->values, (std::vector<double>{0, 0, 255, 9}));
  EXPECT_EQ(find(m.attributes.face, "red")->type, "double");
  EXPECT_EQ(find(m.attributes.face, "green")->values, (std::vector<double>{0.25, 1}));
  write_mesh(d / "back.off", m.mesh, Encoding::Default, m.attributes);
  const MeshWithAttributes back = read_mesh_with_attributes(d / "back.off");
  for (const char* name : {"red", "green", "blue", "alpha"}) {
    expect_same_values(*find(back.attributes.vertex, name), *find(m.attributes.vertex, name));
    if (std::string(name) != "alpha") expect_same_values(*find(back.attributes.face, name), *find(m.attributes.face, name));
  }
  {
    std::ofstream(std::string(d / "short.off")) << "COFF\n3 1 0\n0 0 0 1 2 3\n1 0 0\n0 1 0 1 2 3\n3 0 1 2\n";
  }
  ReadReport report;
  const MeshWithAttributes s = read_mesh_with_attributes(d / "short.off", &report);
  EXPECT_TRUE(s.attributes.vertex.empty());
  ASSERT_FALSE(report.repairs.empty());
  EXPECT_NE(report.repairs[0].find("not kept"), std::string::npos) << report.repairs[0];
}
