// The default denoiser: measured noise, piecewise-flat model within the discrepancy, else the
// smooth low-pass (denoise.h).
#include "mrfmesh/denoise.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "model/discrepancy.h"
#include "model/edge_potentials.h"
#include "model/ridge_curves.h"
#include "util/threads.h"
#include "mesh/outliers.h"
#include "mesh/reorder.h"
#include "solve/checks.h"
#include "solve/ordered.h"

namespace mrfmesh {
namespace {

// Radius of the ball around a noisy vertex that holds its clean position with probability
// 0.999 under isotropic Gaussian noise of sigma per axis: sqrt of the 0.999 quantile of
// chi-squared with 3 degrees of freedom (16.266), in units of sigma.
constexpr double kNoiseBall = 4.0331;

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

namespace solve {

int validate_denoise(const DenoiseOptions& o, int num_vertices) {
  if (!(std::isfinite(o.max_discrepancy) && o.max_discrepancy > 0))
    throw UsageError("the discrepancy bound must be a finite number > 0");
  if (o.threads < 0) throw UsageError("threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    if (v < 0 || v >= num_vertices) throw UsageError("pinned vertex " + std::to_string(v) + " does not exist");
  return util::resolve_threads(o.threads);
}

NormalMrfOptions default_normal_field(const DenoiseOptions& o, const DenoiseResult& r, int threads, int num_vertices) {
  NormalMrfOptions nf = o.normal_field;
  nf.pinned = o.pinned;
  nf.threads = threads;
  nf.max_vertex_move = std::min(nf.max_vertex_move, kNoiseBall * r.noise.sigma);
  nf.stop_above_move = o.max_discrepancy * r.noise.sigma;  // rejected anyway once it crosses: the move grows with the rounds
  validate_normal_mrf(nf, num_vertices);
  return nf;
}

bool accept_normal_field(const DenoiseOptions& o, DenoiseResult& r) {
  const NormalMrfRound& last = r.normal_field.trace.back();
  r.normal_field_move = last.normal_move / r.noise.sigma;
  if (last.normal_move > o.max_discrepancy * r.noise.sigma) {
    r.normal_field_verdict = NormalFieldVerdict::MovedTooFar;
    return false;
  }
  // Within the noise, but a piecewise-flat model only where its ridges are creases, which
  // are curves (docs/defaults.md, step 3a): a field that facets a smooth surface of long
  // thin triangles can explain the data as well as a smooth one (blade: 0.93-0.97 sigma).
  if (!model::ridges_form_curves({last.ridge_vertices, last.curve_vertices})) {
    r.normal_field_verdict = NormalFieldVerdict::RidgesNotCurves;
    return false;
  }
  // And only where the data show its ridges as creases (step 3b): on a smooth surface at
  // high noise a field can flatten facets joined by ridge curves, all within the noise, and
  // a crease term at those ridges explains no more of the input than noise would.
  const RidgeCreases& c = r.normal_field.ridge_creases;
  if (!model::ridges_are_creases(c.vertices, c.mean_gain, c.gain_error, r.noise.sigma)) {
    r.normal_field_verdict = NormalFieldVerdict::RidgesNotCreases;
    return false;
  }
  r.normal_field_verdict = NormalFieldVerdict::Accepted;
  // Moved, not copied: on the 1M-vertex cube the copies were 46 MB of the peak.
  r.model = DenoiseModel::NormalField;
  r.V = std::move(r.normal_field.V);
  r.labels = std::move(r.normal_field.labels);
  return true;
}

LowPassOptions default_low_pass(const DenoiseOptions& o, DenoiseResult& r, int threads, int num_vertices) {
  LowPassOptions lp = o.low_pass;
  lp.sigma = r.noise.sigma;
  // The discrepancy bound (docs/defaults.md, step 4b): the filter may not move the surface
  // further than the noise, the lowest bound the residuals give on it (step 1).
  lp.max_normal_move = std::min(lp.max_normal_move, r.noise.sigma);
  lp.pinned = o.pinned;
  lp.threads = threads;
  validate_low_pass(lp, num_vertices);
  r.normal_field.V = Positions();  // rejected: its memory is not needed any more
  r.normal_field.labels = std::vector<double>();
  return lp;
}

void take_low_pass(LowPassResult low_pass, long long num_edges, DenoiseResult& r) {
  r.labels.assign(static_cast<size_t>(num_edges), 1.0);  // the smooth model reports no ridge
  r.low_pass = std::move(low_pass);
  r.V = std::move(r.low_pass.V);
  r.model = r.low_pass.iterations > 0 ? DenoiseModel::LowPass : DenoiseModel::Unchanged;
}

void finish_with_low_pass(const Mesh& mesh, const Topology& t, const reorder::Reordered& m, const DenoiseOptions& o,
                          int threads, DenoiseResult& r) {
  const LowPassOptions lp = default_low_pass(o, r, threads, mesh.num_vertices());
  take_low_pass(low_pass_reordered(mesh, m, lp), t.num_edges, r);
}

}  // namespace solve

namespace {

// Steps 1 and 0 on the caller's mesh: the noise into r, and the outliers' replacements
// (step 0; none without measurable noise). False: no noise, r holds the unchanged result.
bool measure(const Mesh& mesh, const Topology& t, const DenoiseOptions& o, int threads, DenoiseResult& r,
             std::vector<outliers::Replacement>& found) {
  const double l = solve::unit_length(t, mesh.V);  // throws for a mesh without an edge of positive length
  r.noise = estimate_noise(mesh, t, threads);
  if (!(r.noise.sigma > 0)) {  // nothing a smooth surface cannot explain: leave it alone
    r.V = mesh.V;
    r.labels.assign(t.num_edges, 1.0);
    return false;
  }
  // Step 0: the outliers onto their two-rings' surface; the models take that as the input.
  if (o.replace_outliers) {
    std::vector<int> pinned = o.pinned;
    std::sort(pinned.begin(), pinned.end());
    found = outliers::find(mesh, t, r.noise.sigma, l, pinned, threads);
    r.outliers = static_cast<int>(found.size());
  }
  return true;
}

// Steps 2 to 4 on `input` (the models' input, in the caller's numbering; t its topology) in
// its cache-friendly order m.
void run_models(const Mesh& input, const Topology& t, const reorder::Reordered& m, const DenoiseOptions& o, int threads,
                DenoiseResult& r) {
  r.normal_field = solve::normal_mrf_reordered(m, solve::default_normal_field(o, r, threads, input.num_vertices()));
  if (!solve::accept_normal_field(o, r)) solve::finish_with_low_pass(input, t, m, o, threads, r);
}

}  // namespace

DenoiseResult denoise(const Mesh& mesh, const Topology& t, const DenoiseOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  const int threads = solve::validate_denoise(o, mesh.num_vertices());
  DenoiseResult r;
  std::vector<outliers::Replacement> found;
  if (!measure(mesh, t, o, threads, r, found)) return r;
  std::optional<Mesh> replaced;
  if (!found.empty()) {
    replaced.emplace(mesh);
    outliers::apply(found, replaced->V);
  }
  const Mesh& input = replaced ? *replaced : mesh;
  // Both models gather neighbours on every step: they run on the mesh in breadth-first order
  // (solve/ordered.h), and hand back in the caller's numbering.
  const reorder::Reordered m(input, t, o.pinned);
  run_models(input, t, m, o, threads, r);
  return r;
}

DenoiseResult denoise_consuming(Mesh& mesh, Topology&& topology, const DenoiseOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  const int threads = solve::validate_denoise(o, mesh.num_vertices());
  DenoiseResult r;
  std::vector<outliers::Replacement> found;
  Topology t = std::move(topology);
  if (!measure(mesh, t, o, threads, r, found)) return r;
  // Step 0 in place; the outliers' own rows go back on the way out.
  std::vector<outliers::Replacement> originals;
  for (const outliers::Replacement& x : found) originals.push_back({x.vertex, Vec3(mesh.V.row(x.vertex))});
  outliers::apply(found, mesh.V);
  std::vector<int> order = reorder::breadth_first_if_worth(t);
  if (order.empty()) {  // the caller's order: denoise's path, without a copy
    const reorder::Reordered m(mesh, t, o.pinned, reorder::Reordered::KeepOrder{});
    run_models(mesh, t, m, o, threads, r);
  } else {
    // The caller's topology goes before the mesh is put in breadth-first order in its place:
    // one topology and one mesh at a time (denoise holds two of each: 177 bytes per vertex
    // more on bunny00). The same mesh and topology as Reordered's copies, so the same bits.
    t = Topology();
    std::vector<int> rank = reorder::inverse(order);
    const std::vector<int> face_order = reorder::permuted_face_order(mesh.F, rank);
    reorder::permute_in_place(mesh, order, rank, face_order);
    std::vector<int> pinned = o.pinned;
    for (int& v : pinned) v = rank[v];
    rank = std::vector<int>();
    {
      const Topology tp = build_topology(mesh.F, mesh.num_vertices());
      const reorder::Reordered m(mesh, tp, pinned, reorder::Reordered::KeepOrder{});
      DenoiseOptions po = o;
      po.pinned = pinned;
      run_models(mesh, tp, m, po, threads, r);
      if (r.model == DenoiseModel::NormalField) r.labels = reorder::edge_values_back(tp, order, std::move(r.labels));
    }
    r.V = reorder::rows_back(r.V, order);
    reorder::unpermute_in_place(mesh, order, face_order);
  }
  for (const outliers::Replacement& x : originals) mesh.V.row(x.vertex) = x.position.transpose();
  return r;
}

DefaultRidges detect_default_ridges(const Mesh& mesh, const Topology& t, const DenoiseOptions& o) {
  DefaultRidges out;
  out.denoised = denoise(mesh, t, o);
  out.labels.assign(t.num_edges, 1.0);
  if (out.denoised.model != DenoiseModel::NormalField) return out;
  out.phi0 = out.denoised.normal_field.trace.back().phi0;
  const std::vector<double> bend = dihedral_angles(t, out.denoised.V);
  for (int e = 0; e < t.num_edges; ++e)
    if (model::is_result_ridge(out.denoised.labels[e], bend[e], out.phi0)) out.labels[e] = 0.0;
  return out;
}

}  // namespace mrfmesh
