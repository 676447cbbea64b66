#pragma once
// The pieces of the SURE low-pass (mrfmesh/low_pass.h) that act on a part of a mesh: the
// whole mesh in core, or one block with its halo (block/blocked_low_pass.h). One place for
// the filter's step, its weights and probes, and the risk with its stopping rule, so that a
// mesh smoothed in blocks gives the in-core bits. Internal to src/.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "mesh/ownership.h"
#include "model/discrepancy.h"
#include "mrfmesh/low_pass.h"
#include "mrfmesh/topology.h"
#include "util/exact_sum.h"

namespace mrfmesh::solve::lowpass {

/// Positions (columns 0-2, mesh scaled to mean edge length 1) and the probe's image
/// (columns 3-5) side by side: the filter is linear and the same for both, and one row holds
/// everything a neighbour contributes (the step is memory-bound).
using Pair = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

/// The neighbours of every vertex in vertex_edges order (the same sums as through the edges).
Csr neighbour_lists(const Topology& t);

/// The neighbour weights of one weighting, aligned with neighbours.indices (neighbour_lists
/// of t, built from the faces F), normalised to sum 1 over each vertex's neighbours. X: the
/// positions the weights are measured on (the input; for Cotangent the pilot).
std::vector<double> umbrella_weights(const Topology& t, const Triangles& F, const Csr& neighbours, model::PositionsView X,
                                     UmbrellaWeights kind);

/// Row v of the start: V.row(v) / l and, when movable, the three Rademacher probes of the
/// vertex with global index `id` (a fixed hash of it: the same on every run, thread count and
/// block), else zeros.
void start_row(Pair& start, Eigen::Index v, const Vec3& x, double l, bool movable, std::uint64_t id);

/// One step Y <- Y + c (L Y) of the umbrella Laplacian on both halves of Y. Jacobi: every
/// vertex reads the previous values only. Vertices not movable, or without neighbours, stay.
void umbrella_step(const Csr& neighbours, const std::vector<double>& w, const std::vector<std::uint8_t>& movable, double c,
                   int threads, const Pair& Y, Pair& out);

/// mu of the lambda|mu pair with pass band k_pb = 1/lambda + 1/mu (negative: the inflating step).
inline double taubin_mu(double lambda, double band) { return 1.0 / (band - 1.0 / lambda); }

/// What one iteration of a chain adds to its risk, summed exactly over the owned vertices
/// (the parts' sums add up to the whole mesh's): the squared move along the iterate's own
/// normals (model/discrepancy.h), z^T s_k(W) z of the three probes, and, when asked for, the
/// sum of squares of the vertices' risk terms r_v = move_v^2 + 2 sigma^2 (z^T s_k(W) z)_v / 3
/// (the risk's standard error, risk_error).
struct IterationSums {
  util::ExactSum move, trace, square;
  void add(const IterationSums& o) {
    move.add(o.move);
    trace.add(o.trace);
    square.add(o.square);
  }
};

/// The sums of iterate Y (start: the part's start rows) over the vertices `owned` reports;
/// the square only with `square` (it costs a third exact sum per vertex), s2 = sigma^2.
/// `spare`: rows whose values are not needed (the step's scratch between iterations): the faces'
/// area normals are put there when they fit (#F <= 2 rows: every closed mesh of genus 0 or 1),
/// else in an array of their own (48 bytes per vertex of the low-pass's peak otherwise).
IterationSums iteration_sums(const Topology& t, const Triangles& F, const Pair& start, const Pair& Y, const Ownership& owned,
                             double s2, bool square, int threads, Pair& spare);

/// One chain's risk over its iterations and its stop (thesis-free: C. Stein 1981, SURE):
///   R(k) / n = (|N^T (X_k - X_0)|^2 + 2 sigma^2 tr s_k(W)) / n_free - sigma^2,
/// tr s_k(W) as the mean of the three probes. The chain stops after `patience` iterations
/// without a lower risk, or at max_iterations. Fed the sums of iterations 1, 2, ... in turn.
///
/// The first iterate stands for the segment X_t = X_0 + t (X_1 - X_0), t in (0, 1]: the
/// relaxed first step, the linear filter (1 - t) I + t s_1(W). One lambda|mu pair is the
/// least a chain can otherwise smooth, and on a mesh with little noise it is far more than
/// the noise asks for (the clean turbine: noise 0.00015 l, one pair moved it 0.014 l and 1.5
/// deg). Along the segment the trace is linear in t and the move, to first order, t times
/// the first pair's, so with M = |N^T (X_1 - X_0)|^2 / n_free and d = tr s_1(W) / n_free
///   R(t) / n = t^2 M + 2 sigma^2 (1 - t + t d) - sigma^2,
/// lowest at t* = sigma^2 (1 - d) / M. When t* < 1 the first iterate is X_{t*}, with that
/// risk (first_step() = t*); later iterates are whole pairs (docs/defaults.md, step 4).
///
/// The discrepancy bound (LowPassOptions::max_normal_move, docs/defaults.md, step 4b): no
/// iterate moves the surface further than the bound, measured as the RMS move along the
/// normals. A first iterate beyond it is shortened to it (t = bound / its move, the move
/// being linear in t to first order); a later one beyond it has infinite risk.
///
/// The iterate kept is not always the lowest: by the one-standard-error rule (Breiman et al.
/// 1984; Hastie, Tibshirani and Friedman, "The Elements of Statistical Learning", 7.10) it is
/// the fewest pairs, from two on, whose risk is within one standard error of the lowest (the
/// error of the lowest, risk_error; the sums must carry their squares). The risk is an
/// estimate (three probes of the trace, the measured sigma); more smoothing that it does not
/// show to be better is not taken.
class ChainRisk {
 public:
  ChainRisk(double s2, long long vertices, long long free_vertices, const LowPassOptions& o)
      : s2_(s2), cap_(o.max_normal_move), vertices_(vertices), free_(free_vertices), patience_(o.patience), max_(o.max_iterations) {}

  /// Whether the chain takes another iteration.
  bool wants_more() const { return iterations_ < max_ && since_best_ < patience_; }
  /// Takes iteration iterations() + 1; true when it is the best so far.
  bool add(const IterationSums& s);
  int iterations() const { return iterations_; }
  int best_iteration() const { return best_iteration_; }  ///< the lowest risk's; 0 when none beat infinity
  double best_risk() const { return best_risk_; }
  /// The iterate kept (the one-standard-error rule, above): 0 when none beat infinity.
  int kept_iteration() const;
  double kept_risk() const { return kept_iteration() > 0 ? risks_[kept_iteration() - 1] : best_risk_; }
  /// RMS move along the normals of the kept iterate
  double kept_move() const { return kept_iteration() > 0 ? moves_[kept_iteration() - 1] : 0.0; }
  /// The fraction t of the first pair the kept iterate takes (relaxed_step): below 1 only
  /// when it is the first.
  double first_step() const { return kept_iteration() == 1 ? first_step_ : 1.0; }

 private:
  double s2_;
  double cap_;  // LowPassOptions::max_normal_move
  long long vertices_, free_;
  int patience_, max_;
  int iterations_ = 0, since_best_ = 0, best_iteration_ = 0;
  double best_risk_ = std::numeric_limits<double>::infinity(), best_error_ = 0, first_step_ = 1;
  std::vector<double> risks_, moves_;  // per iteration
};

/// The relaxed first step t* of ChainRisk, in (0, 1]: sigma^2 (1 - d) / M clamped to 1, for
/// the first pair's mean squared move M and mean trace d (1 when M is 0).
double relaxed_step(double s2, double mean_move, double mean_trace);

/// Y <- start + t (Y - start), every column (positions and probes: the filter is linear):
/// the relaxed first step's iterate from the first pair's Y; nothing when t is 1.
void relax(const Pair& start, double t, Pair& Y);

/// The standard error of a chain's risk `risk` (ChainRisk::best_risk) from the square sum of
/// the same iterate (iteration_sums): the standard deviation of the vertices' terms r_v over
/// sqrt(n_free). Neighbours' terms are correlated, so it is a lower bound.
double risk_error(const util::ExactSum& square, double risk, double s2, long long free_vertices);

/// What the bank keeps of one chain: its filter and its best iterate's risk.
struct ChainChoice {
  UmbrellaWeights weights = UmbrellaWeights::Uniform;
  double band = 0;
  int iterations = 0;  ///< 0: the chain beat no risk (never kept)
  double risk = 0, move = 0;
  double first_step = 1;  ///< ChainRisk::first_step: the first pair relaxed (iterations 1 only)
};

/// The chain's choice from its risk: its kept iterate, risk, move and first step.
inline ChainChoice chain_choice(UmbrellaWeights kind, double band, const ChainRisk& risk) {
  return {kind, band, risk.kept_iteration(), risk.kept_risk(), risk.kept_move(), risk.first_step()};
}

/// The chain whose best iterate is the cotangent weights' pilot: the lowest risk of `chains`
/// (the first on a tie; the chains before the cotangent ones), -1 when none took an iterate.
int pilot_chain(const std::vector<ChainChoice>& chains);

/// The bank's order, one place for the bank in core and in blocks: `run(kind)` runs the chains
/// of one weighting (every pass band) and appends them to `chains`. First every weighting but
/// Cotangent; then, when the options hold Cotangent and a chain took an iterate,
/// `pilot(pilot_chain(chains))` makes that chain's best iterate the pilot, and the cotangent
/// chains run on it.
template <class Run, class Pilot>
void run_bank(const LowPassOptions& o, const std::vector<ChainChoice>& chains, Run&& run, Pilot&& pilot) {
  for (UmbrellaWeights kind : o.weightings)
    if (kind != UmbrellaWeights::Cotangent) run(kind);
  if (std::find(o.weightings.begin(), o.weightings.end(), UmbrellaWeights::Cotangent) == o.weightings.end()) return;
  const int p = pilot_chain(chains);
  if (p < 0) return;
  pilot(p);
  for (UmbrellaWeights kind : o.weightings)
    if (kind == UmbrellaWeights::Cotangent) run(kind);
}

/// The fields of a LowPassResult that describe chain c (all but V and sigma).
void describe_chain(const ChainChoice& c, LowPassResult& r);

/// The chain the bank keeps, as an index into `chains` (in the bank's order), or -1 when none
/// took an iterate: the lowest risk (the first on a tie), except that the uniform umbrella is
/// preferred when its lowest risk is within one standard error of the lowest. Its filter is
/// linear in the data, so SURE is unbiased for it; the inverse-distance weights follow the
/// noise, and the fixed-weight probes leave their part of the divergence out (by finite
/// differences it is larger, docs/defaults.md, step 4), so that filter's risk reads low. A tie
/// within the estimate's own error goes to the filter whose risk is exact.
/// `error(i)`: the standard error of chain i's risk (risk_error; the caller reruns the chain),
/// asked for at most once, for the lowest chain, and only when that is not uniform.
int choose_chain(const std::vector<ChainChoice>& chains, const std::function<double(int)>& error);

}  // namespace mrfmesh::solve::lowpass
