#pragma once
// Edge labels as CSV: one row "v0,v1,label" per edge, v0 < v1 (0-based vertex indices),
// label in [0, 1], 0 = ridge (thesis ch. 8); header line "v0,v1,label".

#include <array>
#include <string>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/shapes.h"

namespace mrfmesh {

struct EdgeLabels {
  std::vector<std::array<int, 2>> edges;  ///< (v0, v1), v0 < v1
  std::vector<double> labels;             ///< one per edge
};

/// Writes labels atomically. Throws InputError when the file cannot be written.
void write_edge_labels(const std::string& path, const EdgeLabels& labels);

/// \brief Writes the mesh's vertices as `v` lines and every detected edge (label < 0.5) as an
/// `l a b` line (1-based), so that MeshLab or Blender show the ridges. Atomic; InputError on failure.
void write_ridges_obj(const std::string& path, const Positions& V, const EdgeLabels& labels);

/// Reads a labels file. Throws InputError naming the file and line on malformed content.
EdgeLabels read_edge_labels(const std::string& path);

/// Ground truth of a synthetic shape: every edge of its mesh, label 0 on its ridges, else 1.
EdgeLabels ridge_truth(const Shape& shape);

}  // namespace mrfmesh
