// Taubin low-pass with the filter and its iterations chosen by SURE (low_pass.h).
#include "mrfmesh/low_pass.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mesh/reorder.h"
#include "mrfmesh/noise_estimate.h"
#include "model/discrepancy.h"
#include "util/threads.h"
#include "solve/checks.h"
#include "solve/low_pass_chain.h"
#include "solve/ordered.h"

namespace mrfmesh {
namespace {

using solve::require;

using solve::lowpass::Pair;
using solve::lowpass::umbrella_step;
namespace lowpass = solve::lowpass;

// What every chain of the bank reads.
struct ChainInput {
  const Csr& neighbours;
  const std::vector<std::uint8_t>& movable;
  const Pair& start;  // positions (l = 1) and probes
  const Topology& t;
  const Triangles& F;
  double s2;          // sigma^2
  int free_vertices;
  const LowPassOptions& o;
  int threads;
};

// One filter of the bank (a weighting and a pass band) from the input until its risk stops
// improving (lowpass::ChainRisk): its kept iterate and that iterate's risk.
lowpass::ChainChoice run_chain(const ChainInput& in, const std::vector<double>& weights, UmbrellaWeights kind, double band) {
  const double mu = lowpass::taubin_mu(in.o.lambda, band);
  lowpass::ChainRisk risk(in.s2, in.start.rows(), in.free_vertices, in.o);
  Pair Y = in.start, scratch;  // scratch: the step's output, swapped in
  while (risk.wants_more()) {
    for (double c : {in.o.lambda, mu}) {
      umbrella_step(in.neighbours, weights, in.movable, c, in.threads, Y, scratch);
      Y.swap(scratch);
    }
    // The move along the iterate's own normals (the input's noisy normals made SURE stop far
    // too early on bunny 0.3: 17.95 deg against 3.22) and the probes' trace. Pinned vertices
    // neither move nor carry probe, so the risk counts the free ones.
    // With the squares: the one-standard-error rule reads the error of the lowest risk.
    risk.add(lowpass::iteration_sums(in.t, in.F, in.start, Y, Ownership{}, in.s2, true, in.threads, scratch));
  }
  return lowpass::chain_choice(kind, band, risk);
}

// Chain c again to its best iterate (its weights measured on X): the positions into V (mesh
// scaled to l = 1), and the standard error of its risk (lowpass::risk_error).
// V's old rows are dropped first and the step's scratch before V is filled: neither is live
// beside the chain's own arrays (24 and 48 bytes per vertex of the peak on the 1M torus).
double rerun_chain(const ChainInput& in, const lowpass::ChainChoice& c, model::PositionsView X, Positions& V) {
  V = Positions();
  const std::vector<double> weights = lowpass::umbrella_weights(in.t, in.F, in.neighbours, X, c.weights);
  const double mu = lowpass::taubin_mu(in.o.lambda, c.band);
  Pair Y = in.start, scratch;
  for (int k = 0; k < c.iterations; ++k)
    for (double step : {in.o.lambda, mu}) {
      umbrella_step(in.neighbours, weights, in.movable, step, in.threads, Y, scratch);
      Y.swap(scratch);
    }
  if (c.iterations == 1) lowpass::relax(in.start, c.first_step, Y);
  const lowpass::IterationSums sums =
      lowpass::iteration_sums(in.t, in.F, in.start, Y, Ownership{}, in.s2, true, in.threads, scratch);
  scratch = Pair();
  V = Y.leftCols<3>();
  return lowpass::risk_error(sums.square, c.risk, in.s2, in.free_vertices);
}

}  // namespace

const char* weights_name(UmbrellaWeights weights) {
  switch (weights) {
    case UmbrellaWeights::Uniform: return "uniform";
    case UmbrellaWeights::InverseDistance: return "inverse-distance";
    case UmbrellaWeights::Cotangent: return "cotangent";
  }
  return "?";
}

void solve::validate_low_pass(const LowPassOptions& o, int num_vertices) {
  require(std::isfinite(o.sigma) && o.sigma >= 0, "the low-pass noise sigma must be >= 0 (0 = estimated)");
  require(std::isfinite(o.lambda) && o.lambda > 0 && o.lambda < 1, "the low-pass lambda must be in (0, 1)");
  require(!o.pass_bands.empty() && !o.weightings.empty(), "give at least one pass band and one weighting");
  require(std::any_of(o.weightings.begin(), o.weightings.end(), [](UmbrellaWeights w) { return w != UmbrellaWeights::Cotangent; }),
          "the cotangent weighting needs another weighting: its angles are measured on their best iterate");
  for (double band : o.pass_bands)
    require(std::isfinite(band) && band > 0 && band < 1 / o.lambda, "the pass band must be in (0, 1/lambda)");
  require(o.max_iterations >= 0 && o.patience >= 1, "iteration counts must be >= 0 (patience >= 1)");
  require(!std::isnan(o.max_normal_move) && o.max_normal_move >= 0, "the low-pass move bound must be >= 0 (infinity: none)");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    require(v >= 0 && v < num_vertices, "pinned vertex " + std::to_string(v) + " does not exist");
}

namespace {

// The filter bank on a mesh whose vertices are in a cache-friendly order (low_pass below):
// options validated, sigma > 0, pins in this mesh's numbering.
LowPassResult low_pass_in_order(const Mesh& mesh, const Topology& t, const LowPassOptions& o) {
  const int threads = util::resolve_threads(o.threads);
  const double l = solve::unit_length(t, mesh.V);

  LowPassResult r;
  r.sigma = o.sigma;
  // r.V is the input bit for bit when no iterate is taken: set on the way out, not held
  // meanwhile (24 bytes per vertex of the peak).
  const double s2 = r.sigma * r.sigma;

  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;
  int free_vertices = 0;
  for (std::uint8_t m : movable) free_vertices += m;
  if (free_vertices == 0) {
    r.V = mesh.V;
    return r;
  }

  // The trace. The filter acts on each coordinate alike, S_k = s_k(W) (x) I_3, so for unit
  // normals tr(N^T S_k N) = sum_v n_v^T s_k(W)_vv n_v = tr s_k(W): the normals drop out, and
  // the three columns carry three independent Rademacher probes of the scalar filter (their
  // mean has a third of the variance of one probe, at no extra cost).
  // The positions on the mesh scaled to l = 1 (the risk is scale-free) are stored once, as
  // start's first three columns, next to the probes.
  Pair start(mesh.V.rows(), 6);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    lowpass::start_row(start, v, mesh.V.row(v).transpose(), l, movable[v] != 0, static_cast<std::uint64_t>(v));

  const Csr neighbours = lowpass::neighbour_lists(t);
  const model::PositionsView X0 = start.leftCols<3>();
  // The bank: one chain per weighting and pass band, each run to its own stop, one after the
  // other (one chain's iterate stays in cache); the cotangent chains last, on the pilot (the
  // best iterate of the others, lowpass::pilot_chain); then the kept one
  // (lowpass::choose_chain) again to its best iterate. The only iterate held is the last one
  // rerun (the pilot, or the lowest chain whose error was asked for).
  const ChainInput in{neighbours, movable, start, t, mesh.F, s2, free_vertices, o, threads};
  std::vector<lowpass::ChainChoice> chains;
  Positions pilot;  // the cotangent weights' positions
  int held = -1;    // the chain whose best iterate r.V holds (or `pilot`, while r.V is empty)
  double held_error = 0;
  const auto hold = [&](int i) {
    if (held == i && r.V.rows() == 0) r.V = pilot;  // the pilot chain's iterate, moved there (below)
    if (held != i) {
      held = i;
      const bool cot = chains[i].weights == UmbrellaWeights::Cotangent;
      held_error = rerun_chain(in, chains[i], cot ? model::PositionsView(pilot) : X0, r.V);
    }
    return held_error;
  };
  lowpass::run_bank(
      o, chains,
      [&](UmbrellaWeights kind) {
        // One weighting's weights at a time (6 doubles per vertex each).
        const bool cot = kind == UmbrellaWeights::Cotangent;
        const std::vector<double> weights = lowpass::umbrella_weights(t, mesh.F, neighbours, cot ? model::PositionsView(pilot) : X0, kind);
        for (double band : o.pass_bands) chains.push_back(run_chain(in, weights, kind, band));
      },
      [&](int p) {
        hold(p);
        pilot = std::move(r.V);  // not a copy: r.V is not needed while the cotangent chains run (24 bytes per vertex of the peak)
        r.V = Positions();
      });
  const int kept = lowpass::choose_chain(chains, hold);
  if (kept < 0) {  // no chain took an iterate
    r.V = mesh.V;
    return r;
  }
  hold(kept);
  lowpass::describe_chain(chains[kept], r);
  r.V *= l;
  return r;
}


}  // namespace

namespace solve {

LowPassResult low_pass_reordered(const Mesh& mesh, const reorder::Reordered& m, const LowPassOptions& o) {
  LowPassOptions po = o;
  po.pinned = m.pinned();
  LowPassResult r = low_pass_in_order(m.mesh(), m.topology(), po);
  if (r.iterations == 0) {
    r.V = mesh.V;  // bit for bit the input
    return r;
  }
  Positions V = m.to_caller(r.V);
  for (int v : o.pinned) V.row(v) = mesh.V.row(v);  // exactly: the scaling to l = 1 and back rounds
  r.V = std::move(V);
  return r;
}

}  // namespace solve

// The steps gather every neighbour's row; in file order those are scattered over the whole
// array (mesh/reorder.h), so the bank runs on the mesh in breadth-first order and the result
// is put back in the caller's order. The noise is measured on the caller's mesh.
LowPassResult low_pass(const Mesh& mesh, const Topology& t, const LowPassOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  solve::validate_low_pass(o, mesh.num_vertices());
  solve::unit_length(t, mesh.V);  // throws for a mesh without an edge of positive length
  LowPassOptions po = o;
  if (po.sigma == 0) po.sigma = estimate_noise(mesh, t, o.threads).sigma;  // on the caller's mesh
  if (!(po.sigma > 0)) {  // nothing measurable: unchanged
    LowPassResult r;
    r.V = mesh.V;
    return r;
  }
  const reorder::Reordered ordered(mesh, t, po.pinned);
  return solve::low_pass_reordered(mesh, ordered, po);
}

}  // namespace mrfmesh
