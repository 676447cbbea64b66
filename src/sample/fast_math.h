#pragma once
// Cheap transcendental functions for the *proposals* of the vertex process only (thesis 6.7.1:
// the step distribution is a proposal, any symmetric-enough spread around the thesis's
// Gaussian serves). A profile of the sweep (bench/README.md, "Speed of the sweeps") showed
// glibc's correctly rounded log, sincos and atan2 at ~25% of a quadratic proposal. These are
// branch-free polynomials with errors far below anything a proposal can notice (stated per
// function); they are pure functions of their arguments, so results stay deterministic and
// independent of the thread count. No energy (delta, full evaluation) may use them.
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace mrfmesh::sample::fast {

/// Natural log for normal x > 0; absolute error below 1e-9. x = m 2^e with m in
/// [sqrt(1/2), sqrt(2)), then log m = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.172, by its
/// series to s^9 (the first term left out is 2 s^11 / 11 < 7e-10).
inline double log(double x) {
  // musl's reduction: offsetting the bits by 1 - sqrt(1/2) carries mantissas >= sqrt(2)
  // into the next exponent, so the rebuilt mantissa lands in [sqrt(1/2), sqrt(2)) without
  // a branch.
  constexpr std::uint64_t kOne = 0x3ff0000000000000ULL, kSqrtHalf = 0x3fe6a09e667f3bcdULL;
  const std::uint64_t ix = std::bit_cast<std::uint64_t>(x) + (kOne - kSqrtHalf);
  const std::int64_t e = static_cast<std::int64_t>(ix >> 52) - 0x3ff;
  const double m = std::bit_cast<double>((ix & 0x000fffffffffffffULL) + kSqrtHalf);
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  const double series = 1.0 + s2 * (1.0 / 3 + s2 * (1.0 / 5 + s2 * (1.0 / 7 + s2 * (1.0 / 9))));
  return 2.0 * s * series + static_cast<double>(e) * std::numbers::ln2;
}

/// cos and sin of 2 pi u for u in [0, 1]; absolute error below 2e-9. 4u is split into the
/// nearest quarter turn k and a rest b in [-pi/4, pi/4] (Taylor to b^9 / b^10), then the
/// result is rotated by k quarter turns with selects instead of branches.
inline void sincos_2pi(double u, double& c, double& s) {
  const double x = 4.0 * u;
  const int k = static_cast<int>(x + 0.5);
  const double b = (x - k) * (std::numbers::pi / 2);
  const double b2 = b * b;
  const double sb = b * (1.0 + b2 * (-1.0 / 6 + b2 * (1.0 / 120 + b2 * (-1.0 / 5040 + b2 * (1.0 / 362880)))));
  const double cb =
      1.0 + b2 * (-0.5 + b2 * (1.0 / 24 + b2 * (-1.0 / 720 + b2 * (1.0 / 40320 + b2 * (-1.0 / 3628800)))));
  const bool odd = k & 1;                      // a quarter turn: (c, s) -> (-s, c)
  const double sign = (k & 2) ? -1.0 : 1.0;    // a half turn: (c, s) -> (-c, -s)
  c = sign * (odd ? -sb : cb);
  s = sign * (odd ? cb : sb);
}

/// atan2(s, c) for s >= 0, in [0, pi]; absolute error below 2e-5 (Abramowitz and Stegun
/// 4.4.48 on the ratio min/max in [0, 1], then reflected into the right octant). For the
/// corner-angle weights of the proposal's vertex normal.
inline double atan2_nonneg_approx(double s, double c) {
  const double ac = std::fabs(c);
  const double hi = s > ac ? s : ac, lo = s > ac ? ac : s;  // not fmax: a libm call
  const double x = hi > 0 ? lo / hi : 0.0;
  const double z = x * x;
  double a = x * (0.9998660 + z * (-0.3302995 + z * (0.1801410 + z * (-0.0851330 + z * 0.0208351))));
  a = s > ac ? std::numbers::pi / 2 - a : a;
  return c < 0 ? std::numbers::pi - a : a;
}

}  // namespace mrfmesh::sample::fast
