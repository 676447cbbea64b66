#pragma once
// The default's two models (normal_mrf.h, low_pass.h) on a mesh already in breadth-first
// order (mesh/reorder.h): their steps gather neighbours, which in file order are scattered
// over the whole array (bunny00 0.2: the normal field's four rounds 0.46 s -> 0.2 s). The
// public functions reorder and call these; the default (denoise.cpp) reorders once for
// both. Results come back in the caller's numbering. Internal to src/.

#include "mesh/reorder.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/low_pass.h"
#include "mrfmesh/normal_mrf.h"

namespace mrfmesh::solve {

/// Throws UsageError for options outside their domain (what low_pass checks first).
void validate_low_pass(const LowPassOptions& options, int num_vertices);

/// \brief The filter bank of low_pass on `ordered`, the caller's `mesh` in breadth-first
/// order (its pins renumbered there), with options validated and options.sigma > 0 (the
/// caller's pins in options.pinned). Returns the result in the caller's numbering, pinned
/// vertices exactly as in `mesh`, `mesh.V` bit for bit when no iterate was taken.
LowPassResult low_pass_reordered(const Mesh& mesh, const reorder::Reordered& ordered, const LowPassOptions& options);

/// Throws UsageError for options outside their domain (what smooth_normal_mrf checks first).
void validate_normal_mrf(const NormalMrfOptions& options, int num_vertices);

/// \brief smooth_normal_mrf on `ordered`, with options validated (the caller's pins in
/// options.pinned). V and labels in the caller's numbering (labels per edge of the caller's
/// topology).
NormalMrfResult normal_mrf_reordered(const reorder::Reordered& ordered, const NormalMrfOptions& options);

/// The steps of denoise (denoise.h) that its out-of-core and MPI versions share (block/).
/// Throws UsageError for options outside their domain; returns the resolved thread count.
int validate_denoise(const DenoiseOptions& options, int num_vertices);
/// The default's normal-field options for the measured noise r.noise, validated.
NormalMrfOptions default_normal_field(const DenoiseOptions& options, const DenoiseResult& r, int threads, int num_vertices);
/// Takes r.normal_field as the result (model, V, labels) when its move is within the
/// discrepancy bound; records the move either way. False: rejected.
bool accept_normal_field(const DenoiseOptions& options, DenoiseResult& r);
/// The default's low-pass options for the measured noise r.noise, validated; frees the
/// rejected normal field's arrays (V and labels) before the bank runs.
LowPassOptions default_low_pass(const DenoiseOptions& options, DenoiseResult& r, int threads, int num_vertices);
/// Takes `low_pass` as r's result: its run, V, labels (num_edges, all 1) and model.
void take_low_pass(LowPassResult low_pass, long long num_edges, DenoiseResult& r);
/// The smooth model on the caller's mesh (ordered: its cache-friendly order): r's low-pass
/// run, V, labels (all 1) and model.
void finish_with_low_pass(const Mesh& mesh, const Topology& t, const reorder::Reordered& ordered,
                          const DenoiseOptions& options, int threads, DenoiseResult& r);

}  // namespace mrfmesh::solve
