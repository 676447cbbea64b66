// The coupled MRF on face normals plus vertex fitting (normal_mrf.h).
#include "mrfmesh/normal_mrf.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "util/threads.h"
#include "solve/normal_rounds.h"
#include "solve/checks.h"
#include "solve/ordered.h"

namespace mrfmesh {

void solve::validate_normal_mrf(const NormalMrfOptions& o, int num_vertices) {
  require(o.rounds >= 1 && o.label_updates >= 1 && o.normal_iterations >= 1 && o.vertex_iterations >= 1,
          "iteration counts must be at least 1");
  require(std::isfinite(o.lambda) && o.lambda >= 0, "lambda must be a finite number >= 0");
  require(std::isfinite(o.alpha) && o.alpha >= 0 && o.alpha < 1, "alpha must be in [0, 1)");
  require(std::isfinite(o.s) && o.s > 0, "the cut-off steepness s must be a finite number > 0");
  require(std::isfinite(o.threshold_factor) && o.threshold_factor > 0, "the threshold factor must be > 0");
  require(std::isfinite(o.min_phi0) && o.min_phi0 > 0 && o.min_phi0 < std::numbers::pi, "phi0 must be in (0, 180) degrees");
  require(!o.phi0 || (std::isfinite(*o.phi0) && *o.phi0 > 0 && *o.phi0 < std::numbers::pi),
          "phi0 must be in (0, 180) degrees");
  require(std::isfinite(o.line_straightness) && o.line_straightness > 0 && o.line_straightness <= std::numbers::pi,
          "the line straightness must be in (0, 180] degrees");
  require(std::isfinite(o.bias_gate) && o.bias_gate >= 0, "the bias gate must be a finite number >= 0");
  require(std::isfinite(o.bias_gain) && o.bias_gain >= 0, "the bias gain must be a finite number >= 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  require(!std::isnan(o.max_vertex_move) && o.max_vertex_move >= 0, "the vertex move bound must be >= 0");
  require(!std::isnan(o.stop_above_move) && o.stop_above_move >= 0, "the discrepancy bound must be >= 0");
  for (int v : o.pinned) require(v >= 0 && v < num_vertices, "pinned vertex " + std::to_string(v) + " does not exist");
}


namespace {

// The whole mesh as the one part of the rounds (solve/normal_rounds.h), owning everything.
struct WholeMesh {
  solve::NormalRoundsPart& part;
  template <class Step>
  void each(Step&& step) {
    step(part);
  }
  void refine(const normal_field::MedianBucket& where, normal_field::MedianHistogram& hist) { part.refine(where, hist); }
  void collect(const normal_field::MedianBucket& where, std::vector<double>& out) { part.collect(where, out); }
  template <class Statistic>
  void combine(Statistic&) {}
  void end_round() {}
};

// The rounds on a mesh in cache-friendly order (solve/ordered.h), options validated, pins in
// this mesh's numbering.
NormalMrfResult normal_mrf_in_order(const Mesh& mesh, const Topology& t, const NormalMrfOptions& o) {
  const int threads = util::resolve_threads(o.threads);
  const double l = solve::unit_length(t, mesh.V);
  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;
  solve::NormalRoundsPart part(mesh, t, {}, std::move(movable), o, threads, l);
  WholeMesh whole{part};
  NormalMrfResult r = solve::run_normal_rounds(whole, o, {mesh.num_vertices(), t.num_faces}, l);
  r.V = std::move(part.positions());
  r.labels = std::move(part.labels());
  return r;
}

}  // namespace

namespace solve {

NormalMrfResult normal_mrf_reordered(const reorder::Reordered& m, const NormalMrfOptions& o) {
  NormalMrfOptions po = o;
  po.pinned = m.pinned();
  NormalMrfResult r = normal_mrf_in_order(m.mesh(), m.topology(), po);
  if (!m.kept_order()) {
    r.V = m.to_caller(r.V);
    r.labels = m.edges_to_caller(r.labels);
  }
  return r;
}

}  // namespace solve

NormalMrfResult smooth_normal_mrf(const Mesh& mesh, const Topology& t, const NormalMrfOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  solve::validate_normal_mrf(o, mesh.num_vertices());
  solve::unit_length(t, mesh.V);  // throws for a mesh without an edge of positive length
  const reorder::Reordered ordered(mesh, t, o.pinned);
  return solve::normal_mrf_reordered(ordered, o);
}

}  // namespace mrfmesh
