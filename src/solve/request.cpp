// One smooth request for every front end (request.h).
#include "mrfmesh/request.h"

#include <algorithm>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "mrfmesh/blocked.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/low_pass.h"

namespace mrfmesh {
namespace {

// "N iterations (weighting, pass band B)" of the kept filter, or the fraction of the one
// iteration the relaxed first step took.
std::string low_pass_steps(const LowPassResult& r) {
  const std::string steps = r.iterations == 1 && r.first_step < 1 ? fmt::format("{:.3g} of one iteration", r.first_step)
                                                                   : fmt::format("{} iterations", r.iterations);
  return fmt::format("{} ({}, pass band {})", steps, weights_name(r.weights), r.pass_band);
}

// The summary and the outputs of the default (auto) from its result.
void finish_default(DenoiseResult&& r, SmoothOutcome& out) {
  out.summary = r.noise.too_small ? std::string("unchanged: the mesh is too small to tell noise from shape")
                                  : fmt::format("noise {:.3g} l; {}", r.noise.sigma, model_name(r.model));
  if (r.outliers > 0) out.summary += fmt::format(" ({} outliers moved onto their two-rings' surface first)", r.outliers);
  if (!r.normal_field.trace.empty()) {
    const NormalMrfRound& last = r.normal_field.trace.back();
    std::string verdict;
    if (r.normal_field_verdict == NormalFieldVerdict::MovedTooFar) verdict = ": more than the noise, rejected";
    if (r.normal_field_verdict == NormalFieldVerdict::RidgesNotCurves)
      verdict = fmt::format("; {} of its {} ridge vertices inside a ridge curve: not creases, rejected", last.curve_vertices,
                            last.ridge_vertices);
    if (r.normal_field_verdict == NormalFieldVerdict::RidgesNotCreases) {
      const RidgeCreases& c = r.normal_field.ridge_creases;
      verdict = fmt::format("; a crease at its {} ridge vertices explains {:.2f} sigma^2 of the input each, less than the 2 it costs: "
                            "not creases, rejected",
                            c.vertices, c.mean_gain / (r.noise.sigma * r.noise.sigma));
    }
    out.summary += fmt::format(" (normal field moved {:.2f} sigma{})", r.normal_field_move, verdict);
  }
  if (r.model == DenoiseModel::LowPass)
    out.summary += ", low-pass " + low_pass_steps(r.low_pass);
  out.V = std::move(r.V);
  out.labels = std::move(r.labels);
  out.normal_field_trace = std::move(r.normal_field.trace);
}


// Throws UsageError for a pin that is not a vertex of the mesh.
void check_pins(const std::vector<int>& pin, const Mesh& mesh) {
  for (int v : pin)
    if (v < 0 || v >= mesh.num_vertices())
      throw UsageError(fmt::format("pinned vertex {} does not exist (the mesh has {} vertices)", v, mesh.num_vertices()));
}

// The default's options of a request (method auto), with its pins.
DenoiseOptions default_options(const SmoothRequest& q, std::vector<int> pinned) {
  DenoiseOptions d;
  d.normal_field = q.normal_field;
  if (q.phi0_deg) d.normal_field.phi0 = *q.phi0_deg * kDeg;
  d.pinned = std::move(pinned);
  d.threads = q.threads;
  return d;
}

// Each name table once, in the order the help texts list it; names() derives the lists the
// front ends check against.
template <class T>
using Named = std::vector<std::pair<std::string, T>>;

template <class T>
T lookup(const Named<T>& table, const std::string& name, const char* what) {
  for (const auto& [n, value] : table)
    if (n == name) return value;
  throw UsageError(fmt::format("unknown {} '{}'", what, name));
}

template <class T>
std::vector<std::string> names(const Named<T>& table) {
  std::vector<std::string> out;
  for (const auto& [n, value] : table) out.push_back(n);
  return out;
}

const Named<Prior>& priors() {
  static const Named<Prior> t{{"curvature", Prior::Curvature}, {"angle", Prior::Angle}, {"quadratic", Prior::Quadratic},
                              {"sqrt", Prior::Sqrt}, {"thresholded", Prior::Thresholded}};
  return t;
}

const Named<Proposal>& proposals() {
  static const Named<Proposal> t{{"normal", Proposal::Normal}, {"iso", Proposal::Isotropic}, {"face", Proposal::Face}};
  return t;
}

const Named<SweepOrder>& sweeps() {
  static const Named<SweepOrder> t{{"colored", SweepOrder::Colored}, {"synchronous", SweepOrder::Synchronous}};
  return t;
}

// The metropolis branch: the vertex process, or with edges the coupled model.
void run_metropolis(const Mesh& mesh, const Topology& topo, const SmoothRequest& q, const std::vector<int>& pinned,
                    SmoothOutcome& out) {
  SmoothOptions s = q.vertex;
  s.prior = {lookup(priors(), q.prior, "prior"), q.phi0_deg.value_or(60.0) * kDeg};
  s.proposal = lookup(proposals(), q.proposal, "proposal");
  s.sweep = lookup(sweeps(), q.sweep, "sweep");
  s.pinned = pinned;
  s.threads = q.threads;
  if (q.edges != "none") {
    CoupledOptions c;
    c.vertex = s;
    c.edge = q.edge;
    c.edge.formulation = parse_edge_method(q.edges);
    c.edge.phi0 = q.edge_phi0_deg * kDeg;
    c.edge.theta0 = q.theta0_deg * kDeg;
    c.edge.seed = s.seed;
    c.vertex_only_sweeps = q.vertex_only_sweeps;
    c.edges_off_sweeps = q.edges_off_sweeps;
    c.auto_alpha = q.auto_alpha;
    CoupledResult r = smooth_coupled(mesh, topo, c);
    const CoupledSweepRecord& last = r.trace.back();
    out.summary = fmt::format(
        "coupled model, edges {}: {} sweeps (T_V0 = {:.4g}, alpha = {:.4g}{}), energy {:.6g} -> {:.6g}, "
        "{} ridge edges, last sweep updated {} vertices and {} labels",
        q.edges, last.sweep, r.t0, r.alpha, r.stopped_early ? ", stopped early" : "", r.trace.front().total(),
        last.total(), last.detected, last.updated_vertices, last.changed_edges);
    out.V = std::move(r.V);
    out.labels = std::move(r.labels);
    out.coupled_trace = std::move(r.trace);
    out.t0 = r.t0;
    out.alpha = r.alpha;
    out.stopped_early = r.stopped_early;
    return;
  }
  if (q.auto_alpha) s.alpha = auto_alpha(mesh, topo, s.prior);
  SmoothResult r = smooth(mesh, topo, s);
  const SweepRecord& last = r.trace.back();
  out.summary = fmt::format("{} sweeps (T0 = {:.4g}{}), energy {:.6g} -> {:.6g}, last sweep accepted {} ({:.1f}%)",
                            last.sweep, r.t0, r.stopped_early ? ", stopped early" : "", r.trace.front().energy.total(),
                            last.energy.total(), last.accepted, 100 * last.accepted_fraction);
  out.V = std::move(r.V);
  out.vertex_trace = std::move(r.trace);
  out.t0 = r.t0;
  out.alpha = s.alpha;
  out.stopped_early = r.stopped_early;
}

}  // namespace

const std::vector<std::string>& smooth_method_names() {
  static const std::vector<std::string> names{"auto", "normal-field", "low-pass", "metropolis"};
  return names;
}

const std::vector<std::string>& prior_names() {
  static const std::vector<std::string> n = names(priors());
  return n;
}

const std::vector<std::string>& proposal_names() {
  static const std::vector<std::string> n = names(proposals());
  return n;
}

const std::vector<std::string>& sweep_names() {
  static const std::vector<std::string> n = names(sweeps());
  return n;
}

std::vector<int> pinned_vertices(const std::vector<int>& pin, bool pin_boundary, const Mesh& mesh, const Topology& t) {
  check_pins(pin, mesh);
  std::vector<int> pinned = pin;
  if (pin_boundary)
    for (int v = 0; v < t.num_vertices; ++v)
      if (t.vertex_boundary[v]) pinned.push_back(v);
  return pinned;
}

SmoothOutcome run_smooth(const Mesh& mesh, const Topology& topo, const SmoothRequest& q) {
  const auto& methods = smooth_method_names();
  if (std::find(methods.begin(), methods.end(), q.method) == methods.end())
    throw UsageError(fmt::format("unknown method '{}'", q.method));
  const std::vector<int> pinned = pinned_vertices(q.pin, q.pin_boundary, mesh, topo);
  SmoothOutcome out;
  if (q.method == "metropolis") {
    run_metropolis(mesh, topo, q, pinned, out);
    return out;
  }
  if (q.method == "low-pass") {
    LowPassOptions lp;
    lp.pinned = pinned;
    lp.threads = q.threads;
    LowPassResult r = low_pass(mesh, topo, lp);
    out.summary = fmt::format("noise {:.3g} l; low-pass, {}", r.sigma, low_pass_steps(r));
    out.V = std::move(r.V);
    return out;
  }
  NormalMrfOptions n = q.normal_field;
  if (q.phi0_deg) n.phi0 = *q.phi0_deg * kDeg;
  if (q.method == "normal-field") {
    n.pinned = pinned;
    n.threads = q.threads;
    NormalMrfResult r = smooth_normal_mrf(mesh, topo, n);
    out.summary = fmt::format("{} rounds, feature threshold {:.1f} deg, {} ridge edges", r.trace.size(),
                              r.trace.back().phi0 / kDeg, r.trace.back().ridge_edges);
    out.V = std::move(r.V);
    out.labels = std::move(r.labels);
    out.normal_field_trace = std::move(r.trace);
    return out;
  }
  finish_default(denoise(mesh, topo, default_options(q, pinned)), out);
  return out;
}

SmoothOutcome run_smooth_consuming(Mesh& mesh, Topology&& topo, const SmoothRequest& q) {
  if (q.method != "auto") {
    const Topology t = std::move(topo);
    return run_smooth(mesh, t, q);
  }
  std::vector<int> pinned = pinned_vertices(q.pin, q.pin_boundary, mesh, topo);
  SmoothOutcome out;
  finish_default(denoise_consuming(mesh, std::move(topo), default_options(q, std::move(pinned))), out);
  return out;
}

SmoothOutcome run_smooth_in_blocks(const Mesh& mesh, const SmoothRequest& q, const BlockedOptions& blocks,
                                   BlockedReport* report) {
  if (q.method != "auto")
    throw UsageError(fmt::format("only the default (method auto) runs in blocks, not method {}", q.method));
  check_pins(q.pin, mesh);
  std::vector<int> pinned = q.pin;
  if (q.pin_boundary) {
    // The vertices of the edges that only one face has, without building the topology.
    std::vector<std::uint64_t> keys;
    keys.reserve(3 * static_cast<size_t>(mesh.F.rows()));
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const auto a = static_cast<std::uint32_t>(mesh.F(f, k)), b = static_cast<std::uint32_t>(mesh.F(f, (k + 1) % 3));
        keys.push_back(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b));
      }
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < keys.size(); ++i)
      if ((i == 0 || keys[i] != keys[i - 1]) && (i + 1 == keys.size() || keys[i] != keys[i + 1])) {
        pinned.push_back(static_cast<int>(keys[i] >> 32));
        pinned.push_back(static_cast<int>(keys[i] & 0xffffffffu));
      }
  }
  SmoothOutcome out;
  finish_default(denoise_in_blocks(mesh, default_options(q, std::move(pinned)), blocks, report), out);
  return out;
}

SmoothOutcome run_smooth_file_in_blocks(const std::string& input, const std::string& output, const SmoothRequest& q,
                                        const BlockedOptions& blocks, BlockedReport* report) {
  if (q.method != "auto")
    throw UsageError(fmt::format("only the default (method auto) runs in blocks, not method {}", q.method));
  if (q.pin_boundary) throw UsageError("pinning the boundary needs the mesh in memory (a run from the file cannot)");
  SmoothOutcome out;
  finish_default(denoise_file_in_blocks(input, output, default_options(q, q.pin), blocks, report), out);
  return out;
}

}  // namespace mrfmesh
