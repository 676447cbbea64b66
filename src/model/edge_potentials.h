#pragma once
// Clique potentials and labeling functions of the edge process (thesis ch. 8), as small pure
// functions. The samplers, the deterministic labelings and the full-energy evaluation all
// call these, so every equation lives once. Angles in radians; labels 0 = ridge.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesh/fast_angle.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::model {

/// Cut-off function h(phi) = 1 / (1 + (phi/phi_0)^s) (thesis 8.3, Fig. 8.2): 1 on flat edges,
/// 0.5 at phi_0, towards 0 for sharper edges; slope -s/(4 phi_0) at phi_0 (erratum 3).
inline double cutoff_h(double phi, double phi0, double s) { return 1.0 / (1.0 + std::pow(phi / phi0, s)); }

/// Cut-off of the deterministic labeling with support, g(x) = atan(gamma x)/pi + 1/2
/// (thesis 8.6, Fig. 8.7): increasing, in (0, 1), g(0) = 0.5, slope gamma/pi at 0.
inline double support_g(double x, double gamma) { return std::atan(gamma * x) / std::numbers::pi + 0.5; }

/// Linear sharpness potential (phi_0 - phi_e)(1 - eps) (thesis 8.3, U_E1): inserting a ridge
/// pays off exactly when the edge is sharper than phi_0.
inline double sharpness_linear(double phi, double phi0, double eps) { return (phi0 - phi) * (1.0 - eps); }

/// Quadratic sharpness potential (eps - h(phi_e))^2 (thesis 8.3, second U_E1): the cut-off
/// labeling with room for randomness. `h` = cutoff_h(phi_e, ...), precomputed per edge.
inline double sharpness_quadratic(double h, double eps) { return (eps - h) * (eps - h); }

/// Linear support potential (theta - theta_0)(1 - eps1)(1 - eps2) (thesis 8.4.1, U_E2):
/// non-zero only between two ridge edges; negative (support) when they continue each other
/// within theta_0, positive (un-support) for sharper bends.
inline double support_linear(double theta, double theta0, double eps1, double eps2) {
  return (theta - theta0) * (1.0 - eps1) * (1.0 - eps2);
}

/// Difference support potential (eps1 - eps2)^2 max(0, theta_0 - theta) (thesis 8.4.1):
/// edges continuing each other within theta_0 should have the same label.
inline double support_difference(double theta, double theta0, double eps1, double eps2) {
  return (eps1 - eps2) * (eps1 - eps2) * std::max(0.0, theta0 - theta);
}

/// The linear potentials are affine in each label: U(eps_e = to) - U(eps_e = from) is
/// (from - to) times the gap U(0) - U(1) of eq. 8.1, whose parts are these (thesis 8.5, 8.6).
/// The sweeps evaluate a label change this way: one product per neighbour instead of two
/// potentials (bench/README.md, profile). Gap of the linear sharpness of one edge:
inline double sharpness_linear_gap(double phi, double phi0) { return phi0 - phi; }

/// Gap of one linear support 2-clique (unweighted) for the label of one edge, the other
/// edge's label `other` fixed.
inline double support_linear_gap(double theta, double theta0, double other) { return (theta - theta0) * (1.0 - other); }

/// Per-edge quantities of the sharpness potential.
struct EdgeSharpness {
  double phi;  ///< dihedral angle phi_e
  double h;    ///< cutoff_h(phi_e)
};

/// The sharpness potential of the formulation (thesis 8.3).
inline double sharpness(Sharpness kind, const EdgeSharpness& e, double phi0, double eps) {
  return kind == Sharpness::Linear ? sharpness_linear(e.phi, phi0, eps) : sharpness_quadratic(e.h, eps);
}

/// The support potential of the formulation, unweighted (thesis 8.4.1; beta multiplies it, 8.5).
inline double support(Support kind, double theta, double theta0, double eps1, double eps2) {
  switch (kind) {
    case Support::None:
      return 0.0;
    case Support::Linear:
      return support_linear(theta, theta0, eps1, eps2);
    case Support::Difference:
      return support_difference(theta, theta0, eps1, eps2);
  }
  return 0.0;
}

/// Support angle theta of two edges p-v and v-q sharing the vertex v (thesis 8.4, Fig. 8.4):
/// the angle between the directions a ridge line takes along them, v - p then q - v; 0 when q
/// continues straight on, pi when the line folds back. Symmetric in p and q. A zero-length
/// edge has no direction: it gets pi/2, the "relatively neutral" orthogonal case (8.4.1).
/// support_angle_args gives the two arguments (s, c) of its atan2_nonneg (geometry.h, angle_args),
/// for set_geometry's batches; a zero-length edge gives (1, 0), whose angle is pi/2 exactly.
inline AngleArgs support_angle_args(const Vec3& p, const Vec3& v, const Vec3& q) {
  const Vec3 in = v - p, out = q - v;
  if (in.squaredNorm() == 0 || out.squaredNorm() == 0) return {1.0, 0.0};
  return angle_args(in, out);
}

/// Label of the Threshold solver: 0 (ridge) when phi_e > phi_0 (thesis 8.3, first paragraph).
inline double threshold_label(double phi, double phi0) { return phi > phi0 ? 0.0 : 1.0; }

/// A label that moved by no more than this has not changed (sweep counts, convergence and
/// flicker tests): continuous labels are doubles, and a Jacobi step that reaches its fixed
/// point still moves them by rounding.
inline constexpr double kLabelTolerance = 1e-9;

/// Whether a label counts as a detected ridge edge (thesis 9: label < 0.5).
inline bool is_detected(double eps) { return eps < 0.5; }

/// Reflects x into [0, 1] (period 2 triangle wave): a Gaussian step followed by reflection is
/// a symmetric proposal on [0, 1], so plain Metropolis acceptance stays exact.
inline double reflect_unit(double x) {
  if (x >= 0.0 && x <= 1.0) return x;  // the common case, without the slow fmod
  x = std::fabs(x);
  // One reflection (x in (1, 2): 2 - x is exact) covers every step below one period;
  // fmod (exact too, so the same value) only for the rare longer ones.
  if (!(x < 2.0)) x = std::fmod(x, 2.0);
  return x > 1.0 ? 2.0 - x : x;
}

}  // namespace mrfmesh::model
