#pragma once
// The page `mrfmesh view` writes: one self-contained HTML file (three.js inlined, no network)
// showing one or two meshes flat-shaded side by side with linked cameras, ridge edges as
// lines, orbit / zoom / pan, the counts and, for two meshes with the same connectivity, the
// `compare` numbers. Everything taken from the input (file names, ...) reaches the page as
// JSON text with <, > and & escaped and is shown with textContent, so it never runs.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mrfmesh/distance.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh::cli {

struct ViewMesh {
  std::string name;  ///< shown above the mesh (the path as given)
  Mesh mesh;
};

struct ViewPage {
  std::vector<ViewMesh> meshes;                ///< one or two
  std::vector<std::array<int, 2>> ridges;      ///< edges (vertex pairs) drawn as lines on every mesh
  std::string ridges_source;                   ///< where they came from (shown), empty: none
  std::optional<Comparison> comparison;        ///< meshes[1] against meshes[0], when they share connectivity
};

/// The whole page. Throws InputError when the build has no WebGL library (viewer/ not installed).
std::string view_html(const ViewPage& page);

}  // namespace mrfmesh::cli
