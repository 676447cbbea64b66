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

/// The same decision with the uniform drawn only when it is needed (dU >= 0 and T > 0):
/// `draw()` returns the u the eager form would get, so the result is bit-identical while
/// downhill moves skip a Philox call.
template <class Draw>
inline bool metropolis_accept_lazy(double dU, double T, Draw&& draw) {
  if (dU < 0) return true;
  return T > 0 && draw() < std::exp(-dU / T);
}

}  // namespace mrfmesh::sample
