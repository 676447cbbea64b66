#pragma once
// The edge process on flat arrays (thesis 8.5, 8.6): geometry (phi_e, h(phi_e), theta per
// neighbour pair), labels, local and full energies, and one sweep of each solver.
// Nothing here allocates after construction (set_geometry and the sweeps reuse their arrays).

#include <cstdint>
#include <vector>

#include "model/edge_potentials.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"
#include "sample/random.h"

namespace mrfmesh::sample {

/// What the potentials read: the energy of a formulation (thesis 8.5).
struct EdgeModel {
  Sharpness sharpness = Sharpness::Linear;
  Support support = Support::Linear;
  double phi0 = 0, theta0 = 0, beta = 0, s = 0;
  /// Whether anything reads h(phi_e): the quadratic sharpness and the Cutoff labels (8.3).
  /// Otherwise set_geometry leaves h at 1 and saves a pow per edge.
  bool uses_h = true;
};

/// Labels and geometry of the edge process on one topology.
class EdgeField {
 public:
  /// threads: the count of its parallel loops (resolved: >= 1).
  EdgeField(const Topology& topo, const EdgeModel& model, int threads);

  /// Recomputes phi_e and (if model().uses_h) h(phi_e) per edge and theta per entry of
  /// neighbors() (theta[k] belongs to the pair (e, neighbors().indices[k]); thesis 8.4, Fig. 8.4).
  /// Incremental: after the first call only the values whose vertices moved since the last
  /// call are recomputed (the others are the same function of the same coordinates, so the
  /// result is bit-identical to a full recomputation), in time proportional to them plus a
  /// pass over the vertices and edges. Returns the change of U_E under the
  /// current labels (meaningless on the first call, which has no previous geometry).
  EdgeEnergy set_geometry(const Positions& V);

  /// Change of U_E, split into its two parts, when eps_e goes from `from` to `to` with every
  /// other label as it is: the sharpness term of e and its 2-cliques with its neighbours
  /// (eq. 8.1 generalised to every formulation).
  EdgeEnergy local_delta(int e, double from, double to) const;

  /// U_E(0) - U_E(1) for edge e: the bracket of eq. 8.1 under linear potentials, whose sign
  /// decides the best label (thesis 8.5, 8.6).
  double label_gap(int e) const {
    const EdgeEnergy d = local_delta(e, 1.0, 0.0);
    return d.total();
  }

  /// Full U_E: every edge's sharpness plus beta times every unordered 2-clique once (8.5).
  EdgeEnergy full_energy() const;

  const Topology& topology() const { return topo_; }
  /// The neighbours of every edge (Fig. 8.3, build_edge_neighbors), built here because only
  /// the edge process needs them.
  const Csr& neighbors() const { return neighbors_; }
  const EdgeModel& model() const { return model_; }
  const std::vector<model::EdgeSharpness>& sharpness() const { return sharp_; }
  const std::vector<double>& theta() const { return theta_; }

  std::vector<double> eps;  ///< labels, one per edge

 private:
  template <Support K>
  double support_delta(int e, double from, double to) const;
  template <Sharpness S, Support K>
  EdgeEnergy full_energy_for() const;

  const Topology& topo_;
  std::vector<std::array<int, 2>> opposite_;  ///< Topology::opposite_corners per edge, read in every sweep
  EdgeModel model_;
  Csr neighbors_;
  int threads_;
  std::vector<model::EdgeSharpness> sharp_;  ///< per edge
  std::vector<double> theta_;                ///< parallel to neighbors_.indices
  std::vector<int> mirror_;                  ///< k of (e, n) -> index of (n, e) in n's row
  /// An unordered neighbour pair (e, n), n > e, at entry k of e's row, in the order of the
  /// loop over (e, k): full_energy sums the support in this order.
  struct Pair {
    int k, e, n;
  };
  std::vector<Pair> pairs_;
  /// A pair whose theta set_geometry recomputes: entry k of edge e's row.
  struct RowEntry {
    int e, k;
  };
  Positions last_V_;                     ///< positions of the last set_geometry
  std::vector<std::uint8_t> moved_;      ///< per vertex: moved since the last set_geometry
  std::vector<std::uint8_t> ends_moved_; ///< per edge: an end moved (its direction, so its pairs' theta)
  std::vector<std::uint8_t> phi_moved_;  ///< per edge: a vertex of its 4-clique moved
  std::vector<int> moved_edges_;         ///< first n: edges whose phi is recomputed, increasing
  std::vector<RowEntry> moved_pairs_;    ///< first n: pairs whose theta is recomputed, each once
  std::vector<double> sharp_change_;     ///< per moved edge: energy change of the last set_geometry
  std::vector<double> support_change_;   ///< per moved pair: (unweighted) support change of the last set_geometry
};

/// What one sweep did.
struct SweepCounts {
  int changed = 0;    ///< labels that changed value
  int flipped = 0;    ///< labels that crossed 0.5 (signed count in `detected_change`)
  int detected_change = 0;
  EdgeEnergy delta;   ///< change of the energy parts (stochastic sweeps only)
};

/// The exact stochastic sweeps (thesis 8.5.1): colour classes in an order drawn per sweep;
/// the edges of a class have disjoint local energies and update against the current state,
/// in parallel (OpenMP, the current thread-count setting), with the same result for any
/// number of threads: draws are keyed by (seed, sweep, edge), and the energy changes are
/// summed in a fixed order.
class EdgeSampler {
 public:
  /// threads: the count of its parallel loops (resolved: >= 1).
  EdgeSampler(EdgeField& field, const Csr& colors, std::uint64_t seed, double step, int threads);

  /// Binary labels: each edge set to 0 with probability 1 / (1 + exp((U(0) - U(1)) / T))
  /// (erratum 2); at T = 0 to the better label, keeping the current one on a tie.
  SweepCounts gibbs_sweep(std::uint64_t sweep, double T);

  /// Continuous labels: propose eps' = reflect(eps + step z), z ~ N(0, 1), accept with
  /// min(1, exp(-dU/T)) (thesis 4.1); at T = 0 only strict improvements.
  SweepCounts metropolis_sweep(std::uint64_t sweep, double T);

 private:
  /// The colour-class loop both sweeps share (edge_sweep.cpp).
  template <class Propose>
  SweepCounts colored_sweep(std::uint64_t sweep, Propose&& propose);
  void draw_color_order(std::uint64_t sweep);
  /// Adds the per-edge energy changes of this sweep in the serial visiting order (colour
  /// order, then class order), so the sum is the same for any number of threads.
  void sum_deltas(SweepCounts& c) const;

  EdgeField& field_;
  const Csr& colors_;
  RandomStream proposal_rng_;  ///< Metropolis: step and acceptance of (sweep, edge)
  RandomStream accept_rng_;    ///< Gibbs: the draw of (sweep, edge)
  RandomStream order_rng_;     ///< colour order of a sweep
  double step_;
  int threads_;
  std::vector<int> order_;  ///< colour order of the current sweep
  std::vector<EdgeEnergy> delta_;  ///< per edge: energy change of its accepted update this sweep (else 0)
};

/// Deterministic labeling with support (thesis 8.6): one synchronous (Jacobi) step
/// eps_e <- g(U(0) - U(1)) for every edge against the previous labels. `next` is work space
/// of one label per edge. Counts labels that moved by more than model::kLabelTolerance.
SweepCounts support_jacobi_sweep(EdgeField& field, double gamma, std::vector<double>& next);

}  // namespace mrfmesh::sample
