#pragma once
// Vertex proposals eight (AVX-512) or four (AVX2) at a time: the proposal of thesis 6.7.1
// (normal move along the angle-weighted vertex normal) and the local energy change of thesis
// 6.6 for several vertices of one colour class in the lanes of vector registers, with the
// Philox draws and Box-Muller of RandomStream::proposal_numbers. Vertices of one class have
// disjoint stencils (coloring.h), so their proposals and deltas read nothing another lane
// writes and can be computed together; the accepted lanes are then committed one by one.
//
// The lanes mirror the scalar code operation by operation (same IEEE operations in the same
// order, no FMA contraction, correctly rounded sqrt and division), so a batched sweep gives
// the same bits as VertexSampler::try_move; test VertexBatch.SameBitsAsScalarSweep guards it.
// Used only where it applies (VertexBatch::applies): a CPU with AVX-512 F/DQ/VL/BW or AVX2
// (checked at run time, the build stays portable), the Normal proposal, the quadratic and sqrt
// priors; everything else, or MRFMESH_NO_SIMD set in the environment, takes the scalar path.

#include <cstdint>
#include <span>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::sample {

class LocalEnergy;
struct VertexSampler;

class VertexBatch {
 public:
  static constexpr int kLanes = 8;  ///< the most lanes (AVX-512); AVX2 uses 4

  /// Lanes of the batched path on this CPU: 8 (AVX-512 F/DQ/VL/BW), 4 (AVX2), 0 (neither, or
  /// MRFMESH_NO_SIMD set). MRFMESH_SIMD=avx2 picks the four-lane path on an AVX-512 CPU.
  static int simd_width();

  /// Work space for the largest ring and stencil of `energy` (allocated here, not in a sweep).
  explicit VertexBatch(const LocalEnergy& energy);

  /// Whether batched moves reproduce try_move for this proposal and prior on this CPU (and
  /// MRFMESH_NO_SIMD is not set).
  static bool applies(Proposal proposal, Prior prior);

  /// try_move(v) for every v of `members` (part of one colour class), width_ at a time;
  /// returns the number of accepted moves.
  int moves(VertexSampler& sampler, std::span<const int> members, std::uint64_t sweep, double T);

 private:
  static void prefetch(const LocalEnergy& energy, const Positions& V, int v);
  int run(VertexSampler& sampler, int count, std::uint64_t sweep, double T);

  int width_;  ///< lanes per batch, simd_width() when the sampler's first batched sweep began
  int max_faces_, max_stencil_;
  // Lane l of slot i at [i * width_ + l] (structure of arrays, one vector load per slot).
  std::vector<double> ax_, ay_, az_, bx_, by_, bz_;  ///< the two other corners of each ring face
  std::vector<double> nx_, ny_, nz_, area_;          ///< new unit normals and |area normals|
  std::vector<double> inner_, outer_;                ///< new potentials of inner / outer stencil edges
  alignas(64) int lanes_[kLanes];                    ///< the vertices of the batch
  alignas(64) std::uint64_t bits_[3][kLanes];        ///< Philox lanes 0-2 of each vertex
  alignas(64) double z_[3][kLanes] = {}, u_[kLanes] = {}, p_[3][kLanes] = {}, delta_[kLanes] = {};
};

}  // namespace mrfmesh::sample
