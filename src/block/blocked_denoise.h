#pragma once
// denoise_in_blocks (mrfmesh/blocked.h) with its blocks spread over the processes of
// `comm` (src/mpi/ for MPI): each process runs the blocks it holds (rank_of_block), and the
// statistics and positions are combined through `comm`. Every process returns the whole
// result. Internal to src/.

#include "block/communicator.h"
#include "io/ply_stream.h"
#include "mrfmesh/blocked.h"

namespace mrfmesh::block {

DenoiseResult denoise_in_blocks(const Mesh& mesh, const DenoiseOptions& options, const BlockedOptions& blocks,
                                BlockedReport* report, Communicator& comm);

/// denoise_file_in_blocks (mrfmesh/blocked.h) from the layout of a streamable file; rank 0
/// writes `output`.
DenoiseResult denoise_file_in_blocks(const io::PlyLayout& input, const std::string& output, const DenoiseOptions& options,
                                     const BlockedOptions& blocks, BlockedReport* report, Communicator& comm);

}  // namespace mrfmesh::block
