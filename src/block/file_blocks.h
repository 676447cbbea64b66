#pragma once
// Blocks cut out of a binary PLY without the whole mesh's faces in memory (issue 16;
// docs/scale.md). A vertex within H rings of a block lies within H times the longest edge of
// it, so block b's part is found in a spatial superset: the vertices in grid cells near the
// cells of b's own vertices ("candidates"), read with every face that touches one of them in a
// pass over the file's faces. extract_block then grows the H rings in that region. A
// candidate has all its faces in the region, so the rings are the whole mesh's rings as long
// as they stay on candidates; when they reach past them the region is widened (coarser cells) and cut
// again. The result is extract_block's on the whole mesh, element for element.

#include <cstdint>
#include <vector>

#include "block/blocks.h"
#include "io/ply_stream.h"

namespace mrfmesh::block {

class FileBlocks {
 public:
  /// `V`: the file's positions (read_ply_positions; their bounding box sets the grid),
  /// `owner`: the block of every vertex (morton_blocks), `cell`: the grid's cell size (a
  /// block's halo in lengths, H l). Keeps references to `layout` and `owner`.
  FileBlocks(const io::PlyLayout& layout, const Positions& V, const std::vector<int>& owner, double cell);

  /// Block b with `halo` rings and positions V (the whole mesh's), as
  /// extract_block(whole mesh, vf, owner, b, halo) gives it. With `check`, the region is first
  /// checked as read_mesh would check the whole mesh, on the vertices whose faces are all in
  /// it (b's own among them): NotRunnableFromFile naming what read_mesh would repair or refuse
  /// (checked_vertex_faces, check_needs_no_repair, and an own vertex no face uses). Every
  /// vertex is checked by its own block, so checking every block checks the whole mesh.
  Block extract(int b, int halo, const Positions& V, bool check = false);

  /// Passes over the file's faces so far (one per block, more when a region was widened).
  int face_passes() const { return passes_; }

 private:
  std::uint64_t cell_key(const Positions& V, int v, double cell) const;
  Block cut(int b, int halo, const Positions& V, double cell, bool check, bool& escaped);
  void check_region(int b, const Mesh& region, const std::vector<int>& ids, const std::vector<int>& face_ids,
                    const std::vector<int>& region_owner, size_t owned) const;

  const io::PlyLayout& layout_;
  const std::vector<int>& owner_;
  Vec3 lo_;
  double cell_;
  std::vector<std::uint8_t> candidate_;  // per vertex, reused
  std::vector<int> local_;               // per vertex: its index in the region, else -1
  ExtractScratch scratch_;
  int passes_ = 0;
};

}  // namespace mrfmesh::block
