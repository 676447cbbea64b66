#pragma once
// Taubin's lambda|mu low-pass filter (G. Taubin, "A signal processing approach to fair
// surface design", SIGGRAPH 1995) on the uniform (umbrella) Laplacian, with the number of
// iterations chosen from the data by generalised cross-validation (Craven & Wahba 1979):
// GCV(k) = n |X_k - X_0|^2 / (n - tr S_k)^2, S_k the filter after k iterations, tr S_k
// estimated with one Rademacher probe b (Hutchinson: b . S_k b). No noise level is needed,
// and GCV weighs what the filter removes against how many degrees of freedom it leaves.
//
// The default (denoise.h) uses it for surfaces that the piecewise-flat normal field cannot
// explain within the noise (organic, coarse curved meshes). Uniform weights also even out the
// tangential noise, which on meshes of long thin triangles decides their normals.

#include <limits>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

struct LowPassOptions {
  double lambda = 0.25;      ///< smoothing step (0, 1); mu follows from the pass band
  /// Pass bands k_pb = 1/lambda + 1/mu tried (a bank of filters stepped together); the one
  /// whose best iterate has the lowest GCV is kept: GCV chooses the filter as well as its
  /// iterations. 0.1 is Taubin's usual value; smaller ones smooth more per iteration.
  std::vector<double> pass_bands{0.1, 0.05, 0.02};
  int max_iterations = 300;  ///< lambda|mu pairs at most
  int patience = 5;          ///< stop after this many iterations without a lower GCV
  /// Stop before the RMS move along the normals (model/discrepancy.h) exceeds this, in mean
  /// edge lengths: the estimated noise in the default. Infinity: GCV alone decides.
  double max_normal_move = std::numeric_limits<double>::infinity();
  std::vector<int> pinned;   ///< vertices that never move
  int threads = 0;           ///< 0 = all cores; the result does not depend on it
};

struct LowPassResult {
  Positions V;               ///< #V by 3, the iterate of lowest GCV (the input if none)
  int iterations = 0;        ///< lambda|mu pairs of that iterate
  double gcv = 0;            ///< its GCV score (mesh scaled to mean edge length 1)
  double pass_band = 0;      ///< the pass band of the kept filter
  double normal_move = 0;    ///< its RMS move along the normals, in mean edge lengths
  bool capped = false;       ///< the move bound stopped the kept filter's iterations
};

/// \brief Taubin low-pass with GCV-chosen iterations (above). Deterministic; throws
/// UsageError for options outside their domain, InputError for a mesh without edge length.
LowPassResult low_pass_gcv(const Mesh& mesh, const Topology& topology, const LowPassOptions& options);

}  // namespace mrfmesh
