#pragma once
// The default of `mrfmesh smooth`: one command, no parameters, for every kind of mesh.
//
// 1. Measure the noise sigma from what a smooth surface cannot explain (noise_estimate.h).
//    No measurable noise (sigma = 0): the mesh is returned as it is.
// 2. Solve the piecewise-flat model: the coupled MRF on the face normals with its edge
//    process (normal_mrf.h), the best model for CAD parts with sharp features. No vertex
//    leaves the ball of 4.03 sigma around its input (the 0.999 quantile of 3-D noise).
// 3. Accept it only if it explains the data: its RMS move along the normals must not exceed
//    the noise (Morozov's discrepancy principle, model/discrepancy.h). A piecewise-flat result
//    of a curved surface has to move further than the noise to flatten it: on the 27 cases of
//    the development set every harmful normal-field result moved 1.04-2.88 sigma, every good
//    one 0.84-0.97 sigma (docs/defaults.md). The rounds stop once the bound is crossed.
//    3a. And only if its ridges are creases, which are curves: the share of its ridge
//    vertices inside a ridge curve is not below one half by more than two binomial standard
//    deviations (model/ridge_curves.h). A field that facets a smooth surface of long thin
//    triangles labels a web of ridges instead, and can stay within the noise while doing so
//    (the blade of the development set).
//    3b. And only if the data show its ridges as creases: at each ridge vertex a crease term
//    along the ridge, added to the cubic fit of the input's two-ring, must pay for itself
//    (lower the residual by 2 sigma^2 on average, Akaike's criterion), not by less by more
//    than two standard errors (model/ridge_curves.h). On a smooth surface at high noise a
//    field can flatten facets joined by ridge curves within the noise (the mushroom, the
//    refined elephant at 0.3); there the crease terms explain no more than noise.
// 4. Otherwise the surface is smooth rather than piecewise flat: Taubin's low-pass, its
//    neighbour weights, pass band and iterations chosen by SURE with the measured noise
//    (low_pass.h), no iterate moving further than the noise (docs/defaults.md).
// Steps 2 and 4 run on the mesh in breadth-first vertex order when the file's order is
// scattered (src/solve/ordered.h); results come back in the caller's numbering.

#include <vector>

#include "mrfmesh/low_pass.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/noise_estimate.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

enum class DenoiseModel { Unchanged, NormalField, LowPass };

/// What the default made of the normal field (steps 2-3).
enum class NormalFieldVerdict {
  NotRun,          ///< the normal field did not run (no measurable noise)
  Accepted,        ///< the model
  MovedTooFar,     ///< its move along the normals exceeds the noise (step 3)
  RidgesNotCurves,  ///< within the noise, but its ridges do not form curves (step 3a)
  RidgesNotCreases  ///< within the noise, but the data do not show its ridges as creases (step 3b)
};

struct DenoiseOptions {
  NormalMrfOptions normal_field{};  ///< the piecewise-flat model (its pinned and threads are overridden)
  LowPassOptions low_pass{};        ///< the smooth model (its sigma, pinned and threads are overridden)
  /// A normal-field result is accepted when its RMS move along the normals is at most this
  /// multiple of the estimated noise. 1: the discrepancy principle.
  double max_discrepancy = 1.0;
  /// Step 0: vertices that stand out from the surface their two-ring describes by more than
  /// the noise explains (impulsive noise, scanner outliers) are moved onto that surface before
  /// both models (src/mesh/outliers.h, docs/defaults.md). false: the models see them as they are.
  bool replace_outliers = true;
  std::vector<int> pinned;          ///< vertices that never move
  int threads = 0;                  ///< 0 = all cores; the result does not depend on it
};

struct DenoiseResult {
  Positions V;                      ///< #V by 3 smoothed positions, same vertex order
  std::vector<double> labels;       ///< per topology edge, 0 = ridge; the normal field's when it is the model, else all 1
  DenoiseModel model = DenoiseModel::Unchanged;
  NoiseEstimate noise;              ///< the measured noise (mean edge lengths)
  int outliers = 0;                 ///< vertices step 0 moved onto their two-ring's surface
  double normal_field_move = 0;     ///< the normal-field result's RMS move along the normals / sigma (0 if not run)
  NormalFieldVerdict normal_field_verdict = NormalFieldVerdict::NotRun;
  NormalMrfResult normal_field;     ///< the normal-field run: its trace (positions and labels moved to V, labels)
  LowPassResult low_pass;           ///< the low-pass run (iterations 0 when not run; positions moved to V)
};

/// \brief The default denoiser (above). Deterministic; throws UsageError for options outside
/// their domain, InputError for a mesh without an edge of positive length.
DenoiseResult denoise(const Mesh& mesh, const Topology& topology, const DenoiseOptions& options = {});

/// \brief denoise for a caller that hands its mesh's topology over and lends the mesh: the
/// same result bit for bit, in less memory on a mesh in scattered vertex order. The models run
/// on the mesh in breadth-first order (as denoise's do); denoise keeps a copy of the mesh and
/// its topology in that order beside the caller's (177 bytes per vertex more on bunny00),
/// this frees `topology` first and reorders `mesh` in its place. On return `mesh` is as it came
/// in (its rows put back, bit for bit) and `topology` is empty; when it throws, `mesh` may be
/// left in the other order (a caller that goes on after an error keeps its own copy).
/// `topology` must be build_topology(mesh.F, #V).
DenoiseResult denoise_consuming(Mesh& mesh, Topology&& topology, const DenoiseOptions& options = {});

/// The default ridge detector (`mrfmesh ridges` without --method, `mrfmesh.ridges(V, F)`).
struct DefaultRidges {
  std::vector<double> labels;  ///< per topology edge: 0 = ridge, 1 = not
  double phi0 = 0;             ///< radians: the normal field's final feature threshold (0 when it was not the model)
  DenoiseResult denoised;      ///< the default denoiser's run the ridges come from
};

/// \brief The ridges of the default denoiser's result: the edges its normal field labels
/// ridges (label < 0.5) along which the denoised surface bends by more than the field's
/// final feature threshold phi0. The labels come from the smoothed normals, the bend from the
/// fitted vertices; asking for both drops ridges the vertex fit flattened (fandisk 0.2
/// against the clean edges above 30 deg: precision 0.80 -> 0.83, recall 0.985 -> 0.982;
/// bench/README.md, "The default ridge detector"). When the denoiser chose the smooth model
/// or left the mesh unchanged, no edge is a ridge: the surface is smooth (issue 13).
DefaultRidges detect_default_ridges(const Mesh& mesh, const Topology& topology, const DenoiseOptions& options = {});

/// The model's name as the CLI prints it: "unchanged", "normal-field", "low-pass".
const char* model_name(DenoiseModel model);

}  // namespace mrfmesh
