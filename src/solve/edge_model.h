#pragma once
// From the edge process's options (ridges.h) to what its potentials read (sample/edge_sweep.h):
// the one place the solver layer translates them, so the sample layer never sees the options.

#include "mrfmesh/ridges.h"
#include "sample/edge_sweep.h"

namespace mrfmesh::solve {

inline sample::EdgeModel edge_model(const EdgeOptions& o) {
  const bool h = o.formulation.sharpness == Sharpness::Quadratic || o.formulation.solver == EdgeSolver::Cutoff;
  return {o.formulation.sharpness, o.formulation.support, o.phi0, o.support_threshold(), o.beta, o.s, h};
}

}  // namespace mrfmesh::solve
