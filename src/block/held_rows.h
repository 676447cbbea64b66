#pragma once
// Positions of the vertices a process holds (issue 16; docs/scale.md): in one process or a
// run that holds the mesh, every vertex's (row v is vertex v); on a rank of a run from the
// file, only those of its blocks, by their sorted global numbers. Internal to src/.

#include <algorithm>
#include <vector>

#include "mrfmesh/mesh.h"

namespace mrfmesh::block {

struct HeldRows {
  bool all = true;       ///< every vertex, row v is vertex v (ids unused)
  std::vector<int> ids;  ///< else the held vertices, increasing
  Positions rows;

  static HeldRows every(Positions V) { return {true, {}, std::move(V)}; }
  static HeldRows some(std::vector<int> ids, Positions rows) { return {false, std::move(ids), std::move(rows)}; }

  /// The row of vertex v, which must be held.
  Eigen::Index index(int v) const {
    return all ? v : static_cast<Eigen::Index>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin());
  }
  bool holds(int v) const { return all || std::binary_search(ids.begin(), ids.end(), v); }
  auto row(int v) { return rows.row(index(v)); }
  auto row(int v) const { return rows.row(index(v)); }
};

}  // namespace mrfmesh::block
