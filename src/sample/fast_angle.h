#pragma once
// Angle between two vectors without libm's atan2, for the angle weights of the proposal's
// vertex normal (thesis 6.7.1). A profile of the vertex sweep (bench/README.md) showed
// half of the time in glibc's correctly rounded atan2 (~60 ns a call); this is the Cephes
// atan rational approximation (relative error about 1e-16, a few ulp) after reducing
// atan2(s, c), s >= 0, to atan of a ratio in [0, 1]. The proposals now use the cheaper
// fast::atan2_nonneg of fast_math.h (2e-5 rad); this near-exact version is kept (and
// tested) for uses that need full precision. The energies keep angle_between() of geometry.h.
#include <cmath>
#include <numbers>

#include "mrfmesh/mesh.h"

namespace mrfmesh::sample {

/// atan(x) for |x| <= 0.66 (the rational P/Q of Cephes atan.c, double precision).
inline double atan_small(double x) {
  const double z = x * x;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                    1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                    4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  return x * (z * p / q) + x;
}

/// atan2(s, c) for s >= 0, in [0, pi]; 0 when s = c = 0. One ratio per call: the first-
/// quadrant angle a = atan(s / |c|) is atan(s/|c|), pi/2 - atan(|c|/s), or, between,
/// pi/4 + atan((s - |c|) / (s + |c|)) (Cephes' reduction, written on s and |c| directly).
inline double atan2_nonneg(double s, double c) {
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  const double ac = std::fabs(c);
  double a;
  if (ac == 0) a = s > 0 ? std::numbers::pi / 2 : 0.0;
  else if (s <= 0.66 * ac) a = atan_small(s / ac);
  else if (ac <= 0.66 * s) a = std::numbers::pi / 2 - (atan_small(ac / s) - kMoreBits);
  else a = std::numbers::pi / 4 + (atan_small((s - ac) / (s + ac)) + 0.5 * kMoreBits);
  return c < 0 ? std::numbers::pi - a : a;
}

/// Angle in [0, pi] between a and b (0 when either is zero), as angle_between() of geometry.h.
inline double fast_angle_between(const Vec3& a, const Vec3& b) { return atan2_nonneg(a.cross(b).norm(), a.dot(b)); }

}  // namespace mrfmesh::sample
