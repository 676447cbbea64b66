#pragma once
// Noise level of a mesh, measured as what a smooth surface cannot explain: the residuals of
// local quadric fits. The median dihedral angle (the old measure) is mostly shape on a coarse
// curved mesh; a quadric height field over a vertex's two rings absorbs the curvature, so its
// residuals are the noise (plus shape finer than the fit, and features where the two rings
// cross a crease). Scale-free: the result is in mean edge lengths.

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

struct NoiseEstimate {
  /// Standard deviation of the noise along the normal, in mean edge lengths: the tightest
  /// upper bound on it that the lower tail of the patch estimates gives. Shape only adds to a
  /// patch's residual, so the q-quantile of the s_v over the same quantile of
  /// sqrt(chi2_nu / nu) bounds the noise for every q; the bound is taken at each q from 1% to
  /// 10% (steps of 0.5%), each at the upper 97.7% confidence limit of its quantile (the order
  /// statistic 2 binomial standard deviations above q), and the lowest is sigma, at most
  /// `upper`. On noisy meshes it is close to `upper` (the 27 development inputs: 0.90-1.00 of
  /// it); on a coarse clean mesh, whose residuals are shape, it is far below (the clean
  /// elephant 0.52, ChineseDragon 0.57, cheese 0.26; docs/defaults.md, step 1).
  double sigma = 0;
  /// The bound at the 10% quantile itself (its point estimate, not its confidence limit):
  /// sigma's upper end, and the noise as the default measured it before 2026-12-25.
  double upper = 0;
  int fits = 0;       ///< fitted patches (vertices whose two rings held enough points)
  int dof = 0;        ///< median residual degrees of freedom of a fit (points - 10)
  bool too_small = false;  ///< sigma is 0 because the mesh holds too few disjoint patches (or none)
};

/// \brief Estimates the noise of mesh.V (#V by 3) on its connectivity t (built from mesh.F).
///
/// For every vertex with at least 14 points in its closed two-ring: a cubic height field
/// h(x, y) (10 coefficients) is fitted by least squares in the frame of the area-weighted
/// vertex normal, and s_v = sqrt(RSS / (k - 10)) is that patch's noise estimate. (A quadric
/// left 0.09 l of shape in the residuals of the clean, coarse elephant, the cubic 0.05 l; on
/// the noisy inputs both are within a few percent of each other.)
/// Patches that cross a feature or a detail finer than the fit only make s_v larger, so the
/// estimate is read from the lower tail of s_v (quantiles of 1% to 10%), each scaled by the
/// same quantile of sqrt(chi2_nu / nu) (Wilson-Hilferty) that an exact fit of pure noise would
/// give (NoiseEstimate::sigma): close to the noise on a noisy plane, 0 on a clean
/// piecewise-flat mesh. sigma = 0 when the mesh holds fewer than
/// 10 disjoint patches (#V < 10 x the median points per patch, about 200 vertices): too few to
/// tell noise from shape (the 8-vertex cube, the 16-vertex corner.off, the 90-vertex mpi.off). On meshes above 50 000 vertices every k-th vertex is fitted (at most
/// 50 000 patches): the quantile's standard error is then far below a percent. Deterministic, parallel over vertices.
NoiseEstimate estimate_noise(const Mesh& mesh, const Topology& t, int threads = 0);

}  // namespace mrfmesh
