#pragma once
// The ridges of a normal-field result (normal_mrf.h), whether they form curves and whether
// the data show them as creases: the rules by which the default accepts the piecewise-flat
// model only where its ridges are creases (denoise.h, step 3; docs/defaults.md, steps 3a
// and 3b).

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/ownership.h"
#include "model/edge_potentials.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"
#include "util/exact_sum.h"

namespace mrfmesh::model {

/// Whether an edge is a ridge of a normal-field result: labelled a ridge (thesis 9: label
/// < 0.5) and the fitted surface bends there by more than the field's final feature
/// threshold phi0 (radians). The labels come from the smoothed normals, the bend from the
/// fitted vertices (detect_default_ridges).
inline bool is_result_ridge(double label, double bend, double phi0) { return is_detected(label) && bend > phi0; }

/// The vertices on a part's result ridges, among those `owned` reports: `ridge` have at least
/// one ridge edge, `curve` exactly two (a point inside a ridge curve).
struct RidgeVertexCounts {
  long long ridge = 0, curve = 0;
  void add(const RidgeVertexCounts& o) {
    ridge += o.ridge;
    curve += o.curve;
  }
};

/// RidgeVertexCounts of positions V with edge labels `labels` (t's edges) and threshold phi0.
/// Every edge of an owned vertex must be in t (a block's halo holds them). Only labelled edges
/// are measured: the cost is their number, a few percent of the edges.
RidgeVertexCounts ridge_vertex_counts(const Topology& t, const Positions& V, const std::vector<double>& labels, double phi0,
                                      const Ownership& owned);

/// Whether the ridges form curves. Creases are curves, and the edge process itself favours a
/// ridge edge that continues another (thesis 8.4, the support term): most ridge vertices of
/// a crease network lie inside a ridge curve (exactly two ridge edges). A field that labels
/// noise or curvature ridges makes a web whose vertices branch: on the open, curved blade of
/// the development set 31-35% of the ridge vertices lie inside a curve (51-59% have three
/// ridge edges or more), on its CAD parts 77-95%. The ridges fail only when the share inside
/// a curve is below one half by more than two binomial standard deviations (sqrt(n) / 2 of
/// n ridge vertices): a few short fragments are no evidence of a web (8 ridge vertices, 2
/// inside a curve, on a locally refined cylinder of 8285 vertices whose field is right).
inline bool ridges_form_curves(const RidgeVertexCounts& c) {
  const double n = static_cast<double>(c.ridge);
  return 2.0 * static_cast<double>(c.curve) >= n - 2.0 * std::sqrt(n);
}

/// The data's evidence for a part's result ridges: at every owned ridge vertex, the gain of
/// a crease term along its ridge in the fit of the data's two-ring (local_fit::crease_gain),
/// summed exactly (and its square, for the standard error), in squared mean edge lengths.
struct RidgeCreaseSums {
  long long vertices = 0;  ///< ridge vertices with a fit
  util::ExactSum gain, square;
  void add(const RidgeCreaseSums& o) {
    vertices += o.vertices;
    gain.add(o.gain);
    square.add(o.square);
  }
};

/// RidgeCreaseSums of the result V (edge labels `labels`, threshold phi0) against the data
/// positions `data` (the faces F, t's), the mesh scaled by `scale` (1 / mean edge length).
/// A ridge vertex's line is the mean direction of its ridge edges in V. Every vertex within
/// two rings of an owned one must be in t with all its edges.
RidgeCreaseSums ridge_crease_sums(const Topology& t, const Triangles& F, const Positions& data, const Positions& V,
                                  const std::vector<double>& labels, double phi0, const Ownership& owned, double scale);

/// Whether the data support the ridges as creases (docs/defaults.md, step 3b). A crease term
/// at a ridge vertex is one more parameter of its fit; it pays when it lowers the residual
/// sum of squares by more than 2 sigma^2 (Akaike's criterion, Mallows' C_p: the same trade as
/// SURE's 2 sigma^2 tr S in the low-pass), and noise alone lowers it by sigma^2 on average.
/// The ridges fail when their mean gain is below 2 sigma^2 by more than two standard errors.
/// The standard error is the gains' own (`error`), but at least what noise gives a crease
/// that pays exactly 2 sigma^2: its gain is sigma^2 times a noncentral chi^2_1 of
/// noncentrality 1, whose variance is 6, so sqrt(6) sigma^2 / sqrt(n). A few ridge vertices
/// are then no evidence either way (a field of 3 or 4 ridge vertices on a locally refined
/// cylinder, whose gains happened to agree, is right); no ridges: nothing to test. `mean`
/// and `error` in squared mean edge lengths, sigma in mean edge lengths.
inline bool ridges_are_creases(long long vertices, double mean, double error, double sigma) {
  if (vertices == 0) return true;
  const double s2 = sigma * sigma;
  const double se = std::max(error, std::sqrt(6.0) * s2 / std::sqrt(static_cast<double>(vertices)));
  return mean >= 2.0 * s2 - 2.0 * se;
}

}  // namespace mrfmesh::model
