// Noise estimate from local cubic fits (noise_estimate.h).
#include "mrfmesh/noise_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/local_fit.h"
#include "mesh/noise_samples.h"
#include "mrfmesh/geometry.h"
#include "util/threads.h"

namespace mrfmesh {

// Patch fits handed to a thread at a time: fits differ in cost (ring sizes, boundary), so the
// schedule is dynamic, in chunks large enough that taking one costs little.
constexpr int kFitsPerChunk = 256;

namespace {

constexpr double kQuantile = 0.10;   // the highest quantile of the patch estimates read (features only raise them)
// The patches overlap: a mesh of #V vertices holds #V / (points per patch) disjoint ones. With
// fewer than 10 the 10% quantile is not set by the data (it would be below the smallest of
// them), and every patch spans a large part of the mesh, so misfit of the shape reads as noise:
// the clean 16-vertex corner.off came out at 0.83 l, the clean 90-vertex mpi.off at 0.22 l
// (and was moved 0.12 l). Such a mesh is too small to tell noise from shape; no noise is
// reported and the default leaves it alone. (The thesis's 602-vertex cube holds 31.)
constexpr int kMinDisjointPatches = 10;
// The quantile is read from at most this many patches, every k-th vertex on larger meshes:
// its standard error is then far below a percent, and the 1M-vertex cube spends 0.2 s
// instead of 3.3 s here.
constexpr int kMaxFits = 50000;
constexpr double kNormalQuantile10 = -1.2815515655446004;  // z of the 10% quantile of N(0, 1)

// The quantiles read: from 1% to 10%, in steps of 0.5%; each at the order statistic this
// many binomial standard deviations above it (its upper confidence limit, 97.7%): on a small
// mesh a low quantile is a few patches, and the lowest of several noisy bounds would read
// below the noise.
constexpr double kLowestQuantile = 0.01, kQuantileStep = 0.005, kBoundConfidence = 2.0;

// NoiseEstimate::sigma from the patch estimates s, whose first q + 1 are the lowest (after
// nth_element at q, the 10% quantile's rank), dof the median degrees of freedom, upper the
// 10% quantile's bound (sigma's upper end).
double lowest_bound(std::vector<double>& s, std::ptrdiff_t q, int dof, double upper) {
  std::sort(s.begin(), s.begin() + q + 1);
  const double n = static_cast<double>(s.size());
  double lowest = upper;
  for (int i = 0;; ++i) {
    const double p = kLowestQuantile + kQuantileStep * i;
    if (p > kQuantile - 1e-12) break;
    const double rank = p * (n - 1) + kBoundConfidence * std::sqrt(n * p * (1 - p));
    const auto k = std::min(q, static_cast<std::ptrdiff_t>(std::ceil(rank)));
    lowest = std::min(lowest, s[k] / local_fit::chi_ratio_quantile(dof, local_fit::normal_quantile(p)));
  }
  return lowest;
}

}  // namespace

int noise_sample_stride(int num_vertices) { return std::max(1, (num_vertices + kMaxFits - 1) / kMaxFits); }

NoiseEstimate noise_from_samples(const std::vector<double>& rms, const std::vector<int>& dofs, int num_vertices) {
  NoiseEstimate out;
  std::vector<double> s;
  std::vector<int> nu;
  for (size_t i = 0; i < rms.size(); ++i)
    if (rms[i] >= 0) {
      s.push_back(rms[i]);
      nu.push_back(dofs[i]);
    }
  out.fits = static_cast<int>(s.size());
  out.too_small = true;
  if (out.fits == 0) return out;
  std::nth_element(nu.begin(), nu.begin() + nu.size() / 2, nu.end());
  out.dof = nu[nu.size() / 2];
  if (num_vertices < kMinDisjointPatches * (out.dof + local_fit::kParams)) return out;
  out.too_small = false;
  const auto q = static_cast<std::ptrdiff_t>(kQuantile * static_cast<double>(s.size() - 1));
  std::nth_element(s.begin(), s.begin() + q, s.end());
  out.upper = s[q] / local_fit::chi_ratio_quantile(out.dof, kNormalQuantile10);  // the same quantile for pure noise
  out.sigma = lowest_bound(s, q, out.dof, out.upper);
  return out;
}

NoiseEstimate estimate_noise(const Mesh& mesh, const Topology& t, int threads) {
  const util::AdaptiveThreads adaptive(threads);
  const Positions& V = mesh.V;
  threads = util::resolve_threads(threads);
  const double l = mean_edge_length(t, V);
  if (!(l > 0) || !std::isfinite(l)) return NoiseEstimate{};
  const int stride = noise_sample_stride(t.num_vertices);
  const int samples = (t.num_vertices + stride - 1) / stride;
  std::vector<double> rms(samples, -1);
  std::vector<int> dofs(samples, 0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<int> ring;
#pragma omp for schedule(dynamic, kFitsPerChunk)
    for (int i = 0; i < samples; ++i) {
      const local_fit::PatchFit fit = local_fit::fit_two_ring(t, V, mesh.F, i * stride, 1.0 / l, false, ring);
      rms[i] = fit.ok ? fit.rms : -1;
      dofs[i] = fit.dof;
    }
  }
  return noise_from_samples(rms, dofs, t.num_vertices);
}

}  // namespace mrfmesh
