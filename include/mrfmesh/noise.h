#pragma once
// Synthetic measurement noise (thesis 7.1: Gaussian, sigma in mean edge lengths).

#include <cstdint>

#include "mrfmesh/mesh.h"

namespace mrfmesh {

enum class NoiseDirection {
  Isotropic,  ///< independent N(0, sigma^2) on each coordinate
  Normal,     ///< one N(0, sigma^2) displacement along the angle-weighted vertex normal
};

/// \brief Returns V plus Gaussian noise of standard deviation `sigma` times the mean edge
/// length of the mesh. The noise of vertex i depends only on (seed, i): same seed, same output.
/// Throws UsageError for a negative or non-finite sigma.
Positions add_gaussian_noise(const Mesh& mesh, double sigma, std::uint64_t seed,
                             NoiseDirection direction = NoiseDirection::Isotropic);

}  // namespace mrfmesh
