#pragma once
// The two halves of estimate_noise (noise_estimate.h), for a mesh split into blocks: which
// vertices carry a patch fit, and the estimate from the fits. A block fits the sampled
// vertices it owns (local_fit::fit_two_ring on its own topology, which orders every two-ring
// as the whole mesh's does); the fits of all blocks give the estimate. Internal to src/.

#include <vector>

#include "mrfmesh/noise_estimate.h"

namespace mrfmesh {

/// Every stride-th vertex (0, stride, 2 stride, ...) is fitted: at most 50 000 patches.
int noise_sample_stride(int num_vertices);

/// The estimate from the fits of the sampled vertices, in their order: rms < 0 for a vertex
/// whose fit failed, dofs its residual degrees of freedom.
NoiseEstimate noise_from_samples(const std::vector<double>& rms, const std::vector<int>& dofs, int num_vertices);

}  // namespace mrfmesh
