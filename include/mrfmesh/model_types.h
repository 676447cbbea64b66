#pragma once
// The model's vocabulary, shared by every layer: the smoothness priors and proposals of the
// vertex process (thesis ch. 6), the edge-labeling formulations of the edge process (ch. 8),
// and the energies and trace rows the solvers report (vertex process, edge process, coupled
// model, normal field). The model, sample and io layers include this
// header, not the solver-level option headers (smooth.h, ridges.h), which build on it.

#include <numbers>

namespace mrfmesh {

/// Smoothness prior f(e) of an interior edge (thesis 6.3, 6.4).
enum class Prior {
  Curvature,    ///< |phi_e| |e|, integral absolute mean curvature (6.3); shrinks
  Angle,        ///< |phi_e| (6.4, f1); scale-free
  Quadratic,    ///< |n123 - n243|^2 (6.4.1, f2); over-smooths, rounds ridges
  Sqrt,         ///< |n123 - n243| (6.4.1, f3); feature preserving
  Thresholded,  ///< min(|phi_e|, phi_0) |e| (6.4.2, f4, erratum 1); stops smoothing above phi_0
};

struct PriorParams {
  Prior prior = Prior::Curvature;
  double phi0 = 60.0 * std::numbers::pi / 180.0;  ///< radians; used by Thresholded only
};

/// How a candidate position v' = v + s is drawn (thesis 6.7.1).
enum class Proposal {
  Isotropic,  ///< s ~ N(0, sigma_n^2 I)
  Normal,     ///< s ~ N(0, R diag(sigma_n^2, sigma_t^2, sigma_t^2) R^T), first axis on the vertex normal
  Face,       ///< s = sum_f s_f phi_f n_f / sum_f phi_f, s_f ~ N(0, sigma_n^2) (Fig. 6.8)
};

/// Order of the updates within a sweep (thesis 6.7.1, docs/thesis-notes.md, erratum 7).
enum class SweepOrder {
  Colored,      ///< exact: vertices with disjoint energy stencils move together, colour by colour
  Synchronous,  ///< the thesis's: every proposal scored against the previous sweep's positions
};

/// Energies of one state, on the mesh scaled to l = 1 (thesis 6.6).
struct EnergyTerms {
  double likelihood = 0;  ///< U_L = alpha sum |v0 - v|^2
  double smoothness = 0;  ///< U_V = sum eps_e f(e)
  double total() const { return likelihood + smoothness; }
};

/// How labels are computed.
enum class EdgeSolver {
  Threshold,   ///< deterministic, binary: eps = 0 iff phi_e > phi_0 (8.3; 6.4.2's implicit labeling)
  Cutoff,      ///< deterministic, continuous: eps = h(phi_e) (8.3)
  Support,     ///< deterministic with support: eps = g[bracket of eq. 8.1], iterated (8.6)
  Stochastic,  ///< MRF on the edges: Gibbs for binary labels, Metropolis for continuous ones (8.5)
};

enum class LabelKind { Binary, Continuous };

/// Single-edge (sharpness) potential (8.3).
enum class Sharpness {
  Linear,     ///< (phi_0 - phi_e)(1 - eps)
  Quadratic,  ///< (eps - h(phi_e))^2
};

/// Two-edge (support) potential over edges sharing a vertex (8.4.1).
enum class Support {
  None,
  Linear,      ///< (theta - theta_0)(1 - eps1)(1 - eps2)
  Difference,  ///< (eps1 - eps2)^2 max(0, theta_0 - theta)
};

/// One edge-labeling formulation of chapter 8. For the deterministic solvers, `sharpness`
/// and `support` name the energy that is reported in the trace (Threshold: linear, none;
/// Cutoff: quadratic, none; Support: linear, linear, the energy whose bracket 8.6 uses).
struct EdgeFormulation {
  EdgeSolver solver = EdgeSolver::Stochastic;
  LabelKind labels = LabelKind::Continuous;
  Sharpness sharpness = Sharpness::Linear;
  Support support = Support::Linear;
  bool operator==(const EdgeFormulation&) const = default;
};

/// Energies of a labeling: U_E = sharpness + support, `support` already weighted by beta (8.5).
struct EdgeEnergy {
  double sharpness = 0;
  double support = 0;
  double total() const { return sharpness + support; }
};

/// One row of the trace (Figs. 9.1, 9.2): the state after sweep `sweep` (0 = initial labeling).
struct EdgeSweepStats {
  int sweep = 0;
  double temperature = 0;
  EdgeEnergy energy;
  int changed = 0;   ///< labels whose value changed (accepted moves; Jacobi: |change| > 1e-9)
  int flipped = 0;   ///< labels that crossed 0.5, i.e. edges that became or stopped being detected
  int detected = 0;  ///< edges with label < 0.5
};

/// One row of the trace (Figs. 7.2-7.11): the state after sweep `sweep` (0 = input).
struct SweepRecord {
  int sweep = 0;
  double temperature = 0;
  EnergyTerms energy;
  int accepted = 0;
  double accepted_fraction = 0;
};

/// One row of the normal field's trace (normal_mrf.h): the state after round `round`.
struct NormalMrfRound {
  int round = 0;
  double phi0 = 0;               ///< radians, the threshold of the last label update
  double normal_energy = 0;      ///< U_N after the round's normal smoothing (and bias correction)
  int ridge_edges = 0;           ///< edges with label < 0.5
  double mean_displacement = 0;  ///< mean vertex move of the round, in mean edge lengths
  double normal_move = 0;        ///< RMS move from the input along the normals after the round, mean edge lengths
  /// Vertices on the round's result ridges (labelled, and bent by more than phi0), and of
  /// those the ones inside a ridge curve (exactly two ridge edges; model/ridge_curves.h).
  long long ridge_vertices = 0, curve_vertices = 0;
};

/// One row of the trace (Figs. 11.6, 11.7): the state after sweep `sweep` (0 = input with the
/// initial labeling). Energies on the mesh scaled to l = 1; total = likelihood + smoothness
/// + sharpness + support (the red curve; the two processes have separate temperatures).
struct CoupledSweepRecord {
  int sweep = 0;
  double likelihood = 0, smoothness = 0, sharpness = 0, support = 0;
  double total() const { return likelihood + smoothness + sharpness + support; }
  int updated_vertices = 0;  ///< accepted vertex moves
  int changed_edges = 0;     ///< edge labels that changed (EdgeSweepStats::changed)
  int detected = 0;          ///< edges with label < 0.5 after the sweep
  double t_v = 0;            ///< vertex temperature of this sweep
  double t_e = 0;            ///< edge temperature of this sweep; 0 in sweeps without an edge sweep
  bool edge_sweep = false;   ///< an edge sweep ran after the vertex sweep
};

}  // namespace mrfmesh
