#pragma once
// The vertex process as a stateful component (thesis 6.7): the mesh scaled to mean edge
// length 1 around its centroid, the local energy, the sampler and the annealing state. Used
// by smooth() (the pure vertex process) and by smooth_coupled() (thesis ch. 10), which
// changes the edge weights between sweeps; the sweep loop lives here only.

#include <cstdint>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/topology.h"
#include "sample/coloring.h"
#include "sample/vertex_sweep.h"

namespace mrfmesh::solve {

class VertexProcess {
 public:
  /// Validates `o` (validate_options), scales the mesh and builds caches for o.edge_weights.
  /// Keeps references to `mesh` and `topology`, which must outlive it.
  VertexProcess(const Mesh& mesh, const Topology& topology, const SmoothOptions& o);
  VertexProcess(const VertexProcess&) = delete;
  VertexProcess& operator=(const VertexProcess&) = delete;

  /// o.t0, or the dummy-sweep estimate of thesis 6.7.2 (worst move accepted with p0) for
  /// the current weights; the state is not changed.
  double initial_temperature();

  /// One sweep (colored or synchronous, per the options) with index `i` at temperature T;
  /// returns the number of accepted moves.
  int sweep(std::uint64_t i, double T);

  /// Replaces eps_e (one per topology edge, in [0, 1]); the caches stay valid.
  void set_weights(const std::vector<double>& eps) { energy_.set_weights(eps); }
  const std::vector<double>& weights() const { return energy_.weights(); }

  /// Energy of the current state (l = 1 scale) with the current weights.
  EnergyTerms energy() const { return energy_.cached_energy(W_); }

  /// Current positions on the l = 1 scale (dihedral and support angles do not depend on scale).
  const Positions& scaled() const { return W_; }
  const Positions& scaled_data() const { return W0_; }
  /// Current positions in the input's coordinates (unmoved vertices bit-identical).
  Positions positions() const { return mesh_.V + (W_ - W0_) * l_; }

  int num_movable() const { return num_movable_; }
  double fraction(int accepted) const { return num_movable_ ? static_cast<double>(accepted) / num_movable_ : 0.0; }
  double mean_edge_length() const { return l_; }

 private:
  static double checked_length(const Mesh& mesh, const Topology& topology, const SmoothOptions& o);

  const Mesh& mesh_;
  const Topology& topo_;
  SmoothOptions o_;
  double l_;
  Positions W0_, W_;
  sample::LocalEnergy energy_;
  Csr colors_;
  std::vector<std::uint8_t> movable_;
  int num_movable_ = 0;
  sample::VertexSampler sampler_;
  Positions next_;
};

}  // namespace mrfmesh::solve
