#pragma once
// Taubin's lambda|mu low-pass filter (G. Taubin, "A signal processing approach to fair
// surface design", SIGGRAPH 1995) with its filter and its number of iterations chosen from
// the data by Stein's unbiased risk estimate (C. Stein 1981; SURE) of the move along the
// normals:
//   R(k) = |N^T (X_k - X_0)|^2 - n sigma^2 + 2 sigma^2 tr(N^T S_k N),
// S_k the filter after k iterations, N the unit vertex normals, sigma the noise. R(k)
// estimates the squared error of the surface along its normals without knowing the clean
// surface; tr S_k (the normals drop out of the trace: S_k acts on each coordinate alike) is
// estimated with three Rademacher probes (Hutchinson).
//
// The bank of filters: three Laplacians times two pass bands. The uniform umbrella
// (Taubin's) suits regular meshes; the scale-dependent umbrella (neighbours weighted by
// 1/|x_u - x_v|: Fujiwara 1995, Desbrun et al. SIGGRAPH 1999) does not drift along long
// thin triangles and fans, where the uniform one pulls vertices towards far neighbours and
// bends creases. The cotangent weights (Pinkall and Polthier 1993; Desbrun et al. 1999:
// the discrete mean-curvature normal) move a vertex along the surface's normal whatever the
// triangles' shapes, and fade across creases (the angle between the two ends' normals); their
// angles are measured on a pilot, the iterate the other filters' risk prefers (a noisy mesh's
// angles are noise). SURE compares all of them on the same scale
// and keeps the lowest, the uniform umbrella on a tie within the risk's standard error.
//
// The default (denoise.h) uses it for surfaces that the piecewise-flat normal field cannot
// explain within the noise (organic, coarse curved meshes, irregular CAD exports).

#include <limits>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

/// The neighbour weights of the umbrella Laplacian (L x)_v = sum_u w_vu x_u / sum_u w_vu - x_v.
enum class UmbrellaWeights {
  Uniform,          ///< w = 1 (Taubin 1995)
  InverseDistance,  ///< w = 1 / |x_u - x_v| of the input (scale-dependent umbrella)
  /// w = (cot a + cot b) / 2 of the two angles facing the edge, clamped at 0, times
  /// exp(-(theta / 60 deg)^2), theta the angle between the area-weighted normals of its two
  /// ends, on the pilot: the best iterate of the other weightings' chains (run after them;
  /// needs one of them)
  Cotangent,
};

struct LowPassOptions {
  /// Noise per axis in mean edge lengths of the input; 0: estimated (noise_estimate.h).
  double sigma = 0;
  double lambda = 0.5;  ///< smoothing step in (0, 1); mu follows from the pass band
  /// Pass bands k_pb = 1/lambda + 1/mu; 0.1 is Taubin's usual value, smaller ones smooth more
  /// per iteration. Every pass band is run with every weighting, one chain after another (a
  /// middle band, 0.05, changed nothing on the development set: docs/defaults.md, step 4).
  std::vector<double> pass_bands{0.1, 0.02};
  std::vector<UmbrellaWeights> weightings{UmbrellaWeights::Uniform, UmbrellaWeights::InverseDistance, UmbrellaWeights::Cotangent};
  int max_iterations = 300;  ///< lambda|mu pairs at most
  int patience = 5;          ///< a filter stops after this many iterations without a lower risk
  /// The most an iterate may move the surface: its RMS move along its own normals, in mean
  /// edge lengths (the discrepancy principle; the default sets the measured noise,
  /// NoiseEstimate::sigma). A first iterate beyond it is shortened to it, a later one is not
  /// taken. Infinity: no bound.
  double max_normal_move = std::numeric_limits<double>::infinity();
  std::vector<int> pinned;  ///< vertices that never move
  int threads = 0;          ///< 0 = all cores; the result does not depend on it
};

struct LowPassResult {
  Positions V;              ///< #V by 3, the iterate of lowest risk (the input if none)
  int iterations = 0;       ///< lambda|mu pairs of that iterate
  /// With iterations 1: the fraction t of the pair taken, X_0 + t (X_1 - X_0) (the relaxed
  /// first step: SURE's minimum along that segment; 1 = the whole pair)
  double first_step = 1;
  double risk = 0;          ///< its risk estimate R(k) / n (mesh scaled to mean edge length 1)
  double sigma = 0;         ///< the noise used, mean edge lengths
  double pass_band = 0;     ///< the pass band of the kept filter
  UmbrellaWeights weights = UmbrellaWeights::Uniform;  ///< the weighting of the kept filter
  double normal_move = 0;   ///< its RMS move along its own normals (model/discrepancy.h), mean edge lengths
};

/// \brief Taubin low-pass with the filter and its iterations chosen by SURE (above).
/// Deterministic; throws UsageError for options outside their domain, InputError for a mesh
/// without edge length. With no measurable noise the input comes back unchanged.
LowPassResult low_pass(const Mesh& mesh, const Topology& topology, const LowPassOptions& options = {});

/// "uniform", "inverse-distance" or "cotangent".
const char* weights_name(UmbrellaWeights weights);

}  // namespace mrfmesh
