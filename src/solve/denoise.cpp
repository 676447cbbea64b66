// The default denoiser: measured noise, piecewise-flat model within the discrepancy, else the
// smooth low-pass (denoise.h).
#include "mrfmesh/denoise.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "model/crease_test.h"
#include "model/discrepancy.h"
#include "sample/threads.h"

namespace mrfmesh {
namespace {

// Radius of the ball around a noisy vertex that holds its clean position with probability
// 0.999 under isotropic Gaussian noise of sigma per axis: sqrt of the 0.999 quantile of
// chi-squared with 3 degrees of freedom (16.266), in units of sigma.
constexpr double kNoiseBall = 4.0331;
// z with P(|Z| > z) = p for Z ~ N(0, 1), by bisection on erfc.
double two_sided_normal_quantile(double p) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The creases the data support (model/crease_test.h), on the input scaled to l = 1: the smooth
// model keeps them. Interior edges only.
std::vector<std::uint8_t> significant_creases(const Mesh& mesh, const Topology& t, double l, double sigma, int threads) {
  std::vector<double> tilt(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    tilt[f] = model::tilt_variance_factor(Vec3(mesh.V.row(mesh.F(f, 0))) / l, Vec3(mesh.V.row(mesh.F(f, 1))) / l,
                                          Vec3(mesh.V.row(mesh.F(f, 2))) / l);
  const Positions N = face_normals(mesh.V, mesh.F);
  // Family-wise: noise alone is expected to mark fewer than one edge of the whole mesh
  // (p = 1 / #E: z = 4.1 at 27k edges, 4.4 at 113k). At a fixed 0.999 level the bunny got a
  // hundred false creases that kept their noise (bunny 0.2: 3.25 -> 3.75 deg).
  const double z = two_sided_normal_quantile(1.0 / std::max(1, t.num_edges));
  std::vector<std::uint8_t> ridge(t.num_edges, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [f0, f1] = t.edge_faces[e];
    if (f1 < 0 || !std::isfinite(tilt[f0]) || !std::isfinite(tilt[f1])) continue;
    ridge[e] = model::is_significant_crease(angle_between(N.row(f0), N.row(f1)), sigma, tilt[f0], tilt[f1], z);
  }
  return ridge;
}

}  // namespace

const char* model_name(DenoiseModel model) {
  switch (model) {
    case DenoiseModel::Unchanged:
      return "unchanged";
    case DenoiseModel::NormalField:
      return "normal-field";
    case DenoiseModel::LowPass:
      return "low-pass";
  }
  return "?";
}

DenoiseResult denoise(const Mesh& mesh, const Topology& t, const DenoiseOptions& o) {
  if (!(std::isfinite(o.max_discrepancy) && o.max_discrepancy > 0))
    throw UsageError("the discrepancy bound must be a finite number > 0");
  if (o.threads < 0) throw UsageError("threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    if (v < 0 || v >= mesh.num_vertices()) throw UsageError("pinned vertex " + std::to_string(v) + " does not exist");
  const int threads = sample::resolve_threads(o.threads);
  const double l = mean_edge_length(t, mesh.V);
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");

  DenoiseResult r;
  r.noise = estimate_noise(mesh, t, threads);
  if (!(r.noise.sigma > 0)) {  // nothing a smooth surface cannot explain: leave it alone
    r.V = mesh.V;
    r.labels.assign(t.num_edges, 1.0);
    return r;
  }
  const double bound = o.max_discrepancy * r.noise.sigma;

  NormalMrfOptions nf = o.normal_field;
  nf.pinned = o.pinned;
  nf.threads = threads;
  nf.max_vertex_move = std::min(nf.max_vertex_move, kNoiseBall * r.noise.sigma);
  nf.stop_above_move = bound;  // rejected anyway once it crosses: the move grows with the rounds
  r.normal_field = smooth_normal_mrf(mesh, t, nf);
  const double move = r.normal_field.trace.back().normal_move;
  r.normal_field_move = move / r.noise.sigma;
  if (move <= bound) {
    // Moved, not copied: on the 1M-vertex cube the copies were 46 MB of the peak.
    r.model = DenoiseModel::NormalField;
    r.V = std::move(r.normal_field.V);
    r.labels = std::move(r.normal_field.labels);
    return r;
  }
  LowPassOptions lp = o.low_pass;
  lp.max_normal_move = bound;
  lp.pinned = o.pinned;
  lp.threads = threads;
  r.normal_field.V = Positions();  // rejected: its memory is not needed any more
  // Piecewise smooth, not piecewise flat: the low-pass keeps the creases the data support.
  lp.ridges = significant_creases(mesh, t, l, r.noise.sigma, threads);
  r.labels.resize(t.num_edges);
  for (int e = 0; e < t.num_edges; ++e) r.labels[e] = lp.ridges[e] ? 0.0 : 1.0;
  r.low_pass = low_pass_gcv(mesh, t, lp);
  r.V = std::move(r.low_pass.V);
  r.model = r.low_pass.iterations > 0 ? DenoiseModel::LowPass : DenoiseModel::Unchanged;
  return r;
}

}  // namespace mrfmesh
