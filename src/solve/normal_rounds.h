#pragma once
// The rounds of the default's piecewise-flat model (normal_mrf.h) as steps between its
// global statistics: the mean face area, the median angle of every label update, the median
// residual of the bias correction and the round's record. Every step is local to a part of
// the mesh (NormalRoundsPart); run_normal_rounds runs the steps on all parts and combines
// their statistics, exactly and in no particular order (util::ExactSum, solve/median.h).
// In core the mesh is one part that owns everything (normal_mrf.cpp); out of core and under
// MPI it is a set of blocks with halos (block/), which therefore give the same bits.
// Internal to src/.

#include <cstdint>
#include <vector>

#include "mesh/ownership.h"
#include "mrfmesh/normal_mrf.h"
#include "solve/median.h"
#include "solve/normal_field.h"
#include "util/exact_sum.h"

namespace mrfmesh::solve {

/// Counts of the whole mesh that the statistics divide by.
struct MeshTotals {
  long long vertices = 0, faces = 0;
};

/// A part's share of a round's record (NormalMrfRound): sums over the elements it owns.
struct RoundSums {
  util::ExactSum energy, move, residual;
  long long ridge_edges = 0;
  void add(const RoundSums& o) {
    energy.add(o.energy);
    move.add(o.move);
    residual.add(o.residual);
    ridge_edges += o.ridge_edges;
  }
};

/// The state of the rounds on one part of the mesh: positions, the normal field, scratch.
/// `mesh` holds the data positions (V0 of the likelihood and of the move bound) and the
/// faces, `t` its topology, `movable` one flag per vertex (0 = pinned), `l` the mean edge
/// length of the whole mesh. The steps are called in the order of run_normal_rounds.
class NormalRoundsPart {
 public:
  NormalRoundsPart(const Mesh& mesh, const Topology& t, Ownership owned, std::vector<std::uint8_t> movable,
                   const NormalMrfOptions& options, int threads, double l);

  util::ExactSum begin_round();                        ///< data normals and areas; the owned faces' area
  void weigh_and_unfold(double mean_area, int round);   ///< data weights, unfold, n = m, angles
  void count_angles(normal_field::MedianHistogram& hist) const;
  void collect_angles(const normal_field::MedianBucket& where, std::vector<double>& out) const;
  void label_and_smooth(double phi0, bool fixed, bool then_angles);  ///< label step, normal sweeps
  void smooth_residual();                              ///< bias correction, first half
  void count_residuals(normal_field::MedianHistogram& hist) const;
  void collect_residuals(const normal_field::MedianBucket& where, std::vector<double>& out) const;
  RoundSums correct_and_fit(double bias_floor, bool correct);  ///< bias correction, vertex step, record

  /// Positions of the part: the current iterate (a block's halo rows are rewritten from
  /// their owners between rounds).
  Positions& positions() { return V_; }
  /// The edge labels of the last label step.
  std::vector<double>& labels() { return field_.eps; }

 private:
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
  std::vector<std::uint8_t> folded_, face_folded_;
};

/// The median over all parts of `value` as counted by `count` and collected by `collect`.
template <class Parts, class Count, class Collect>
double median_over_parts(Parts& parts, Count count, Collect collect) {
  normal_field::MedianHistogram hist;
  parts.each([&](NormalRoundsPart& p) { count(p, hist); });
  const normal_field::MedianBucket where = normal_field::locate_median(hist);
  std::vector<double> values;
  if (where.count > 0) parts.each([&](NormalRoundsPart& p) { collect(p, where, values); });
  return normal_field::select_median(where, values);
}

/// \brief The rounds of smooth_normal_mrf on `parts`, options validated: the trace and
/// whether it stopped above the move bound (positions and labels stay in the parts).
/// `Parts` has each(f), calling f(NormalRoundsPart&) on every part, and end_round(), called
/// between rounds, which makes every part's positions those of the round's result.
template <class Parts>
NormalMrfResult run_normal_rounds(Parts& parts, const NormalMrfOptions& o, const MeshTotals& totals, double l) {
  NormalMrfResult r;
  for (int round = 1; round <= o.rounds; ++round) {
    util::ExactSum area;
    parts.each([&](NormalRoundsPart& p) { area.add(p.begin_round()); });
    const double mean_area = area.value() / static_cast<double>(std::max(1LL, totals.faces));
    parts.each([&](NormalRoundsPart& p) { p.weigh_and_unfold(mean_area, round); });
    // A fixed threshold applies from the second half of the rounds on: the first half
    // denoises with the adaptive threshold, which keeps every feature, so that noise on a
    // ridge does not push some of its edges below phi_0 and unzip it (thesis 11.2: the order
    // of denoising and labeling matters on noisy input).
    const bool fixed = o.phi0 && 2 * round > o.rounds;
    const bool bias = o.bias_correction && totals.faces > 0;
    double phi0 = 0;
    for (int k = 0; k < o.label_updates; ++k) {
      // The median dihedral angle of the interior edges: most edges lie in smooth parts, so
      // it measures the noise left in the normals.
      phi0 = fixed ? *o.phi0
                   : std::max(o.min_phi0,
                              o.threshold_factor * median_over_parts(
                                                       parts, [](auto& p, auto& h) { p.count_angles(h); },
                                                       [](auto& p, auto& w, auto& out) { p.collect_angles(w, out); }));
      const bool last = k + 1 == o.label_updates;
      parts.each([&](NormalRoundsPart& p) {
        p.label_and_smooth(phi0, fixed, !last);
        if (last && bias) p.smooth_residual();
      });
    }
    const double floor =
        bias ? o.bias_gate * median_over_parts(
                                 parts, [](auto& p, auto& h) { p.count_residuals(h); },
                                 [](auto& p, auto& w, auto& out) { p.collect_residuals(w, out); })
             : 0.0;
    RoundSums sums;
    parts.each([&](NormalRoundsPart& p) { sums.add(p.correct_and_fit(floor, bias)); });
    const double vertices = static_cast<double>(std::max(1LL, totals.vertices));
    const NormalMrfRound rec{round,
                             phi0,
                             sums.energy.value(),
                             static_cast<int>(sums.ridge_edges),
                             totals.vertices > 0 ? sums.move.value() / vertices / l : 0.0,
                             totals.vertices > 0 ? std::sqrt(sums.residual.value() / vertices) / l : 0.0};
    r.trace.push_back(rec);
    if (rec.normal_move > o.stop_above_move) {
      r.stopped_above_move = true;
      break;
    }
    if (round < o.rounds) parts.end_round();
  }
  return r;
}

}  // namespace mrfmesh::solve
