#pragma once
// The blocks as ranges of a space-filling curve (issue 16; docs/scale.md, "Partition"). Every
// vertex has a Morton (Z-order) code from its position in the mesh's bounding box; the blocks
// are consecutive ranges of codes holding equal numbers of vertices (vertices of one code
// stay together). The block of a vertex then follows from its position alone, so no process
// needs an array of every vertex's block, and the ranges are found from each process's share
// of the positions: a binary search on the code values whose counts are summed over the
// processes (64 sums of #blocks integers). The result does not depend on the blocks (every
// step is exact on a block's own elements, blocks.h), so any partition gives the same bits.

#include <cstdint>
#include <utility>
#include <vector>

#include "block/communicator.h"
#include "io/ply_stream.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh::block {

struct CodeRanges {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< the bounding box the codes are taken in
  /// first[b - 1]: the lowest code of block b >= 1 (block 0 starts at code 0); non-decreasing,
  /// a block whose range is empty owns nothing.
  std::vector<std::uint64_t> first;

  int count() const { return static_cast<int>(first.size()) + 1; }
  /// The Morton code of a position: 21 bits per axis over the box, interleaved.
  std::uint64_t code(const Vec3& p) const;
  /// The block whose range holds p's code.
  int block_of(const Vec3& p) const;
};

/// Rank r's rows [first, second) of n rows split over `ranks`: [r n / P, (r + 1) n / P)
/// (what each rank reads of a file's positions and faces).
std::pair<int, int> row_share(long long n, int rank, int ranks);

/// The ranges of `blocks` >= 1 blocks for the positions V (all of them, one process): block
/// b holds the vertices of rank [ceil(b n / blocks), ceil((b + 1) n / blocks)) in code order,
/// but that a run of equal codes lies in one block.
CodeRanges code_ranges(const Positions& V, int blocks);

/// The same ranges from the file `layout`, each process reading only its share of the
/// positions (rows [r n / P, (r + 1) n / P)): the bounding box is a maximum over the
/// processes, then each boundary is found by the binary search. Throws read_ply_positions'
/// InputError for a non-finite coordinate, on every process (agreed).
CodeRanges code_ranges(const io::PlyLayout& layout, int blocks, Communicator& comm);

/// The block of every vertex of V in code_ranges(V, blocks) (for a run that holds the mesh).
std::vector<int> morton_blocks(const Positions& V, int blocks);

}  // namespace mrfmesh::block
