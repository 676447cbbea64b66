#pragma once
// The low-pass (low_pass.h) on a mesh its caller has already put in breadth-first order:
// the default (denoise.cpp) reorders once for both of its models. Internal to src/.

#include "mesh/reorder.h"
#include "mrfmesh/low_pass.h"

namespace mrfmesh::solve {

/// Throws UsageError for options outside their domain (what low_pass checks first).
void validate_low_pass(const LowPassOptions& options, int num_vertices);

/// \brief The filter bank of low_pass on `ordered`, the caller's `mesh` in breadth-first
/// order (its pins renumbered there), with options validated and options.sigma > 0 (the
/// caller's pins in options.pinned). Returns the result in the caller's numbering, pinned
/// vertices exactly as in `mesh`, `mesh.V` bit for bit when no iterate was taken.
LowPassResult low_pass_reordered(const Mesh& mesh, const reorder::Reordered& ordered, const LowPassOptions& options);

}  // namespace mrfmesh::solve
