#pragma once
// One sweep of the vertex process over all movable vertices (thesis 6.7.1).

#include <cstdint>
#include <vector>

#include "sample/local_energy.h"
#include "sample/proposal.h"
#include "sample/random.h"
#include "sample/vertex_batch.h"

namespace mrfmesh::sample {

struct VertexSampler {
  LocalEnergy& energy;
  Positions& V;
  ProposalParams proposal;
  RandomStream proposal_rng;
  RandomStream order_rng;
  const Csr& colors;                   ///< colour classes (coloring.h); used by the coloured sweep
  const std::vector<std::uint8_t>& movable;  ///< 1 for vertices that may move
  int threads;                    ///< OpenMP threads for a sweep
  std::vector<Scratch> scratch;   ///< one work space per thread
  std::vector<int> color_order = {};  ///< work space of colored_sweep (colour order of a sweep)
  std::vector<VertexBatch> batches = {};  ///< per-thread work space of the batched sweep (vertex_batch.h)
  Csr batch_colors = {};  ///< `colors` with each class sorted by ring size, for the batched sweep

  /// Work space of the batched coloured sweep (vertex_batch.h), when it applies: call once
  /// after `scratch` is sized, so that no sweep allocates (else the first sweep does it).
  void prepare_batches();

  /// Exact sweep: colour classes in an order drawn for this sweep; within a class every
  /// vertex moves against the current state (their stencils are disjoint). Returns the
  /// number of accepted moves.
  int colored_sweep(std::uint64_t sweep, double T);

  /// Thesis sweep: every proposal is scored against the state at the start of the sweep,
  /// and the accepted ones are applied together at the end. `next` is work space (#V x 3).
  int synchronous_sweep(std::uint64_t sweep, double T, Positions& next);

  /// Largest energy increase over one proposal per movable vertex against the current state
  /// (the dummy sweep of thesis 6.7.2); the state is not changed.
  double max_dummy_increase(std::uint64_t sweep);

  /// One Metropolis update of vertex v in sweep `sweep`; 1 when the move was accepted.
  int try_move(int v, std::uint64_t sweep, double T, Scratch& s);
};

}  // namespace mrfmesh::sample
