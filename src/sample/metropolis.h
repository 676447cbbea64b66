#pragma once
// The two acceptance rules of the samplers: the Metropolis criterion (thesis 4.1), accept a
// change dU with probability min(1, exp(-dU/T)), and the Gibbs probability of a binary label.
#include <cmath>

namespace mrfmesh::sample {

/// u: a uniform number in (0, 1). At T = 0 only strict improvements are accepted (the
/// greedy "zero temperature" of thesis 6.7.2).
///
/// Exactly the decision u < exp(-dU/T), mostly without calling exp: e^x >= 1 + x + x^2/2 +
/// x^3/6 for x >= 0, so u (1 + x + x^2/2 + x^3/6) >= 1 already means u >= exp(-x). The margin
/// 1e-12 covers the rounding of the cubic (a few ulp) and of exp (< 1 ulp), so a rejection
/// here is one the exp test makes too; the rest goes to exp. Most rejections of the edge
/// sweep end here (bench/README.md, profile: exp was ~8% of an edge update).
inline bool metropolis_accept(double dU, double T, double u) {
  if (dU < 0) return true;
  if (!(T > 0)) return false;
  const double x = dU / T;
  if (u * (1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6)))) >= 1.0 + 1e-12) return false;
  return u < std::exp(-x);
}

/// Gibbs probability of label 0 from dU = U(0) - U(1) (thesis 8.5.1, docs/thesis-notes.md erratum 2:
/// P(0) / (P(0) + P(1)) = 1 / (1 + exp(dU / T))). T > 0.
inline double gibbs_p0(double dU, double T) {
  const double x = dU / T;
  return x > 700 ? 0.0 : 1.0 / (1.0 + std::exp(x));  // exp overflows past ~709
}

}  // namespace mrfmesh::sample
