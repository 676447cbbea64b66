#pragma once
// The local smooth-surface model shared by the noise estimate and the impulse test: a cubic
// height field h(x, y) (10 coefficients) fitted by least squares to a vertex's closed two-ring,
// in the frame of the area-weighted normal of the vertex's faces. Internal to src/.

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"
#include "util/bisect.h"

namespace mrfmesh::local_fit {

inline constexpr int kParams = 10;      ///< coefficients of the cubic height field
inline constexpr int kMinPoints = 14;   ///< points for a fit with at least 4 residual degrees of freedom

struct PatchFit {
  bool ok = false;            ///< enough points, a frame, full rank
  double rms = 0;             ///< sqrt(RSS / dof) over the fitted points
  int dof = 0;                ///< fitted points - kParams
  Vec3 normal = Vec3::Zero(); ///< the frame's normal
  double height = 0;          ///< the fit's height at the vertex (x = y = 0) above the vertex, along `normal`
  double height_scale = 0;    ///< sqrt(1 + e^T (M^T M)^-1 e), e the constant term: sd of the vertex's residual / sigma
};

/// The quantile of sqrt(chi2_nu / nu) at the standard normal quantile z, by the
/// Wilson-Hilferty cube-root approximation (within 1% for nu >= 4; 0 where it would be
/// negative): the ratio of a patch's residual RMS to sigma for pure noise, at that level.
inline double chi_ratio_quantile(int nu, double z) {
  const double a = 2.0 / (9.0 * nu);
  const double c = 1.0 - a + z * std::sqrt(a);
  return std::sqrt(std::max(c, 0.0) * c * c);
}

/// z with P(N(0, 1) < z) = p, p in (0, 1): bisection on erfc to the last bit.
inline double normal_quantile(double p) {
  return util::bisect(-40, 40, [p](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)) < p; });
}

/// The closed two-ring of v (v, its neighbours and theirs), sorted by vertex, into `ring`.
void closed_two_ring(const Topology& t, int v, std::vector<int>& ring);

/// \brief Fits the cubic height field to the two-ring of v in X (#V by 3), with every
/// offset from v multiplied by `scale` (1 / mean edge length: the fit is on the mesh scaled to
/// l = 1 without copying it); F: the faces t was built from. `leave_out`: the vertex itself is
/// not a fitted point (then `height` predicts it from its neighbours). `ring` is scratch.
PatchFit fit_two_ring(const Topology& t, const Positions& X, const Triangles& F, int v, double scale, bool leave_out,
                      std::vector<int>& ring);

/// \brief How much better a crease explains v's closed two-ring in X than the smooth surface
/// does: the fall of the residual sum of squares (in squared units of X times `scale`) when
/// the term |d . a| joins the cubic height field, d a point's offset from v and a the unit
/// direction across the line through v along `along` in the fit's plane (a crease along
/// that line adds a kink of the height there). The frame is fit_two_ring's. Under pure
/// noise of sigma on a smooth surface it is sigma^2 chi^2_1 (the term is one more parameter);
/// across a crease it grows with the crease's angle. nullopt when there is no fit.
std::optional<double> crease_gain(const Topology& t, const Positions& X, const Triangles& F, int v, double scale,
                                  const Vec3& along, std::vector<int>& ring);

}  // namespace mrfmesh::local_fit
