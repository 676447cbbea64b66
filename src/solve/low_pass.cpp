// Taubin low-pass with the filter and its iterations chosen by SURE (low_pass.h).
#include "mrfmesh/low_pass.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise_estimate.h"
#include "model/discrepancy.h"
#include "sample/threads.h"
#include "solve/checks.h"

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

// The neighbour weights of one weighting, aligned with neighbours.indices.
std::vector<double> umbrella_weights(const Csr& neighbours, const Positions& X0, UmbrellaWeights kind) {
  std::vector<double> w(neighbours.indices.size(), 1.0);
  if (kind == UmbrellaWeights::Uniform) return w;
  for (int v = 0; v < neighbours.rows(); ++v)
    for (int j = neighbours.offsets[v]; j < neighbours.offsets[v + 1]; ++j)
      w[j] = 1.0 / std::max((X0.row(v) - X0.row(neighbours.indices[j])).norm(), kShortestEdge);
  return w;
}

// One step Y <- Y + c (L Y) of the umbrella Laplacian on both arrays of `in` (the positions
// and the probe: the same linear filter), Jacobi: every vertex reads the previous values
// only. One pass over the neighbour lists for both.
void umbrella_step(const Csr& neighbours, const std::vector<double>& w, const std::vector<std::uint8_t>& movable,
                   double c, int threads, const Positions& X, const Positions& B, Positions& X_out, Positions& B_out) {
  X_out.resize(X.rows(), 3);
  B_out.resize(B.rows(), 3);
  const int n = neighbours.rows();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < n; ++v) {
    const int begin = neighbours.offsets[v], end = neighbours.offsets[v + 1];
    if (!movable[v] || begin == end) {
      X_out.row(v) = X.row(v);
      B_out.row(v) = B.row(v);
      continue;
    }
    Vec3 mx = Vec3::Zero(), mb = Vec3::Zero();
    double sum = 0;
    for (int j = begin; j < end; ++j) {
      const int u = neighbours.indices[j];
      mx += w[j] * Vec3(X.row(u));
      mb += w[j] * Vec3(B.row(u));
      sum += w[j];
    }
    X_out.row(v) = (Vec3(X.row(v)) + c * (mx / sum - Vec3(X.row(v)))).transpose();
    B_out.row(v) = (Vec3(B.row(v)) + c * (mb / sum - Vec3(B.row(v)))).transpose();
  }
}

// One filter of the bank: its iterate, its probe image and the best iterate so far.
struct Chain {
  const std::vector<double>* weights = nullptr;
  double mu = 0;
  Positions X, Sb;
  LowPassResult best;
  double best_risk = std::numeric_limits<double>::infinity();
  int since_best = 0;
  bool done = false;
};

}  // namespace

const char* weights_name(UmbrellaWeights weights) {
  return weights == UmbrellaWeights::Uniform ? "uniform" : "inverse-distance";
}

LowPassResult low_pass(const Mesh& mesh, const Topology& t, const LowPassOptions& o) {
  require(std::isfinite(o.sigma) && o.sigma >= 0, "the low-pass noise sigma must be >= 0 (0 = estimated)");
  require(std::isfinite(o.lambda) && o.lambda > 0 && o.lambda < 1, "the low-pass lambda must be in (0, 1)");
  require(!o.pass_bands.empty() && !o.weightings.empty(), "give at least one pass band and one weighting");
  for (double band : o.pass_bands)
    require(std::isfinite(band) && band > 0 && band < 1 / o.lambda, "the pass band must be in (0, 1/lambda)");
  require(o.max_iterations >= 0 && o.patience >= 1, "iteration counts must be >= 0 (patience >= 1)");
  require(!std::isnan(o.max_normal_move) && o.max_normal_move >= 0, "the move bound must be >= 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    require(v >= 0 && v < mesh.num_vertices(), "pinned vertex " + std::to_string(v) + " does not exist");
  const int threads = sample::resolve_threads(o.threads);
  const double l = solve::unit_length(t, mesh.V);

  LowPassResult r;
  r.V = mesh.V;  // bit for bit the input when no iterate is taken
  r.sigma = o.sigma > 0 ? o.sigma : estimate_noise(mesh, t, threads).sigma;
  if (!(r.sigma > 0)) return r;
  const double s2 = r.sigma * r.sigma;

  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;
  int free_vertices = 0;
  for (std::uint8_t m : movable) free_vertices += m;
  if (free_vertices == 0) return r;

  const Positions X0 = mesh.V / l;  // on the mesh scaled to l = 1: the risk and the bound are scale-free
  // The probe: a random sign along each vertex normal, so that b . S_k b estimates the trace
  // of the filter restricted to the normals (the directions the risk measures).
  Positions probe = vertex_normals(X0, mesh.F);
  for (Eigen::Index v = 0; v < X0.rows(); ++v) probe.row(v) *= movable[v] ? rademacher(static_cast<std::uint64_t>(v)) : 0.0;

  // The neighbours of each vertex, in vertex_edges order (the same sums as through the edges).
  const Csr neighbours = build_csr(t.num_vertices, [&t](auto&& emit) {
    for (int v = 0; v < t.num_vertices; ++v)
      for (int e : t.vertex_edges.row(v)) emit(v, t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
  });
  std::vector<std::vector<double>> weights;
  for (UmbrellaWeights kind : o.weightings) weights.push_back(umbrella_weights(neighbours, X0, kind));
  // The bank: one chain per weighting and pass band, stepped together; each stops on its own.
  std::vector<Chain> chains;
  for (size_t i = 0; i < o.weightings.size(); ++i)
    for (double band : o.pass_bands) {
      Chain& ch = chains.emplace_back();
      ch.weights = &weights[i];
      ch.mu = 1.0 / (band - 1.0 / o.lambda);  // negative: the inflating step
      ch.X = X0;
      ch.Sb = probe;
      ch.best.pass_band = band;
      ch.best.weights = o.weightings[i];
    }
  std::vector<double> trace_terms(X0.rows());
  Positions tmp_x, tmp_b;  // the step's output, swapped in: one pair for the whole bank
  Positions face_normals;  // scratch of the move bound
  for (int it = 1; it <= o.max_iterations; ++it) {
    bool active = false;
    for (Chain& ch : chains) {
      if (ch.done) continue;
      active = true;
      for (double c : {o.lambda, ch.mu}) {
        umbrella_step(neighbours, *ch.weights, movable, c, threads, ch.X, ch.Sb, tmp_x, tmp_b);
        ch.X.swap(tmp_x);
        ch.Sb.swap(tmp_b);
      }
      const double move = model::normal_residual_rms(t, mesh.F, ch.X, X0, threads, face_normals);
      if (move > o.max_normal_move) {
        ch.best.capped = true;
        ch.done = true;
        continue;
      }
#pragma omp parallel for schedule(static) num_threads(threads)
      for (Eigen::Index v = 0; v < X0.rows(); ++v) trace_terms[v] = probe.row(v).dot(ch.Sb.row(v));
      double trace = 0;  // in vertex order: the same for any thread count
      for (double x : trace_terms) trace += x;
      // R(k) / n; pinned vertices neither move nor carry probe, so n counts the free ones.
      const double rss = move * move * static_cast<double>(X0.rows());
      const double risk = (rss + 2 * s2 * trace) / free_vertices - s2;
      if (risk < ch.best_risk) {
        ch.best_risk = risk;
        ch.since_best = 0;
        ch.best.V = ch.X;
        ch.best.iterations = it;
        ch.best.risk = risk;
        ch.best.normal_move = move;
      } else if (++ch.since_best >= o.patience) {
        ch.done = true;
      }
    }
    if (!active) break;
  }
  // The chain of lowest risk (the first on a tie; none when no chain took an iterate).
  Chain* kept = nullptr;
  for (Chain& ch : chains)
    if (ch.best.iterations > 0 && (!kept || ch.best.risk < kept->best.risk)) kept = &ch;
  if (!kept) {
    for (const Chain& ch : chains) r.capped = r.capped || ch.best.capped;
    return r;
  }
  const double sigma = r.sigma;
  r = std::move(kept->best);
  r.sigma = sigma;
  r.V *= l;
  return r;
}

}  // namespace mrfmesh
