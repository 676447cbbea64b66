#pragma once
// Clique potentials of the vertex process (thesis ch. 6). Each is a small pure function;
// the samplers and the full-energy evaluation both call these, so every equation lives once.

#include <algorithm>
#include <cmath>

#include "mrfmesh/geometry.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::model {

/// Smoothness potential f(e) of one interior edge from the unit normals n1 = n123, n2 = n243
/// of its two faces and its length |e| (thesis 6.3 and 6.4). Zero-area faces have zero
/// normals (geometry.h), which keeps every value finite.
inline double edge_potential(const PriorParams& p, const Vec3& n1, const Vec3& n2, double length) {
  switch (p.prior) {
    case Prior::Curvature:  // thesis 6.3, eq. 6.1: |phi_e| |e|
      return angle_between(n1, n2) * length;
    case Prior::Angle:  // thesis 6.4, f1 = |phi_e|
      return angle_between(n1, n2);
    case Prior::Quadratic:  // thesis 6.4.1, f2 = |n123 - n243|^2 [Szeliski and Tonnesen]
      return (n1 - n2).squaredNorm();
    case Prior::Sqrt:  // thesis 6.4.1, f3 = |n123 - n243| [Diebel et al.]
      return (n1 - n2).norm();
    case Prior::Thresholded:  // thesis 6.4.2, f4 = min(|phi_e|, phi_0) |e| (erratum 1: min, not max)
      return std::min(angle_between(n1, n2), p.phi0) * length;
  }
  return 0.0;
}

/// Whether the prior reads the edge length (then incident edges change with their lengths).
inline bool uses_length(Prior prior) { return prior == Prior::Curvature || prior == Prior::Thresholded; }

}  // namespace mrfmesh::model
