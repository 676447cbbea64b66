// Mesh writers: OBJ, OFF, PLY (ASCII / binary little endian), STL (ASCII / binary).
// Text numbers use std::to_chars' shortest round-trip form; binary values are assembled
// byte by byte in little-endian order, so the output is the same on any host.

#include <bit>
#include <cfloat>
#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "io/atomic_file.h"
#include "io/io_common.h"
#include "io/ply_stream.h"
#include "io/mesh_format.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/io.h"

namespace mrfmesh {

namespace io {

namespace {

// Output assembled in a string and handed to the stream in large blocks: much faster than
// many small stream insertions, and independent of the stream's locale and flags.
class Out {
 public:
  explicit Out(std::ostream& os) : os_(&os) { buffer_.reserve(kBlock + 4096); }
  /// Without a stream, for output written by offsets: the caller takes bytes() and clear()s.
  Out() { buffer_.reserve(kBlock + 4096); }

  Out& text(std::string_view s) {
    buffer_.append(s);
    return *this;
  }
  Out& number(double x) {
    char tmp[32];
    buffer_.append(tmp, std::to_chars(tmp, tmp + sizeof tmp, x).ptr);
    return *this;
  }
  Out& number(std::int64_t i) {
    char tmp[24];
    buffer_.append(tmp, std::to_chars(tmp, tmp + sizeof tmp, i).ptr);
    return *this;
  }
  Out& point(const Vec3& p) { return number(p.x()).text(" ").number(p.y()).text(" ").number(p.z()); }

  template <class UInt>
  Out& little_endian(UInt bits) {
    for (std::size_t i = 0; i < sizeof(UInt); ++i) buffer_.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
    return *this;
  }
  Out& f64(double x) { return little_endian(std::bit_cast<std::uint64_t>(x)); }
  Out& f32(float x) { return little_endian(std::bit_cast<std::uint32_t>(x)); }
  Out& i32(std::int32_t x) { return little_endian(static_cast<std::uint32_t>(x)); }

  /// Call after each record: hands full blocks to the stream.
  void end_record() {
    if (buffer_.size() >= kBlock) flush();
  }
  void flush() {
    os_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }
  std::string_view bytes() const { return buffer_; }
  void clear() { buffer_.clear(); }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  std::ostream* os_ = nullptr;
  std::string buffer_;
};

// ---- formats --------------------------------------------------------------------------

// The vertex attributes red, green, blue when all three are there: OBJ's "v x y z r g b".
// OBJ colours are in [0, 1]: integer types (PLY's uchar 0-255) are scaled.
std::array<const Attribute*, 3> obj_colours(const MeshAttributes& attributes) {
  std::array<const Attribute*, 3> rgb{};
  static constexpr const char* kNames[] = {"red", "green", "blue"};
  for (int k = 0; k < 3; ++k)
    for (const Attribute& a : attributes.vertex)
      if (a.name == kNames[k] && !a.is_list()) rgb[k] = &a;
  if (!rgb[0] || !rgb[1] || !rgb[2]) return {};
  return rgb;
}

double obj_colour(const Attribute& a, int v) {
  const double x = a.values[v];
  if (a.type == "uchar") return x / 255.0;
  if (a.type == "ushort") return x / 65535.0;
  return x;
}

void write_obj(Out& out, const Mesh& mesh, const MeshAttributes& attributes) {
  const ObjExtras& obj = attributes.obj;
  std::size_t next = 0;  // the next statement to write
  const auto statements_before = [&](int face) {
    for (; next < obj.statements.size() && obj.statements[next].first <= face; ++next)
      out.text(obj.statements[next].second).text("\n");
  };
  statements_before(0);  // mtllib and the first group or material, before the vertices
  const auto rgb = obj_colours(attributes);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    out.text("v ").point(mesh.vertex(v));
    if (rgb[0])
      for (int k = 0; k < 3; ++k) out.text(" ").number(obj_colour(*rgb[k], v));
    out.text("\n");
    out.end_record();
  }
  for (const auto& t : obj.texcoords) {
    out.text("vt ").number(t[0]).text(" ").number(t[1]);
    if (obj.texcoord_dims == 3) out.text(" ").number(t[2]);
    out.text("\n");
    out.end_record();
  }
  if (obj.normals) {  // recomputed from the geometry written, one per vertex
    const Positions N = vertex_normals(mesh.V, mesh.F);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      out.text("vn ").point(N.row(v).transpose()).text("\n");
      out.end_record();
    }
  }
  const bool texcoords = !obj.corner_texcoord.empty();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    statements_before(f);
    out.text("f");
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = std::int64_t{mesh.F(f, k)} + 1;  // OBJ counts from 1
      out.text(" ").number(v);
      const int vt = texcoords ? obj.corner_texcoord[3 * static_cast<std::size_t>(f) + k] : -1;
      if (vt >= 0) out.text("/").number(std::int64_t{vt} + 1);
      if (obj.normals) out.text(vt >= 0 ? "/" : "//").number(v);
    }
    out.text("\n");
    out.end_record();
  }
  statements_before(INT_MAX);
}

// An attribute's PLY type, resolved once per attribute rather than per value.
enum class ValueType { Bits8, Bits16, Bits32, Float, Double };

ValueType value_type(const std::string& type) {
  if (type == "double") return ValueType::Double;
  if (type == "float") return ValueType::Float;
  if (type == "char" || type == "uchar") return ValueType::Bits8;
  if (type == "short" || type == "ushort") return ValueType::Bits16;
  return ValueType::Bits32;  // int, uint
}

// An attribute with its value types resolved (the writers' unit of output).
struct Column {
  const Attribute* attribute;
  ValueType type, count_type;
};

std::vector<Column> columns_of(const std::vector<const Attribute*>& attributes) {
  std::vector<Column> out;
  for (const Attribute* a : attributes)
    out.push_back({a, value_type(a->type), a->is_list() ? value_type(a->count_type) : ValueType::Bits8});
  return out;
}

void attribute_value(Out& out, ValueType type, double x, bool binary);

// The scalar attribute `name` of `list`, or nullptr.
const Attribute* scalar_attribute(const std::vector<Attribute>& list, const char* name) {
  for (const Attribute& a : list)
    if (a.name == name && !a.is_list()) return &a;
  return nullptr;
}

// OFF's optional columns, in the order they are written: what the header keyword announces.
struct OffColumns {
  std::vector<const Attribute*> normals, colours, texcoords, face_colours;
};

// A group is written when all of its attributes are there (colours: alpha is optional).
OffColumns off_columns(const MeshAttributes& attributes) {
  OffColumns c;
  const auto group = [&](const std::vector<Attribute>& list, std::initializer_list<const char*> names, std::size_t needed) {
    std::vector<const Attribute*> out;
    for (const char* name : names)
      if (const Attribute* a = scalar_attribute(list, name)) out.push_back(a);
      else break;
    if (out.size() < needed) out.clear();
    return out;
  };
  c.normals = group(attributes.vertex, {"nx", "ny", "nz"}, 3);
  c.colours = group(attributes.vertex, {"red", "green", "blue", "alpha"}, 3);
  c.texcoords = group(attributes.vertex, {"s", "t"}, 2);
  c.face_colours = group(attributes.face, {"red", "green", "blue", "alpha"}, 3);
  return c;
}

void off_values(Out& out, const std::vector<Column>& columns, int i) {
  for (const Column& c : columns) {
    out.text(" ");
    attribute_value(out, c.type, c.attribute->values[i], false);
  }
}

// The attributes a format writes, by the same selection its writer makes: PLY every one, OBJ
// the vertex colours, OFF the [ST][C][N]OFF columns and face colours, STL none.
std::vector<const Attribute*> held(MeshFormat format, const MeshAttributes& attributes, bool vertex) {
  std::vector<const Attribute*> out;
  if (format == MeshFormat::Ply) {
    for (const Attribute& a : vertex ? attributes.vertex : attributes.face) out.push_back(&a);
  } else if (format == MeshFormat::Obj && vertex) {
    const auto rgb = obj_colours(attributes);
    if (rgb[0]) out.assign(rgb.begin(), rgb.end());
  } else if (format == MeshFormat::Off) {
    const OffColumns c = off_columns(attributes);
    if (vertex) {
      for (const auto* group : {&c.normals, &c.colours, &c.texcoords}) out.insert(out.end(), group->begin(), group->end());
    } else {
      out = c.face_colours;
    }
  }
  return out;
}

void write_off(Out& out, const Mesh& mesh, const MeshAttributes& attributes) {
  const OffColumns c = off_columns(attributes);
  const std::vector<Column> normals = columns_of(c.normals), colours = columns_of(c.colours),
                            texcoords = columns_of(c.texcoords), face_colours = columns_of(c.face_colours);
  out.text(!c.texcoords.empty() ? "ST" : "").text(!c.colours.empty() ? "C" : "").text(!c.normals.empty() ? "N" : "");
  out.text("OFF\n").number(std::int64_t{mesh.num_vertices()}).text(" ").number(std::int64_t{mesh.num_faces()}).text(" 0\n");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    out.point(mesh.vertex(v));
    off_values(out, normals, v);
    off_values(out, colours, v);
    off_values(out, texcoords, v);
    out.text("\n");
    out.end_record();
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out.text("3");
    for (int k = 0; k < 3; ++k) out.text(" ").number(std::int64_t{mesh.F(f, k)});
    off_values(out, face_colours, f);
    out.text("\n");
    out.end_record();
  }
}

// One attribute value in its PLY type: binary little endian, or its shortest text (floats
// as float, so that a float attribute reads back bit for bit).
void attribute_value(Out& out, ValueType type, double x, bool binary) {
  if (type == ValueType::Double) {
    binary ? out.f64(x) : out.number(x);
  } else if (type == ValueType::Float) {
    if (binary) {
      out.f32(static_cast<float>(x));
    } else {
      char tmp[32];
      out.text(std::string_view(tmp, static_cast<std::size_t>(std::to_chars(tmp, tmp + sizeof tmp, static_cast<float>(x)).ptr - tmp)));
    }
  } else if (!binary) {
    out.number(static_cast<std::int64_t>(x));
  } else if (type == ValueType::Bits8) {
    out.little_endian(static_cast<std::uint8_t>(static_cast<std::int64_t>(x)));
  } else if (type == ValueType::Bits16) {
    out.little_endian(static_cast<std::uint16_t>(static_cast<std::int64_t>(x)));
  } else {  // int, uint
    out.little_endian(static_cast<std::uint32_t>(static_cast<std::int64_t>(x)));
  }
}

void attribute_header(Out& out, const Attribute& a) {
  if (a.is_list()) out.text("property list ").text(a.count_type).text(" ").text(a.type).text(" ").text(a.name).text("\n");
  else out.text("property ").text(a.type).text(" ").text(a.name).text("\n");
}

// Element i of every column, in header order.
void attribute_record(Out& out, const std::vector<Column>& columns, int i, bool binary) {
  for (const Column& c : columns) {
    const Attribute& a = *c.attribute;
    if (a.is_list()) {
      const int n = a.offsets[i + 1] - a.offsets[i];
      if (!binary) out.text(" ");
      attribute_value(out, c.count_type, n, binary);
      for (int k = a.offsets[i]; k < a.offsets[i + 1]; ++k) {
        if (!binary) out.text(" ");
        attribute_value(out, c.type, a.values[k], binary);
      }
    } else {
      if (!binary) out.text(" ");
      attribute_value(out, c.type, a.values[i], binary);
    }
  }
}

std::vector<Column> all_columns(const std::vector<Attribute>& attributes) {
  std::vector<const Attribute*> all;
  for (const Attribute& a : attributes) all.push_back(&a);
  return columns_of(all);
}

void write_ply_header(Out& out, std::int64_t vertices, std::int64_t faces, bool binary, const MeshAttributes& attributes) {
  out.text("ply\n")
      .text(binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n")
      .text("comment written by mrfmesh\n")
      .text("element vertex ")
      .number(vertices)
      .text("\nproperty double x\nproperty double y\nproperty double z\n");
  for (const Attribute& a : attributes.vertex) attribute_header(out, a);
  out.text("element face ").number(faces).text("\nproperty list uchar int vertex_indices\n");
  for (const Attribute& a : attributes.face) attribute_header(out, a);
  out.text("end_header\n");
}

void binary_triangle(Out& out, int a, int b, int c) {
  out.little_endian(std::uint8_t{3});
  out.i32(a).i32(b).i32(c);
}

void write_ply(Out& out, const Mesh& mesh, bool binary, const MeshAttributes& attributes) {
  write_ply_header(out, mesh.num_vertices(), mesh.num_faces(), binary, attributes);
  const std::vector<Column> vertex_columns = all_columns(attributes.vertex), face_columns = all_columns(attributes.face);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (binary) {
      for (int k = 0; k < 3; ++k) out.f64(mesh.V(v, k));
    } else {
      out.point(mesh.vertex(v));
    }
    attribute_record(out, vertex_columns, v, binary);
    if (!binary) out.text("\n");
    out.end_record();
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (binary) {
      binary_triangle(out, mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
    } else {
      out.text("3");
      for (int k = 0; k < 3; ++k) out.text(" ").number(std::int64_t{mesh.F(f, k)});
    }
    attribute_record(out, face_columns, f, binary);
    if (!binary) out.text("\n");
    out.end_record();
  }
}

Vec3 unit_normal(const Mesh& mesh, int f) {
  const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)), c = mesh.vertex(mesh.F(f, 2));
  const Vec3 n = (b - a).cross(c - a);
  const double length = n.norm();
  // Zero-area faces get the zero normal, as STL readers expect; never NaN.
  return length > 0 && std::isfinite(length) ? Vec3(n / length) : Vec3::Zero();
}

void write_stl_ascii(Out& out, const Mesh& mesh) {
  out.text("solid mrfmesh\n");
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out.text("  facet normal ").point(unit_normal(mesh, f)).text("\n    outer loop\n");
    for (int k = 0; k < 3; ++k) out.text("      vertex ").point(mesh.vertex(mesh.F(f, k))).text("\n");
    out.text("    endloop\n  endfacet\n");
    out.end_record();
  }
  out.text("endsolid mrfmesh\n");
}

void write_stl_binary(Out& out, const Mesh& mesh) {
  // The header must not start with "solid": some readers would take the file for ASCII.
  char header[80] = {};
  const char text[] = "binary STL written by mrfmesh";
  std::memcpy(header, text, sizeof text - 1);
  out.text(std::string_view(header, sizeof header));
  out.little_endian(static_cast<std::uint32_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 n = unit_normal(mesh, f);
    for (int k = 0; k < 3; ++k) out.f32(static_cast<float>(n[k]));
    // Rounded to the nearest float32: binary STL holds nothing else (checked in range).
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) out.f32(static_cast<float>(mesh.V(mesh.F(f, c), k)));
    out.little_endian(std::uint16_t{0});  // attribute byte count
    out.end_record();
  }
}

// ---- checks -----------------------------------------------------------------------------

// A file that the readers would reject is not written: better to fail now than later.
void check_positions_writable(const std::string& path, const Positions& V, bool float32) {
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const double x = V(v, k);
      if (std::isnan(x)) fail(path, fmt::format("cannot write: vertex {} has a NaN coordinate", v));
      if (std::isinf(x)) fail(path, fmt::format("cannot write: vertex {} has an infinite coordinate", v));
      // Beyond FLT_MAX the conversion to float is undefined behaviour, not just inf.
      if (float32 && std::abs(x) > static_cast<double>(FLT_MAX))
        fail(path, fmt::format("cannot write binary STL: vertex {} has the coordinate {}, outside the float32 "
                               "range (use PLY to keep doubles)",
                               v, format_double(x)));
    }
  }
}

void check_writable(const std::string& path, const Mesh& mesh, bool float32) {
  check_positions_writable(path, mesh.V, float32);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= mesh.num_vertices())
        fail(path, fmt::format("cannot write: face {} refers to vertex {} but the mesh has {}", f, mesh.F(f, k),
                               count_of(mesh.num_vertices(), "vertex", "vertices")));
}

// The attributes as written: sizes checked against the mesh, normal components (nx, ny, nz)
// recomputed from the geometry being written (vertex: vertex_normals; face: unit normal).
MeshAttributes attributes_to_write(const std::string& path, const Mesh& mesh, const MeshAttributes& in) {
  MeshAttributes out = in;
  const auto check = [&](const std::vector<Attribute>& list, int n, const char* what) {
    for (const Attribute& a : list) {
      if (a.size() != n || (a.is_list() && (a.offsets.front() != 0 || a.offsets.back() != static_cast<int>(a.values.size()))))
        fail(path, fmt::format("cannot write: {} attribute '{}' describes {} elements, the mesh has {}", what, a.name,
                               a.size(), n));
      if (a.name.empty() || a.name.find_first_of(" \t\r\n") != std::string::npos)
        fail(path, fmt::format("cannot write: {} attribute name '{}' is empty or has a space", what, a.name));
    }
  };
  check(out.vertex, mesh.num_vertices(), "vertex");
  const ObjExtras& obj = out.obj;
  if (!obj.corner_texcoord.empty()) {
    if (obj.corner_texcoord.size() != 3 * static_cast<std::size_t>(mesh.num_faces()))
      fail(path, fmt::format("cannot write: {} corner texture coordinates for {} faces", obj.corner_texcoord.size(), mesh.num_faces()));
    for (int t : obj.corner_texcoord)
      if (t < -1 || t >= static_cast<int>(obj.texcoords.size()))
        fail(path, fmt::format("cannot write: a corner refers to texture coordinate {} of {}", t, obj.texcoords.size()));
  }
  for (const auto& [face, line] : obj.statements)
    if (line.find_first_of("\r\n") != std::string::npos) fail(path, "cannot write: an OBJ statement spans lines");
  check(out.face, mesh.num_faces(), "face");
  Positions vertex_normals;
  for (Attribute& a : out.vertex) {
    if (!is_normal_component(a.name) || a.is_list()) continue;
    if (vertex_normals.rows() == 0) vertex_normals = mrfmesh::vertex_normals(mesh.V, mesh.F);
    const int k = a.name[1] - 'x';
    for (int v = 0; v < mesh.num_vertices(); ++v) a.values[v] = vertex_normals(v, k);
  }
  for (Attribute& a : out.face) {
    if (!is_normal_component(a.name) || a.is_list()) continue;
    const int k = a.name[1] - 'x';
    for (int f = 0; f < mesh.num_faces(); ++f) a.values[f] = unit_normal(mesh, f)[k];
  }
  return out;
}

}  // namespace

}  // namespace io

void write_mesh(const std::string& path, const Mesh& mesh, Encoding encoding) {
  write_mesh(path, mesh, encoding, MeshAttributes{});
}

std::string attributes_dropped(const std::string& path, const MeshAttributes& attributes) {
  using namespace io;
  const MeshFormat format = mesh_format_of(path);
  std::string out;
  const auto add = [&](const std::string& what) { out += (out.empty() ? "" : "; ") + what; };
  for (const bool vertex : {true, false}) {
    const std::vector<const Attribute*> kept = held(format, attributes, vertex);
    std::string names;
    for (const Attribute& a : vertex ? attributes.vertex : attributes.face)
      if (std::find(kept.begin(), kept.end(), &a) == kept.end()) names += (names.empty() ? "" : ", ") + a.name;
    if (!names.empty()) add((vertex ? "vertex " : "face ") + names);
  }
  if (format != MeshFormat::Obj) {
    if (!attributes.obj.texcoords.empty()) add("texture coordinates");
    if (!attributes.obj.statements.empty()) add("mtllib/usemtl/g/o/s statements");
  }
  return out;
}

void write_mesh(const std::string& path, const Mesh& mesh, Encoding encoding, const MeshAttributes& attributes) {
  using namespace io;
  const MeshFormat format = mesh_format_of(path);
  const bool text_only = format == MeshFormat::Obj || format == MeshFormat::Off;
  if (text_only && encoding == Encoding::Binary)
    throw UsageError(fmt::format("{}: {} has no binary encoding", path, format == MeshFormat::Obj ? "OBJ" : "OFF"));
  // Default: binary where the format has it (PLY keeps doubles exactly, STL is float32 anyway).
  const bool binary = !text_only && encoding != Encoding::Ascii;
  check_writable(path, mesh, binary && format == MeshFormat::Stl);
  const MeshAttributes written = attributes_to_write(path, mesh, attributes);

  write_file_atomically(path, [&](std::ostream& os) {
    Out out(os);
    switch (format) {
      case MeshFormat::Obj: write_obj(out, mesh, written); break;
      case MeshFormat::Off: write_off(out, mesh, written); break;
      case MeshFormat::Ply: write_ply(out, mesh, binary, written); break;
      case MeshFormat::Stl: binary ? write_stl_binary(out, mesh) : write_stl_ascii(out, mesh); break;
    }
    out.flush();
  });
}

namespace io {

std::string ply_streamed_header(std::int64_t vertices, std::int64_t faces) {
  Out out;
  write_ply_header(out, vertices, faces, true, {});
  return std::string(out.bytes());
}

namespace {

// The encoded bytes of `out` at `offset`, then cleared for the next piece.
void write_out_at(const std::string& path, int fd, std::uint64_t offset, Out& out) {
  write_at(path, fd, offset, out.bytes().data(), out.bytes().size());
  out.clear();
}

// Rows [from, from + count) of `rows` through `out`, at the places of vertices [first, first +
// count), one write per 2^16 rows.
void write_rows(const std::string& path, int fd, std::uint64_t header_bytes, const Positions& rows, int from, int first,
                int count, Out& out) {
  constexpr int kPiece = 1 << 16;
  for (int begin = 0; begin < count; begin += kPiece) {
    const int end = std::min(count, begin + kPiece);
    for (int i = begin; i < end; ++i)
      for (int k = 0; k < 3; ++k) out.f64(rows(from + i, k));
    write_out_at(path, fd, header_bytes + kPlyVertexBytes * static_cast<std::uint64_t>(first + begin), out);
  }
}

}  // namespace

void write_ply_rows_at(const std::string& path, int fd, std::uint64_t header_bytes, const Positions& V, int first,
                       int count) {
  Out out;
  write_rows(path, fd, header_bytes, V, first, first, count, out);
}

void write_ply_rows_at(const std::string& path, int fd, std::uint64_t header_bytes, const Positions& rows,
                       const std::vector<int>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(rows(static_cast<Eigen::Index>(i), k)))
        fail(path, fmt::format("cannot write: vertex {} has a non-finite coordinate", ids[i]));
  Out out;  // one buffer for every run
  for (std::size_t i = 0; i < ids.size();) {  // each run of consecutive ids at once
    std::size_t end = i + 1;
    while (end < ids.size() && ids[end] == ids[end - 1] + 1) ++end;
    write_rows(path, fd, header_bytes, rows, static_cast<int>(i), ids[i], static_cast<int>(end - i), out);
    i = end;
  }
}

void write_ply_faces_at(const std::string& path, int fd, std::uint64_t offset, const PlyLayout& faces_from, int begin,
                        int end) {
  Out out;
  for_each_ply_face_chunk(
      faces_from,
      [&](int first, const int* c, int count) {
        for (int i = 0; i < count; ++i) binary_triangle(out, c[3 * i], c[3 * i + 1], c[3 * i + 2]);
        write_out_at(path, fd, offset + kPlyTriangleBytes * static_cast<std::uint64_t>(first), out);
      },
      1 << 18, begin, end);
}

void write_ply_streamed(const std::string& path, const Positions& V, const PlyLayout& faces_from) {
  check_positions_writable(path, V, false);
  write_file_atomically_at(path, [&](int fd, const std::string&) {
    const std::string header = ply_streamed_header(V.rows(), faces_from.num_faces);
    write_at(path, fd, 0, header.data(), header.size());
    write_ply_rows_at(path, fd, header.size(), V, 0, static_cast<int>(V.rows()));
    write_ply_faces_at(path, fd, header.size() + kPlyVertexBytes * static_cast<std::uint64_t>(V.rows()), faces_from);
  });
}

}  // namespace io

}  // namespace mrfmesh
