// The steps of the normal field's rounds on one part of the mesh (normal_rounds.h).
#include "solve/normal_rounds.h"

#include <cmath>
#include <utility>

#include "model/discrepancy.h"
#include "model/edge_potentials.h"
#include "mrfmesh/geometry.h"
#include "solve/vertex_fit.h"

namespace mrfmesh::solve {

using normal_field::MedianBucket;
using normal_field::MedianHistogram;

NormalRoundsPart::NormalRoundsPart(const Mesh& mesh, const Topology& t, Ownership owned, std::vector<std::uint8_t> movable,
                                   const NormalMrfOptions& options, int threads, double l)
    : mesh_(mesh),
      t_(t),
      owned_(owned),
      movable_(std::move(movable)),
      o_(options),
      threads_(threads),
      l_(l),
      V_(mesh.V),
      buffer_(t),
      field_{.t = t,
             .w = std::vector<double>(t.num_faces),
             .next = Positions(t.num_faces, 3),
             .eps = std::vector<double>(t.num_edges, 1.0),
             .threads = threads,
             .buffer = &buffer_,
             .continuation = options.line_support ? buffer_.continuations() : std::span<std::array<int, 2>>(),
             .phi = buffer_.angles()} {}

util::ExactSum NormalRoundsPart::begin_round() {
  // The data normals as face_normals(V, F) computes them, and the areas; parallel per face.
  field_.m.resize(t_.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int f = 0; f < t_.num_faces; ++f) {
    const auto a = V_.row(mesh_.F(f, 0)), b = V_.row(mesh_.F(f, 1)), c = V_.row(mesh_.F(f, 2));
    field_.m.row(f) = triangle_unit_normal(a, b, c).transpose();
    field_.w[f] = triangle_area_normal(a, b, c).norm();
  }
  if (o_.line_support) normal_field::line_continuations(t_, V_, o_.line_straightness, threads_, field_.continuation);
  return util::exact_sum_of(t_.num_faces, [&](long long f) { return owned_.face(static_cast<int>(f)) ? field_.w[f] : 0.0; }, threads_);
}

void NormalRoundsPart::weigh_and_unfold(double mean_area, int round) {
  for (double& w : field_.w) w = mean_area > 0 ? o_.lambda * w / mean_area : o_.lambda;
  field_.unfold_data_normals();
  // Only in the first round, on the raw noisy normals: undoing in later rounds as well
  // added flipped faces (27 against 22 on the 36 benchmark runs) for the same quality.
  field_.undo_isolated_unfolds = o_.undo_isolated_unfolds && round == 1;
  field_.n = field_.m;
  field_.compute_angles();
}

void NormalRoundsPart::count_angles(MedianHistogram& hist) const {
  normal_field::count_for_median(
      t_.num_edges, [this](int e) { return field_.phi[e]; },
      [this](int e) { return !t_.is_boundary_edge(e) && owned_.edge(e); }, threads_, hist);
}

void NormalRoundsPart::collect_angles(const MedianBucket& where, std::vector<double>& out) const {
  normal_field::collect_median_bucket(
      t_.num_edges, [this](int e) { return field_.phi[e]; },
      [this](int e) { return !t_.is_boundary_edge(e) && owned_.edge(e); }, where, out);
}

void NormalRoundsPart::label_and_smooth(double phi0, bool fixed, bool then_angles) {
  field_.update_labels(phi0, o_.s, fixed, o_.connect_isolated_faces);
  for (int i = 0; i < o_.normal_iterations; ++i) field_.sweep();
  if (then_angles) field_.compute_angles();
}

void NormalRoundsPart::smooth_residual() { field_.smooth_residual(o_.label_updates * o_.normal_iterations); }

void NormalRoundsPart::count_residuals(MedianHistogram& hist) const {
  normal_field::count_for_median(
      t_.num_faces, [this](int f) { return field_.residual_size(f); }, [this](int f) { return owned_.face(f); }, threads_,
      hist);
}

void NormalRoundsPart::collect_residuals(const MedianBucket& where, std::vector<double>& out) const {
  normal_field::collect_median_bucket(
      t_.num_faces, [this](int f) { return field_.residual_size(f); }, [this](int f) { return owned_.face(f); }, where,
      out);
}

RoundSums NormalRoundsPart::correct_and_fit(double bias_floor, bool correct) {
  if (correct) field_.correct_bias(bias_floor, o_.bias_gain);
  Eigen::Map<Positions> iterate = buffer_.vertex_rows(0), round_start = buffer_.vertex_rows(1);
  round_start = V_;
  for (int i = 0; i < o_.vertex_iterations; ++i) {
    // Scratch shared with the steps that are done by now: the round buffer holds V's rows
    // for the untangling, then the fit's iterate; the field's `next` (free until the next
    // round's sweeps) holds the face centroids.
    vertex_fit::untangle_folds(t_, mesh_.F, field_.n, movable_, threads_, V_, folded_, face_folded_, iterate);
    vertex_fit::fit_vertices(t_, mesh_.F, field_.n, movable_, mesh_.V, o_.alpha, threads_, V_, iterate, field_.next);
    if (std::isfinite(o_.max_vertex_move)) vertex_fit::clamp_moves(mesh_.V, o_.max_vertex_move * l_, threads_, V_);
  }
  RoundSums s;
  s.energy = field_.energy(owned_);
  s.move = util::exact_sum_of(
      t_.num_vertices,
      [&](long long v) { return owned_.vertex(static_cast<int>(v)) ? (V_.row(v) - round_start.row(v)).norm() : 0.0; },
      threads_);
  s.residual = model::normal_residual_sum(t_, mesh_.F, V_, mesh_.V, threads_, field_.next, owned_);
  for (int e = 0; e < t_.num_edges; ++e) s.ridge_edges += owned_.edge(e) && model::is_detected(field_.eps[e]);
  return s;
}

}  // namespace mrfmesh::solve
