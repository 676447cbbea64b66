#pragma once
// Reading and writing meshes: OBJ, OFF, PLY (ASCII and binary), STL (ASCII and binary).
// The format comes from the file extension (case-insensitive).

#include <cstdint>
#include <string>
#include <vector>

#include "mrfmesh/attributes.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh {

/// What reading a mesh changed, in words a user can act on. Empty when the
/// file was used as it is (then the vertex order is the file's order).
struct ReadReport {
  std::vector<std::string> repairs;  ///< e.g. "reoriented 12 faces", "removed 3 unreferenced vertices"
  bool vertices_renumbered = false;  ///< true when a vertex was removed, merged or split
};

/// The memory a caller will need per vertex and per face of a mesh it reads, in bytes: the
/// readers refuse a mesh whose need exceeds the memory available, with a message, instead of
/// being killed half way (docs/limits.md). The default is the heaviest command's peak
/// (smooth --edges, the coupled model: ~1960 bytes per vertex of a closed mesh, measured on
/// generated cubes) with a 20% margin: 1200 + 2 x 575 = 2350 bytes per vertex.
struct MemoryNeed {
  std::uint64_t per_vertex = 1200;
  std::uint64_t per_face = 575;
};
/// What reading a mesh needs by itself (the file's bytes and the polygon soup while it parses):
/// the need of a command that only reads, changes positions and writes (noise, convert).
inline constexpr MemoryNeed kReaderNeed{200, 100};

/// \brief Reads and validates a triangle mesh (polygons are triangulated).
/// Unrepairable input throws InputError with a message naming the file and the problem;
/// repairs made are listed in `report` (never silently). See docs/input.md for the rules.
Mesh read_mesh(const std::string& path, ReadReport* report = nullptr);

/// A mesh with what its file carries besides positions and connectivity.
struct MeshWithAttributes {
  Mesh mesh;
  MeshAttributes attributes;  ///< per vertex and per face of `mesh` (after the repairs of read_mesh)
};

/// \brief read_mesh, keeping the file's other vertex and face properties (attributes.h):
/// PLY: every property besides x, y, z and the face index list. OBJ, OFF and STL carry none
/// here yet. The attributes follow the repairs (split, merged, removed, triangulated).
MeshWithAttributes read_mesh_with_attributes(const std::string& path, ReadReport* report = nullptr,
                                             const MemoryNeed& need = {});

enum class Encoding { Default, Ascii, Binary };

/// \brief Writes a mesh, the format from the extension. Written to a temporary file in the
/// same directory and renamed, so a failure leaves no partial file and the old file intact.
/// Default encoding: binary for PLY (float64, exact) and STL (float32 by definition of the
/// format); OBJ and OFF are text. Text coordinates are written in the shortest form that
/// reads back to the same double (exact round trip). Throws InputError on failure.
void write_mesh(const std::string& path, const Mesh& mesh, Encoding encoding = Encoding::Default);

/// \brief write_mesh with attributes (one value or list per vertex / face of `mesh`). PLY
/// writes each with its name and type (floats as floats, so values come back bit for bit);
/// normal components nx, ny, nz are recomputed from `mesh` (vertex normals as
/// vertex_normals, thesis 6.7.1; face normals the unit normals).
/// OBJ writes the vertex colours (and its own extras), OFF the [ST][C][N]OFF columns and
/// face colours, STL none: `attributes_dropped` says which were not written.
/// Throws InputError when an attribute's size does not match the mesh.
void write_mesh(const std::string& path, const Mesh& mesh, Encoding encoding, const MeshAttributes& attributes);

/// The attributes a file of `path`'s format cannot hold ("vertex red, green, blue; face
/// quality"), empty when it holds them all.
std::string attributes_dropped(const std::string& path, const MeshAttributes& attributes);

}  // namespace mrfmesh
