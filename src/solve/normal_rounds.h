#pragma once
// The rounds of the default's piecewise-flat model (normal_mrf.h) as steps between its
// global statistics: the mean face area, the median angle of every label update, the median
// residual of the bias correction and the round's record. Every step is local to a part of
// the mesh (NormalRoundsPart); run_normal_rounds runs the steps on all parts and combines
// their statistics, exactly and in no particular order (util::ExactSum, solve/median.h).
// In core the mesh is one part that owns everything (normal_mrf.cpp); out of core and under
// MPI it is a set of blocks with halos (block/), which therefore give the same bits.
// Internal to src/.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "mesh/ownership.h"
#include "model/ridge_curves.h"
#include "mrfmesh/normal_mrf.h"
#include "solve/median.h"
#include "solve/normal_field.h"
#include "util/exact_sum.h"

namespace mrfmesh::solve {

/// Counts of the whole mesh that the statistics divide by.
struct MeshTotals {
  long long vertices = 0, faces = 0;
};

/// A part's share of a round's record (NormalMrfRound): sums over the elements it owns, and
/// the area of its own faces at the round's end (the next round's weights).
struct RoundSums {
  util::ExactSum energy, move, residual, area;
  long long ridge_edges = 0;
  model::RidgeVertexCounts ridge_vertices;
  model::RidgeCreaseSums creases;  ///< the last round's only (correct_and_fit's `last`)
  void add(const RoundSums& o) {
    energy.add(o.energy);
    move.add(o.move);
    residual.add(o.residual);
    area.add(o.area);
    ridge_edges += o.ridge_edges;
    ridge_vertices.add(o.ridge_vertices);
    creases.add(o.creases);
  }
};

/// The statistic a step of the rounds counts for the next median.
enum class Counted { Nothing, Angles, Residuals };

/// The state of the rounds on one part of the mesh: positions, the normal field, scratch.
/// `mesh` holds the data positions (V0 of the likelihood and of the move bound) and the
/// faces, `t` its topology, `movable` one flag per vertex (0 = pinned), `l` the mean edge
/// length of the whole mesh. The steps are called in the order of run_normal_rounds; each
/// step that counts a median's values keeps them until the next step (collect).
class NormalRoundsPart {
 public:
  NormalRoundsPart(const Mesh& mesh, const Topology& t, Ownership owned, std::vector<std::uint8_t> movable,
                   const NormalMrfOptions& options, int threads, double l);

  /// The owned faces' area at the current positions: the first round's weights.
  util::ExactSum area() const;
  /// Data normals and weights, line continuations, unfold, n = m, angles (counted into `hist`
  /// unless it is null).
  void start_round(int round, double mean_area, normal_field::MedianHistogram* hist);
  /// The label step with threshold phi0 and the normal sweeps; then the angles or the bias
  /// correction's smoothed residual, counted into `hist`, as `then` says.
  void label_and_smooth(double phi0, bool fixed, Counted then, normal_field::MedianHistogram* hist);
  /// The bias correction above `bias_floor` (when `correct`), the vertex step, the record
  /// (its ridges those of the label step's threshold phi0; on the `last` round also the data's
  /// evidence for them, model::ridge_crease_sums).
  RoundSums correct_and_fit(double bias_floor, bool correct, double phi0, bool last);
  /// Counts the values of the last step's count that `where` holds, one level below it.
  void refine(const normal_field::MedianBucket& where, normal_field::MedianHistogram& hist) const;
  /// Appends the values of the last step's count that `where` holds.
  void collect(const normal_field::MedianBucket& where, std::vector<double>& out) const;
  /// The owned values of the last step's count, in element order (a block swapped out keeps
  /// these instead of its state; collect_values filters them).
  std::vector<double> counted_values() const;

  /// What a part keeps between two steps when it is swapped out (block/): positions, normals,
  /// unfold flags and labels, after the residual step the smoothed residual as well.
  /// resume() recomputes the rest (data normals, weights, continuations, angles) from them.
  struct Live {
    int round = 0;
    double mean_area = 0;
    Counted counted = Counted::Nothing;
    bool after_fit = false;  // then only V and eps: the next round starts from the positions
    Positions V, n, residual;
    std::vector<std::uint8_t> unfolded;
    std::vector<double> eps;
  };
  Live suspend();
  void resume(Live live);
  /// Whether the last step was the vertex step (its positions are the round's result).
  bool after_fit() const { return after_fit_; }

  /// Positions of the part: the current iterate (a block's halo rows are rewritten from
  /// their owners between rounds).
  Positions& positions() { return V_; }
  /// The edge labels of the last label step.
  std::vector<double>& labels() { return field_.eps; }

 private:
  void data_normals_and_weights(double mean_area);
  bool keep_for_median(int i) const;
  double counted_value(int i) const;
  int counted_size() const;

  const Mesh& mesh_;
  const Topology& t_;
  Ownership owned_;
  std::vector<std::uint8_t> movable_;
  const NormalMrfOptions& o_;
  int threads_;
  double l_;
  Positions V_;
  normal_field::RoundBuffer buffer_;
  normal_field::NormalField field_;
  std::vector<std::uint8_t> folded_;
  int round_ = 0;
  double mean_area_ = 0;
  Counted counted_ = Counted::Nothing;
  bool after_fit_ = false;
};

/// refine and collect on a part's counted_values (a block swapped out).
inline void refine_values(const std::vector<double>& values, const normal_field::MedianBucket& where,
                          normal_field::MedianHistogram& hist) {
  normal_field::count_for_median(static_cast<int>(values.size()), [&](int i) { return values[i]; }, [](int) { return true; }, 1,
                                 hist, where);
}
inline void collect_values(const std::vector<double>& values, const normal_field::MedianBucket& where,
                           std::vector<double>& out) {
  for (double x : values)
    if (where.holds(x)) out.push_back(x);
}

/// The median of the values counted into `hist` by the last step on all parts: the bucket
/// of the top 16 bits, within it the bucket of the top 32 bits (parts.refine), whose values
/// the parts hand over (parts.collect).
template <class Parts>
double median_over_parts(Parts& parts, const normal_field::MedianHistogram& hist) {
  // A bucket of up to a million values (8 MB) is handed over as it is; the second
  // histogram, a pass over all values, pays only on larger meshes (~3% of the 1M-vertex run).
  constexpr long long kHandOver = 1 << 20;
  const normal_field::MedianBucket top = normal_field::narrow_median({}, hist);
  if (top.count == 0) return 0;
  normal_field::MedianBucket where = top;
  if (top.size > kHandOver) {
    normal_field::MedianHistogram next;
    parts.refine(top, next);
    where = normal_field::narrow_median(top, next);
  }
  // Reserved at their count: grown by doubling, the bucket (~250 000 values on the 1M cube)
  // was the default's peak with a copy and up to twice its size (docs/limits.md).
  std::vector<double> values;
  values.reserve(static_cast<size_t>(where.size));
  parts.collect(where, values);
  return normal_field::select_median(where, values);
}

/// The record of the data's evidence for the ridges (NormalMrfResult::ridge_creases) from the
/// sums of every part.
inline RidgeCreases crease_support(const model::RidgeCreaseSums& s) {
  RidgeCreases c;
  c.vertices = s.vertices;
  if (s.vertices == 0) return c;
  const double n = static_cast<double>(s.vertices);
  c.mean_gain = s.gain.value() / n;
  c.gain_error = std::sqrt(std::max(0.0, s.square.value() / n - c.mean_gain * c.mean_gain) / n);
  return c;
}

/// \brief The rounds of smooth_normal_mrf on `parts`, options validated: the trace and
/// whether it stopped above the move bound (positions and labels stay in the parts).
/// `Parts` has each(f), calling f(NormalRoundsPart&) on every part (of this process);
/// combine(x) for a util::ExactSum, a MedianHistogram and RoundSums, which adds up the
/// other processes' shares (MPI; a no-op in one process); refine(where, hist) and
/// collect(where, out), NormalRoundsPart's over every part (and process); and end_round(), called
/// between rounds, which makes every part's positions those of the round's result.
template <class Parts>
NormalMrfResult run_normal_rounds(Parts& parts, const NormalMrfOptions& o, const MeshTotals& totals, double l) {
  using normal_field::MedianHistogram;
  NormalMrfResult r;
  const double faces = static_cast<double>(std::max(1LL, totals.faces));
  util::ExactSum area;
  parts.each([&](NormalRoundsPart& p) { area.add(p.area()); });
  parts.combine(area);
  double mean_area = area.value() / faces;
  for (int round = 1; round <= o.rounds; ++round) {
    // A fixed threshold applies from the second half of the rounds on: the first half
    // denoises with the adaptive threshold, which keeps every feature, so that noise on a
    // ridge does not push some of its edges below phi_0 and unzip it (thesis 11.2: the order
    // of denoising and labeling matters on noisy input).
    const bool fixed = o.phi0 && 2 * round > o.rounds;
    const bool bias = o.bias_correction && totals.faces > 0;
    auto hist = std::make_unique<MedianHistogram>();
    parts.each([&, round, mean_area](NormalRoundsPart& p) { p.start_round(round, mean_area, fixed ? nullptr : hist.get()); });
    parts.combine(*hist);
    double phi0 = 0;
    for (int k = 0; k < o.label_updates; ++k) {
      // The median dihedral angle of the interior edges: most edges lie in smooth parts, so
      // it measures the noise left in the normals.
      phi0 = fixed ? *o.phi0 : std::max(o.min_phi0, o.threshold_factor * median_over_parts(parts, *hist));
      const bool last = k + 1 == o.label_updates;
      const Counted then = !last ? (fixed ? Counted::Nothing : Counted::Angles) : (bias ? Counted::Residuals : Counted::Nothing);
      hist = std::make_unique<MedianHistogram>();
      parts.each([&, phi0, then](NormalRoundsPart& p) { p.label_and_smooth(phi0, fixed, then, hist.get()); });
      parts.combine(*hist);
    }
    const double floor = bias ? o.bias_gate * median_over_parts(parts, *hist) : 0.0;
    RoundSums sums;
    const bool last = round == o.rounds;
    parts.each([&, floor, phi0, last](NormalRoundsPart& p) { sums.add(p.correct_and_fit(floor, bias, phi0, last)); });
    parts.combine(sums);
    mean_area = sums.area.value() / faces;
    const double vertices = static_cast<double>(std::max(1LL, totals.vertices));
    const NormalMrfRound rec{round,
                             phi0,
                             sums.energy.value(),
                             static_cast<int>(sums.ridge_edges),
                             totals.vertices > 0 ? sums.move.value() / vertices / l : 0.0,
                             totals.vertices > 0 ? std::sqrt(sums.residual.value() / vertices) / l : 0.0,
                             sums.ridge_vertices.ridge,
                             sums.ridge_vertices.curve};
    r.trace.push_back(rec);
    if (last) r.ridge_creases = crease_support(sums.creases);
    if (rec.normal_move > o.stop_above_move) {
      r.stopped_above_move = true;
      break;
    }
    if (round < o.rounds) parts.end_round();
  }
  return r;
}

}  // namespace mrfmesh::solve
