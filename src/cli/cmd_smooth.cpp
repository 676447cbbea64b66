// mrfmesh smooth: feature-preserving denoising. Methods:
//   auto (default)          measured noise; the normal field below where it explains the data
//                           within the noise, else the SURE low-pass (denoise.h)
//   low-pass                Taubin's filter, filter and iterations chosen by SURE (low_pass.h)
//   normal-field            the coupled MRF on face normals with an edge process, then a
//                           vertex fit (normal_mrf.h): the best results, in milliseconds
//   metropolis              the thesis's vertex process (ch. 6-7): Metropolis sampling with
//                           simulated annealing of one of the five smoothness priors; with
//                           --edges METHOD the coupled model of ch. 10 (vertex process with the
//                           piecewise smoothness prior, alternated with the edge process of ch. 8)
// --preset thesis-11.N sets the parameters of the thesis's Fig. 11.N (mrfmesh/presets.h).
#include <algorithm>
#include <chrono>
#include <functional>
#include <set>
#include <iostream>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/progress.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/coupled.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/presets.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/trace.h"

namespace mrfmesh::cli {
namespace {


struct Opts {
  std::string input, output, trace, labels, ridges, encoding;
  std::string method = "auto";
  std::string prior = "curvature", proposal = "normal", sweep = "colored";
  SmoothOptions s;        // metropolis
  NormalMrfOptions n;     // normal-field
  double t0 = 0, phi0_deg = 60;
  bool no_early_stop = false, pin_boundary = false, auto_alpha = false;
  std::vector<int> pin;
  // The coupled model (metropolis --edges METHOD).
  std::string edges = "none", preset;
  EdgeOptions e;
  double edge_phi0_deg = 60, theta0_deg = 90;
  int vertex_only_sweeps = 0, edges_off_sweeps = 0;
};

// Applies a preset to every option the user did not give: the rules are the library's
// (preset_settings, mrfmesh/presets.h, shared with the Python module); this only maps the
// option names onto the fields here.
void apply_preset(Opts& o, const CLI::App& cmd) {
  std::set<std::string> given;
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->count() == 0) continue;
    std::string name = opt->get_name();
    name.erase(0, name.find_first_not_of('-'));
    std::replace(name.begin(), name.end(), '-', '_');
    given.insert(name);
  }
  const auto number = [](const PresetValue& v) { return std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v); };
  const std::map<std::string, std::function<void(const PresetValue&)>> field{
      {"prior", [&](const PresetValue& v) { o.prior = std::get<std::string>(v); }},
      {"alpha", [&](const PresetValue& v) { o.s.alpha = number(v); }},
      {"auto_alpha", [&](const PresetValue& v) { o.auto_alpha = std::get<bool>(v); }},
      {"sigma_n", [&](const PresetValue& v) { o.s.sigma_n = number(v); }},
      {"sigma_t", [&](const PresetValue& v) { o.s.sigma_t = number(v); }},
      {"iterations", [&](const PresetValue& v) { o.s.iterations = std::get<int>(v); }},
      {"t0", [&](const PresetValue& v) { o.s.t0 = number(v); }},
      {"k", [&](const PresetValue& v) { o.s.k = number(v); }},
      {"phi0", [&](const PresetValue& v) { o.phi0_deg = number(v); }},
      {"edges", [&](const PresetValue& v) { o.edges = std::get<std::string>(v); }},
      {"edge_phi0", [&](const PresetValue& v) { o.edge_phi0_deg = number(v); }},
      {"theta0", [&](const PresetValue& v) { o.theta0_deg = number(v); }},
      {"beta", [&](const PresetValue& v) { o.e.beta = number(v); }},
      {"edge_temperature", [&](const PresetValue& v) { o.e.temperature = number(v); }},
      {"edge_k", [&](const PresetValue& v) { o.e.k = number(v); }},
  };
  for (const auto& [name, value] : preset_settings(o.preset, given)) field.at(name)(value);
}

// Options that only mean something for one method: using one with the other is an error,
// not silently ignored.
struct MethodOptions {
  std::vector<CLI::Option*> metropolis, normal_field;
  std::vector<CLI::Option*> edge;  ///< metropolis with --edges other than none only
};

void check_method_options(const Opts& o, const MethodOptions& m) {
  const auto check = [&o](const std::vector<CLI::Option*>& foreign, const char* owner) {
    for (const CLI::Option* opt : foreign)
      if (opt->count())
        throw UsageError(fmt::format("{} applies to --method {}, not to --method {}", opt->get_name(), owner, o.method));
  };
  if (o.method != "metropolis") check(m.metropolis, "metropolis");
  if (o.method == "metropolis" || o.method == "low-pass") check(m.normal_field, "auto or normal-field");
}

std::vector<int> pinned_vertices(const Opts& o, const Mesh& mesh, const Topology& t) {
  std::vector<int> pinned = o.pin;
  for (int v : pinned)
    if (v < 0 || v >= mesh.num_vertices())
      throw UsageError(fmt::format("--pin: vertex {} does not exist (the mesh has {} vertices)", v, mesh.num_vertices()));
  if (o.pin_boundary)
    for (int v = 0; v < t.num_vertices; ++v)
      if (t.vertex_boundary[v]) pinned.push_back(v);
  return pinned;
}

}  // namespace

void add_smooth(CLI::App& root, Globals& g) {
  auto o = std::make_shared<Opts>();
  MethodOptions m;
  auto* cmd = root.add_subcommand(
      "smooth",
      "Denoise a mesh while keeping its sharp features. Default (auto, no parameters needed): the noise is "
      "measured; the coupled MRF on face normals with an edge process is used where it explains the data within "
      "the noise, else a Taubin low-pass whose filter and iterations minimise SURE (docs/defaults.md). --method metropolis runs the thesis's vertex process (ch. 6) with the "
      "typical parameters of 7.1 as defaults; lengths are in mean edge lengths of the input, alpha is for the "
      "mesh scaled to mean edge length 1");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--method", o->method,
                  "auto (default: normal-field or low-pass, chosen by the discrepancy), normal-field, low-pass or "
                  "metropolis")
      ->check(CLI::IsMember({"auto", "normal-field", "low-pass", "metropolis"}))
      ->capture_default_str();
  cmd->add_option("--phi0", o->phi0_deg,
                  "Feature angle in degrees: normal-field: a fixed ridge threshold instead of the automatic one; "
                  "metropolis: the threshold of the thresholded prior")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 179.0));
  // normal-field
  m.normal_field.push_back(cmd->add_option("--rounds", o->n.rounds, "normal-field: rounds of normal smoothing and "
                                                                    "vertex fitting")
                               ->check(integer_at_least(1))
                               ->capture_default_str());
  m.normal_field.push_back(cmd->add_option("--lambda", o->n.lambda, "normal-field: data weight on the face normals")
                               ->check(finite_at_least(0))
                               ->capture_default_str());
  // metropolis
  m.metropolis.push_back(cmd->add_option("--prior", o->prior, "metropolis: smoothness prior f(e): curvature (6.3), "
                                                              "angle (6.4), quadratic, sqrt (6.4.1), thresholded (6.4.2)")
                             ->check(CLI::IsMember({"curvature", "angle", "quadratic", "sqrt", "thresholded"}))
                             ->capture_default_str());
  m.metropolis.push_back(
      cmd->add_option("--alpha", o->s.alpha, "metropolis: data weight alpha (6.5)")->check(finite_at_least(0))->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--iterations", o->s.iterations, "metropolis: number of sweeps at most")
                             ->check(integer_at_least(1))
                             ->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--k", o->s.k, "metropolis: annealing constant, T_i = k T_(i-1) (6.7.2)")
                             ->check(finite_positive())
                             ->check(CLI::Range(0.0, 1.0))
                             ->capture_default_str());
  auto* t0 = cmd->add_option("--t0", o->t0, "metropolis: initial temperature (0 = greedy); default: estimated with --p0")
                 ->check(finite_at_least(0));
  auto* p0 = cmd->add_option("--p0", o->s.p0, "metropolis: estimate T0 so that the worst move of a dummy sweep is "
                                              "accepted with this probability (6.7.2)")
                 ->check(finite_positive())
                 ->check(CLI::Range(0.0, 1.0))
                 ->capture_default_str();
  t0->excludes(p0);
  m.metropolis.insert(m.metropolis.end(), {t0, p0});
  m.metropolis.push_back(cmd->add_option("--sigma-n", o->s.sigma_n, "metropolis: proposal step along the vertex "
                                                                    "normal, in mean edge lengths")
                             ->check(finite_positive())
                             ->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--sigma-t", o->s.sigma_t, "metropolis: proposal step in the tangent plane, "
                                                                    "in mean edge lengths")
                             ->check(finite_at_least(0))
                             ->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--proposal", o->proposal,
                                         "metropolis: normal: Gaussian elongated along the vertex normal (6.7.1); "
                                         "iso: isotropic with sigma-n; face: per-face variant of Fig. 6.8")
                             ->check(CLI::IsMember({"normal", "iso", "face"}))
                             ->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--sweep", o->sweep,
                                         "metropolis: colored: exact, vertices with disjoint stencils move together; "
                                         "synchronous: the thesis's, scored against the previous sweep")
                             ->check(CLI::IsMember({"colored", "synchronous"}))
                             ->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--stop-fraction", o->s.stop_fraction,
                                         "metropolis: stop when a sweep accepts fewer than this fraction of vertices")
                             ->check(finite_at_least(0))
                             ->check(CLI::Range(0.0, 1.0))
                             ->capture_default_str());
  m.metropolis.push_back(cmd->add_flag("--no-early-stop", o->no_early_stop, "metropolis: run exactly --iterations sweeps"));
  m.metropolis.push_back(
      cmd->add_option("--seed", o->s.seed, "metropolis: random seed; the same seed gives the same output")->capture_default_str());
  m.metropolis.push_back(cmd->add_option("--trace", o->trace, "metropolis: per-sweep energies and accepted moves as CSV "
                                                              "(with --edges: also edge energies, changed labels, T_V, T_E)"));
  m.metropolis.push_back(cmd->add_flag("--auto-alpha", o->auto_alpha,
                                       "metropolis: data weight = mean initial edge potential f(e) of the input "
                                       "(thesis 7.5)")
                             ->excludes("--alpha"));
  // the coupled model
  m.metropolis.push_back(cmd->add_option("--edges", o->edges,
                                         "metropolis: couple the vertex process with this edge process (thesis ch. "
                                         "10), same names as `ridges --method` (e.g. linear, the thesis's choice); "
                                         "none: the pure vertex process")
                             ->check(CLI::IsMember([] {
                               std::vector<std::string> v{"none"};
                               for (const auto& n : edge_method_names()) v.push_back(n);
                               return v;
                             }()))
                             ->capture_default_str());
  m.edge.push_back(cmd->add_option("--edge-phi0", o->edge_phi0_deg, "--edges: sharpness threshold phi_0, degrees")
                       ->check(finite_positive())
                       ->check(CLI::Range(0.0, 180.0))
                       ->capture_default_str());
  m.edge.push_back(cmd->add_option("--theta0", o->theta0_deg, "--edges: support threshold theta_0, degrees")
                       ->check(finite_at_least(0))
                       ->check(CLI::Range(0.0, 180.0))
                       ->capture_default_str());
  m.edge.push_back(cmd->add_option("--beta", o->e.beta, "--edges: support weight beta (8.5)")
                       ->check(finite_at_least(0))
                       ->capture_default_str());
  m.edge.push_back(cmd->add_option("--edge-temperature", o->e.temperature,
                                   "--edges: edge temperature T_E of the first edge sweep (0 = greedy)")
                       ->check(finite_at_least(0))
                       ->capture_default_str());
  m.edge.push_back(cmd->add_option("--edge-k", o->e.k, "--edges: edge cooling, T_E,j = k T_E,(j-1)")
                       ->check(finite_positive())
                       ->check(CLI::Range(0.0, 1.0))
                       ->capture_default_str());
  m.edge.push_back(cmd->add_option("--vertex-only-sweeps", o->vertex_only_sweeps,
                                   "--edges: sweeps of the vertex process alone before the edge process starts "
                                   "(11.2: for very noisy input)")
                       ->check(integer_at_least(0))
                       ->capture_default_str());
  m.edge.push_back(cmd->add_option("--edges-off-sweeps", o->edges_off_sweeps,
                                   "--edges: final sweeps with the edge process off (labels frozen at their last "
                                   "values, 11.2)")
                       ->check(integer_at_least(0))
                       ->capture_default_str());
  m.metropolis.insert(m.metropolis.end(), m.edge.begin(), m.edge.end());
  cmd->add_option("--preset", o->preset,
                  "Parameters of a thesis figure (implies --method metropolis; explicit options override): "
                  "thesis-11.5 (cube), 11.6, 11.7 (fandisk), 11.8 (edgy, phi_0 85), 11.9 (thresholded prior, no "
                  "edge process, phi0 65)")
      ->check(CLI::IsMember(smooth_preset_names()));
  // common
  cmd->add_option("--pin", o->pin, "Vertices (0-based indices) that must not move")->delimiter(',');
  cmd->add_flag("--pin-boundary", o->pin_boundary, "Keep boundary vertices in place (default: they are smoothed "
                                                   "like the others)");
  cmd->add_option("--labels", o->labels, "auto, normal-field or --edges: write the final edge labels as CSV 'v0,v1,label' (auto: all 1 when the low-pass was chosen) "
                                         "(0 = ridge)");
  cmd->add_option("--ridges", o->ridges, "auto, normal-field or --edges: write the smoothed mesh's detected ridges as OBJ "
                                         "'l' lines");
  cmd->add_option("--threads", o->s.threads, "Threads (0 = all cores); the output does not depend on it")
      ->check(integer_at_least(0))
      ->capture_default_str();
  add_encoding_flags(*cmd, o->encoding);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, m, t0, cmd, &g] {
    if (!o->preset.empty()) {
      if (cmd->get_option("--method")->count() && o->method != "metropolis")
        throw UsageError(fmt::format("--preset {} runs the thesis's model: use it with --method metropolis", o->preset));
      o->method = "metropolis";
      apply_preset(*o, *cmd);
    }
    check_method_options(*o, m);
    if (o->method == "metropolis" && o->edges == "none")
      for (const CLI::Option* opt : m.edge)
        if (opt->count()) throw UsageError(fmt::format("{} needs an edge process: give --edges METHOD", opt->get_name()));
    const Mesh mesh = load_mesh(o->input, g);
    const Topology topo = build_topology(mesh.F, mesh.num_vertices());
    const std::vector<int> pinned = pinned_vertices(*o, mesh, topo);
    const bool phi0_given = cmd->get_option("--phi0")->count() > 0;
    const auto start = std::chrono::steady_clock::now();
    Mesh out = mesh;
    std::string summary;
    std::vector<double> labels;
    if (o->method == "metropolis") {
      const bool coupled = o->edges != "none";
      if (!coupled && (!o->labels.empty() || !o->ridges.empty()))
        throw UsageError("--labels and --ridges need an edge process: give --edges METHOD or use --method auto or normal-field");
      static const std::map<std::string, Prior> priors{{"curvature", Prior::Curvature}, {"angle", Prior::Angle},
                                                       {"quadratic", Prior::Quadratic}, {"sqrt", Prior::Sqrt},
                                                       {"thresholded", Prior::Thresholded}};
      static const std::map<std::string, Proposal> proposals{
          {"normal", Proposal::Normal}, {"iso", Proposal::Isotropic}, {"face", Proposal::Face}};
      SmoothOptions s = o->s;
      s.prior = {priors.at(o->prior), o->phi0_deg * kDeg};
      s.proposal = proposals.at(o->proposal);
      s.sweep = o->sweep == "synchronous" ? SweepOrder::Synchronous : SweepOrder::Colored;
      if (t0->count()) s.t0 = o->t0;
      if (o->no_early_stop) s.stop_fraction = 0;
      s.pinned = pinned;
      Progress progress(g.quiet, s.iterations);
      s.on_sweep = [&progress](const SweepRecord& r) { progress(r); };
      if (coupled) {
        CoupledOptions c;
        c.vertex = s;
        c.edge = o->e;
        c.edge.formulation = parse_edge_method(o->edges);
        c.edge.phi0 = o->edge_phi0_deg * kDeg;
        c.edge.theta0 = o->theta0_deg * kDeg;
        c.edge.seed = s.seed;
        c.vertex_only_sweeps = o->vertex_only_sweeps;
        c.edges_off_sweeps = o->edges_off_sweeps;
        c.auto_alpha = o->auto_alpha;
        const CoupledResult r = smooth_coupled(mesh, topo, c);
        out.V = r.V;
        labels = r.labels;
        if (!o->trace.empty()) write_coupled_trace_csv(o->trace, r.trace);
        const CoupledSweepRecord& last = r.trace.back();
        summary = fmt::format(
            "coupled model, edges {}: {} sweeps (T_V0 = {:.4g}, alpha = {:.4g}{}), energy {:.6g} -> {:.6g}, "
            "{} ridge edges, last sweep updated {} vertices and {} labels",
            o->edges, last.sweep, r.t0, r.alpha, r.stopped_early ? ", stopped early" : "", r.trace.front().total(),
            last.total(), last.detected, last.updated_vertices, last.changed_edges);
      } else {
      if (o->auto_alpha) s.alpha = auto_alpha(mesh, topo, s.prior);
      const SmoothResult r = smooth(mesh, topo, s);
      out.V = r.V;
      if (!o->trace.empty()) write_trace_csv(o->trace, r.trace);
      const SweepRecord& last = r.trace.back();
      summary = fmt::format("{} sweeps (T0 = {:.4g}{}), energy {:.6g} -> {:.6g}, last sweep accepted {} ({:.1f}%)",
                            last.sweep, r.t0, r.stopped_early ? ", stopped early" : "",
                            r.trace.front().energy.total(), last.energy.total(), last.accepted,
                            100 * last.accepted_fraction);
      }
    } else if (o->method == "normal-field") {
      NormalMrfOptions n = o->n;
      if (phi0_given) n.phi0 = o->phi0_deg * kDeg;
      n.pinned = pinned;
      n.threads = o->s.threads;
      const NormalMrfResult r = smooth_normal_mrf(mesh, topo, n);
      out.V = r.V;
      labels = r.labels;
      summary = fmt::format("{} rounds, feature threshold {:.1f} deg, {} ridge edges", r.trace.size(),
                            r.trace.back().phi0 / kDeg, r.trace.back().ridge_edges);
    } else if (o->method == "low-pass") {
      if (!o->labels.empty() || !o->ridges.empty())
        throw UsageError("--labels and --ridges need an edge process: the low-pass has none (use --method auto)");
      LowPassOptions lp;
      lp.pinned = pinned;
      lp.threads = o->s.threads;
      const LowPassResult r = low_pass(mesh, topo, lp);
      out.V = r.V;
      summary = fmt::format("noise {:.3g} l; low-pass, {} iterations ({}, pass band {})", r.sigma, r.iterations,
                            weights_name(r.weights), r.pass_band);
    } else {
      DenoiseOptions d;
      d.normal_field = o->n;
      if (phi0_given) d.normal_field.phi0 = o->phi0_deg * kDeg;
      d.pinned = pinned;
      d.threads = o->s.threads;
      const DenoiseResult r = denoise(mesh, topo, d);
      out.V = r.V;
      labels = r.labels;
      summary = r.noise.too_small ? std::string("unchanged: the mesh is too small to tell noise from shape")
                : fmt::format("noise {:.3g} l; {}", r.noise.sigma, model_name(r.model));
      if (!r.normal_field.trace.empty())
        summary += fmt::format(" (normal field moved {:.2f} sigma{})", r.normal_field_move,
                               r.model == DenoiseModel::NormalField ? "" : ": more than the noise, rejected");
      if (r.model == DenoiseModel::LowPass) summary += fmt::format(", {} low-pass iterations ({}, pass band {})", r.low_pass.iterations,
                               weights_name(r.low_pass.weights), r.low_pass.pass_band);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    save_mesh(o->output, out, o->encoding);
    if (!labels.empty()) {
      const EdgeLabels el = to_edge_labels(topo, labels);
      if (!o->labels.empty()) write_edge_labels(o->labels, el);
      if (!o->ridges.empty()) write_ridges_obj(o->ridges, out.V, el);
    }
    info(g, fmt::format("{}: {} in {:.3f} s", o->output, summary, seconds));
  });
}

}  // namespace mrfmesh::cli
