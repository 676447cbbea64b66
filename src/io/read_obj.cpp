// Wavefront OBJ: "v x y z [r g b]" and "f i j k ..." make the mesh; vertex colours, "vt"
// texture coordinates with the corners that use them, the presence of "vn", and the
// mtllib / usemtl / g / o / s statements are kept (attributes.h); the rest is skipped.

#include <climits>
#include <cmath>

#include <fmt/format.h>

#include "io/io_common.h"
#include "io/polygon_soup.h"

namespace mrfmesh::io {

namespace {

class ObjParser {
 public:
  ObjParser(const std::string& path, std::string_view text, bool attributes)
      : path_(path), lines_(text), keep_(attributes) {}

  PolygonSoup parse() {
    while (lines_.next()) {
      split_tokens(lines_.line(), tokens_, /*hash_comments=*/true);
      if (tokens_.empty()) continue;
      const std::string_view keyword = tokens_[0];
      if (keyword == "v") {
        read_vertex();
      } else if (keyword == "f") {
        read_face();
      } else if (!keep_) {
        // vt, vn, g, o, s, usemtl, mtllib: attributes, not asked for
      } else if (keyword == "vt") {
        read_texcoord();
      } else if (keyword == "vn") {
        soup_.attributes.obj.normals = true;  // recomputed when written
      } else if (keyword == "mtllib" || keyword == "usemtl" || keyword == "g" || keyword == "o" || keyword == "s") {
        std::string statement;  // its tokens, comment dropped
        for (std::string_view t : tokens_) statement.append(statement.empty() ? "" : " ").append(t);
        soup_.attributes.obj.statements.emplace_back(soup_.num_polygons(), std::move(statement));
      }
      // l, p, curves ...: nothing a triangle mesh needs.
    }
    check_forward_references();
    if (keep_) keep_colours();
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
    if (!keep_) return;
    // "v x y z r g b": the common colour extension (a fourth value alone is w, not kept).
    std::array<double, 3> rgb{};
    bool has_rgb = tokens_.size() >= 7;
    for (int k = 0; has_rgb && k < 3; ++k) has_rgb = parse_double(tokens_[4 + k], rgb[k]) == NumberParse::Ok && std::isfinite(rgb[k]);
    // Kept only while every vertex so far has one, so files without colours store nothing.
    if (has_rgb && coloured_ + 1 == soup_.points.size())
      for (int k = 0; k < 3; ++k) colours_[k].push_back(rgb[k]);
    if (!has_rgb && coloured_ > 0)
      for (auto& c : colours_) std::vector<double>().swap(c);
    coloured_ += has_rgb;
  }

  // Vertex colours become the attributes red, green, blue when every vertex has them.
  void keep_colours() {
    if (coloured_ == 0) return;
    if (coloured_ != soup_.points.size()) {
      soup_.dropped.push_back(fmt::format("vertex colours not kept: {} of {} have them", coloured_, soup_.points.size()));
      return;
    }
    static constexpr const char* kNames[] = {"red", "green", "blue"};
    for (int k = 0; k < 3; ++k) {
      Attribute a;
      a.name = kNames[k];
      a.type = "double";
      a.values = std::move(colours_[k]);
      soup_.attributes.vertex.push_back(std::move(a));
    }
  }

  void read_texcoord() {
    if (tokens_.size() < 3) fail_here("texture coordinate needs at least u and v");
    std::array<double, 3> t{};
    for (std::size_t k = 0; k < 3 && k + 1 < tokens_.size(); ++k) {
      const NumberParse status = parse_double(tokens_[1 + k], t[k]);
      if (status != NumberParse::Ok) fail_here(number_problem(tokens_[1 + k], status));
    }
    if (tokens_.size() >= 4) soup_.attributes.obj.texcoord_dims = 3;
    if (soup_.attributes.obj.texcoords.size() >= static_cast<std::size_t>(INT_MAX)) fail_here("too many texture coordinates");
    soup_.attributes.obj.texcoords.push_back(t);
  }

  void read_face() {
    if (tokens_.size() < 4)
      fail_here(fmt::format("face has {} (at least 3 needed)",
                            count_of(tokens_.size() - 1, "corner", "corners")));
    corners_.clear();
    for (std::size_t k = 1; k < tokens_.size(); ++k) {
      corners_.push_back(vertex_of_corner(tokens_[k]));
      if (!keep_) continue;
      const int vt = texcoord_of_corner(tokens_[k]);
      // Stored from the first corner with a texture coordinate on (the earlier ones get -1).
      std::vector<int>& ct = soup_.attributes.obj.corner_texcoord;
      if (vt >= 0 && !texcoords_used_) {
        ct.assign(soup_.indices.size() + corners_.size() - 1, -1);
        texcoords_used_ = true;
      }
      if (texcoords_used_) ct.push_back(vt);
    }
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

  // The vt of a corner "v/vt[/vn]": an index into the texture coordinates so far (they
  // precede the faces that use them), -1 when the corner has none.
  int texcoord_of_corner(std::string_view corner) {
    const std::size_t slash = corner.find('/');
    if (slash == std::string_view::npos) return -1;
    const std::string_view vt = corner.substr(slash + 1, corner.find('/', slash + 1) - slash - 1);
    if (vt.empty()) return -1;
    std::int64_t index = 0;
    if (!parse_int64(vt, index)) fail_here(fmt::format("cannot read '{}' as a texture coordinate index", corner.substr(0, 40)));
    const auto defined = static_cast<std::int64_t>(soup_.attributes.obj.texcoords.size());
    if (index < 0) index += defined + 1;
    if (index < 1 || index > defined)
      fail_here(fmt::format("face refers to texture coordinate {} but {} precede it", index,
                            count_of(defined, "texture coordinate", "texture coordinates")));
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
  std::array<std::vector<double>, 3> colours_;  // r, g, b per vertex, while every vertex has them
  std::size_t coloured_ = 0;                    // vertices with colours
  bool texcoords_used_ = false;                 // a corner so far had a texture coordinate
  bool keep_;                                   // keep the attributes
  PolygonSoup soup_;
};

}  // namespace

PolygonSoup parse_obj(const std::string& path, const std::string& bytes, bool attributes) {
  const std::string_view text = skip_bom(bytes);
  require_text(path, text);
  return ObjParser(path, text, attributes).parse();
}

}  // namespace mrfmesh::io
