// Driver of the edge process: method names, options, the stateful EdgeProcess used by the
// coupled model, and ridge detection on a fixed mesh (thesis chs. 8-9).
#include "mrfmesh/ridges.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mrfmesh/errors.h"
#include "sample/annealing.h"
#include "sample/edge_coloring.h"
#include "sample/edge_sweep.h"
#include "util/threads.h"
#include "solve/checks.h"
#include "solve/edge_model.h"
#include "model/edge_potentials.h"

namespace mrfmesh {
namespace {

using solve::require;

bool finite(double x) { return std::isfinite(x); }

struct NamedMethod {
  std::string name;
  EdgeFormulation formulation;
};

// Canonical names, then the aliases of thesis 8.7 (the first match is the canonical name).
const std::vector<NamedMethod>& method_table() {
  static const std::vector<NamedMethod> table = [] {
    std::vector<NamedMethod> t = {
        {"threshold", {EdgeSolver::Threshold, LabelKind::Binary, Sharpness::Linear, Support::None}},
        {"cutoff", {EdgeSolver::Cutoff, LabelKind::Continuous, Sharpness::Quadratic, Support::None}},
        {"support", {EdgeSolver::Support, LabelKind::Continuous, Sharpness::Linear, Support::Linear}},
    };
    const std::pair<const char*, Sharpness> sharpness[] = {{"linear", Sharpness::Linear},
                                                           {"quadratic", Sharpness::Quadratic}};
    const std::pair<const char*, Support> support[] = {
        {"linear", Support::Linear}, {"none", Support::None}, {"difference", Support::Difference}};
    for (const auto& [sn, sk] : sharpness)
      for (const auto& [pn, pk] : support)
        for (const auto kind : {LabelKind::Continuous, LabelKind::Binary})
          t.push_back({std::string(sn) + "-" + pn + (kind == LabelKind::Binary ? "-binary" : ""),
                       {EdgeSolver::Stochastic, kind, sk, pk}});
    t.push_back({"linear", {EdgeSolver::Stochastic, LabelKind::Continuous, Sharpness::Linear, Support::Linear}});
    t.push_back({"linear-binary", {EdgeSolver::Stochastic, LabelKind::Binary, Sharpness::Linear, Support::Linear}});
    t.push_back({"quadratic", {EdgeSolver::Stochastic, LabelKind::Continuous, Sharpness::Quadratic, Support::None}});
    t.push_back({"quadratic-binary", {EdgeSolver::Stochastic, LabelKind::Binary, Sharpness::Quadratic, Support::None}});
    return t;
  }();
  return table;
}

}  // namespace

EdgeFormulation parse_edge_method(const std::string& name) {
  for (const auto& m : method_table())
    if (m.name == name) return m.formulation;
  throw UsageError("unknown edge method '" + name + "' (e.g. threshold, cutoff, support, linear, linear-binary, "
                   "quadratic, linear-difference; see --help)");
}

const std::vector<std::string>& edge_method_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& m : method_table()) n.push_back(m.name);
    return n;
  }();
  return names;
}

std::string edge_method_name(const EdgeFormulation& f) {
  for (const auto& m : method_table())
    if (m.formulation == f) return m.name;
  throw UsageError("edge formulation without a name");
}

double default_theta0(Support support) {
  return (support == Support::Difference ? 40.0 : 90.0) * std::numbers::pi / 180.0;
}

double EdgeOptions::support_threshold() const { return theta0 ? *theta0 : default_theta0(formulation.support); }

void validate_edge_options(const EdgeOptions& o) {
  edge_method_name(o.formulation);  // only named formulations exist
  require(finite(o.phi0) && o.phi0 > 0 && o.phi0 <= std::numbers::pi, "phi0 must be in (0, 180] degrees");
  require(!o.theta0 || (finite(*o.theta0) && *o.theta0 >= 0 && *o.theta0 <= std::numbers::pi),
          "theta0 must be in [0, 180] degrees");
  require(finite(o.beta) && o.beta >= 0, "beta must be a finite number >= 0");
  require(finite(o.s) && o.s > 0, "s must be a finite number > 0");
  require(finite(o.gamma) && o.gamma > 0, "gamma must be a finite number > 0");
  require(finite(o.temperature) && o.temperature >= 0, "the temperature must be a finite number >= 0");
  require(finite(o.k) && o.k > 0 && o.k <= 1, "the cooling constant k must be in (0, 1]");
  require(o.iterations >= 0, "iterations must be >= 0");
  require(finite(o.step) && o.step > 0, "step must be a finite number > 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
}

struct EdgeProcess::State {
  State(const Topology& t, const EdgeOptions& o)
      : topo(t),
        options(o),
        field(t, solve::edge_model(o), util::resolve_threads(o.threads)),
        colors(sample::color_edges(field.neighbors())),
        sampler(field, colors, o.seed, o.step, util::resolve_threads(o.threads)),
        next(t.num_edges) {}

  void recount() {
    detected = 0;
    for (double x : field.eps) detected += model::is_detected(x);
    energy = field.full_energy();
  }

  EdgeSweepStats stats(int sweep, double T, const sample::SweepCounts& c) const {
    return {sweep, T, energy, c.changed, c.flipped, detected};
  }

  const Topology& topo;
  EdgeOptions options;
  sample::EdgeField field;
  Csr colors;
  sample::EdgeSampler sampler;  // refers to field and colors
  std::vector<double> next;     // Jacobi work space
  EdgeEnergy energy;            // of the current labels and geometry
  int detected = 0;
  bool has_geometry = false;
};

EdgeProcess::EdgeProcess(const Topology& topology, const EdgeOptions& options) {
  validate_edge_options(options);
  state_ = std::make_unique<State>(topology, options);
}

EdgeProcess::~EdgeProcess() = default;
EdgeProcess::EdgeProcess(EdgeProcess&&) noexcept = default;
EdgeProcess& EdgeProcess::operator=(EdgeProcess&&) noexcept = default;

void EdgeProcess::set_geometry(const Positions& V) {
  State& s = *state_;
  if (V.rows() != s.topo.num_vertices)
    throw InputError("the positions have " + std::to_string(V.rows()) + " vertices, the topology " +
                     std::to_string(s.topo.num_vertices));
  // After the first geometry the energy follows from the recomputed terms alone (their
  // changes summed in a fixed order); a full evaluation per coupled sweep was ~8% of the run.
  const EdgeEnergy change = s.field.set_geometry(V);
  if (s.has_geometry) {
    s.energy.sharpness += change.sharpness;
    s.energy.support += change.support;
  } else {
    s.energy = s.field.full_energy();
  }
  s.has_geometry = true;
}

EdgeSweepStats EdgeProcess::init(const Positions& V) {
  set_geometry(V);
  State& s = *state_;
  const auto& sharp = s.field.sharpness();
  for (int e = 0; e < s.topo.num_edges; ++e)
    s.field.eps[e] = s.options.formulation.solver == EdgeSolver::Cutoff ? sharp[e].h  // thesis 8.3
                                                                        : model::threshold_label(sharp[e].phi, s.options.phi0);
  s.recount();
  return s.stats(0, s.options.temperature, {});
}

EdgeSweepStats EdgeProcess::sweep(std::uint64_t sweep_index, double T) {
  State& s = *state_;
  if (!s.has_geometry) throw std::logic_error("EdgeProcess::sweep before init or set_geometry");
  require(finite(T) && T >= 0, "the edge temperature must be a finite number >= 0");
  sample::SweepCounts c;
  switch (s.options.formulation.solver) {
    case EdgeSolver::Threshold:
    case EdgeSolver::Cutoff:
      break;  // a function of phi_e alone: init() already set it
    case EdgeSolver::Support: {
      c = sample::support_jacobi_sweep(s.field, s.options.gamma, s.next);
      s.energy = s.field.full_energy();  // every label moved at once
      break;
    }
    case EdgeSolver::Stochastic:
      c = s.options.formulation.labels == LabelKind::Binary ? s.sampler.gibbs_sweep(sweep_index, T)
                                                            : s.sampler.metropolis_sweep(sweep_index, T);
      s.energy.sharpness += c.delta.sharpness;
      s.energy.support += c.delta.support;
      break;
  }
  s.detected += c.detected_change;
  return s.stats(static_cast<int>(sweep_index), T, c);
}

EdgeSweepStats EdgeProcess::sweep(const Positions& V, std::uint64_t sweep_index, double T) {
  set_geometry(V);
  return sweep(sweep_index, T);
}

const std::vector<double>& EdgeProcess::labels() const { return state_->field.eps; }

void EdgeProcess::set_labels(const std::vector<double>& labels) {
  State& s = *state_;
  if (static_cast<int>(labels.size()) != s.topo.num_edges)
    throw UsageError("edge labels must have one value per edge (" + std::to_string(s.topo.num_edges) + ")");
  const bool binary = s.options.formulation.labels == LabelKind::Binary;
  for (double x : labels) {
    require(finite(x) && x >= 0 && x <= 1, "edge labels must be in [0, 1]");
    require(!binary || x == 0 || x == 1, "binary edge labels must be 0 or 1");
  }
  s.field.eps = labels;
  s.recount();
}

std::vector<double> EdgeProcess::dihedral_angles() const {
  std::vector<double> phi;
  phi.reserve(state_->topo.num_edges);
  for (const auto& e : state_->field.sharpness()) phi.push_back(e.phi);
  return phi;
}

EdgeEnergy EdgeProcess::energy() const { return state_->field.full_energy(); }
int EdgeProcess::detected() const { return state_->detected; }

EdgeLabels to_edge_labels(const Topology& topo, const std::vector<double>& labels) {
  EdgeLabels l;
  l.edges.reserve(topo.num_edges);
  for (const auto& [a, b] : topo.edge_vertices) l.edges.push_back({std::min(a, b), std::max(a, b)});
  l.labels = labels;
  return l;
}

RidgeResult detect_ridges(const Mesh& mesh, const EdgeOptions& options) {
  validate_edge_options(options);
  return detect_ridges(mesh, build_topology(mesh.F, mesh.num_vertices()), options);
}

RidgeResult detect_ridges(const Mesh& mesh, const Topology& topo, const EdgeOptions& o) {
  const util::AdaptiveThreads adaptive(o.threads);
  EdgeProcess process(topo, o);
  RidgeResult r;
  r.trace.push_back(process.init(mesh.V));
  const EdgeSolver solver = o.formulation.solver;
  if (solver == EdgeSolver::Threshold || solver == EdgeSolver::Cutoff) {
    r.converged = true;  // nothing to iterate
  } else {
    // Thesis 9.2: the deterministic labeling with support may alternate between two
    // configurations. Say so when the last labels are much nearer (summed over the edges)
    // to those two sweeps back than to the previous ones: a 2-cycle of the Jacobi map, or a
    // barely damped one, on top of which a few labels may still drift.
    std::vector<double> one_ago, two_ago;
    auto distance = [](const std::vector<double>& a, const std::vector<double>& b) {
      double d = 0;
      for (size_t e = 0; e < a.size(); ++e) d += std::abs(a[e] - b[e]);
      return d;
    };
    sample::GeometricSchedule schedule(o.temperature, o.k);
    for (int i = 1; i <= o.iterations; ++i) {
      const double T = schedule.temperature();
      if (solver == EdgeSolver::Support) {
        two_ago.swap(one_ago);
        one_ago = process.labels();
      }
      const EdgeSweepStats st = process.sweep(static_cast<std::uint64_t>(i), T);
      r.trace.push_back(st);
      if (solver == EdgeSolver::Support && i >= 2) {
        const double d1 = distance(process.labels(), one_ago);
        r.flickering = d1 > model::kLabelTolerance && distance(process.labels(), two_ago) < 0.5 * d1;
      }
      // A Jacobi step that changes nothing is a fixed point; so is a T = 0 sweep without a
      // change (Gibbs: exactly; Metropolis: none of this sweep's proposals improved).
      if (st.changed == 0 && (solver == EdgeSolver::Support || T == 0)) {
        r.converged = true;
        break;
      }
      schedule.cool();
    }
  }
  r.labels = to_edge_labels(topo, process.labels());
  return r;
}

}  // namespace mrfmesh
