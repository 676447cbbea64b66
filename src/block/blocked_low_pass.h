#pragma once
// The SURE low-pass (mrfmesh/low_pass.h), the default's smooth model, in blocks with halos:
// for meshes larger than memory and over MPI ranks (issue 16; docs/scale.md). The result is
// the in-core filter bank's, bit for bit.
//
// How: a chain of the bank runs in batches. In a batch every block takes the rows of its
// part (its own vertices and its halo) from the last batch, runs (halo - 1) / 2 lambda|mu
// pairs, and keeps the rows of its own vertices for the next batch. Each pair reaches two
// rings and the risk's vertex normals one more, so after the batch every own vertex and its
// normal are exactly the in-core ones. The risk's sums of every iteration of the batch are
// exact over the own vertices (solve/low_pass_chain.h), so the chain stops where it stops in
// core; the iterations computed past the stop are dropped. The chain of lowest risk is then
// run again to its best iteration (the filter is deterministic), instead of keeping every
// block's best iterate. With a scratch directory one block is in memory at a time, and the
// rows of each batch wait on disk. Nothing over the whole mesh is held: a row is found by its
// block (Block::vertex_blocks) and its place among that block's own vertices. Internal to src/.

#include <functional>
#include <string>
#include <vector>

#include "block/blocks.h"
#include "block/communicator.h"
#include "mrfmesh/blocked.h"
#include "mrfmesh/low_pass.h"

namespace mrfmesh::block {

struct LowPassBlocks {
  int vertices = 0;                         ///< of the whole mesh
  int count = 1;                            ///< blocks
  int halo = 3;                             ///< rings around each block, >= 3 (one pair per batch)
  std::function<Block(int)> extract;        ///< block b with its halo at the input positions
  std::vector<int> pinned;                  ///< in the blocks' numbering
  double l = 0;                             ///< mean edge length of the input
  std::string scratch;                      ///< "" = the blocks and their rows stay in memory
  std::function<void()> extracted;          ///< called once every block is cut (may be empty)
};

/// \brief low_pass (mrfmesh/low_pass.h) with options `o` (sigma > 0, validated) in blocks
/// spread over the processes of `comm`. The result's V: in one process, or with `everything`
/// on every process, all #V rows; else the rows of this process's own vertices, which `own`
/// receives (increasing), in that order. Adds the scratch bytes and the batches to `report`.
LowPassResult low_pass_in_blocks(const LowPassBlocks& in, const LowPassOptions& o, Communicator& comm, bool everything,
                                 std::vector<int>* own, BlockedReport& report);

/// The lambda|mu pairs a batch runs with a halo of `halo` rings.
inline int pairs_per_batch(int halo) { return (halo - 1) / 2; }

}  // namespace mrfmesh::block
