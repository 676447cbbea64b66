// Driver of the vertex process: scaling, annealing schedule, sweeps, trace (thesis 6.7).
#include <cmath>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/smooth.h"
#include "sample/coloring.h"
#include "sample/threads.h"
#include "sample/vertex_sweep.h"

namespace mrfmesh {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw UsageError(what);
}

bool finite(double x) { return std::isfinite(x); }

}  // namespace

void validate_options(const SmoothOptions& o, int num_vertices, int num_edges) {
  require(finite(o.alpha) && o.alpha >= 0, "alpha must be a finite number >= 0");
  require(o.iterations >= 1, "iterations must be at least 1");
  require(finite(o.k) && o.k > 0 && o.k <= 1, "the annealing constant k must be in (0, 1]");
  require(!o.t0 || (finite(*o.t0) && *o.t0 >= 0), "the initial temperature t0 must be a finite number >= 0");
  require(finite(o.p0) && o.p0 > 0 && o.p0 < 1, "p0 must be in (0, 1)");
  require(finite(o.sigma_n) && o.sigma_n > 0, "sigma-n must be a finite number > 0");
  require(finite(o.sigma_t) && o.sigma_t >= 0, "sigma-t must be a finite number >= 0");
  require(finite(o.stop_fraction) && o.stop_fraction >= 0 && o.stop_fraction < 1, "stop fraction must be in [0, 1)");
  require(finite(o.prior.phi0) && o.prior.phi0 > 0 && o.prior.phi0 <= std::numbers::pi,
          "phi0 must be in (0, 180] degrees");
  require(o.edge_weights.empty() || static_cast<int>(o.edge_weights.size()) == num_edges,
          "edge weights must have one value per edge");
  for (double w : o.edge_weights) require(finite(w) && w >= 0 && w <= 1, "edge weights must be in [0, 1]");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  for (int v : o.pinned)
    require(v >= 0 && v < num_vertices, "pinned vertex " + std::to_string(v) + " does not exist");
}

SmoothResult smooth(const Mesh& mesh, const SmoothOptions& options) {
  return smooth(mesh, build_topology(mesh.F, mesh.num_vertices()), options);
}

SmoothResult smooth(const Mesh& mesh, const Topology& topo, const SmoothOptions& o) {
  validate_options(o, mesh.num_vertices(), topo.num_edges);
  const double l = mean_edge_length(topo, mesh.V);
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");

  // Work on the mesh translated to its centroid and scaled to l = 1 (DESIGN.md section 3):
  // alpha, steps and temperatures then mean the same on every mesh, and coordinates far
  // from the origin keep their precision.
  const Eigen::RowVector3d centre = mesh.V.colwise().mean();
  const Positions W0 = (mesh.V.rowwise() - centre) / l;
  Positions W = W0;

  sample::LocalEnergy energy(topo, mesh.F, W0, o.prior, o.alpha, o.edge_weights);
  energy.reset(W);
  const Csr colors = o.sweep == SweepOrder::Colored ? sample::color_vertices(topo) : Csr{};
  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;
  int num_movable = 0;
  for (auto m : movable) num_movable += m;

  sample::VertexSampler sampler{energy,
                                W,
                                {o.proposal, o.sigma_n, o.sigma_t},
                                RandomStream(o.seed, Purpose::VertexProposal),
                                RandomStream(o.seed, Purpose::VertexAccept),
                                RandomStream(o.seed, Purpose::SweepOrder),
                                colors,
                                movable,
                                sample::resolve_threads(o.threads),
                                {}};
  sampler.scratch.assign(sampler.threads, energy.make_scratch());
  Positions next;

  SmoothResult r;
  // Thesis 6.7.2: T0 such that the worst move of a dummy sweep (sweep index 0) is accepted
  // with probability p0.
  r.t0 = o.t0 ? *o.t0 : -sampler.max_dummy_increase(0) / std::log(o.p0);
  r.trace.push_back({0, r.t0, energy.cached_energy(W), 0, 0.0});
  double T = r.t0;
  for (int i = 1; i <= o.iterations; ++i) {
    const int accepted = o.sweep == SweepOrder::Colored ? sampler.colored_sweep(i, T)
                                                        : sampler.synchronous_sweep(i, T, next);
    const double fraction = num_movable ? static_cast<double>(accepted) / num_movable : 0.0;
    r.trace.push_back({i, T, energy.cached_energy(W), accepted, fraction});
    T *= o.k;
    if (fraction < o.stop_fraction) {
      r.stopped_early = i < o.iterations;
      break;
    }
  }
  // Map back: adding the scaled displacement keeps unmoved vertices bit-identical.
  r.V = mesh.V + (W - W0) * l;
  return r;
}

}  // namespace mrfmesh
