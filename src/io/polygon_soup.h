#pragma once
// Raw content of a mesh file before validation: points and polygons as written.
// The per-format readers fill it; validate.cpp turns it into a Mesh.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mrfmesh/attributes.h"

namespace mrfmesh::io {

struct PolygonSoup {
  std::vector<std::array<double, 3>> points;
  std::vector<int> polygon_offsets{0};  ///< CSR: polygon i uses indices[offsets[i] .. offsets[i+1])
  std::vector<int> indices;             ///< 0-based point indices, already range-checked
  bool from_stl = false;                ///< STL stores corners, not shared vertices: weld them
  MeshAttributes attributes;            ///< per point and per polygon, as in the file
  std::vector<std::string> dropped;     ///< attributes the reader could not keep, in words (reported as repairs)

  int num_polygons() const { return static_cast<int>(polygon_offsets.size()) - 1; }
  void add_polygon(const int* first, int count) {
    indices.insert(indices.end(), first, first + count);
    polygon_offsets.push_back(static_cast<int>(indices.size()));
  }
};

/// Whole file in memory (meshes are read once; this keeps the parsers simple and fast).
/// Throws InputError naming the file when it cannot be opened or read.
std::string read_file_bytes(const std::string& path);

// Each parser throws InputError with "<path>: line N: <problem>" (text formats) or
// "<path>: <problem> at byte N" (binary), for: truncated data, unparsable numbers,
// NaN/Inf coordinates, indices out of range, counts that the file size cannot hold.
// `attributes`: also keep what the file carries besides positions and faces (soup.attributes,
// soup.dropped); read_mesh passes false, so the common path stores nothing extra.
PolygonSoup parse_obj(const std::string& path, const std::string& bytes, bool attributes = true);
PolygonSoup parse_off(const std::string& path, const std::string& bytes, bool attributes = true);
PolygonSoup parse_ply(const std::string& path, const std::string& bytes, bool attributes = true);
PolygonSoup parse_stl(const std::string& path, const std::string& bytes);

}  // namespace mrfmesh::io
