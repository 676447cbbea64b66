#pragma once
// From the raw content of a file to a mesh the rest of mrfmesh can rely on (what
// build_topology requires): triangles only, no repeated corner, no duplicate face,
// edge- and vertex-manifold, consistently oriented, every vertex used.
// The rules (repair or reject) are listed for users in docs/input.md.

#include <string>
#include <vector>

#include "io/polygon_soup.h"
#include "mrfmesh/io.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh::io {

/// Where each element of the validated mesh came from: its point and polygon in the soup.
struct SourceMap {
  std::vector<int> vertex;  ///< per mesh vertex, a soup point (a split copy names the point it copies)
  std::vector<int> face;    ///< per mesh face, a soup polygon (each triangle of a polygon names it)
  std::vector<int> corner;  ///< per mesh face corner (3 f + k), its corner in the soup (an offset into soup.indices)
};

/// \brief Repairs what can be repaired and rejects the rest with InputError("<path>: ...").
/// `vertex_base` is how the file numbers its vertices (1 for OBJ, 0 otherwise), so that
/// vertex numbers in messages match what the user sees in the file. Repairs made are
/// appended to report->repairs (report may be null: the repairs still happen).
/// `sources` (may be null) receives where each vertex and face came from.
Mesh soup_to_mesh(PolygonSoup soup, const std::string& path, int vertex_base, ReadReport* report,
                  SourceMap* sources = nullptr);

}  // namespace mrfmesh::io
