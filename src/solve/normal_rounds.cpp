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

void NormalRoundsPart::data_normals_and_weights(double mean_area) {
  // The data normals as face_normals(V, F) computes them, and the areas; parallel per face.
  field_.m.resize(t_.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int f = 0; f < t_.num_faces; ++f) {
    const auto a = V_.row(mesh_.F(f, 0)), b = V_.row(mesh_.F(f, 1)), c = V_.row(mesh_.F(f, 2));
    field_.m.row(f) = triangle_unit_normal(a, b, c).transpose();
    const double area = triangle_area_normal(a, b, c).norm();
    field_.w[f] = mean_area > 0 ? o_.lambda * area / mean_area : o_.lambda;
  }
  mean_area_ = mean_area;
}

util::ExactSum NormalRoundsPart::area() const {
  return util::exact_sum_of(
      t_.num_faces,
      [&](long long i) {
        const int f = static_cast<int>(i);
        if (!owned_.face(f)) return 0.0;
        return triangle_area_normal(V_.row(mesh_.F(f, 0)), V_.row(mesh_.F(f, 1)), V_.row(mesh_.F(f, 2))).norm();
      },
      threads_);
}

void NormalRoundsPart::start_round(int round, double mean_area, MedianHistogram* hist) {
  round_ = round;
  after_fit_ = false;
  data_normals_and_weights(mean_area);
  if (o_.line_support) normal_field::line_continuations(t_, V_, o_.line_straightness, threads_, field_.continuation);
  field_.unfold_data_normals();
  // Only in the first round, on the raw noisy normals: undoing in later rounds as well
  // added flipped faces (27 against 22 on the 36 benchmark runs) for the same quality.
  field_.undo_isolated_unfolds = o_.undo_isolated_unfolds && round == 1;
  field_.n = field_.m;
  field_.compute_angles();
  counted_ = hist ? Counted::Angles : Counted::Nothing;
  if (hist) refine(MedianBucket{}, *hist);  // the first histogram: every value
}

int NormalRoundsPart::counted_size() const { return counted_ == Counted::Angles ? t_.num_edges : t_.num_faces; }

// The median's values: the angles of the owned interior edges, or the sizes of the smoothed
// residual of the owned faces.
bool NormalRoundsPart::keep_for_median(int i) const {
  return counted_ == Counted::Angles ? !t_.is_boundary_edge(i) && owned_.edge(i) : owned_.face(i);
}

double NormalRoundsPart::counted_value(int i) const {
  return counted_ == Counted::Angles ? field_.phi[i] : field_.residual_size(i);
}

void NormalRoundsPart::refine(const MedianBucket& where, MedianHistogram& hist) const {
  if (counted_ == Counted::Nothing) return;
  normal_field::count_for_median(counted_size(), [this](int i) { return counted_value(i); }, [this](int i) { return keep_for_median(i); }, threads_, hist, where);
}

void NormalRoundsPart::collect(const MedianBucket& where, std::vector<double>& out) const {
  if (counted_ == Counted::Nothing) return;
  normal_field::collect_median_bucket(counted_size(), [this](int i) { return counted_value(i); }, [this](int i) { return keep_for_median(i); }, where, out);
}

std::vector<double> NormalRoundsPart::counted_values() const {
  std::vector<double> out;
  if (counted_ == Counted::Nothing) return out;
  for (int i = 0; i < counted_size(); ++i)
    if (keep_for_median(i)) out.push_back(counted_value(i));
  return out;
}

void NormalRoundsPart::label_and_smooth(double phi0, bool fixed, Counted then, MedianHistogram* hist) {
  field_.update_labels(phi0, o_.s, fixed, o_.connect_isolated_faces);
  for (int i = 0; i < o_.normal_iterations; ++i) field_.sweep();
  if (then == Counted::Angles) field_.compute_angles();
  if (then == Counted::Residuals) field_.smooth_residual(o_.label_updates * o_.normal_iterations);
  counted_ = then;
  if (then != Counted::Nothing)
    refine(MedianBucket{}, *hist);
}

RoundSums NormalRoundsPart::correct_and_fit(double bias_floor, bool correct, double phi0, bool last) {
  counted_ = Counted::Nothing;
  after_fit_ = true;
  if (correct) field_.correct_bias(bias_floor, o_.bias_gain);
  Eigen::Map<Positions> iterate = buffer_.vertex_rows(0), round_start = buffer_.vertex_rows(1);
  round_start = V_;
  for (int i = 0; i < o_.vertex_iterations; ++i) {
    // Scratch shared with the steps that are done by now: the round buffer holds V's rows
    // for the untangling, then the fit's iterate; the field's `next` (free until the next
    // round's sweeps) holds the face centroids, and its byte per face for the label step's
    // join candidates the folded faces (2 bytes per vertex of the peak, docs/limits.md).
    vertex_fit::untangle_folds(t_, mesh_.F, field_.n, movable_, threads_, V_, folded_, field_.candidate, iterate);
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
  s.ridge_vertices = model::ridge_vertex_counts(t_, V_, field_.eps, phi0, owned_);
  if (last) s.creases = model::ridge_crease_sums(t_, mesh_.F, mesh_.V, V_, field_.eps, phi0, owned_, 1.0 / l_);
  s.area = area();
  return s;
}

NormalRoundsPart::Live NormalRoundsPart::suspend() {
  Live live;
  live.round = round_;
  live.mean_area = mean_area_;
  live.counted = counted_;
  live.after_fit = after_fit_;
  live.V = std::move(V_);
  // The labels are read by the bias correction and, after the last round, by the caller;
  // a label step computes them afresh.
  if (after_fit_ || counted_ == Counted::Residuals) live.eps = std::move(field_.eps);
  if (after_fit_) return live;  // the next round starts from the positions alone
  live.n = std::move(field_.n);
  live.unfolded = std::move(field_.unfolded);
  if (counted_ == Counted::Residuals) {
    live.residual = Eigen::Map<const Positions>(field_.smoothed_residual, t_.num_faces, 3);
  }
  return live;
}

void NormalRoundsPart::resume(Live live) {
  round_ = live.round;
  counted_ = live.counted;
  after_fit_ = live.after_fit;
  V_ = std::move(live.V);
  if (!live.eps.empty()) field_.eps = std::move(live.eps);
  if (round_ == 0 || after_fit_) return;  // before a round: the positions (and labels) are all it reads
  field_.n = std::move(live.n);
  field_.unfolded = std::move(live.unfolded);
  field_.undo_isolated_unfolds = o_.undo_isolated_unfolds && round_ == 1;
  // The data normals as the round's start made them: the unfold turned the flagged faces
  // over, and an isolated face turned back had its flag cleared (join_isolated_faces).
  data_normals_and_weights(live.mean_area);
  for (int f = 0; f < t_.num_faces; ++f)
    if (field_.unfolded[f]) field_.m.row(f) = -field_.m.row(f);
  if (counted_ == Counted::Residuals) {
    // Before the bias correction: the labels and the residual (into `next`, which the
    // vertex step overwrites only after the correction has read it).
    field_.next = std::move(live.residual);
    field_.smoothed_residual = field_.next.data();
    return;
  }
  // Before a label step: its continuations and the angles of n.
  if (o_.line_support) normal_field::line_continuations(t_, V_, o_.line_straightness, threads_, field_.continuation);
  field_.compute_angles();
}

}  // namespace mrfmesh::solve
