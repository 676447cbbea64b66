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

// One step X <- X + c (L X - X) of the umbrella Laplacian (mean of the neighbours), Jacobi:
// every vertex reads the previous positions only.
void umbrella_step(const Topology& t, const std::vector<std::uint8_t>& movable, double c, int threads, const Positions& X,
                   Positions& out) {
  out.resize(X.rows(), 3);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < t.num_vertices; ++v) {
    const auto edges = t.vertex_edges.row(v);
    if (!movable[v] || edges.empty()) {
      out.row(v) = X.row(v);
      continue;
    }
    Vec3 mean = Vec3::Zero();
    for (int e : edges) {
      const auto [a, b] = t.edge_vertices[e];
      mean += Vec3(X.row(a == v ? b : a));
    }
    mean /= static_cast<double>(edges.size());
    out.row(v) = (Vec3(X.row(v)) + c * (mean - Vec3(X.row(v)))).transpose();
  }
}

// Sum over rows of a(v) . b(v), in vertex order (thread-independent).
double rowwise_dot_sum(const Positions& a, const Positions& b) {
  double s = 0;
  for (Eigen::Index v = 0; v < a.rows(); ++v) s += a.row(v).dot(b.row(v));
  return s;
}

}  // namespace

LowPassResult low_pass_gcv(const Mesh& mesh, const Topology& t, const LowPassOptions& o) {
  require(std::isfinite(o.lambda) && o.lambda > 0 && o.lambda < 1, "the low-pass lambda must be in (0, 1)");
  require(std::isfinite(o.pass_band) && o.pass_band > 0 && o.pass_band < 1 / o.lambda,
          "the pass band must be in (0, 1/lambda)");
  require(o.max_iterations >= 0 && o.patience >= 1, "iteration counts must be >= 0 (patience >= 1)");
  require(!std::isnan(o.max_normal_move) && o.max_normal_move >= 0, "the move bound must be >= 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    require(v >= 0 && v < mesh.num_vertices(), "pinned vertex " + std::to_string(v) + " does not exist");
  const int threads = sample::resolve_threads(o.threads);
  const double l = mean_edge_length(t, mesh.V);
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");
  const double mu = 1.0 / (o.pass_band - 1.0 / o.lambda);  // negative: the inflating step

  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;
  int free_coords = 0;
  for (std::uint8_t m : movable) free_coords += 3 * m;

  const Positions X0 = mesh.V / l;  // on the mesh scaled to l = 1: GCV and the bound are scale-free
  Positions X = X0, probe(X0.rows(), 3), Sb, tmp;
  for (Eigen::Index v = 0; v < X0.rows(); ++v)
    for (int k = 0; k < 3; ++k) probe(v, k) = movable[v] ? rademacher(3 * static_cast<std::uint64_t>(v) + k) : 0.0;
  Sb = probe;

  LowPassResult r;
  r.V = X0;
  double best = std::numeric_limits<double>::infinity();
  for (int it = 1, since_best = 0; it <= o.max_iterations && since_best < o.patience && free_coords > 0; ++it) {
    for (double c : {o.lambda, mu}) {
      umbrella_step(t, movable, c, threads, X, tmp);
      X.swap(tmp);
      umbrella_step(t, movable, c, threads, Sb, tmp);  // the same linear filter on the probe
      Sb.swap(tmp);
    }
    const double move = model::normal_residual_rms(t, mesh.F, X, X0, threads);
    if (move > o.max_normal_move) {
      r.capped = true;
      break;
    }
    const Positions d = X - X0;
    const double rss = rowwise_dot_sum(d, d), trace = rowwise_dot_sum(probe, Sb);
    const double dof_left = free_coords - trace;
    const double gcv = dof_left > 0 ? free_coords * rss / (dof_left * dof_left) : std::numeric_limits<double>::infinity();
    if (gcv < best) {
      best = gcv;
      since_best = 0;
      r.V = X;
      r.iterations = it;
      r.gcv = gcv;
      r.normal_move = move;
    } else {
      ++since_best;
    }
  }
  r.V *= l;
  if (r.iterations == 0) r.V = mesh.V;  // bit for bit the input when no iterate was taken
  return r;
}

}  // namespace mrfmesh
