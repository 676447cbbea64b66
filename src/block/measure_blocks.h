#pragma once
// What the default in blocks measures before its rounds (issue 16; docs/scale.md): the
// block count, the mean edge length, the noise, step 0's outliers and whether the mesh is in
// scattered order, with the bits the in-core default measures. A run in memory measures the
// whole mesh it holds (start_in_blocks); a run from the file measures on its blocks, cut out
// of the file (start_from_file_blocks), and holds no face or adjacency of the whole mesh.
// Internal to src/.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "block/blocks.h"
#include "block/communicator.h"
#include "block/file_blocks.h"
#include "mesh/outliers.h"
#include "mrfmesh/blocked.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/noise_estimate.h"

namespace mrfmesh::block {

// Every edge once, as (lower, higher) in increasing order: the order of build_topology's
// edges, so the running count is the edge's index there.
template <class Visit>
void for_each_edge(const Csr& vf, const Triangles& F, int num_vertices, Visit&& visit) {
  std::vector<int> around;
  for (int v = 0; v < num_vertices; ++v) {
    sorted_neighbours(vf, F, v, around);
    for (int u : around)
      if (u > v) visit(v, u);
  }
}

inline std::uint64_t edge_key(int a, int b) {
  return (std::uint64_t{static_cast<std::uint32_t>(std::min(a, b))} << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

inline int edge_end(std::uint64_t key, int which) { return static_cast<int>(which == 0 ? key >> 32 : key & 0xffffffffu); }


/// What the rounds in blocks start from.
struct Start {
  int count = 1;                                ///< blocks
  double l = 0;                                 ///< mean edge length (of the replaced mesh, with outliers)
  NoiseEstimate noise;
  std::vector<outliers::Replacement> outliers;  ///< step 0 (outliers.h), in the caller's numbering
  bool scattered = false;                       ///< worth_reordering: the models run in breadth-first order
  std::vector<int> order, rank;                 ///< breadth-first order and its inverse (start_in_blocks); empty: the file's order
};

/// The rounds' halo: halo_rings (what a round of the normal field reaches; its rounds and
/// sweeps do not depend on the measured noise), or the request's.
int rounds_halo(const BlockedOptions& bo, const DenoiseOptions& o);

/// The block count of a request (from --blocks, or the memory budget), after its checks
/// (UsageError).
int blocks_for(const BlockedOptions& bo, const DenoiseOptions& o, int n);

/// \brief Measured on the whole mesh (its faces `mesh.F` and their vertex-face lists `vf`,
/// checked_vertex_faces), in noise blocks of at most 2^18 vertices with 3-ring halos spread
/// over the processes. `edges`: every edge once as edge_key, in build_topology's order.
Start start_in_blocks(const Mesh& mesh, const Csr& vf, const std::vector<std::uint64_t>& edges, const DenoiseOptions& o,
                      const BlockedOptions& bo, int threads, Communicator& comm);

/// A length for the cells FileBlocks finds a block's region in (any positive length gives the
/// same blocks; a region too small is widened): the mean edge length of the file's first
/// faces, each edge counted once per face.
double cell_length(const io::PlyLayout& in, const CodeRanges& ranges);

/// \brief start_in_blocks for a run from the file, measured on this process's blocks of the
/// rounds (`count` of them with `halo` rings), cut out of the file by `source`, instead of the
/// whole mesh: read_mesh's checks on every block's region (FileBlocks::extract with its
/// check; a fault any process finds stops all of them), the mean edge length and the order's
/// spans over the blocks' own edges, the noise's fits and step 0's tests on their own
/// vertices, each pass's candidates from the two-rings in the blocks. The same numbers as
/// start_in_blocks: every sum is exact and every fit and test runs on a block's topology,
/// which orders each neighbourhood as the whole mesh's (blocks.h); the halo holds the three
/// rings they read. `kept`: room for this process's blocks when they stay in memory (#blocks
/// entries; null: every visit cuts its block again); they leave with step 0's replacements
/// in their positions. Order: no breadth-first order is made (a scattered file is not run
/// from the file).
Start start_from_file_blocks(FileBlocks& source, int count, int halo, const DenoiseOptions& o, int threads, Communicator& comm,
                             std::vector<std::optional<Block>>* kept);

/// The replacements of `all` (sorted by vertex) whose vertex is among `ids` (increasing),
/// renumbered to its place there: a block's or a set of rows' local numbers.
std::vector<outliers::Replacement> replacements_among(const std::vector<int>& ids,
                                                      const std::vector<outliers::Replacement>& all);

/// The replacements (sorted by vertex) into the rows of the block's vertices they move.
inline void take_replacements(Block& block, const std::vector<outliers::Replacement>& all) {
  outliers::apply(replacements_among(block.vertex_ids, all), block.mesh.V);
}

}  // namespace mrfmesh::block
