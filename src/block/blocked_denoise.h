#pragma once
// denoise_in_blocks (mrfmesh/blocked.h) with its blocks spread over the processes of
// `comm` (src/mpi/ for MPI): each process runs the blocks it holds (rank_of_block), and the
// statistics and positions are combined through `comm`. Every process returns the whole
// result. Internal to src/.

#include "block/communicator.h"
#include "mrfmesh/blocked.h"

namespace mrfmesh::block {

DenoiseResult denoise_in_blocks(const Mesh& mesh, const DenoiseOptions& options, const BlockedOptions& blocks,
                                BlockedReport* report, Communicator& comm);

}  // namespace mrfmesh::block
