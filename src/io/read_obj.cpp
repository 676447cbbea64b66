// Wavefront OBJ: "v x y z" and "f i j k ..." statements; everything else is skipped.

#include <climits>

#include <fmt/format.h>

#include "io/io_common.h"
#include "io/polygon_soup.h"

namespace mrfmesh::io {

namespace {

class ObjParser {
 public:
  ObjParser(const std::string& path, std::string_view text) : path_(path), lines_(text) {}

  PolygonSoup parse() {
    while (lines_.next()) {
      split_tokens(lines_.line(), tokens_, /*hash_comments=*/true);
      if (tokens_.empty()) continue;
      if (tokens_[0] == "v") {
        read_vertex();
      } else if (tokens_[0] == "f") {
        read_face();
      }
      // vn, vt, g, o, s, usemtl, mtllib, l, p, curves ...: nothing a triangle mesh needs.
    }
    check_forward_references();
    return std::move(soup_);
  }

 private:
  [[noreturn]] void fail_here(std::string_view problem) const {
    // A malformed last line without a newline is most likely a cut-off file: say so.
    if (lines_.unterminated())
      fail_at_line(path_, lines_.number(), fmt::format("{} (the file may be truncated)", problem));
    fail_at_line(path_, lines_.number(), problem);
  }

  void read_vertex() {
    if (tokens_.size() < 4)
      fail_here(fmt::format("vertex {} has {} (3 needed)", soup_.points.size() + 1,
                            count_of(tokens_.size() - 1, "coordinate", "coordinates")));
    if (soup_.points.size() >= static_cast<std::size_t>(INT_MAX)) fail_here("too many vertices");
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k) {
      const NumberParse status = parse_double(tokens_[1 + k], p[k]);
      if (status != NumberParse::Ok) fail_here(number_problem(tokens_[1 + k], status));
    }
    // OBJ numbers vertices from 1: messages use the file's numbering.
    if (const char* problem = nonfinite_problem(p))
      fail_here(fmt::format("vertex {} has {}", soup_.points.size() + 1, problem));
    soup_.points.push_back(p);
    // Extra values (w, or r g b colours) are not needed.
  }

  void read_face() {
    if (tokens_.size() < 4)
      fail_here(fmt::format("face has {} (at least 3 needed)",
                            count_of(tokens_.size() - 1, "corner", "corners")));
    corners_.clear();
    for (std::size_t k = 1; k < tokens_.size(); ++k) corners_.push_back(vertex_of_corner(tokens_[k]));
    if (soup_.indices.size() + corners_.size() > static_cast<std::size_t>(INT_MAX))
      fail_here("too many face corners");
    soup_.add_polygon(corners_.data(), static_cast<int>(corners_.size()));
    face_lines_.push_back(lines_.number());
  }

  // A corner is "v", "v/vt", "v/vt/vn" or "v//vn"; only v matters here.
  int vertex_of_corner(std::string_view corner) {
    const std::string_view v = corner.substr(0, corner.find('/'));
    std::int64_t index = 0;
    if (!parse_int64(v, index)) fail_here(fmt::format("cannot read '{}' as a vertex index", corner.substr(0, 40)));
    const auto defined = static_cast<std::int64_t>(soup_.points.size());
    if (index == 0) fail_here("face refers to vertex 0, but OBJ numbers vertices from 1");
    if (index < 0) {
      // Relative index: -1 is the vertex defined last before this line.
      if (index < -defined)
        fail_here(fmt::format("face refers to vertex {} but only {} precede it", index,
                              count_of(defined, "vertex", "vertices")));
      return static_cast<int>(defined + index);
    }
    // A positive index may refer to a vertex defined further down; checked at the end.
    if (index > INT_MAX) fail_here(fmt::format("face refers to vertex {}, beyond any file", index));
    return static_cast<int>(index - 1);
  }

  void check_forward_references() const {
    const int num_points = static_cast<int>(soup_.points.size());
    for (int f = 0; f < soup_.num_polygons(); ++f) {
      for (int i = soup_.polygon_offsets[f]; i < soup_.polygon_offsets[f + 1]; ++i) {
        if (soup_.indices[i] >= num_points)
          fail_at_line(path_, face_lines_[f],
                       fmt::format("face refers to vertex {} but the file has {}", soup_.indices[i] + 1,
                                   count_of(num_points, "vertex", "vertices")));
      }
    }
  }

  const std::string& path_;
  LineReader lines_;
  std::vector<std::string_view> tokens_;
  std::vector<int> corners_;
  std::vector<int> face_lines_;  // line of each polygon, for deferred index errors
  PolygonSoup soup_;
};

}  // namespace

PolygonSoup parse_obj(const std::string& path, const std::string& bytes) {
  const std::string_view text = skip_bom(bytes);
  require_text(path, text);
  return ObjParser(path, text).parse();
}

}  // namespace mrfmesh::io
