// Stanford PLY in its three encodings. The header declares elements (each a count and a
// list of properties). Vertex x, y, z and the face index list make the mesh; every other
// vertex and face property is kept as an attribute (mrfmesh/attributes.h) with its name and
// type; other elements are skipped. The same record walker serves all encodings.

#include <algorithm>
#include <bit>
#include <climits>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "io/io_common.h"
#include "io/ply_stream.h"
#include "io/polygon_soup.h"

namespace mrfmesh::io {

namespace {

enum class Encoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

std::optional<Scalar> scalar_from_name(std::string_view name) {
  struct Entry {
    std::string_view name;
    Scalar type;
  };
  // Both the original names and the sized ones of later writers.
  static constexpr Entry kNames[] = {
      {"char", Scalar::Int8},     {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},
      {"uint8", Scalar::UInt8},   {"short", Scalar::Int16},     {"int16", Scalar::Int16},
      {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},   {"int", Scalar::Int32},
      {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},     {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64},
      {"float64", Scalar::Float64},
  };
  for (const Entry& e : kNames)
    if (e.name == name) return e.type;
  return std::nullopt;
}


// The name an attribute keeps and the writer writes (the original names, not the sized ones).
const char* scalar_name(Scalar t) {
  switch (t) {
    case Scalar::Int8: return "char";
    case Scalar::UInt8: return "uchar";
    case Scalar::Int16: return "short";
    case Scalar::UInt16: return "ushort";
    case Scalar::Int32: return "int";
    case Scalar::UInt32: return "uint";
    case Scalar::Float32: return "float";
    case Scalar::Float64: return "double";
  }
  return "double";
}

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;  ///< the scalar, or the item type of a list
  bool is_list = false;
  Scalar count_type = Scalar::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

// What the walker extracts: which element and properties carry the mesh.
struct Roles {
  int vertex_element = -1;
  int face_element = -1;
  int xyz[3] = {-1, -1, -1};  ///< property indices in the vertex element
  int face_list = -1;         ///< property index of vertex_indices in the face element
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  Roles roles;
  std::size_t data_offset = 0;  ///< first byte after "end_header\n"
  int data_line = 1;            ///< line number of that byte (ASCII messages)
};

// "12 vertices", "1 face", or "3 'edge' elements", for messages about counts.
std::string count_of_element(std::uint64_t n, const Element& e) {
  if (e.name == "vertex") return count_of(n, "vertex", "vertices");
  if (e.name == "face") return count_of(n, "face", "faces");
  return count_of(n, fmt::format("'{}' element", e.name), fmt::format("'{}' elements", e.name));
}

// ---- header -------------------------------------------------------------------------

class HeaderParser {
 public:
  HeaderParser(const std::string& path, std::string_view bytes) : path_(path), lines_(bytes) {}

  Header parse() {
    if (!lines_.next() || trimmed(lines_.line()) != "ply") fail(path_, "not a PLY file (the first line is not 'ply')");
    bool have_format = false;
    while (lines_.next()) {
      split_tokens(lines_.line(), tokens_, /*hash_comments=*/false);
      if (tokens_.empty()) continue;
      const std::string_view keyword = tokens_[0];
      if (keyword == "end_header") {
        if (!have_format) fail_here("the header has no 'format' line");
        header_.data_offset = lines_.end_offset();
        header_.data_line = lines_.number() + 1;
        assign_roles();
        return std::move(header_);
      }
      if (keyword == "format") {
        read_format();
        have_format = true;
      } else if (keyword == "element") {
        read_element();
      } else if (keyword == "property") {
        read_property();
      } else if (keyword != "comment" && keyword != "obj_info") {
        fail_here(fmt::format("unknown PLY header line '{}'", printable_prefix(keyword)));
      }
    }
    fail(path_, "truncated: the PLY header has no 'end_header' line");
  }

 private:
  [[noreturn]] void fail_here(std::string_view problem) const { fail_at_line(path_, lines_.number(), problem); }

  static std::string_view trimmed(std::string_view s) {
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    return s;
  }

  // The header of a damaged file may hold any bytes: quote only a readable start.
  static std::string printable_prefix(std::string_view s) {
    std::string out;
    for (char c : s.substr(0, 30)) out += (c >= 0x20 && c < 0x7F) ? c : '?';
    return out;
  }

  void read_format() {
    if (tokens_.size() < 2) fail_here("the format line names no encoding");
    if (tokens_[1] == "ascii") {
      header_.encoding = Encoding::Ascii;
    } else if (tokens_[1] == "binary_little_endian") {
      header_.encoding = Encoding::BinaryLittleEndian;
    } else if (tokens_[1] == "binary_big_endian") {
      header_.encoding = Encoding::BinaryBigEndian;
    } else {
      fail_here(fmt::format("unknown PLY encoding '{}'", printable_prefix(tokens_[1])));
    }
  }

  void read_element() {
    std::int64_t count = 0;
    if (tokens_.size() != 3) fail_here("expected 'element <name> <count>'");
    if (!parse_int64(tokens_[2], count) || count < 0)
      fail_here(fmt::format("cannot read '{}' as an element count", printable_prefix(tokens_[2])));
    header_.elements.push_back(Element{std::string(tokens_[1]), static_cast<std::uint64_t>(count), {}});
  }

  Scalar scalar_type(std::string_view name) const {
    const std::optional<Scalar> type = scalar_from_name(name);
    if (!type) fail_here(fmt::format("unknown PLY property type '{}'", printable_prefix(name)));
    return *type;
  }

  void read_property() {
    if (header_.elements.empty()) fail_here("a property comes before any element");
    Property p;
    if (tokens_.size() == 5 && tokens_[1] == "list") {
      p.is_list = true;
      p.count_type = scalar_type(tokens_[2]);
      p.type = scalar_type(tokens_[3]);
      p.name = tokens_[4];
      if (!is_integer(p.count_type)) fail_here("a list length must have an integer type");
    } else if (tokens_.size() == 3) {
      p.type = scalar_type(tokens_[1]);
      p.name = tokens_[2];
    } else {
      fail_here("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
    }
    header_.elements.back().properties.push_back(std::move(p));
  }

  int find_property(const Element& e, std::string_view name) const {
    for (std::size_t i = 0; i < e.properties.size(); ++i)
      if (e.properties[i].name == name) return static_cast<int>(i);
    return -1;
  }

  void assign_roles() {
    Roles& roles = header_.roles;
    for (std::size_t i = 0; i < header_.elements.size(); ++i) {
      const std::string& name = header_.elements[i].name;
      if (name == "vertex" && roles.vertex_element < 0) roles.vertex_element = static_cast<int>(i);
      if (name == "face" && roles.face_element < 0) roles.face_element = static_cast<int>(i);
    }
    if (roles.vertex_element >= 0) {
      const Element& vertex = header_.elements[roles.vertex_element];
      static constexpr const char* kAxes[] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        roles.xyz[k] = find_property(vertex, kAxes[k]);
        if (roles.xyz[k] < 0) fail(path_, fmt::format("the vertex element has no '{}' property", kAxes[k]));
        if (vertex.properties[roles.xyz[k]].is_list) fail(path_, fmt::format("vertex property '{}' is a list", kAxes[k]));
      }
    }
    if (roles.face_element >= 0) {
      const Element& face = header_.elements[roles.face_element];
      roles.face_list = find_property(face, "vertex_indices");
      if (roles.face_list < 0) roles.face_list = find_property(face, "vertex_index");
      if (roles.face_list < 0) fail(path_, "the face element has no 'vertex_indices' list");
      const Property& list = face.properties[roles.face_list];
      if (!list.is_list || !is_integer(list.type)) fail(path_, "the face vertex indices must be a list of integers");
    }
  }

  const std::string& path_;
  LineReader lines_;
  std::vector<std::string_view> tokens_;
  Header header_;
};

// ---- data sources -------------------------------------------------------------------
// Both sources read one scalar at a time as the header declares it; they throw Truncated
// when the data ends, which the walker turns into "announces N, found M".

struct Truncated {};

class AsciiSource {
 public:
  AsciiSource(const std::string& path, std::string_view data, int first_line)
      : path_(path), data_(data), tokens_(data, first_line) {}

  void mark() {}
  double real(Scalar) {
    const std::string_view token = next();
    double value = 0;
    const NumberParse status = parse_double(token, value);
    if (status != NumberParse::Ok) fail_here(number_problem(token, status));
    return value;
  }
  std::int64_t integer(Scalar) {
    const std::string_view token = next();
    std::int64_t value = 0;
    if (!parse_int64(token, value))
      fail_here(fmt::format("cannot read '{}' as an integer", token.substr(0, 40)));
    return value;
  }
  void skip(Scalar) { next(); }
  /// Whether the rest of the data could hold n more values (each a digit and a separator).
  bool can_hold(std::uint64_t n, Scalar) const { return n <= (data_.size() + 1) / 2; }
  [[noreturn]] void fail_here(std::string_view problem) const { fail_at_line(path_, tokens_.line(), problem); }

 private:
  std::string_view next() {
    const std::string_view token = tokens_.next();
    if (token.empty()) throw Truncated{};
    return token;
  }

  const std::string& path_;
  std::string_view data_;
  TokenStream tokens_;
};

class BinarySource {
 public:
  BinarySource(const std::string& path, std::string_view data, std::size_t file_offset, bool swap)
      : path_(path), data_(data), file_offset_(file_offset), swap_(swap) {}

  /// Start of a record: errors point at it.
  void mark() { record_start_ = pos_; }
  double real(Scalar t) {
    need(scalar_size(t));
    const double x = decode_real(t, bytes(), swap_);
    pos_ += scalar_size(t);
    return x;
  }
  // Only called for integer types (the header parser makes sure of it).
  std::int64_t integer(Scalar t) {
    if (!is_integer(t)) fail_here("internal error: integer read of a float property");
    need(scalar_size(t));
    const std::int64_t i = decode_integer(t, bytes(), swap_);
    pos_ += scalar_size(t);
    return i;
  }
  void skip(Scalar t) {
    need(scalar_size(t));
    pos_ += scalar_size(t);
  }
  bool can_hold(std::uint64_t n, Scalar t) const { return n <= (data_.size() - pos_) / scalar_size(t); }
  [[noreturn]] void fail_here(std::string_view problem) const {
    fail(path_, fmt::format("{} at byte {}", problem, file_offset_ + record_start_));
  }

 private:
  void need(std::size_t n) const {
    if (data_.size() - pos_ < n) throw Truncated{};
  }

  const unsigned char* bytes() const { return reinterpret_cast<const unsigned char*>(data_.data()) + pos_; }

  const std::string& path_;
  std::string_view data_;
  std::size_t file_offset_;
  bool swap_;
  std::size_t pos_ = 0;
  std::size_t record_start_ = 0;
};

void reserve(const Header& header, PolygonSoup& soup) {
  // Only called after check_counts_fit: the counts are then bounded by the file size.
  const Roles& roles = header.roles;
  if (roles.vertex_element >= 0) soup.points.reserve(header.elements[roles.vertex_element].count);
  if (roles.face_element >= 0) {
    const std::uint64_t faces = header.elements[roles.face_element].count;
    soup.polygon_offsets.reserve(faces + 1);
    soup.indices.reserve(3 * faces);
  }
}

// ---- record walker ------------------------------------------------------------------

template <class Source>
class BodyReader {
 public:
  BodyReader(const std::string& path, const Header& header, Source& source, bool attributes)
      : path_(path), header_(header), source_(source), keep_(attributes) {}

  PolygonSoup read() {
    const Roles& roles = header_.roles;
    if (roles.vertex_element >= 0) num_vertices_ = header_.elements[roles.vertex_element].count;
    reserve(header_, soup_);
    if (roles.vertex_element >= 0 && keep_)
      vertex_slot_ = declare(header_.elements[roles.vertex_element], {roles.xyz[0], roles.xyz[1], roles.xyz[2]},
                             soup_.attributes.vertex);
    if (roles.face_element >= 0 && keep_)
      face_slot_ = declare(header_.elements[roles.face_element], {roles.face_list}, soup_.attributes.face);
    for (std::size_t e = 0; e < header_.elements.size(); ++e) read_element(static_cast<int>(e));
    return std::move(soup_);
  }

 private:
  void read_element(int e) {
    const Element& element = header_.elements[e];
    // An element without properties occupies no bytes: nothing to walk (and its count
    // could be anything).
    if (element.properties.empty()) return;
    std::uint64_t r = 0;
    try {
      for (; r < element.count; ++r) {
        source_.mark();
        if (e == header_.roles.vertex_element) {
          read_vertex(element, r);
        } else if (e == header_.roles.face_element) {
          read_face(element, r);
        } else {
          for (const Property& p : element.properties) skip(p);
        }
      }
    } catch (const Truncated&) {
      fail(path_, fmt::format("truncated: header announces {}, found {}", count_of_element(element.count, element), r));
    }
  }

  // One attribute per property that is not one of `own`; returns the property -> attribute
  // index map (-1 for the mesh's own properties).
  static std::vector<int> declare(const Element& element, std::initializer_list<int> own, std::vector<Attribute>& out) {
    std::vector<int> slot(element.properties.size(), -1);
    for (int i = 0; i < static_cast<int>(element.properties.size()); ++i) {
      if (std::find(own.begin(), own.end(), i) != own.end()) continue;
      const Property& p = element.properties[i];
      Attribute a;
      a.name = p.name;
      a.type = scalar_name(p.type);
      if (p.is_list) {
        a.count_type = scalar_name(p.count_type);
        a.offsets.push_back(0);
      }
      slot[i] = static_cast<int>(out.size());
      out.push_back(std::move(a));
    }
    return slot;
  }

  // One attribute value: a float property holds a float, so ASCII text is rounded to one
  // (as the binary encodings store it), and it is written back as the same float.
  double value(Scalar t) {
    const double x = source_.real(t);
    return t == Scalar::Float32 ? static_cast<double>(static_cast<float>(x)) : x;
  }

  // Reads one value (or list) of property p into attribute a.
  void read_into(const Property& p, Attribute& a) {
    if (!p.is_list) {
      a.values.push_back(value(p.type));
      return;
    }
    const std::uint64_t n = list_length(p, "list");
    if (a.values.size() + n > static_cast<std::size_t>(INT_MAX)) source_.fail_here("too many list items");
    for (std::uint64_t i = 0; i < n; ++i) a.values.push_back(value(p.type));
    a.offsets.push_back(static_cast<int>(a.values.size()));
  }

  void skip(const Property& p) {
    if (!p.is_list) return source_.skip(p.type);
    const std::uint64_t n = list_length(p, "list");
    for (std::uint64_t i = 0; i < n; ++i) source_.skip(p.type);
  }

  // A list length from the file, checked against what the rest of the data can hold.
  std::uint64_t list_length(const Property& p, const char* what) {
    const std::int64_t n = source_.integer(p.count_type);
    if (n < 0) source_.fail_here(fmt::format("{} has a negative length", what));
    if (!source_.can_hold(static_cast<std::uint64_t>(n), p.type)) throw Truncated{};
    return static_cast<std::uint64_t>(n);
  }

  void read_vertex(const Element& element, std::uint64_t r) {
    std::array<double, 3> point{};
    const Roles& roles = header_.roles;
    for (int i = 0; i < static_cast<int>(element.properties.size()); ++i) {
      const Property& p = element.properties[i];
      const int axis = i == roles.xyz[0] ? 0 : i == roles.xyz[1] ? 1 : i == roles.xyz[2] ? 2 : -1;
      if (axis < 0) {
        if (keep_) read_into(p, soup_.attributes.vertex[vertex_slot_[i]]);
        else skip(p);
      } else {
        point[axis] = source_.real(p.type);
      }
    }
    if (const char* problem = nonfinite_problem(point)) source_.fail_here(fmt::format("vertex {} has {}", r, problem));
    soup_.points.push_back(point);
  }

  void read_face(const Element& element, std::uint64_t r) {
    for (int i = 0; i < static_cast<int>(element.properties.size()); ++i) {
      const Property& p = element.properties[i];
      if (i != header_.roles.face_list) {
        if (keep_) read_into(p, soup_.attributes.face[face_slot_[i]]);
        else skip(p);
        continue;
      }
      const std::uint64_t n = list_length(p, "face index list");
      if (n < 3)
        source_.fail_here(fmt::format("face {} has {} (at least 3 needed)", r, count_of(n, "corner", "corners")));
      if (soup_.indices.size() + n > static_cast<std::size_t>(INT_MAX)) source_.fail_here("too many face corners");
      corners_.clear();
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::int64_t index = source_.integer(p.type);
        if (index < 0 || static_cast<std::uint64_t>(index) >= num_vertices_)
          source_.fail_here(fmt::format("face {} refers to vertex {} but the file has {}", r, index,
                                        count_of(num_vertices_, "vertex", "vertices")));
        corners_.push_back(static_cast<int>(index));
      }
      soup_.add_polygon(corners_.data(), static_cast<int>(n));
    }
  }

  const std::string& path_;
  const Header& header_;
  Source& source_;
  std::uint64_t num_vertices_ = 0;
  std::vector<int> corners_;
  std::vector<int> vertex_slot_, face_slot_;  // property -> attribute (-1: position or indices)
  bool keep_;                                 // keep the attributes
  PolygonSoup soup_;
};

// Smallest number of bytes one record of an element can take: the bound that keeps an
// untrusted count from driving allocation or a long loop.
std::uint64_t min_record_bytes(const Element& e, Encoding encoding) {
  std::uint64_t bytes = 0;
  for (const Property& p : e.properties) {
    // ASCII: every value is at least one digit and one separator.
    bytes += encoding == Encoding::Ascii ? 2 : scalar_size(p.is_list ? p.count_type : p.type);
  }
  return bytes;
}

void check_counts_fit(const std::string& path, const Header& header, std::uint64_t data_size) {
  // ASCII: the last value needs no separator.
  std::uint64_t budget = data_size + (header.encoding == Encoding::Ascii ? 1 : 0);
  for (const Element& e : header.elements) {
    const std::uint64_t each = min_record_bytes(e, header.encoding);
    if (each == 0) continue;
    if (e.count > budget / each)
      fail(path, fmt::format("header announces {}, more than the {} of data can hold", count_of_element(e.count, e),
                             count_of(data_size, "byte", "bytes")));
    budget -= e.count * each;
  }
}

}  // namespace

PolygonSoup parse_ply(const std::string& path, const std::string& bytes, bool attributes) {
  const Header header = HeaderParser(path, bytes).parse();
  const std::string_view data = std::string_view(bytes).substr(header.data_offset);
  check_counts_fit(path, header, data.size());
  const Roles& roles = header.roles;
  if (roles.vertex_element >= 0 && header.elements[roles.vertex_element].count > INT_MAX)
    fail(path, fmt::format("header announces {} vertices, more than mrfmesh supports",
                           header.elements[roles.vertex_element].count));
  PolygonSoup soup;
  if (header.encoding == Encoding::Ascii) {
    require_text(path, data, header.data_line);
    AsciiSource source(path, data, header.data_line);
    soup = BodyReader<AsciiSource>(path, header, source, attributes).read();
  } else {
    const std::endian file_order =
        header.encoding == Encoding::BinaryLittleEndian ? std::endian::little : std::endian::big;
    BinarySource source(path, data, header.data_offset, file_order != std::endian::native);
    soup = BodyReader<BinarySource>(path, header, source, attributes).read();
  }
  return soup;
}


std::optional<PlyLayout> streamable_ply(const std::string& path, std::string* why) {
  const auto no = [why](std::string reason) -> std::optional<PlyLayout> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  // The header only: its first MB (a longer header is no mesh this path was made for).
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, fmt::format("cannot open: {}", std::strerror(errno)));
  std::string head(1 << 20, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.empty()) fail(path, "the file is empty");
  if (head.size() == (1u << 20) && head.find("end_header") == std::string::npos) return no("a header longer than 1 MB");
  const Header header = HeaderParser(path, head).parse();
  if (header.encoding == Encoding::Ascii) return no("ASCII PLY");
  const Roles& roles = header.roles;
  if (roles.vertex_element < 0 || roles.face_element < 0) return no("no vertex or no face element");
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  PlyLayout layout;
  layout.path = path;
  layout.swap = (header.encoding == Encoding::BinaryLittleEndian) != (std::endian::native == std::endian::little);
  std::uint64_t offset = header.data_offset;
  for (int e = 0; e < roles.face_element; ++e) {
    const Element& element = header.elements[e];
    std::size_t stride = 0;
    for (const Property& p : element.properties) {
      if (p.is_list) return no(fmt::format("the '{}' element has a list before the faces", element.name));
      stride += scalar_size(p.type);
    }
    if (e == roles.vertex_element) {
      for (int i = 0; i < static_cast<int>(element.properties.size()); ++i)
        if (i != roles.xyz[0] && i != roles.xyz[1] && i != roles.xyz[2])
          return no(fmt::format("the vertices carry other properties ({})", element.properties[i].name));
      layout.vertex_offset = offset;
      layout.vertex_stride = stride;
      for (int k = 0; k < 3; ++k) {
        std::size_t at = 0;
        for (int i = 0; i < roles.xyz[k]; ++i) at += scalar_size(element.properties[i].type);
        layout.xyz_offset[k] = at;
        layout.xyz_type[k] = element.properties[roles.xyz[k]].type;
      }
    }
    if (element.count > (file_size - std::min(file_size, offset)) / std::max<std::size_t>(stride, 1))
      return no("the file is shorter than its header announces");
    offset += element.count * stride;
  }
  if (roles.vertex_element > roles.face_element) return no("the faces come before the vertices");
  const Element& faces = header.elements[roles.face_element];
  if (faces.properties.size() != 1) return no("the faces carry other properties");
  for (size_t e = roles.face_element + 1; e < header.elements.size(); ++e)
    if (header.elements[e].count > 0 && !header.elements[e].properties.empty())
      return no(fmt::format("the '{}' element follows the faces", header.elements[e].name));
  const Property& list = faces.properties[0];
  layout.count_type = list.count_type;
  layout.index_type = list.type;
  layout.face_offset = offset;
  const std::uint64_t vertices = header.elements[roles.vertex_element].count;
  if (vertices > INT_MAX || faces.count > INT_MAX / 3) return no("more vertices or faces than mrfmesh supports");
  layout.num_vertices = static_cast<int>(vertices);
  layout.num_faces = static_cast<int>(faces.count);
  if (faces.count > (file_size - std::min(file_size, offset)) / layout.face_stride())
    return no("the file is too short for triangles only");
  return layout;
}

}  // namespace mrfmesh::io
