// STL, ASCII ("solid ... facet normal ... outer loop vertex x y z ... endsolid") and binary
// (80-byte header, uint32 count, 50-byte records). STL stores every triangle corner on its
// own; validate.cpp welds them into shared vertices.

#include <bit>
#include <climits>
#include <cstring>

#include <fmt/format.h>

#include "io/io_common.h"
#include "io/polygon_soup.h"

namespace mrfmesh::io {

namespace {

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kPrefixBytes = kHeaderBytes + 4;  // header + triangle count
constexpr std::size_t kRecordBytes = 50;                // normal, 3 corners (float32), attribute

std::uint32_t load_u32_le(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

float load_f32_le(const char* p) { return std::bit_cast<float>(load_u32_le(p)); }

void add_triangle(PolygonSoup& soup, const std::array<std::array<double, 3>, 3>& corners) {
  const int first = static_cast<int>(soup.points.size());
  const int ids[3] = {first, first + 1, first + 2};
  soup.points.insert(soup.points.end(), corners.begin(), corners.end());
  soup.add_polygon(ids, 3);
}

// ---- binary -------------------------------------------------------------------------

PolygonSoup parse_binary(const std::string& path, std::string_view bytes) {
  const std::uint64_t count = load_u32_le(bytes.data() + kHeaderBytes);
  // The caller checked 84 + 50 * count == size, so the count is bounded by the file.
  if (3 * count > static_cast<std::uint64_t>(INT_MAX)) fail(path, "binary STL has more triangles than mrfmesh supports");
  PolygonSoup soup;
  soup.from_stl = true;
  soup.points.reserve(3 * count);
  soup.polygon_offsets.reserve(count + 1);
  soup.indices.reserve(3 * count);
  for (std::uint64_t t = 0; t < count; ++t) {
    const std::size_t record = kPrefixBytes + t * kRecordBytes;
    const char* corner = bytes.data() + record + 12;  // skip the normal
    std::array<std::array<double, 3>, 3> corners{};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) corners[c][k] = load_f32_le(corner + 12 * c + 4 * k);
    for (const auto& p : corners)
      if (const char* problem = nonfinite_problem(p))
        fail(path, fmt::format("triangle {} has {} at byte {}", t, problem, record));
    add_triangle(soup, corners);
  }
  return soup;
}

// ---- ASCII --------------------------------------------------------------------------

class AsciiStlParser {
 public:
  AsciiStlParser(const std::string& path, std::string_view text) : path_(path), tokens_(text) {}

  PolygonSoup parse() {
    soup_.from_stl = true;
    expect("solid");
    skip_rest_of_line();  // the solid's name
    for (;;) {
      const std::string_view token = next("'facet' or 'endsolid'");
      if (iequals(token, "facet")) {
        read_facet();
      } else if (iequals(token, "endsolid")) {
        // Some files hold several solids one after the other.
        skip_rest_of_line();
        const std::string_view more = tokens_.next();
        if (more.empty()) break;
        if (!iequals(more, "solid")) unexpected(more, "'solid' or the end of the file");
        skip_rest_of_line();
      } else {
        unexpected(token, "'facet' or 'endsolid'");
      }
    }
    return std::move(soup_);
  }

 private:
  [[noreturn]] void unexpected(std::string_view token, std::string_view wanted) const {
    std::string shown(token.substr(0, 30));
    fail_at_line(path_, tokens_.line(), fmt::format("expected {}, found '{}'", wanted, shown));
  }

  std::string_view next(std::string_view wanted) {
    const std::string_view token = tokens_.next();
    if (token.empty()) fail(path_, fmt::format("truncated: the file ends where {} should follow (line {})", wanted, tokens_.line()));
    return token;
  }

  void expect(std::string_view keyword) {
    const std::string_view token = next(fmt::format("'{}'", keyword));
    if (!iequals(token, keyword)) unexpected(token, fmt::format("'{}'", keyword));
  }

  // Names after "solid"/"endsolid" may contain spaces: they run to the end of the line.
  void skip_rest_of_line() {
    const int line = tokens_.line();
    TokenStream probe = tokens_;
    while (true) {
      TokenStream before = probe;
      const std::string_view token = probe.next();
      if (token.empty() || probe.line() != line) {
        tokens_ = before;
        return;
      }
    }
  }

  double coordinate() {
    const std::string_view token = next("a coordinate");
    double value = 0;
    const NumberParse status = parse_double(token, value);
    if (status != NumberParse::Ok) fail_at_line(path_, tokens_.line(), number_problem(token, status));
    return value;
  }

  void read_facet() {
    // The normal is not used (it is often wrong, or even NaN for degenerate facets).
    expect("normal");
    for (int k = 0; k < 3; ++k) next("a normal component");
    expect("outer");
    expect("loop");
    std::array<std::array<double, 3>, 3> corners{};
    int n = 0;
    for (;;) {
      const std::string_view token = next("'vertex' or 'endloop'");
      if (iequals(token, "endloop")) break;
      if (!iequals(token, "vertex")) unexpected(token, "'vertex' or 'endloop'");
      if (n == 3) fail_at_line(path_, tokens_.line(), "facet has more than 3 vertices");
      for (int k = 0; k < 3; ++k) corners[n][k] = coordinate();
      if (const char* problem = nonfinite_problem(corners[n]))
        fail_at_line(path_, tokens_.line(), fmt::format("triangle {} has {}", soup_.num_polygons(), problem));
      ++n;
    }
    if (n < 3) fail_at_line(path_, tokens_.line(), fmt::format("facet has {} (3 needed)", count_of(n, "vertex", "vertices")));
    expect("endfacet");
    if (soup_.points.size() + 3 > static_cast<std::size_t>(INT_MAX)) fail(path_, "too many triangles");
    add_triangle(soup_, corners);
  }

  const std::string& path_;
  TokenStream tokens_;
  PolygonSoup soup_;
};

// The first bytes look like ASCII STL: "solid" and no control bytes. Binary files may
// begin with "solid" too, but their triangle count (bytes 80-83) almost always holds a
// zero byte, so text-only bytes up to there are a reliable sign of ASCII.
bool looks_ascii(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (is_blank(bytes[i]) || bytes[i] == '\n')) ++i;
  if (!iequals(bytes.substr(i, 5), "solid")) return false;
  for (const char ch : bytes.substr(0, kPrefixBytes)) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && !is_blank(ch) && ch != '\n') || c == 0x7F) return false;
  }
  return true;
}

}  // namespace

PolygonSoup parse_stl(const std::string& path, const std::string& bytes) {
  // The size rule decides first: a file of exactly 84 + 50 n bytes is binary, even when its
  // header starts with "solid" as many exporters write.
  if (bytes.size() >= kPrefixBytes) {
    const std::uint64_t count = load_u32_le(bytes.data() + kHeaderBytes);
    if (kPrefixBytes + kRecordBytes * count == bytes.size()) return parse_binary(path, bytes);
  }
  const std::string_view text = skip_bom(bytes);
  if (looks_ascii(text)) {
    require_text(path, text);
    return AsciiStlParser(path, text).parse();
  }
  if (bytes.size() < kPrefixBytes)
    fail(path, fmt::format("not an STL file: {} is too short for binary STL and it does not start with 'solid'",
                           count_of(bytes.size(), "byte", "bytes")));
  const std::uint64_t count = load_u32_le(bytes.data() + kHeaderBytes);
  fail(path, fmt::format("binary STL announces {} but the file holds {}", count_of(count, "triangle", "triangles"),
                         (bytes.size() - kPrefixBytes) / kRecordBytes));
}

}  // namespace mrfmesh::io
