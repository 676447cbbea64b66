#pragma once
// The default denoiser (denoise.h) on a mesh split into spatially coherent blocks with
// halos, for meshes larger than memory (issue 16; docs/scale.md). The result is the one
// denoise() gives, bit for bit: every block computes its own vertices, faces and edges
// exactly as the whole mesh would, because its halo reaches further than one round of the
// model does and every global statistic (sums, medians) is combined exactly over the blocks.
// With a scratch directory only one block is in memory at a time; the others wait on disk
// between the steps of a round.
//
// Scales: the noise estimate, the reorder decision, the normal field, and the smooth
// low-pass model for a mesh the normal field does not explain (in batches of iterations
// between halo refreshes, block/blocked_low_pass.h). denoise_in_blocks takes the
// mesh in memory; denoise_file_in_blocks reads a binary PLY by offsets instead: with its
// blocks in memory one process holds the positions of every vertex beside them, a rank of
// several only its blocks' rows; with the blocks on disk only the rows that cross ranks
// (docs/scale.md).

#include <cstdint>
#include <string>

#include "mrfmesh/denoise.h"
#include "mrfmesh/io.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh {

struct BlockedOptions {
  int blocks = 0;              ///< number of blocks; 0 = from `memory` (1 without a budget)
  std::uint64_t memory = 0;    ///< bytes one block may take; 0 = no budget
  int halo = 0;                ///< rings around each block; 0 = what the rounds need (docs/scale.md)
  std::string scratch;         ///< directory for blocks waiting on disk ("" = all blocks stay in memory)
};

struct BlockedReport {
  int blocks = 0;                     ///< blocks of the normal field
  int halo = 0;                       ///< rings of their halos
  long long part_vertices = 0;        ///< vertices of all blocks with their halos (each vertex once per block holding it)
  long long largest_part = 0;         ///< vertices of the largest block with its halo
  std::uint64_t bytes_written = 0;    ///< to the scratch directory
  std::uint64_t bytes_read = 0;       ///< from the scratch directory
  int low_pass_batches = 0;           ///< batches of the low-pass in blocks (0: the normal field was kept)
  bool from_file = false;             ///< the blocks were cut out of the input file (denoise_file_in_blocks)
  int face_passes = 0;                ///< passes over the file's faces to cut them out
  int file_cuts = 0;                  ///< cuts of a rank of several that read the whole file (rank_share.h)
  std::uint64_t input_bytes_read = 0;  ///< read from the input file by this process (a run from the file)
};

/// \brief denoise(mesh, build_topology(mesh.F), options), computed in blocks. Throws what
/// denoise throws (UsageError for bad options, InputError for a mesh without an edge of
/// positive length or with a non-manifold edge), and InputError naming the scratch directory
/// when it cannot be written. `report`, when given, is filled in.
DenoiseResult denoise_in_blocks(const Mesh& mesh, const DenoiseOptions& options, const BlockedOptions& blocks,
                                BlockedReport* report = nullptr);

/// \brief denoise_in_blocks from a binary PLY file to a binary PLY file (written atomically,
/// byte for byte what write_mesh writes of denoise_in_blocks' positions), never holding the
/// whole mesh's faces while the rounds run: the positions are read once, the faces and their
/// adjacency only for the checks, the noise and the order of the rounds, and then each block is
/// cut out of the file (docs/scale.md). The file must be a mesh read_mesh would not repair
/// (no polygon but triangles, no unused vertex, duplicate face, pinch point or inconsistent
/// orientation), carry only x y z per vertex and only the index list per face, and be in an
/// order breadth-first order would not improve; otherwise InputError says why. Returns
/// what denoise_in_blocks returns but the labels (empty).
DenoiseResult denoise_file_in_blocks(const std::string& input, const std::string& output, const DenoiseOptions& options,
                                     const BlockedOptions& blocks, BlockedReport* report = nullptr);

/// Bytes per vertex of a closed mesh that the default needs in core, with its input arrays
/// (450 measured at 1M and 10M vertices, docs/limits.md, plus a 20% margin): a front end
/// smooths a mesh that needs more than the memory it has in blocks.
inline constexpr std::uint64_t kInCoreBytesPerVertex = 550;
/// What reading the mesh needs for a run in blocks, for the reader's guard: reading alone.
inline constexpr MemoryNeed kBlockedReaderNeed = kReaderNeed;

/// A run from a file (denoise_file_in_blocks) in one process: bytes per vertex of the whole
/// mesh beside its blocks, counted from the arrays, with a margin: the positions between
/// rounds (24, until 2026-12-25 also with the blocks on disk, where the halos now go through
/// files: 4 per halo vertex), the low-pass's own ids (4), the candidate bits and the region
/// being cut; the codes of the partition (8) are freed before any block is cut. It measures
/// the mesh on the same blocks, so that phase needs no more (until 2026-12-24, late, it held
/// the whole mesh's faces and adjacency: 100 bytes per vertex). A rank of several holds
/// less: the rows of its blocks' vertices (docs/scale.md).
inline constexpr std::uint64_t kFileBlockedBytesPerVertex = 40;

/// Bytes per vertex (with its halo) that one block of the normal field holds at its peak:
/// the estimate behind BlockedOptions::memory (docs/scale.md).
inline constexpr std::uint64_t kBlockBytesPerVertex = 600;
/// Bytes per vertex of the whole mesh that a run in blocks keeps beside its blocks: V and F,
/// the vertex-face adjacency, the positions between rounds, the labels and their edge keys
/// (36 + 28 + 24 + 48, and the block of each vertex), measured at 1M vertices (docs/scale.md).
inline constexpr std::uint64_t kBlockedBytesPerVertex = 150;

}  // namespace mrfmesh
