#pragma once
// Which elements of a part of a mesh the part reports in global sums and medians. A block of
// an out-of-core or MPI run holds its own elements plus a halo of its neighbours'; the halo
// is computed as well (its results feed the block's own elements), but every vertex, face
// and edge is counted by exactly one block (docs/scale.md). The whole mesh in core owns all.

#include <cstdint>
#include <span>

namespace mrfmesh {

struct Ownership {
  // One flag per element of the part (1 = owned), or empty when the part owns all of them.
  std::span<const std::uint8_t> vertices{}, faces{}, edges{};

  bool vertex(int v) const { return vertices.empty() || vertices[v]; }
  bool face(int f) const { return faces.empty() || faces[f]; }
  bool edge(int e) const { return edges.empty() || edges[e]; }
};

}  // namespace mrfmesh
