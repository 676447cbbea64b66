#pragma once
// Candidate positions for the Metropolis sampler (thesis 6.7.1, Figs. 6.7 and 6.8).

#include <array>
#include <cstdint>

#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"
#include "sample/local_energy.h"
#include "sample/random.h"

namespace mrfmesh::sample {

/// Step sizes in the units of the (scaled) mesh.
struct ProposalParams {
  Proposal kind = Proposal::Normal;
  double sigma_n = 0.1;
  double sigma_t = 0.05;
};

/// Angle-weighted normal of v (thesis 6.7.1) from the cached unit face normals of `energy`:
/// sum_f phi_f n_f normalised; zero when it vanishes.
Vec3 vertex_normal(const LocalEnergy& energy, const Positions& V, int v);

/// Draws v' for vertex v in sweep `sweep` from the standard normals `z` of
/// RandomStream::proposal_numbers(sweep, v) (the face proposal draws more from `rng`): a pure
/// function of (seed, sweep, v) and the state.
Vec3 propose(const ProposalParams& p, const LocalEnergy& energy, const Positions& V, int v,
             const std::array<double, 4>& z, const RandomStream& rng, std::uint64_t sweep);

}  // namespace mrfmesh::sample
