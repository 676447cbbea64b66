// Driver of the coupled model (thesis ch. 10): alternates the vertex process (solve/
// vertex_process.h, shared with smooth()) and the edge process (EdgeProcess).
#include "mrfmesh/coupled.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "io/atomic_file.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "util/threads.h"
#include "solve/vertex_process.h"
#include "solve/checks.h"
#include "sample/annealing.h"
#include "model/edge_potentials.h"

namespace mrfmesh {
namespace {

using solve::require;

}  // namespace

SmoothOptions CoupledOptions::default_vertex() {
  SmoothOptions s;
  s.prior.prior = Prior::Quadratic;
  s.alpha = 0.5;
  s.t0 = 0.0;
  s.k = 1.0;
  s.sigma_n = 0.1;
  s.sigma_t = 0.05;
  s.iterations = 100;
  return s;
}

double auto_alpha(const Mesh& mesh, const Topology& topo, const PriorParams& prior) {
  const double l = solve::unit_length(topo, mesh.V);
  const Positions W0 = solve::unit_frame(mesh.V, l);
  const EnergyTerms e = vertex_energy(topo, mesh.F, W0, W0, prior, 0.0, {});
  int interior = 0;
  for (int i = 0; i < topo.num_edges; ++i) interior += topo.is_boundary_edge(i) ? 0 : 1;
  return interior ? e.smoothness / interior : 0.0;
}

void validate_coupled_options(const CoupledOptions& o, int num_vertices, int num_edges) {
  validate_options(o.vertex, num_vertices, num_edges);
  validate_edge_options(o.edge);
  require(o.vertex.edge_weights.empty(), "the coupled model sets the edge weights itself: leave them empty");
  require(o.vertex_only_sweeps >= 0, "vertex-only sweeps must be >= 0");
  require(o.edges_off_sweeps >= 0, "edges-off sweeps must be >= 0");
  require(o.vertex_only_sweeps + o.edges_off_sweeps <= o.vertex.iterations,
          "vertex-only sweeps plus edges-off sweeps must not exceed the number of sweeps");
}

CoupledResult smooth_coupled(const Mesh& mesh, const CoupledOptions& options) {
  return smooth_coupled(mesh, build_topology(mesh.F, mesh.num_vertices()), options);
}

CoupledResult smooth_coupled(const Mesh& mesh, const Topology& topo, const CoupledOptions& o) {
  const util::AdaptiveThreads adaptive(o.vertex.threads);
  validate_coupled_options(o, mesh.num_vertices(), topo.num_edges);
  CoupledResult r;
  SmoothOptions vo = o.vertex;
  if (o.auto_alpha) vo.alpha = auto_alpha(mesh, topo, vo.prior);
  r.alpha = vo.alpha;

  solve::VertexProcess vp(mesh, topo, vo);
  EdgeOptions eo = o.edge;
  eo.threads = vo.threads;  // the edge sweeps use the vertex process's count
  EdgeProcess ep(topo, eo);
  const bool deterministic =
      o.edge.formulation.solver == EdgeSolver::Threshold || o.edge.formulation.solver == EdgeSolver::Cutoff;
  const int n = vo.iterations;
  const int edges_from = o.vertex_only_sweeps + 1;  // first sweep followed by an edge sweep
  const int edges_to = n - o.edges_off_sweeps;      // last sweep followed by an edge sweep
  bool labeled = false;
  EdgeEnergy ee{};

  // The initial labeling of the current geometry: threshold on phi_e (Cutoff: h(phi_e)),
  // "iteration 1, based only on sharpness" of Fig. 11.6.
  // The edge energy ee comes from the stats of init() and sweep() (a full evaluation after
  // init, the tracked sum of the sweep's local changes after a stochastic sweep), not from
  // another EdgeProcess::energy(): a full pass over every neighbour pair per sweep was ~10%
  // of a coupled run (bench/README.md, profile).
  auto start_edges = [&] {
    ee = ep.init(vp.scaled()).energy;
    vp.set_weights(ep.labels());
    labeled = true;
  };
  auto record = [&](int sweep, int updated, int changed, double t_v, double t_e, bool edge_sweep) {
    const EnergyTerms ve = vp.energy();
    CoupledSweepRecord row;
    row.sweep = sweep;
    row.likelihood = ve.likelihood;
    row.smoothness = ve.smoothness;
    row.sharpness = labeled ? ee.sharpness : 0.0;
    row.support = labeled ? ee.support : 0.0;
    row.updated_vertices = updated;
    row.changed_edges = changed;
    row.detected = labeled ? ep.detected() : 0;
    row.t_v = t_v;
    row.t_e = t_e;
    row.edge_sweep = edge_sweep;
    r.trace.push_back(row);
    if (sweep > 0 && o.vertex.on_sweep)
      o.vertex.on_sweep({sweep, t_v, {row.likelihood, row.smoothness}, updated, vp.fraction(updated)});
  };

  if (o.vertex_only_sweeps == 0 && edges_to >= 1) start_edges();
  r.t0 = vp.initial_temperature();
  record(0, 0, 0, r.t0, 0.0, false);

  sample::GeometricSchedule vertex_schedule(r.t0, vo.k), edge_schedule(o.edge.temperature, o.edge.k);
  for (int i = 1; i <= n; ++i) {
    const double T_V = vertex_schedule.temperature();
    if (i == edges_from && !labeled && i <= edges_to) start_edges();
    const int updated = vp.sweep(i, T_V);
    int changed = 0;
    const bool edge_sweep = labeled && i >= edges_from && i <= edges_to;
    double t_e = 0.0;
    if (edge_sweep) {
      if (deterministic) {
        // Threshold and Cutoff labels are a function of the geometry: relabel it.
        const std::vector<double> before = ep.labels();
        ee = ep.init(vp.scaled()).energy;
        for (std::size_t e = 0; e < before.size(); ++e) changed += std::abs(before[e] - ep.labels()[e]) > model::kLabelTolerance;
      } else {
        const EdgeSweepStats st = ep.sweep(vp.scaled(), i, edge_schedule.temperature());
        changed = st.changed;
        ee = st.energy;
      }
      vp.set_weights(ep.labels());
      t_e = edge_schedule.temperature();
      edge_schedule.cool();  // the edge temperature falls only with edge sweeps
    } else if (labeled) {
      // Edges off: labels frozen, but the edge energy is reported for the new geometry.
      ep.set_geometry(vp.scaled());
      ee = ep.energy();
    }
    record(i, updated, changed, T_V, t_e, edge_sweep);
    vertex_schedule.cool();
    if (i > o.vertex_only_sweeps && vp.fraction(updated) < vo.stop_fraction && changed == 0) {
      r.stopped_early = i < n;
      break;
    }
  }
  r.V = vp.positions();
  r.labels = vp.weights();
  return r;
}

}  // namespace mrfmesh
