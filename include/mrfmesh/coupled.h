#pragma once
// The coupled model of thesis ch. 10: the vertex process with the piecewise smoothness prior
// U_V(V|E) = sum_e eps_e f(e) (10.1), alternated with the edge process of ch. 8 (10.2):
// one vertex sweep at T_V with the current labels as weights, then one edge sweep at T_E on
// the new geometry. Two temperatures and two cooling schemes instead of the weight delta.

#include <string>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

/// Parameters of the coupled model. Defaults: thesis Fig. 11.5 (quadratic prior, alpha 0.5,
/// T_V = 0, sigma_N = 2 sigma_T = 0.1; edge process "linear", beta 0.5, phi_0 60, theta_0 90,
/// T_E 0.05, k_E = 1), 100 sweeps.
struct CoupledOptions {
  /// The vertex process: prior, alpha, steps, sweeps (iterations), T_V = t0 with cooling k
  /// (t0 empty: the dummy-sweep estimate of 6.7.2, for the initial weights), seed, threads,
  /// pinned vertices. edge_weights must be empty: the edge process sets them.
  /// stop_fraction: stop when a sweep accepts fewer vertex moves than this fraction of the
  /// movable vertices *and* changes no edge label (checked after the vertex-only sweeps).
  SmoothOptions vertex = default_vertex();
  /// The edge process: formulation, phi_0, theta_0, beta, T_E = temperature with cooling k
  /// (T_E of the j-th edge sweep = temperature k^(j-1)), step, seed. `iterations` is unused:
  /// the schedule below decides the number of edge sweeps.
  EdgeOptions edge;
  /// Vertex sweeps with all eps = 1 before the edge process starts (11.2: for very noisy input).
  int vertex_only_sweeps = 0;
  /// Final vertex sweeps with the edge process switched off (11.2, "turning the edge labeling
  /// off"): the labels are frozen at their last values and keep weighting the prior, so the
  /// detected ridges stay preserved while the low-frequency noise is smoothed. (Resetting eps
  /// to 1 would just be the pure prior, which rounds the ridges with the quadratic potential.)
  int edges_off_sweeps = 0;
  /// Replace vertex.alpha by auto_alpha() of the input (the rule of thesis 7.5, see there).
  bool auto_alpha = false;

  static SmoothOptions default_vertex();
};

struct CoupledResult {
  Positions V;                     ///< smoothed positions, input vertex order
  std::vector<double> labels;      ///< final eps per topology edge (0 = ridge)
  std::vector<CoupledSweepRecord> trace;
  double t0 = 0;                   ///< initial vertex temperature used
  double alpha = 0;                ///< data weight used (auto_alpha or vertex.alpha)
  bool stopped_early = false;
};

/// \brief Data weight of thesis 7.5 ("calculated from the average initial edge potential"):
/// the mean of f(e) over the interior edges of the input, scaled to l = 1, for `prior`. It makes
/// the data energy of moving one vertex by one mean edge length equal to the prior energy of an
/// average edge of the noisy input, so alpha scales with how rough the input is under `prior`.
double auto_alpha(const Mesh& mesh, const Topology& topology, const PriorParams& prior);

/// Throws UsageError naming the first option outside its domain.
void validate_coupled_options(const CoupledOptions& options, int num_vertices, int num_edges);

/// \brief Runs the coupled model: [vertex_only_sweeps pure vertex sweeps], initial labeling of
/// the current geometry (threshold on phi_e, Cutoff: h(phi_e)), then per sweep one vertex sweep
/// with eps = labels and one edge sweep on the new geometry, the last edges_off_sweeps without
/// the edge sweep. Deterministic for the same input, options and seeds; independent of threads.
CoupledResult smooth_coupled(const Mesh& mesh, const CoupledOptions& options);
CoupledResult smooth_coupled(const Mesh& mesh, const Topology& topology, const CoupledOptions& options);


}  // namespace mrfmesh
