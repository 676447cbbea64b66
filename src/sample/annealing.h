#pragma once
// Simulated annealing's schedule (thesis 4.2 and 6.7.2), the one place every driver (vertex
// process, edge process, coupled model) takes its temperatures from.

#include <cmath>

namespace mrfmesh::sample {

/// The geometric cooling schedule T_i = k T_(i-1) (thesis 6.7.2).
class GeometricSchedule {
 public:
  GeometricSchedule(double t0, double k) : T_(t0), k_(k) {}
  /// The temperature of the current sweep.
  double temperature() const { return T_; }
  /// On to the next sweep.
  void cool() { T_ *= k_; }

 private:
  double T_, k_;
};

/// The initial temperature at which a move that raises the energy by `max_increase` (the
/// worst move of a dummy sweep) is accepted with probability p0 in (0, 1): exp(-max_increase
/// / T0) = p0 (thesis 6.7.2).
inline double initial_temperature(double max_increase, double p0) { return -max_increase / std::log(p0); }

}  // namespace mrfmesh::sample
