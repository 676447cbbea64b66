// The coupled MRF on face normals plus vertex fitting (normal_mrf.h).
#include "mrfmesh/normal_mrf.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "model/discrepancy.h"
#include "model/edge_potentials.h"
#include "util/exact_sum.h"
#include "util/threads.h"
#include "solve/normal_field.h"
#include "solve/vertex_fit.h"
#include "solve/checks.h"
#include "solve/ordered.h"

namespace mrfmesh {

void solve::validate_normal_mrf(const NormalMrfOptions& o, int num_vertices) {
  require(o.rounds >= 1 && o.label_updates >= 1 && o.normal_iterations >= 1 && o.vertex_iterations >= 1,
          "iteration counts must be at least 1");
  require(std::isfinite(o.lambda) && o.lambda >= 0, "lambda must be a finite number >= 0");
  require(std::isfinite(o.alpha) && o.alpha >= 0 && o.alpha < 1, "alpha must be in [0, 1)");
  require(std::isfinite(o.s) && o.s > 0, "the cut-off steepness s must be a finite number > 0");
  require(std::isfinite(o.threshold_factor) && o.threshold_factor > 0, "the threshold factor must be > 0");
  require(std::isfinite(o.min_phi0) && o.min_phi0 > 0 && o.min_phi0 < std::numbers::pi, "phi0 must be in (0, 180) degrees");
  require(!o.phi0 || (std::isfinite(*o.phi0) && *o.phi0 > 0 && *o.phi0 < std::numbers::pi),
          "phi0 must be in (0, 180) degrees");
  require(std::isfinite(o.line_straightness) && o.line_straightness > 0 && o.line_straightness <= std::numbers::pi,
          "the line straightness must be in (0, 180] degrees");
  require(std::isfinite(o.bias_gate) && o.bias_gate >= 0, "the bias gate must be a finite number >= 0");
  require(std::isfinite(o.bias_gain) && o.bias_gain >= 0, "the bias gain must be a finite number >= 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  require(!std::isnan(o.max_vertex_move) && o.max_vertex_move >= 0, "the vertex move bound must be >= 0");
  require(!std::isnan(o.stop_above_move) && o.stop_above_move >= 0, "the discrepancy bound must be >= 0");
  for (int v : o.pinned) require(v >= 0 && v < num_vertices, "pinned vertex " + std::to_string(v) + " does not exist");
}


using normal_field::NormalField;
using vertex_fit::clamp_moves;
using vertex_fit::fit_vertices;
using vertex_fit::untangle_folds;

namespace {

// Mean distance between the rows of A and B, summed exactly (util::exact_sum).
double mean_move(const Positions& A, const Eigen::Map<Positions>& B, int threads) {
  if (A.rows() == 0) return 0;
  return util::exact_sum(A.rows(), [&](long long v) { return (A.row(v) - B.row(v)).norm(); }, threads) / A.rows();
}

// The rounds on a mesh in cache-friendly order (solve/ordered.h), options validated, pins in
// this mesh's numbering.
NormalMrfResult normal_mrf_in_order(const Mesh& mesh, const Topology& t, const NormalMrfOptions& o) {
  const int threads = util::resolve_threads(o.threads);
  const double l = solve::unit_length(t, mesh.V);
  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;

  NormalMrfResult r;
  Positions V = mesh.V;
  const normal_field::RoundBuffer buffer(t);
  NormalField field{.t = t,
                    .w = std::vector<double>(t.num_faces),
                    .next = Positions(t.num_faces, 3),
                    .eps = std::vector<double>(t.num_edges, 1.0),
                    .threads = threads,
                    .buffer = &buffer,
                    .continuation = o.line_support ? buffer.continuations() : std::span<std::array<int, 2>>(),
                    .phi = buffer.angles()};
  Eigen::Map<Positions> iterate = buffer.vertex_rows(0), round_start = buffer.vertex_rows(1);
  std::vector<double> work;
  std::vector<std::uint8_t> folded, face_folded;
  for (int round = 1; round <= o.rounds; ++round) {
    // The data normals as face_normals(V, F) computes them, and the areas; parallel per face,
    // the mean summed exactly (util::exact_sum: the same bits for any split into blocks).
    field.m.resize(t.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      const auto a = V.row(mesh.F(f, 0)), b = V.row(mesh.F(f, 1)), c = V.row(mesh.F(f, 2));
      field.m.row(f) = triangle_unit_normal(a, b, c).transpose();
      field.w[f] = triangle_area_normal(a, b, c).norm();
    }
    if (o.line_support) normal_field::line_continuations(t, V, o.line_straightness, threads, field.continuation);
    const double mean_area =
        util::exact_sum(t.num_faces, [&](long long f) { return field.w[f]; }, threads) / std::max(1, t.num_faces);
    for (double& w : field.w) w = mean_area > 0 ? o.lambda * w / mean_area : o.lambda;
    field.unfold_data_normals();
    // Only in the first round, on the raw noisy normals: undoing in later rounds as well
    // added flipped faces (27 against 22 on the 36 benchmark runs) for the same quality.
    field.undo_isolated_unfolds = o.undo_isolated_unfolds && round == 1;
    field.n = field.m;
    double phi0 = 0;
    for (int k = 0; k < o.label_updates; ++k) {
      // A fixed threshold applies from the second half of the rounds on: the first half
      // denoises with the adaptive threshold, which keeps every feature, so that noise on a
      // ridge does not push some of its edges below phi_0 and unzip it (thesis 11.2: the order
      // of denoising and labeling matters on noisy input).
      const bool fixed = o.phi0 && 2 * round > o.rounds;
      field.compute_angles();
      phi0 = fixed ? *o.phi0 : std::max(o.min_phi0, o.threshold_factor * normal_field::median_angle(t, field.phi, threads, work));
      field.update_labels(phi0, o.s, fixed, o.connect_isolated_faces);
      for (int i = 0; i < o.normal_iterations; ++i) field.sweep();
    }
    if (o.bias_correction && t.num_faces > 0) field.restore_smoothing_bias(o.bias_gate, o.bias_gain, o.label_updates * o.normal_iterations, work);
    round_start = V;
    for (int i = 0; i < o.vertex_iterations; ++i) {
      // Scratch shared with the steps that are done by now: the round buffer holds V's rows
      // for the untangling, then the fit's iterate; the field's `next` (free until the next
      // round's sweeps) holds the face centroids.
      untangle_folds(t, mesh.F, field.n, movable, threads, V, folded, face_folded, iterate);
      fit_vertices(t, mesh.F, field.n, movable, mesh.V, o.alpha, threads, V, iterate, field.next);
      if (std::isfinite(o.max_vertex_move)) clamp_moves(mesh.V, o.max_vertex_move * l, threads, V);
    }
    NormalMrfRound rec{round, phi0, field.energy(), 0, mean_move(V, round_start, threads) / l,
                       model::normal_residual_rms(t, mesh.F, V, mesh.V, threads, field.next) / l};
    for (double e : field.eps) rec.ridge_edges += model::is_detected(e);
    r.trace.push_back(rec);
    if (rec.normal_move > o.stop_above_move) {
      r.stopped_above_move = true;
      break;
    }
  }
  r.V = std::move(V);
  r.labels = std::move(field.eps);
  return r;
}

}  // namespace

namespace solve {

NormalMrfResult normal_mrf_reordered(const reorder::Reordered& m, const NormalMrfOptions& o) {
  NormalMrfOptions po = o;
  po.pinned = m.pinned();
  NormalMrfResult r = normal_mrf_in_order(m.mesh(), m.topology(), po);
  if (!m.kept_order()) {
    r.V = m.to_caller(r.V);
    r.labels = m.edges_to_caller(r.labels);
  }
  return r;
}

}  // namespace solve

NormalMrfResult smooth_normal_mrf(const Mesh& mesh, const Topology& t, const NormalMrfOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  solve::validate_normal_mrf(o, mesh.num_vertices());
  solve::unit_length(t, mesh.V);  // throws for a mesh without an edge of positive length
  const reorder::Reordered ordered(mesh, t, o.pinned);
  return solve::normal_mrf_reordered(ordered, o);
}

}  // namespace mrfmesh
