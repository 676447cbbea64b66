#pragma once
// The edge process (thesis ch. 8) as a ridge detector on a fixed mesh (ch. 9), and as a
// stateful component that the coupled model (ch. 10) sweeps between vertex sweeps.
//
// Labels: one per edge, eps in {0, 1} (binary) or [0, 1] (continuous); 0 = ridge, and an
// edge is "detected" when eps < 0.5 (thesis 9, first paragraph). Angles are in radians here;
// the command line takes degrees.

#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mrfmesh/edge_labels.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

/// \brief The formulation called `name`; throws UsageError for an unknown name.
///
/// Names (edge_method_names() lists them):
///   threshold, cutoff, support               the deterministic labelings (8.3, 8.6)
///   SHARPNESS-SUPPORT[-binary]               stochastic: SHARPNESS in {linear, quadratic},
///                                            SUPPORT in {none, linear, difference};
///                                            continuous labels (Metropolis) unless -binary (Gibbs)
///   linear[-binary]                          = linear-linear[-binary], the thesis's "linear
///                                            edge labeling" (8.7), used in chs. 10-11
///   quadratic[-binary]                       = quadratic-none[-binary], the stochastic cut-off (8.7)
EdgeFormulation parse_edge_method(const std::string& name);

/// Every accepted method name, canonical names first, then the four aliases.
const std::vector<std::string>& edge_method_names();

/// Canonical name of a formulation (inverse of parse_edge_method on canonical names).
std::string edge_method_name(const EdgeFormulation& f);

/// Parameters of the edge process. Defaults: the edge process of thesis Fig. 11.5 (beta 0.5,
/// phi_0 60, theta_0 90, T_E 0.05, no annealing), which the coupled model reuses; ch. 9's
/// settings are: Fig. 9.2 phi_0 90, theta_0 90, beta 1; Fig. 9.3 phi_0 50, theta_0 60, beta 1;
/// Fig. 9.4 phi_0 90 / 80, theta_0 90, beta 0.8 / 0.5; Fig. 9.1 phi_0 120, T0 1, k 0.95.
struct EdgeOptions {
  EdgeFormulation formulation;                    ///< default: "linear" (stochastic, continuous, linear-linear)
  double phi0 = 60.0 * std::numbers::pi / 180;    ///< sharpness threshold phi_0, radians, in (0, pi]
  /// Support threshold theta_0, radians, in [0, pi]; empty: default_theta0(formulation.support).
  std::optional<double> theta0;
  double beta = 0.5;                              ///< support weight (8.5), >= 0
  double s = 4.0;             ///< steepness of h (8.3); slope at phi_0 is -s/(4 phi_0) (erratum 3)
  double gamma = std::numbers::pi;  ///< steepness of g (8.6); slope g'(0) = gamma/pi = 1 (Fig. 8.7 cyan)
  double temperature = 0.05;  ///< T_E of the first sweep, >= 0; 0 = greedy (ICM)
  double k = 1.0;             ///< cooling: T_i = k T_(i-1), in (0, 1] (Fig. 9.1 uses 0.95, erratum 5)
  int iterations = 10;        ///< sweeps after the initial labeling, >= 0 (Fig. 9.2: 10)
  std::uint64_t seed = 1;
  double step = 0.25;         ///< continuous labels: Metropolis proposal eps' = eps + step N(0,1), reflected into [0,1]
  int threads = 0;            ///< 0 = all cores; the result does not depend on it

  /// theta0, or the default of the formulation's support potential.
  double support_threshold() const;
};

/// Default support threshold: 90 degrees for the linear support ("typically set to 90",
/// 8.4.1; 9.1.1: orthogonal edges neutral); 40 degrees for the difference support, which
/// smooths labels between every pair bending less than theta_0: at 90 it also ties a ridge
/// to the 45-degree diagonals of a regular grid, and continuous labels then lose the cube's
/// ridges, while below 45 only continuations along a line are tied.
double default_theta0(Support support);

/// Throws UsageError naming the first option outside its domain.
void validate_edge_options(const EdgeOptions& options);

/// \brief The edge process on one topology: labels, geometry (phi_e, h(phi_e), theta of every
/// neighbour pair) and one sweep at a time. Keeps a reference to `topology`, which must
/// outlive it. No allocation happens inside a sweep.
///
/// Sweeps are exact for the stochastic solvers: edges are coloured so that neighbours
/// (build_edge_neighbors) differ, and the edges of one colour update together; colours in an order
/// drawn per sweep. Every random number is a function of (seed, sweep index, edge) only.
class EdgeProcess {
 public:
  EdgeProcess(const Topology& topology, const EdgeOptions& options);
  ~EdgeProcess();
  EdgeProcess(EdgeProcess&&) noexcept;
  EdgeProcess& operator=(EdgeProcess&&) noexcept;

  /// Recomputes phi_e, h(phi_e) and theta from V (call when the vertices moved); keeps labels.
  void set_geometry(const Positions& V);

  /// set_geometry(V), then the initial labeling: h(phi_e) for Cutoff, else the threshold on
  /// phi_e (the "fast" scheme of 9.1). Returns the initial state as trace row 0.
  EdgeSweepStats init(const Positions& V);

  /// One sweep at temperature T on the current geometry (T is ignored by deterministic solvers;
  /// Threshold and Cutoff never change labels after init).
  EdgeSweepStats sweep(std::uint64_t sweep_index, double T);

  /// set_geometry(V), then sweep (for the coupled model, where V changes between edge sweeps).
  EdgeSweepStats sweep(const Positions& V, std::uint64_t sweep_index, double T);

  /// Current labels, one per topology edge.
  const std::vector<double>& labels() const;

  /// Replaces the labels (one per edge, each in [0, 1]; binary kinds need 0 or 1).
  void set_labels(const std::vector<double>& labels);

  /// Dihedral angles phi_e of the current geometry (a copy).
  std::vector<double> dihedral_angles() const;

  /// Full evaluation of U_E for the current labels (8.5).
  EdgeEnergy energy() const;

  int detected() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct RidgeResult {
  EdgeLabels labels;                  ///< every edge (v0 < v1, sorted) with its final label
  std::vector<EdgeSweepStats> trace;  ///< initial labeling and one row per sweep
  bool converged = false;  ///< stopped early: no label changed at T = 0 (Jacobi: max change < 1e-9)
  bool flickering = false;  ///< Support solver only: the last sweeps alternated between two labelings (9.2)
};

/// \brief Detects ridges on a fixed mesh: init(V), then up to options.iterations sweeps with
/// T_i = temperature * k^(i-1). Same mesh, options and seed give the same labels.
RidgeResult detect_ridges(const Mesh& mesh, const EdgeOptions& options);
RidgeResult detect_ridges(const Mesh& mesh, const Topology& topology, const EdgeOptions& options);

/// Labels of a topology's edges as EdgeLabels (edges as (lo, hi), in topology order, which is
/// sorted by (lo, hi)).
EdgeLabels to_edge_labels(const Topology& topology, const std::vector<double>& labels);


}  // namespace mrfmesh
