#pragma once
// A rank's share of a binary PLY (issue 16; docs/scale.md, "Each rank reads its part"): what
// its blocks' regions (file_blocks.h) may hold, gathered with each rank reading only 1/P of
// the file. Rank r reads the positions [r n / P, (r + 1) n / P) and the faces
// [r m / P, (r + 1) m / P) (row_share), and the ranks hand each other, in four exchanges:
//   1. every vertex to the rank of its block (its own vertices), and the cells of every
//      rank's own vertices to all ranks;
//   2. for the corners of its faces, a question to the rank that read the corner: which
//      ranks' widened own cells hold it;
//   3. that rank's answer, with the corner's row;
//   4. each face, with its corners' rows, to every rank one of its corners is near.
// A rank then holds its own vertices, every face that touches a vertex within `reach` cells of
// its own vertices' cells, and those faces' corners: every region a cut with cells of at most
// `cut_cell_limit()` finds, element for element (a vertex within reach + 1 smaller cells of an
// own vertex is within reach share cells of it, cell_grid.h).

#include <cstdint>
#include <vector>

#include "block/cell_grid.h"
#include "block/communicator.h"
#include "block/partition.h"
#include "io/ply_stream.h"

namespace mrfmesh::block {

struct RankShare {
  std::vector<int> vertex_ids;  ///< increasing
  Positions rows;               ///< the file's position of each, in that order
  std::vector<int> face_ids;    ///< increasing
  Triangles faces;              ///< their corners, in the file's numbers
  double cell = 0;              ///< the cells the share was gathered with
  int reach = 0;                ///< ... widened by this many cells each way

  /// Cuts with cells up to this size find their whole region here.
  double cut_cell_limit() const { return cell * reach / (reach + 1.0) * (1 - 1e-9); }
  /// The index of v in vertex_ids, or -1.
  Eigen::Index find(int v) const;
};

/// Gathers rank comm.rank()'s share (collective: every rank calls it). `grid`: the cells of
/// the cuts' regions (the share's are (reach + 1) / reach times as large, so that a cut with
/// `grid`'s cells finds its region in the share); `reach`: cells each way. A
/// fault in the file (a NaN, a corner out of range, a polygon) found by any rank is thrown
/// on every rank, as InputError or NotRunnableFromFile with the reader's message.
/// The exchanges run in rounds of `round` rows (step 1) and faces (steps 2-4), so that what
/// is in flight (the lists, their flat copies in MPI, the answers) is bounded by the round,
/// not by the rank's share: in one go they took 254 MB of heap on a rank of the 1M cube under
/// -np 2, five times the share they gathered. The share does not depend on `round`.
constexpr int kShareRound = 1 << 17;
RankShare gather_rank_share(const io::PlyLayout& layout, const CodeRanges& ranges, const CellGrid& grid, int reach,
                            Communicator& comm, int round = kShareRound);

}  // namespace mrfmesh::block
