// Driver of the vertex process: scaling, annealing schedule, sweeps, trace (thesis 6.7).
#include <cmath>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/smooth.h"
#include "sample/coloring.h"
#include "util/threads.h"
#include "sample/vertex_sweep.h"
#include "solve/vertex_process.h"
#include "solve/checks.h"
#include "sample/annealing.h"

namespace mrfmesh {
namespace {

using solve::require;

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

namespace solve {

double VertexProcess::checked_length(const Mesh& mesh, const Topology& topo, const SmoothOptions& o) {
  validate_options(o, mesh.num_vertices(), topo.num_edges);
  const double l = solve::unit_length(topo, mesh.V);
  return l;
}

// Work on the mesh in the frame of unit mean edge length (solve::unit_frame).
VertexProcess::VertexProcess(const Mesh& mesh, const Topology& topo, const SmoothOptions& o)
    : mesh_(mesh),
      topo_(topo),
      o_(o),
      l_(checked_length(mesh, topo, o)),
      W0_(solve::unit_frame(mesh.V, l_)),
      W_(W0_),
      energy_(topo, mesh.F, W0_, o.prior, o.alpha, o.edge_weights),
      colors_(o.sweep == SweepOrder::Colored ? sample::color_vertices(topo, mesh.F) : Csr{}),
      movable_(mesh.num_vertices(), 1),
      sampler_{energy_,
               W_,
               {o.proposal, o.sigma_n, o.sigma_t},
               RandomStream(o.seed, Purpose::VertexProposal),
               RandomStream(o.seed, Purpose::SweepOrder),
               colors_,
               movable_,
               util::resolve_threads(o.threads),
               {}} {
  energy_.reset(W_);
  for (int v : o.pinned) movable_[v] = 0;
  for (auto m : movable_) num_movable_ += m;
  sampler_.scratch.assign(sampler_.threads, energy_.make_scratch());
  if (o.sweep == SweepOrder::Colored) sampler_.prepare_batches();
}

double VertexProcess::initial_temperature() {
  // Thesis 6.7.2: T0 such that the worst move of a dummy sweep (sweep index 0) is accepted
  // with probability p0.
  return o_.t0 ? *o_.t0 : sample::initial_temperature(sampler_.max_dummy_increase(0), o_.p0);
}

int VertexProcess::sweep(std::uint64_t i, double T) {
  return o_.sweep == SweepOrder::Colored ? sampler_.colored_sweep(i, T) : sampler_.synchronous_sweep(i, T, next_);
}

}  // namespace solve

SmoothResult smooth(const Mesh& mesh, const Topology& topo, const SmoothOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  solve::VertexProcess vp(mesh, topo, o);
  SmoothResult r;
  r.t0 = vp.initial_temperature();
  r.trace.push_back({0, r.t0, vp.energy(), 0, 0.0});
  sample::GeometricSchedule schedule(r.t0, o.k);
  for (int i = 1; i <= o.iterations; ++i) {
    const double T = schedule.temperature();
    const int accepted = vp.sweep(i, T);
    const double fraction = vp.fraction(accepted);
    r.trace.push_back({i, T, vp.energy(), accepted, fraction});
    if (o.on_sweep) o.on_sweep(r.trace.back());
    schedule.cool();
    if (fraction < o.stop_fraction) {
      r.stopped_early = i < o.iterations;
      break;
    }
  }
  r.V = vp.positions();
  return r;
}

}  // namespace mrfmesh
