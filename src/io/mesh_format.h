#pragma once
// The mesh format of a path, from its extension (case-insensitive); shared by read_mesh
// and write_mesh so that both accept exactly the same names.

#include <string>

namespace mrfmesh::io {

enum class MeshFormat { Obj, Off, Ply, Stl };

/// Throws InputError "<path>: unknown mesh format '.xyz' (use .obj, .off, .ply or .stl)".
MeshFormat mesh_format_of(const std::string& path);

}  // namespace mrfmesh::io
