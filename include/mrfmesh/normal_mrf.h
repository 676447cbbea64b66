#pragma once
// The default denoiser: the coupled model of thesis ch. 10 (quadratic prior weighted by an
// edge process) solved on the dual graph, with the face normals as MRF sites, as thesis 5.2
// suggests ("smoothing the normals of the faces and using those to reconstruct a smooth
// surface"), followed by a vertex update that fits the mesh to the smoothed normals.
//
// Normal field energy, for unit face normals n_f, input normals m_f and edge labels eps_e:
//   U_N = lambda sum_f (a_f / mean a) |n_f - m_f|^2 + sum_e eps_e |n_f - n_g|^2
// (the quadratic prior f2 of 6.4.1 with the data term of 6.5 moved to the normals), with
// eps_e = h(phi_e) the cut-off labels of thesis 8.3 on the current normals, and phi_0 set
// from the data (a multiple of the median dihedral angle: the noise level). Three
// refinements, each with its option below and its measurement in docs/defaults.md: labels
// read angles averaged along feature lines, faces cut off on all sides are joined to a
// neighbour (in the first round turned back first if the unfold of folded data normals had
// turned them over), and the flattening of curved parts by the smoothing is added back
// (twicing).

#include <limits>
#include <optional>
#include <vector>

#include "mrfmesh/geometry.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

/// Parameters of smooth_normal_mrf. Defaults: chosen on the noisy cube and fandisk with a
/// different noise seed than the benchmark's and checked on other seeds (bench/README.md).
struct NormalMrfOptions {
  int rounds = 10;              ///< outer rounds: normals from the current mesh, smoothed, vertices fitted
  int label_updates = 5;        ///< edge-label updates per round
  int normal_iterations = 5;    ///< Jacobi sweeps of the normal field per label update
  int vertex_iterations = 6;    ///< vertex-update sweeps per round (docs/defaults.md)
  double lambda = 0.1;          ///< weight of the data term on the normals
  double alpha = 0.0;           ///< weight of the likelihood alpha |v0 - v|^2 (6.5) in the vertex fit
  double s = 4;                 ///< steepness of the cut-off h(phi) = 1/(1+(phi/phi_0)^s) (8.3)
  double threshold_factor = 2.5;  ///< phi_0 = max(min_phi0, factor * median dihedral angle)
  double min_phi0 = 8.0 * kDeg;  ///< radians: floor of phi_0 (docs/defaults.md; 7 invents ridges on the sigma 0.3 sphere)
  /// Adaptive labels read each edge's angle averaged along its feature line: with the edges
  /// that continue it straight on at either end (thesis 8.4: ridges are continuous lines).
  /// Noise is independent from edge to edge, a ridge is not, so the average keeps ridges and
  /// damps noise. Applies to the adaptive threshold only; a fixed phi0 reads each edge alone.
  bool line_support = true;
  /// Radians: an edge continues another at a shared vertex when the two make at least this
  /// angle there (pi = exactly straight).
  double line_straightness = 160.0 * kDeg;
  /// A face whose three edges are all labelled ridges keeps only its own, noisy, normal; it
  /// is joined to the neighbour nearest in normal instead (adaptive labels only).
  bool connect_isolated_faces = true;
  /// In the first round, a face that the unfold of folded data normals turned over and that
  /// then comes out isolated is turned back before it is joined: an unfolded face should
  /// agree with the neighbours it was turned towards. The unfold's reference (the sum of the
  /// three neighbours' normals) fails where they lie on different planes: of the faces it
  /// turns on the noisy cube, fandisk and sphere at sigma 0.2-0.3, 28-44% were not folded
  /// (docs/defaults.md). Needs connect_isolated_faces.
  bool undo_isolated_unfolds = true;
  /// Smoothing the normals flattens curved parts (on fandisk, sigma 0.1, vertices in curved
  /// regions ended 0.03 l on the concave side on average). After each round's smoothing the
  /// residual (data - smoothed normals) is smoothed again with the same labels and added
  /// back ("twicing"), on the faces where it stands out from the noise: gain
  /// bias_gain max(0, 1 - (bias_gate * median |r| / |r_f|)^2), times the smallest label of the face's
  /// edges (no correction next to ridges, where it would sharpen noise into false ridges).
  bool bias_correction = true;
  double bias_gate = 2.0;  ///< multiple of the median smoothed residual below which nothing is added back
  /// Scale of the residual added back: one smoothing S of the residual (I - S) m returns
  /// S (I - S) m, less than the (I - S) m the smoothing removed, so a gain above 1 stands for
  /// further twicing passes (docs/defaults.md: 1 -> 1.5 brought fandisk 0.1 from 0.0244-0.0262 l
  /// to 0.0219-0.0237 l).
  double bias_gain = 1.5;
  /// Radians: a fixed feature threshold (Fig. 11.8's sharpness control), used in the second
  /// half of the rounds after the first half denoised with the adaptive threshold. Its labels
  /// are the thesis's binary threshold labels (8.3: eps = 0 iff phi > phi_0): a soft cut-off
  /// lets a ridge just above a fixed phi_0 leak, lose angle and fall below it.
  std::optional<double> phi0;
  /// Mean edge lengths: no vertex ends further than this from its input position (checked
  /// after every vertex sweep). The default (denoise.h) sets a high quantile of the measured
  /// noise; infinity: no bound.
  double max_vertex_move = std::numeric_limits<double>::infinity();
  /// Mean edge lengths: stop after the first round whose RMS move along the normals
  /// (model/discrepancy.h) exceeds this. The default rejects such a result anyway; the move
  /// grows with the rounds, so it is rejected after the round that crosses the bound instead
  /// of after all of them. Infinity: run every round.
  double stop_above_move = std::numeric_limits<double>::infinity();
  std::vector<int> pinned;      ///< vertices that never move
  int threads = 0;              ///< 0 = all cores; the result does not depend on it
};

/// The data's evidence for the result's ridges, after the last round (docs/defaults.md, step
/// 3b): over the ridge vertices, how much a crease term along the ridge lowers the residual
/// sum of squares of a cubic fitted to the input's two-ring, in squared mean edge lengths.
struct RidgeCreases {
  long long vertices = 0;  ///< ridge vertices measured (0: no ridge, or the rounds stopped early)
  double mean_gain = 0;    ///< their mean gain
  double gain_error = 0;   ///< its standard error (the gains' standard deviation / sqrt(vertices))
};

struct NormalMrfResult {
  Positions V;                       ///< smoothed positions, same vertex order as the input
  std::vector<double> labels;        ///< edge labels eps_e in [0, 1] per topology edge (0 = ridge)
  std::vector<NormalMrfRound> trace;
  bool stopped_above_move = false;   ///< the rounds stopped at NormalMrfOptions::stop_above_move
  RidgeCreases ridge_creases;        ///< measured on the last round (none when the rounds stopped early)
};

/// \brief Feature-preserving denoising by the coupled MRF on face normals (see above).
/// Deterministic; throws UsageError for options outside their domain.
NormalMrfResult smooth_normal_mrf(const Mesh& mesh, const Topology& topology, const NormalMrfOptions& options);

}  // namespace mrfmesh
