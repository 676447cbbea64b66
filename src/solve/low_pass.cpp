// Taubin low-pass with GCV-chosen iterations (low_pass.h).
#include "mrfmesh/low_pass.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "model/discrepancy.h"
#include "sample/threads.h"

namespace mrfmesh {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw UsageError(what);
}

// A fixed Rademacher probe: entry i is +-1 from a SplitMix64 hash of i (no state, so the
// same for any thread count and on every run).
double rademacher(std::uint64_t i) {
  std::uint64_t z = i + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (z >> 63) ? 1.0 : -1.0;
}

// One step Y <- Y + c (L Y - Y) of the umbrella Laplacian (mean of the neighbours) on both
// arrays of `in` (the positions and the probe: the same linear filter), Jacobi: every vertex
// reads the previous values only. One pass over the neighbour lists for both.
void umbrella_step(const Csr& neighbours, const std::vector<std::uint8_t>& movable, double c, int threads,
                   const Positions& X, const Positions& B, Positions& X_out, Positions& B_out) {
  X_out.resize(X.rows(), 3);
  B_out.resize(B.rows(), 3);
  const int n = neighbours.rows();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < n; ++v) {
    const auto around = neighbours.row(v);
    if (!movable[v] || around.empty()) {
      X_out.row(v) = X.row(v);
      B_out.row(v) = B.row(v);
      continue;
    }
    Vec3 mx = Vec3::Zero(), mb = Vec3::Zero();
    for (int u : around) {
      mx += Vec3(X.row(u));
      mb += Vec3(B.row(u));
    }
    mx /= static_cast<double>(around.size());
    mb /= static_cast<double>(around.size());
    X_out.row(v) = (Vec3(X.row(v)) + c * (mx - Vec3(X.row(v)))).transpose();
    B_out.row(v) = (Vec3(B.row(v)) + c * (mb - Vec3(B.row(v)))).transpose();
  }
}

// One filter of the bank: its iterate, its probe image and the best iterate so far.
struct Chain {
  double mu = 0;
  Positions X, Sb, tmp_x, tmp_b;
  LowPassResult best;
  double best_gcv = std::numeric_limits<double>::infinity();
  int since_best = 0;
  bool done = false;
};

}  // namespace

LowPassResult low_pass_gcv(const Mesh& mesh, const Topology& t, const LowPassOptions& o) {
  require(std::isfinite(o.lambda) && o.lambda > 0 && o.lambda < 1, "the low-pass lambda must be in (0, 1)");
  require(!o.pass_bands.empty(), "give at least one pass band");
  for (double band : o.pass_bands)
    require(std::isfinite(band) && band > 0 && band < 1 / o.lambda, "the pass band must be in (0, 1/lambda)");
  require(o.max_iterations >= 0 && o.patience >= 1, "iteration counts must be >= 0 (patience >= 1)");
  require(!std::isnan(o.max_normal_move) && o.max_normal_move >= 0, "the move bound must be >= 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    require(v >= 0 && v < mesh.num_vertices(), "pinned vertex " + std::to_string(v) + " does not exist");
  const int threads = sample::resolve_threads(o.threads);
  const double l = mean_edge_length(t, mesh.V);
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");

  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;
  int free_coords = 0;
  for (std::uint8_t m : movable) free_coords += 3 * m;

  const Positions X0 = mesh.V / l;  // on the mesh scaled to l = 1: GCV and the bound are scale-free
  Positions probe(X0.rows(), 3);
  for (Eigen::Index v = 0; v < X0.rows(); ++v)
    for (int k = 0; k < 3; ++k) probe(v, k) = movable[v] ? rademacher(3 * static_cast<std::uint64_t>(v) + k) : 0.0;

  // The neighbours of each vertex, in vertex_edges order (the same sums as through the edges).
  const Csr neighbours = build_csr(t.num_vertices, [&t](auto&& emit) {
    for (int v = 0; v < t.num_vertices; ++v)
      for (int e : t.vertex_edges.row(v)) emit(v, t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
  });
  // The bank: one chain per pass band, stepped together; each stops on its own.
  std::vector<Chain> chains(o.pass_bands.size());
  for (size_t i = 0; i < chains.size(); ++i) {
    chains[i].mu = 1.0 / (o.pass_bands[i] - 1.0 / o.lambda);  // negative: the inflating step
    chains[i].X = X0;
    chains[i].Sb = probe;
    chains[i].best.V = X0;
    chains[i].best.pass_band = o.pass_bands[i];
  }
  std::vector<double> rss_terms(X0.rows()), trace_terms(X0.rows());
  Positions face_normals;  // scratch of the move bound
  for (int it = 1; it <= o.max_iterations && free_coords > 0; ++it) {
    bool active = false;
    for (Chain& ch : chains) {
      if (ch.done) continue;
      active = true;
      for (double c : {o.lambda, ch.mu}) {
        umbrella_step(neighbours, movable, c, threads, ch.X, ch.Sb, ch.tmp_x, ch.tmp_b);
        ch.X.swap(ch.tmp_x);
        ch.Sb.swap(ch.tmp_b);
      }
      const double move = model::normal_residual_rms(t, mesh.F, ch.X, X0, threads, face_normals);
      if (move > o.max_normal_move) {
        ch.best.capped = true;
        ch.done = true;
        continue;
      }
#pragma omp parallel for schedule(static) num_threads(threads)
      for (Eigen::Index v = 0; v < X0.rows(); ++v) {
        rss_terms[v] = (ch.X.row(v) - X0.row(v)).squaredNorm();
        trace_terms[v] = probe.row(v).dot(ch.Sb.row(v));
      }
      double rss = 0, trace = 0;  // in vertex order: the same for any thread count
      for (Eigen::Index v = 0; v < X0.rows(); ++v) {
        rss += rss_terms[v];
        trace += trace_terms[v];
      }
      const double dof_left = free_coords - trace;
      const double gcv = dof_left > 0 ? free_coords * rss / (dof_left * dof_left) : std::numeric_limits<double>::infinity();
      if (gcv < ch.best_gcv) {
        ch.best_gcv = gcv;
        ch.since_best = 0;
        ch.best.V = ch.X;
        ch.best.iterations = it;
        ch.best.gcv = gcv;
        ch.best.normal_move = move;
      } else if (++ch.since_best >= o.patience) {
        ch.done = true;
      }
    }
    if (!active) break;
  }
  // The chain of lowest GCV (the first band on a tie; none when no chain took an iterate).
  LowPassResult r;
  r.V = X0;
  for (Chain& ch : chains)
    if (ch.best.iterations > 0 && (r.iterations == 0 || ch.best.gcv < r.gcv)) r = std::move(ch.best);
  if (r.iterations == 0)
    for (const Chain& ch : chains) r.capped = r.capped || ch.best.capped;
  r.V *= l;
  if (r.iterations == 0) r.V = mesh.V;  // bit for bit the input when no iterate was taken
  return r;
}

}  // namespace mrfmesh
