// read_mesh: format from the extension, parse, then validate and repair.

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "io/io_common.h"
#include "io/memory_limit.h"
#include "io/mesh_format.h"
#include "io/polygon_soup.h"
#include "io/validate.h"
#include "mrfmesh/io.h"

namespace mrfmesh {

namespace io {

MeshFormat mesh_format_of(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (iequals(ext, ".obj")) return MeshFormat::Obj;
  if (iequals(ext, ".off")) return MeshFormat::Off;
  if (iequals(ext, ".ply")) return MeshFormat::Ply;
  if (iequals(ext, ".stl")) return MeshFormat::Stl;
  if (ext.empty()) fail(path, "no file extension to tell the mesh format (use .obj, .off, .ply or .stl)");
  fail(path, fmt::format("unknown mesh format '{}' (use .obj, .off, .ply or .stl)", ext));
}

}  // namespace io

namespace {

MeshWithAttributes read_any(const std::string& path, ReadReport* report, bool keep_attributes, const MemoryNeed& need) {
  using namespace io;
  // The extension is checked before touching the file: a typo fails without I/O.
  const MeshFormat format = mesh_format_of(path);
  if (report) *report = ReadReport{};
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) fail(path, "the file is empty");
  PolygonSoup soup;
  switch (format) {
    case MeshFormat::Obj: soup = parse_obj(path, bytes, keep_attributes); break;
    case MeshFormat::Off: soup = parse_off(path, bytes, keep_attributes); break;
    case MeshFormat::Ply: soup = parse_ply(path, bytes, keep_attributes); break;
    case MeshFormat::Stl: soup = parse_stl(path, bytes); break;
  }
  // STL repeats each vertex in every triangle: welded, a closed mesh has about F/2 vertices.
  check_fits_in_memory(path, soup.from_stl ? soup.points.size() / 6 : soup.points.size(),
                       static_cast<std::uint64_t>(soup.num_polygons()), need);
  MeshAttributes raw = std::move(soup.attributes);
  if (report)
    for (const std::string& note : soup.dropped) report->repairs.push_back(note);
  SourceMap sources;
  MeshWithAttributes out;
  // OBJ counts vertices from 1; messages about vertices follow the file's convention.
  out.mesh = soup_to_mesh(std::move(soup), path, format == MeshFormat::Obj ? 1 : 0, report, keep_attributes ? &sources : nullptr);
  if (!keep_attributes) return out;
  for (const Attribute& a : raw.vertex) out.attributes.vertex.push_back(reindexed(a, sources.vertex));
  for (const Attribute& a : raw.face) out.attributes.face.push_back(reindexed(a, sources.face));
  // OBJ: the corners' texture coordinates follow the corners; each statement goes before
  // the first face made from a polygon after it (faces keep the polygons' order).
  ObjExtras& obj = out.attributes.obj;
  obj.texcoords = std::move(raw.obj.texcoords);
  obj.texcoord_dims = raw.obj.texcoord_dims;
  obj.normals = raw.obj.normals;
  if (!raw.obj.corner_texcoord.empty())
    for (int c : sources.corner) obj.corner_texcoord.push_back(raw.obj.corner_texcoord[c]);
  for (auto& [polygons, line] : raw.obj.statements) {
    const auto first = std::lower_bound(sources.face.begin(), sources.face.end(), polygons);
    obj.statements.emplace_back(static_cast<int>(first - sources.face.begin()), std::move(line));
  }
  return out;
}

}  // namespace

Mesh read_mesh(const std::string& path, ReadReport* report) { return read_any(path, report, false, {}).mesh; }

MeshWithAttributes read_mesh_with_attributes(const std::string& path, ReadReport* report, const MemoryNeed& need) {
  return read_any(path, report, true, need);
}

}  // namespace mrfmesh
