#pragma once
// The Metropolis criterion (thesis 4.1): accept a change dU with probability min(1, exp(-dU/T)).
#include <cmath>

namespace mrfmesh::sample {

/// u: a uniform number in (0, 1). At T = 0 only strict improvements are accepted (the
/// greedy "zero temperature" of thesis 6.7.2).
inline bool metropolis_accept(double dU, double T, double u) {
  if (dU < 0) return true;
  return T > 0 && u < std::exp(-dU / T);
}

}  // namespace mrfmesh::sample
