#pragma once
// Bisection to the last bit of a double, for the quantiles the default computes from a
// monotone function (the normal quantile of the noise estimate's quantiles, the family-wise z of step 0).

namespace mrfmesh::util {

/// The smallest x in [lo, hi] (to the last bit) with below(x) false, where below is true up to
/// some point and false after it; hi when below holds everywhere.
template <class Below>
double bisect(double lo, double hi, Below&& below) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (below(mid) ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace mrfmesh::util
