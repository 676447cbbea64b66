#pragma once
// Shared by the solvers: one message for each kind of bad request or bad mesh, and the
// frame of unit mean edge length.

#include <cmath>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"

namespace mrfmesh::solve {

/// Throws UsageError(what) unless ok: an option outside its domain.
inline void require(bool ok, const std::string& what) {
  if (!ok) throw UsageError(what);
}

/// The mean edge length l, the unit of every length option (docs/thesis-notes.md,
/// conventions); throws InputError when the mesh has no edge of positive, finite length.
inline double unit_length(const Topology& t, const Positions& V) {
  const double l = mean_edge_length(t, V);
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");
  return l;
}

/// V translated to its centroid and scaled by 1 / l, the frame the vertex process works in
/// (docs/thesis-notes.md, conventions): alpha, steps and temperatures mean the same on every
/// mesh, and coordinates far from the origin keep their precision.
inline Positions unit_frame(const Positions& V, double l) { return (V.rowwise() - V.colwise().mean()) / l; }

}  // namespace mrfmesh::solve
