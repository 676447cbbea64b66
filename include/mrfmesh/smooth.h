#pragma once
// The vertex process: MAP-MRF mesh smoothing (thesis ch. 6), Metropolis sampling with
// simulated annealing.

#include <cstdint>
#include <functional>
#include <numbers>
#include <optional>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

/// Parameters of `smooth`. Lengths are in mean edge lengths l of the input and alpha is
/// defined on the mesh scaled to l = 1, so the values transfer between meshes of any size.
/// Defaults: the "typical smoothing" of thesis 7.1 / Fig. 7.2.
struct SmoothOptions {
  PriorParams prior;
  double alpha = 0.5;              ///< data weight (Fig. 7.2 caption; the 7.1 text says 0.1)
  int iterations = 100;            ///< sweeps at most (Fig. 7.2 shows convergence by 100)
  double k = 0.9;                  ///< annealing constant, T_i = k T_{i-1} (6.7.2)
  std::optional<double> t0;        ///< initial temperature; empty: estimate with p0 (6.7.2)
  double p0 = 0.5;                 ///< acceptance probability of the worst dummy move (7.1)
  double sigma_n = 0.1;            ///< step along the normal (7.1: sigma_N = 2 sigma_T = 0.1 l)
  double sigma_t = 0.05;           ///< step in the tangent plane
  Proposal proposal = Proposal::Normal;
  SweepOrder sweep = SweepOrder::Colored;
  double stop_fraction = 0.01;     ///< stop when a sweep accepts fewer moves than this fraction (6.7.2)
  std::uint64_t seed = 1;
  int threads = 0;                   ///< 0 = all cores; the result does not depend on it
  std::vector<double> edge_weights;  ///< eps_e per topology edge in [0, 1]; empty = all 1 (no edge process)
  std::vector<int> pinned;           ///< vertices that never move
  /// Called after every sweep with its trace row (progress displays); may be empty.
  std::function<void(const SweepRecord&)> on_sweep;
};

struct SmoothResult {
  Positions V;                     ///< smoothed positions, same vertex order as the input
  std::vector<SweepRecord> trace;  ///< input state and one row per sweep
  double t0 = 0;                   ///< initial temperature used
  bool stopped_early = false;      ///< the accepted fraction fell below stop_fraction
};

/// \brief Smooths a mesh with the vertex process of thesis ch. 6.
/// Same input, options and seed give the same output. Throws UsageError for options
/// outside their domain (checked by validate_options).
SmoothResult smooth(const Mesh& mesh, const SmoothOptions& options);
SmoothResult smooth(const Mesh& mesh, const Topology& topology, const SmoothOptions& options);

/// Throws UsageError naming the first option outside its domain.
void validate_options(const SmoothOptions& options, int num_vertices, int num_edges);

/// Energy terms of positions V against data V0 (full evaluation, for tests and traces),
/// for a mesh already scaled to l = 1.
EnergyTerms vertex_energy(const Topology& topology, const Triangles& F, const Positions& V0, const Positions& V,
                          const PriorParams& prior, double alpha, const std::vector<double>& edge_weights);

}  // namespace mrfmesh
