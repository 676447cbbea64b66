// Gaussian noise in units of the mean edge length (thesis 7.1, Fig. 7.1).
#include "mrfmesh/noise.h"

#include <cmath>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "sample/random.h"

namespace mrfmesh {

Positions add_gaussian_noise(const Mesh& mesh, double sigma, std::uint64_t seed, NoiseDirection direction) {
  if (!std::isfinite(sigma) || sigma < 0) throw UsageError("noise sigma must be a finite number >= 0");
  const double scale = sigma * mean_edge_length(mesh);
  const RandomStream rng(seed, Purpose::Noise);
  Positions V = mesh.V;
  const Positions N = direction == NoiseDirection::Normal ? vertex_normals(mesh.V, mesh.F) : Positions();
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const auto z = rng.normals(0, static_cast<std::uint64_t>(v));
    if (direction == NoiseDirection::Isotropic)
      V.row(v) += scale * Eigen::RowVector3d(z[0], z[1], z[2]);
    else
      V.row(v) += scale * z[0] * N.row(v);
  }
  return V;
}

}  // namespace mrfmesh
