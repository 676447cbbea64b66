// Object File Format: optional "[ST][C][N]OFF" header, "nv nf [ne]", nv vertex lines
// "x y z [nx ny nz] [r g b [a]] [s t]" (the columns the keyword announces, in that order),
// nf face lines "n i0 ... i(n-1) [r g b [a]]". Normals, colours and texture coordinates are
// kept as vertex attributes (nx ny nz, red green blue alpha, s t) and face colours as face
// attributes (attributes.h); colours are uchar when every value is an integer (0-255), else
// doubles (0-1). Read line by line.

#include <climits>

#include <fmt/format.h>

#include "io/io_common.h"
#include "io/polygon_soup.h"

namespace mrfmesh::io {

namespace {

// Shortest possible lines, to bound the counts a file of a given size can hold.
constexpr std::uint64_t kMinVertexLineBytes = 6;  // "0 0 0\n"
constexpr std::uint64_t kMinFaceLineBytes = 8;    // "3 0 1 2\n"

// "OFF" and the variants that only add per-vertex columns: [ST][C][N]OFF. The 4OFF and
// nOFF variants change the number of coordinates and are not supported.
bool is_off_keyword(std::string_view token) {
  if (token.size() < 3 || token.substr(token.size() - 3) != "OFF") return false;
  for (char c : token.substr(0, token.size() - 3))
    if (c != 'S' && c != 'T' && c != 'C' && c != 'N') return false;
  return true;
}

class OffParser {
 public:
  OffParser(const std::string& path, std::string_view text, bool attributes)
      : path_(path), text_(text), lines_(text), extras_ok_(attributes), keep_(attributes) {}

  PolygonSoup parse() {
    read_header();
    for (std::uint64_t v = 0; v < num_vertices_; ++v) {
      if (!next_content_line()) truncated(num_vertices_, v, "vertex", "vertices");
      read_vertex(v);
    }
    for (std::uint64_t f = 0; f < num_faces_; ++f) {
      if (!next_content_line()) truncated(num_faces_, f, "face", "faces");
      read_face();
    }
    // Anything after the faces (edges of some writers) is not needed.
    if (keep_) keep_attributes();
    return std::move(soup_);
  }

 private:
  [[noreturn]] void fail_here(std::string_view problem) const {
    if (lines_.unterminated())
      fail_at_line(path_, lines_.number(), fmt::format("{} (the file may be truncated)", problem));
    fail_at_line(path_, lines_.number(), problem);
  }

  [[noreturn]] void truncated(std::uint64_t announced, std::uint64_t found, std::string_view singular,
                              std::string_view plural) const {
    fail(path_, fmt::format("truncated: header announces {}, found {}", count_of(announced, singular, plural), found));
  }

  // Skips blank and comment lines; false at the end of the file.
  bool next_content_line() {
    while (lines_.next()) {
      split_tokens(lines_.line(), tokens_, /*hash_comments=*/true);
      if (!tokens_.empty()) return true;
    }
    return false;
  }

  void read_header() {
    if (!next_content_line()) fail(path_, "the file has no OFF header");
    std::size_t first = 0;
    if (is_off_keyword(tokens_[0])) {
      const std::string_view prefix = tokens_[0].substr(0, tokens_[0].size() - 3);
      has_normals_ = prefix.find('N') != std::string_view::npos;
      has_colours_ = prefix.find('C') != std::string_view::npos;
      has_texcoords_ = prefix.find("ST") != std::string_view::npos;
      if (tokens_.size() > 1 && tokens_[1] == "BINARY") fail_here("binary OFF is not supported");
      // The counts may follow on the same line ("OFF 8 6 0") or on the next.
      if (tokens_.size() > 1) {
        first = 1;
      } else if (!next_content_line()) {
        fail(path_, "truncated: the OFF header has no counts");
      }
    } else if (tokens_[0].find("OFF") != std::string_view::npos) {
      fail_here(fmt::format("unsupported OFF variant '{}'", tokens_[0].substr(0, 20)));
    }
    // The header keyword is optional: a file may start with the counts.
    if (tokens_.size() < first + 2) fail_here("expected the counts 'vertices faces [edges]'");
    num_vertices_ = read_count(tokens_[first], "vertex");
    num_faces_ = read_count(tokens_[first + 1], "face");
    check_counts_fit();
  }

  std::uint64_t read_count(std::string_view token, const char* what) const {
    std::int64_t n = 0;
    if (!parse_int64(token, n) || n < 0)
      fail_here(fmt::format("cannot read '{}' as a {} count", token.substr(0, 40), what));
    return static_cast<std::uint64_t>(n);
  }

  // Counts come from the file and cannot be trusted: refuse what the remaining bytes could
  // not hold before anything is allocated for it.
  void check_counts_fit() {
    const std::uint64_t remaining = text_.size() - lines_.end_offset() + 1;  // + 1: no final '\n'
    if (num_vertices_ > remaining / kMinVertexLineBytes || num_vertices_ > INT_MAX)
      fail(path_, fmt::format("header announces {}, more than the remaining {} can hold",
                              count_of(num_vertices_, "vertex", "vertices"), count_of(remaining - 1, "byte", "bytes")));
    if (num_faces_ > remaining / kMinFaceLineBytes)
      fail(path_, fmt::format("header announces {}, more than the remaining {} can hold",
                              count_of(num_faces_, "face", "faces"), count_of(remaining - 1, "byte", "bytes")));
    soup_.points.reserve(num_vertices_);
    soup_.polygon_offsets.reserve(num_faces_ + 1);
    soup_.indices.reserve(3 * num_faces_);
  }

  void read_vertex(std::uint64_t v) {
    if (tokens_.size() < 3)
      fail_here(fmt::format("vertex {} has {} (3 needed)", v, count_of(tokens_.size(), "coordinate", "coordinates")));
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k) {
      const NumberParse status = parse_double(tokens_[k], p[k]);
      if (status != NumberParse::Ok) fail_here(number_problem(tokens_[k], status));
    }
    if (const char* problem = nonfinite_problem(p)) fail_here(fmt::format("vertex {} has {}", v, problem));
    soup_.points.push_back(p);
    // The announced columns: normals (3), colour (3 or 4, fixed by the first vertex), s t (2).
    // A vertex without them (some writers announce columns they do not write) drops them all.
    if (!extras_ok_) return;
    std::size_t next = 3;
    if (has_normals_) {
      vertex_extra(next, 3, normals_, "normal");
      next += 3;
    }
    if (has_colours_) {
      if (v == 0) colour_size_ = tokens_.size() >= next + 4 + (has_texcoords_ ? 2 : 0) ? 4 : 3;
      vertex_extra(next, colour_size_, colours_, "colour");
      next += colour_size_;
    }
    if (has_texcoords_) vertex_extra(next, 2, texcoords_, "texture coordinate");
  }

  // `count` numbers of column `first` on; all integers keeps colours as uchar.
  void vertex_extra(std::size_t first, std::size_t count, std::vector<double>& out, const char* what) {
    if (!extras_ok_) return;
    if (tokens_.size() < first + count) {
      extras_ok_ = false;
      soup_.dropped.push_back(fmt::format("vertex columns of the {}OFF header not kept: vertex {} has no {}",
                                          std::string(has_texcoords_ ? "ST" : "") + (has_colours_ ? "C" : "") + (has_normals_ ? "N" : ""),
                                          soup_.points.size() - 1, what));
      return;
    }
    for (std::size_t k = first; k < first + count; ++k) {
      double x = 0;
      const NumberParse status = parse_double(tokens_[k], x);
      if (status != NumberParse::Ok) fail_here(number_problem(tokens_[k], status));
      std::int64_t i = 0;
      if (&out == &colours_ && !parse_int64(tokens_[k], i)) colours_integer_ = false;
      out.push_back(x);
    }
  }

  // Columns of `values` (count per element) as attributes named `names`.
  static void add_columns(std::vector<Attribute>& out, const std::vector<double>& values, std::size_t count,
                          std::initializer_list<const char*> names, const char* type) {
    std::size_t k = 0;
    for (const char* name : names) {
      if (k == count) break;
      Attribute a;
      a.name = name;
      a.type = type;
      for (std::size_t i = k; i < values.size(); i += count) a.values.push_back(values[i]);
      out.push_back(std::move(a));
      ++k;
    }
  }

  void keep_attributes() {
    MeshAttributes& a = soup_.attributes;
    if (!extras_ok_) has_normals_ = has_colours_ = has_texcoords_ = false;
    if (has_normals_) add_columns(a.vertex, normals_, 3, {"nx", "ny", "nz"}, "float");
    if (has_colours_)
      add_columns(a.vertex, colours_, colour_size_, {"red", "green", "blue", "alpha"}, colours_integer_ ? "uchar" : "double");
    if (has_texcoords_) add_columns(a.vertex, texcoords_, 2, {"s", "t"}, "double");
    if (face_colour_size_ > 0)
      add_columns(a.face, face_colours_, static_cast<std::size_t>(face_colour_size_), {"red", "green", "blue", "alpha"},
                  face_colours_integer_ ? "uchar" : "double");
    else if (face_colour_size_ < 0)
      soup_.dropped.push_back("face colours not kept: the faces list different numbers of colour values");
  }

  void read_face() {
    std::int64_t n = 0;
    if (!parse_int64(tokens_[0], n) || n < 0)
      fail_here(fmt::format("cannot read '{}' as a corner count", tokens_[0].substr(0, 40)));
    if (n < 3) fail_here(fmt::format("face has {} (at least 3 needed)", count_of(n, "corner", "corners")));
    if (static_cast<std::uint64_t>(n) > tokens_.size() - 1)
      fail_here(fmt::format("face announces {} corners but lists {}", n, tokens_.size() - 1));
    if (soup_.indices.size() + n > static_cast<std::size_t>(INT_MAX)) fail_here("too many face corners");
    corners_.clear();
    for (std::int64_t k = 1; k <= n; ++k) {
      std::int64_t index = 0;
      if (!parse_int64(tokens_[k], index))
        fail_here(fmt::format("cannot read '{}' as a vertex index", tokens_[k].substr(0, 40)));
      if (index < 0 || static_cast<std::uint64_t>(index) >= num_vertices_)
        fail_here(fmt::format("face refers to vertex {} but the file has {}", index,
                              count_of(num_vertices_, "vertex", "vertices")));
      corners_.push_back(static_cast<int>(index));
    }
    // Tokens after the corners are a colour (3 or 4 values); kept when every face has one
    // of the same size (face_colour_size_: 0 before the first face, -1 when they differ).
    const int extra = keep_ ? static_cast<int>(tokens_.size() - 1 - static_cast<std::size_t>(n)) : 0;
    const int size = extra == 3 || extra == 4 ? extra : 0;
    if (soup_.num_polygons() == 0) face_colour_size_ = size;
    if (face_colour_size_ != size) face_colour_size_ = face_colour_size_ == 0 && size == 0 ? 0 : -1;
    if (face_colour_size_ > 0) {
      for (int k = 0; k < size; ++k) {
        const std::string_view t = tokens_[1 + n + k];
        double x = 0;
        std::int64_t i = 0;
        if (parse_double(t, x) != NumberParse::Ok) {
          face_colour_size_ = -1;
          break;
        }
        if (!parse_int64(t, i)) face_colours_integer_ = false;
        face_colours_.push_back(x);
      }
    }
    soup_.add_polygon(corners_.data(), static_cast<int>(n));
  }

  const std::string& path_;
  std::string_view text_;
  LineReader lines_;
  std::vector<std::string_view> tokens_;
  std::vector<int> corners_;
  std::uint64_t num_vertices_ = 0;
  std::uint64_t num_faces_ = 0;
  bool has_normals_ = false, has_colours_ = false, has_texcoords_ = false;
  bool extras_ok_;  // every vertex so far had the announced columns (false: not asked for)
  bool keep_;       // keep the attributes
  std::size_t colour_size_ = 3;
  bool colours_integer_ = true, face_colours_integer_ = true;
  int face_colour_size_ = 0;
  std::vector<double> normals_, colours_, texcoords_, face_colours_;
  PolygonSoup soup_;
};

}  // namespace

PolygonSoup parse_off(const std::string& path, const std::string& bytes, bool attributes) {
  const std::string_view text = skip_bom(bytes);
  require_text(path, text);
  return OffParser(path, text, attributes).parse();
}

}  // namespace mrfmesh::io
