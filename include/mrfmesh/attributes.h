#pragma once
// What a mesh file carries besides positions and connectivity: per-vertex and per-face
// properties (PLY: every property other than x, y, z and the face index list, with its name
// and type: colours, alpha, quality, labels, normals, any scalar or list; OBJ: vertex
// colours, texture coordinates of the corners, normals, materials and groups). read_mesh_with_
// attributes keeps them in step with the validated mesh (a vertex split into copies gives
// each copy the values, a removed vertex or face takes its values along, a triangulated
// polygon gives each triangle its values); write_mesh writes them back, with normals
// (nx, ny, nz) recomputed from the geometry being written, never carried stale.

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace mrfmesh {

/// One property of the vertices or of the faces.
struct Attribute {
  std::string name;             ///< as in the file: "red", "quality", "nx", "texcoord"
  std::string type = "double";  ///< PLY type of the values: char uchar short ushort int uint float double
  std::string count_type;       ///< a list property: the PLY type of its lengths; empty for a scalar
  /// Scalars: one value per element. Lists: every element's items, one element after the
  /// other. Doubles hold every PLY type exactly, so values come back bit for bit.
  std::vector<double> values;
  std::vector<int> offsets;     ///< lists: element i holds values[offsets[i] .. offsets[i+1]); size elements + 1

  bool is_list() const { return !count_type.empty(); }
  /// Elements described: values.size() for a scalar, offsets.size() - 1 for a list.
  int size() const;
};

/// What an OBJ file carries besides "v x y z" and the corners' vertex indices (its vertex
/// colours "v x y z r g b" are the vertex attributes red, green, blue).
struct ObjExtras {
  std::vector<std::array<double, 3>> texcoords;  ///< "vt u v [w]", in file order
  int texcoord_dims = 2;                          ///< values written per vt: 3 when any vt has a w
  /// Per face corner (3 f + k): the corner's index into texcoords, -1 when it has none. Empty
  /// when no corner has one.
  std::vector<int> corner_texcoord;
  bool normals = false;  ///< the file had "vn": written again, recomputed, one per vertex
  /// The statements mtllib, usemtl, g, o and s as written, each with the number of faces that
  /// precede it, so that they are written back in their place.
  std::vector<std::pair<int, std::string>> statements;

  bool empty() const { return texcoords.empty() && !normals && statements.empty(); }
};

struct MeshAttributes {
  std::vector<Attribute> vertex;  ///< per vertex, in the file's order of properties
  std::vector<Attribute> face;    ///< per face
  ObjExtras obj;                  ///< OBJ only

  bool empty() const { return vertex.empty() && face.empty() && obj.empty(); }
};

/// \brief The attributes for a new numbering: element i of the result is element source[i]
/// of `a` (source: #new elements, each in [0, a.size())).
Attribute reindexed(const Attribute& a, const std::vector<int>& source);

/// Whether `name` is a normal component (nx, ny, nz), which writers recompute.
bool is_normal_component(const std::string& name);

}  // namespace mrfmesh
