#pragma once
// The edge process's angles: an atan2 for s >= 0 that is correctly rounded to within 3 ulp
// and a few times cheaper than libm's, and the arguments (|a x b|, a . b) of the angle
// between two vectors, computed apart so that a batch of them can be evaluated first.
// Private: the public geometry (angle_between) stays on libm; dihedral_angles() uses these.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mrfmesh/geometry.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh {

namespace detail {
/// Bases of atan2_nonneg as hi + lo (the exact value rounded, then the rest rounded; computed
/// with 60 decimal digits), a = j/8 for j = 0..8: rows 0-8 atan(a), 9-17 pi/2 - atan(a),
/// 18-26 pi - atan(a), 27-35 pi/2 + atan(a).
inline constexpr double kAtan2Base[36][2] = {
    {0.0, 0.0},
    {0.12435499454676144, -3.1253241424539383e-18},
    {0.24497866312686414, 1.0698755618734451e-17},
    {0.35877067027057225, -2.4623815582638635e-17},
    {0.4636476090008061, 2.2698777452961687e-17},
    {0.5585993153435624, -5.4556305485916264e-18},
    {0.6435011087932844, 1.5834785051444286e-17},
    {0.7188299996216245, -2.1478388444456983e-17},
    {0.7853981633974483, 3.061616997868383e-17},
    {1.5707963267948966, 6.123233995736766e-17},
    {1.446441332248135, 9.211323971545052e-17},
    {1.3258176636680326, -8.824429373951136e-17},
    {1.2120256565243244, 3.034500430874847e-17},
    {1.1071487177940904, 9.40447137356638e-17},
    {1.0121970114513341, 6.668797050595929e-17},
    {0.9272952180016122, 4.5397554905923374e-17},
    {0.8519663271732721, -2.831157406069101e-17},
    {0.7853981633974483, 3.061616997868383e-17},
    {3.141592653589793, 1.2246467991473532e-16},
    {3.017237659043032, -6.869902525221314e-17},
    {2.896613990462929, 1.950326511428876e-16},
    {2.782821983319221, 9.157734426611613e-17},
    {2.677945044588987, 1.5527705369303147e-16},
    {2.5829933382462307, 1.2792031046332694e-16},
    {2.498091544796509, -4.392407599224622e-18},
    {2.4227626539681686, 1.439430683591923e-16},
    {2.356194490192345, 9.184850993605148e-17},
    {1.5707963267948966, 6.123233995736766e-17},
    {1.695151321341658, 3.0351440199284805e-17},
    {1.8157749899217608, -1.133563127078463e-17},
    {1.9295669970654687, 9.211967560598685e-17},
    {2.0344439357957027, 2.841996617907152e-17},
    {2.129395642138459, 5.577670940877603e-17},
    {2.214297435588181, 1.880894274713276e-16},
    {2.289626326416521, 3.975395151291068e-17},
    {2.356194490192345, 9.184850993605148e-17},
};
}  // namespace detail

/// atan2(s, c) in [0, pi] for s >= 0 (a norm and a dot product), within 3 ulp of libm's
/// (tests/test_topology.cpp) and a few times cheaper than glibc's, whose atan2 was the largest
/// single cost of the edge process's geometry (bench/README.md, profile). t = min(s, |c|) /
/// max(s, |c|) in [0, 1], a = t rounded to a multiple of 1/8, atan t = atan a + atan x with
/// x = (t - a) / (1 + a t), |x| <= 1/16 (t - a is exact), and atan x by its Taylor series to
/// x^13 (the first term left out, x^15 / 15, is below 2^-56 x); whether s > |c| and the sign
/// of c pick the base (pi/2 - ..., pi - ..., pi/2 + ...) and the sign of atan x. Zero,
/// infinite and NaN arguments go to std::atan2 for its conventions (atan2(0, -0) = pi).
inline double atan2_nonneg(double s, double c) {
  // Without branches on the data (max/min, a sign bit): the quadrant of a support angle is
  // random, and mispredicted branches cost more than the rest of the function.
  const double ac = std::fabs(c);
  const bool swap = s > ac;
  const double hi = std::max(s, ac), lo = std::min(s, ac);
  if (!(hi > 0 && hi <= std::numeric_limits<double>::max()) || std::isnan(c)) return std::atan2(s, c);
  const double t = lo / hi;
  const int j = static_cast<int>(t * 8.0 + 0.5);  // 0..8
  const double a = 0.125 * j;
  const double x = (t - a) / (1.0 + a * t);
  // atan x = x + x z q(z), z = x^2, q by Estrin's scheme (three levels instead of Horner's
  // six: the angles are latency-bound, bench/README.md).
  const double z = x * x, z2 = z * z;
  const double q = (-1.0 / 3 + z * (1.0 / 5)) + z2 * ((-1.0 / 7 + z * (1.0 / 9)) + z2 * (-1.0 / 11 + z * (1.0 / 13)));
  const double atan_x = x + x * z * q;
  const bool negative = std::signbit(c);
  const double* base = detail::kAtan2Base[j + 9 * (swap + 2 * negative)];
  const std::uint64_t flip = static_cast<std::uint64_t>(swap != negative) << 63;  // minus atan x
  return base[0] + (std::bit_cast<double>(std::bit_cast<std::uint64_t>(atan_x) ^ flip) + base[1]);
}

/// The two arguments (s, c) = (|a x b|, a . b) of the angle between a and b, atan2_nonneg(s, c).
/// Separate so that the edge process can compute a batch of them, then the batch's angles
/// (bench/README.md, profile).
struct AngleArgs {
  double s, c;
};
inline AngleArgs angle_args(const Vec3& a, const Vec3& b) { return {a.cross(b).norm(), a.dot(b)}; }

/// Dihedral angle of the 4-clique of thesis Fig. 6.3: edge (v2, v3) between faces
/// (v1, v2, v3) and (v2, v4, v3); phi = angle between n123 and n243, in [0, pi].
/// The one place this equation lives: the samplers call it too (the edge process through
/// the atan2 arguments, for its batches; dihedral_angles() through dihedral_angle, so the
/// two agree bit for bit).
inline AngleArgs dihedral_angle_args(const Vec3& v1, const Vec3& v2, const Vec3& v3, const Vec3& v4) {
  return angle_args(triangle_area_normal(v1, v2, v3), triangle_area_normal(v2, v4, v3));
}
inline double dihedral_angle(const Vec3& v1, const Vec3& v2, const Vec3& v3, const Vec3& v4) {
  const AngleArgs x = dihedral_angle_args(v1, v2, v3, v4);
  return atan2_nonneg(x.s, x.c);
}

}  // namespace mrfmesh
