#pragma once
// Blocks cut out of a binary PLY without the whole mesh in memory (issue 16; docs/scale.md):
// neither its faces nor its positions nor the block of every vertex. A vertex within H rings
// of a block lies within H times the longest edge of it, so block b's part is found in a
// spatial superset: the vertices in grid cells near the cells of b's own vertices
// ("candidates"), read with every face that touches one of them in a pass over the file's
// faces. extract_block then grows the H rings in that region. A candidate has all its faces
// in the region, so the rings are the whole mesh's rings as long as they stay on candidates;
// when they reach past them the region is widened (coarser cells) and cut again. The result
// is extract_block's on the whole mesh, element for element. A cut streams the positions
// twice (b's own cells; the candidates) and reads the region's rows by their ids; the block
// of a vertex is its code range's (partition.h). Over the whole mesh it holds one bit per
// vertex (the candidates).
// On a rank of several, the cuts read the rank's share (rank_share.h) instead of the file:
// each rank reads 1/P of the file once, and a cut whose region needs cells wider than the
// share's reads the file as one process does (counted, file_cuts).

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "block/blocks.h"
#include "block/cell_grid.h"
#include "block/communicator.h"
#include "block/partition.h"
#include "block/rank_share.h"
#include "io/ply_stream.h"

namespace mrfmesh::block {

class FileBlocks {
 public:
  /// `ranges`: the blocks (code_ranges of the file; their box sets the grid), `cell`: the
  /// grid's cell size (a block's halo in lengths, H l). Keeps references to both arguments.
  /// With `comm` of several ranks, gathers this rank's share (collective, rank_share.h).
  FileBlocks(const io::PlyLayout& layout, const CodeRanges& ranges, double cell, Communicator* comm = nullptr);

  /// Block b with `halo` rings at the file's positions, as extract_block(whole mesh, vf,
  /// owner, b, halo) gives it. With `check`, the region is first checked as read_mesh would
  /// check the whole mesh, on the vertices whose faces are all in it (b's own among them):
  /// NotRunnableFromFile naming what read_mesh would repair or refuse (checked_vertex_faces,
  /// check_needs_no_repair, and an own vertex no face uses). Every vertex is checked by its
  /// own block, so checking every block checks the whole mesh.
  Block extract(int b, int halo, bool check = false);

  /// Whether block b's part may hold the vertex at file position p: false only when p is
  /// outside the region b was last cut from (every vertex of the part is in it). True for a
  /// block never cut.
  bool may_hold(int b, const Vec3& p) const;

  /// The file's rows of `ids` (increasing): from the share where it holds them, else read.
  Positions rows(const std::vector<int>& ids) const;

  /// Cuts that read the whole file although a share was gathered (their regions' cells
  /// were wider than the share's).
  int file_cuts() const { return file_cuts_; }

  /// Passes over the file's faces so far (one per block, more when a region was widened).
  int face_passes() const { return passes_; }
  const io::PlyLayout& layout() const { return layout_; }

 private:
  Block cut(int b, int halo, const CellGrid& grid, bool check, bool& escaped, std::vector<std::uint64_t>& near);
  template <class Visit>
  void each_position(const RankShare* from, Visit&& visit) const;
  template <class Visit>
  void each_face(const RankShare* from, Visit&& visit) const;
  bool is_candidate(int v) const { return (candidate_[static_cast<size_t>(v) >> 6] >> (v & 63)) & 1; }
  void check_region(const Mesh& region, const std::vector<int>& ids, const std::vector<int>& face_ids,
                    const std::vector<int>& own) const;

  const io::PlyLayout& layout_;
  const CodeRanges& ranges_;
  CellGrid grid_;
  std::optional<RankShare> share_;
  std::vector<std::uint64_t> candidate_;  // one bit per vertex, reused
  struct Region {
    CellGrid grid;
    std::vector<std::uint64_t> cells;  // sorted keys of the candidates' cells
  };
  std::map<int, Region> regions_;  // of the blocks cut so far, as last cut
  ExtractScratch scratch_;
  int passes_ = 0;
  int file_cuts_ = 0;
};

}  // namespace mrfmesh::block
