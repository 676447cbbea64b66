// Taubin low-pass with the filter and its iterations chosen by SURE (low_pass.h).
#include "mrfmesh/low_pass.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mesh/reorder.h"
#include "mrfmesh/noise_estimate.h"
#include "model/discrepancy.h"
#include "util/threads.h"
#include "solve/checks.h"
#include "solve/ordered.h"

namespace mrfmesh {
namespace {

using solve::require;

// Shortest edge length the inverse-distance weights divide by (mesh scaled to l = 1): a
// zero-length edge then ties its two vertices together instead of dividing by zero.
constexpr double kShortestEdge = 1e-9;

// A fixed Rademacher sign: +-1 from a SplitMix64 hash of i (no state, so the same for any
// thread count and on every run).
double rademacher(std::uint64_t i) {
  std::uint64_t z = i + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (z >> 63) ? 1.0 : -1.0;
}

// The neighbour weights of one weighting, aligned with neighbours.indices, normalised to sum
// 1 over each vertex's neighbours (once here rather than on every step).
std::vector<double> umbrella_weights(const Csr& neighbours, model::PositionsView X0, UmbrellaWeights kind) {
  std::vector<double> w(neighbours.indices.size(), 1.0);
  for (int v = 0; v < neighbours.rows(); ++v) {
    const int begin = neighbours.offsets[v], end = neighbours.offsets[v + 1];
    double sum = 0;
    for (int j = begin; j < end; ++j) {
      if (kind == UmbrellaWeights::InverseDistance)
        w[j] = 1.0 / std::max((X0.row(v) - X0.row(neighbours.indices[j])).norm(), kShortestEdge);
      sum += w[j];
    }
    for (int j = begin; j < end; ++j) w[j] /= sum;
  }
  return w;
}

// The positions (columns 0-2) and the probe's image (columns 3-5) side by side: the filter
// is linear and the same for both, and one row holds everything a neighbour contributes, so
// each neighbour costs one memory access instead of two (the step is memory-bound).
using Pair = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// One step Y <- Y + c (L Y) of the umbrella Laplacian on both halves of Y, w normalised
// (umbrella_weights). Jacobi: every vertex reads the previous values only.
void umbrella_step(const Csr& neighbours, const std::vector<double>& w, const std::vector<std::uint8_t>& movable,
                   double c, int threads, const Pair& Y, Pair& out) {
  out.resize(Y.rows(), 6);
  const int n = neighbours.rows();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < n; ++v) {
    const int begin = neighbours.offsets[v], end = neighbours.offsets[v + 1];
    if (!movable[v] || begin == end) {
      out.row(v) = Y.row(v);
      continue;
    }
    Vec6 mean = Vec6::Zero();
    for (int j = begin; j < end; ++j) mean += w[j] * Y.row(neighbours.indices[j]).transpose();
    out.row(v) = Y.row(v) + c * (mean.transpose() - Y.row(v));
  }
}

// Vertices summed by one task of the trace: fixed blocks, summed in block order, so the sum
// is the same for any thread count.
constexpr Eigen::Index kTraceBlock = 4096;

// The Hutchinson estimate of tr s_k(W): the mean over the three probes z of z^T s_k(W) z,
// with z in columns 3-5 of `start` and s_k(W) z in those of Y.
double probe_trace(const Pair& start, const Pair& Y, int threads) {
  const Eigen::Index n = Y.rows(), blocks = (n + kTraceBlock - 1) / kTraceBlock;
  std::vector<double> partial(static_cast<size_t>(blocks), 0.0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Eigen::Index b = 0; b < blocks; ++b) {
    double sum = 0;
    for (Eigen::Index v = b * kTraceBlock; v < std::min(n, (b + 1) * kTraceBlock); ++v)
      sum += start.block<1, 3>(v, 3).dot(Y.block<1, 3>(v, 3));
    partial[static_cast<size_t>(b)] = sum;
  }
  double trace = 0;
  for (double p : partial) trace += p;
  return trace / 3;
}

// What every chain of the bank reads.
struct ChainInput {
  const Csr& neighbours;
  const std::vector<std::uint8_t>& movable;
  const Pair& start;  // positions (l = 1) and probes
  model::PositionsView X0;  // the positions (l = 1): start's first three columns
  const Topology& t;
  const Triangles& F;
  double s2;          // sigma^2
  int free_vertices;
  const LowPassOptions& o;
  int threads;
};

// One filter of the bank (a weighting and a pass band) from the input until its risk has not
// improved for `patience` iterations: its best iterate (iterations 0 when none beat infinity).
LowPassResult run_chain(const ChainInput& in, const std::vector<double>& weights, double band) {
  const double mu = 1.0 / (band - 1.0 / in.o.lambda);  // negative: the inflating step
  LowPassResult best;
  best.pass_band = band;
  best.risk = std::numeric_limits<double>::infinity();
  Pair Y = in.start, scratch;  // scratch: the step's output, swapped in
  Positions face_normals;      // scratch of the normal move
  int since_best = 0;
  for (int it = 1; it <= in.o.max_iterations && since_best < in.o.patience; ++it) {
    for (double c : {in.o.lambda, mu}) {
      umbrella_step(in.neighbours, weights, in.movable, c, in.threads, Y, scratch);
      Y.swap(scratch);
    }
    // R(k) / n: the move along the iterate's own normals (model/discrepancy.h; the input's
    // noisy normals made SURE stop far too early on bunny 0.3: 17.95 deg against 3.22) and
    // the probe's trace in vertex order (the same for any thread count). Pinned vertices
    // neither move nor carry probe, so n counts the free ones.
    const double move = model::normal_residual_rms(in.t, in.F, Y.leftCols<3>(), in.X0, in.threads, face_normals);
    const double rss = move * move * static_cast<double>(in.X0.rows());
    const double trace = probe_trace(in.start, Y, in.threads);
    const double risk = (rss + 2 * in.s2 * trace) / in.free_vertices - in.s2;
    if (risk < best.risk) {
      since_best = 0;
      best.V = Y.leftCols<3>();
      best.iterations = it;
      best.risk = risk;
      best.normal_move = move;
    } else {
      ++since_best;
    }
  }
  return best;
}

}  // namespace

const char* weights_name(UmbrellaWeights weights) {
  return weights == UmbrellaWeights::Uniform ? "uniform" : "inverse-distance";
}

void solve::validate_low_pass(const LowPassOptions& o, int num_vertices) {
  require(std::isfinite(o.sigma) && o.sigma >= 0, "the low-pass noise sigma must be >= 0 (0 = estimated)");
  require(std::isfinite(o.lambda) && o.lambda > 0 && o.lambda < 1, "the low-pass lambda must be in (0, 1)");
  require(!o.pass_bands.empty() && !o.weightings.empty(), "give at least one pass band and one weighting");
  for (double band : o.pass_bands)
    require(std::isfinite(band) && band > 0 && band < 1 / o.lambda, "the pass band must be in (0, 1/lambda)");
  require(o.max_iterations >= 0 && o.patience >= 1, "iteration counts must be >= 0 (patience >= 1)");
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
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    start.block<1, 3>(v, 0) = mesh.V.row(v) / l;
    for (int k = 0; k < 3; ++k)
      start(v, 3 + k) = movable[v] ? rademacher(3 * static_cast<std::uint64_t>(v) + static_cast<std::uint64_t>(k)) : 0.0;
  }

  // The neighbours of each vertex, in vertex_edges order (the same sums as through the edges).
  const Csr neighbours = build_csr(t.num_vertices, [&t](auto&& emit) {
    for (int v = 0; v < t.num_vertices; ++v)
      for (int e : t.vertex_edges.row(v)) emit(v, t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
  });
  const model::PositionsView X0 = start.leftCols<3>();
  // The bank: one chain per weighting and pass band, each run to its own stop, one after the
  // other: one chain's iterate stays in cache, and only the best result so far is kept (not
  // every chain's), for the same choice as stepping them together.
  const ChainInput in{neighbours, movable, start, X0, t, mesh.F, s2, free_vertices, o, threads};
  std::optional<LowPassResult> kept;  // the chain of lowest risk (the first on a tie)
  for (size_t i = 0; i < o.weightings.size(); ++i) {
    // One weighting's weights at a time (6 doubles per vertex each).
    const std::vector<double> weights = umbrella_weights(neighbours, X0, o.weightings[i]);
    for (double band : o.pass_bands) {
      LowPassResult best = run_chain(in, weights, band);
      best.weights = o.weightings[i];
      if (best.iterations > 0 && (!kept || best.risk < kept->risk)) kept = std::move(best);
    }
  }
  if (!kept) {  // no chain took an iterate
    r.V = mesh.V;
    return r;
  }
  const double sigma = r.sigma;
  r = std::move(*kept);
  r.sigma = sigma;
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
