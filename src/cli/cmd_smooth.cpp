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
#include "mrfmesh/request.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/trace.h"

namespace mrfmesh::cli {
namespace {


struct Opts {
  std::string input, output, trace, labels, ridges, encoding, preset;
  SmoothRequest q;  // everything the library runs (mrfmesh/request.h)
  double t0 = 0, phi0_deg = 60;  // given only when their options are (t0, phi0 stay empty otherwise)
  bool no_early_stop = false;
};

// The options the user gave, by their request names (mrfmesh/request.h: --sigma-n is
// sigma_n, --lambda lambda_, --no-early-stop early_stop), each with its spelling here.
std::vector<std::pair<std::string, std::string>> given_options(const CLI::App& cmd) {
  std::vector<std::pair<std::string, std::string>> given;
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->count() == 0) continue;
    std::string name = opt->get_name();
    name.erase(0, name.find_first_not_of('-'));
    std::replace(name.begin(), name.end(), '-', '_');
    if (name == "lambda") name = "lambda_";
    if (name == "no_early_stop") name = "early_stop";
    given.emplace_back(name, opt->get_name());
  }
  return given;
}

// Applies a preset to every option the user did not give: the rules are the library's
// (preset_settings, mrfmesh/presets.h, shared with the Python module); this only maps the
// option names onto the fields here.
void apply_preset(Opts& o, const CLI::App& cmd) {
  std::set<std::string> given;
  for (const auto& [name, spelled] : given_options(cmd)) given.insert(name);
  const auto number = [](const PresetValue& v) { return std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v); };
  const std::map<std::string, std::function<void(const PresetValue&)>> field{
      {"prior", [&](const PresetValue& v) { o.q.prior = std::get<std::string>(v); }},
      {"alpha", [&](const PresetValue& v) { o.q.vertex.alpha = number(v); }},
      {"auto_alpha", [&](const PresetValue& v) { o.q.auto_alpha = std::get<bool>(v); }},
      {"sigma_n", [&](const PresetValue& v) { o.q.vertex.sigma_n = number(v); }},
      {"sigma_t", [&](const PresetValue& v) { o.q.vertex.sigma_t = number(v); }},
      {"iterations", [&](const PresetValue& v) { o.q.vertex.iterations = std::get<int>(v); }},
      {"t0", [&](const PresetValue& v) { o.q.vertex.t0 = number(v); }},
      {"k", [&](const PresetValue& v) { o.q.vertex.k = number(v); }},
      {"phi0", [&](const PresetValue& v) { o.q.phi0_deg = number(v); }},
      {"edges", [&](const PresetValue& v) { o.q.edges = std::get<std::string>(v); }},
      {"edge_phi0", [&](const PresetValue& v) { o.q.edge_phi0_deg = number(v); }},
      {"theta0", [&](const PresetValue& v) { o.q.theta0_deg = number(v); }},
      {"beta", [&](const PresetValue& v) { o.q.edge.beta = number(v); }},
      {"edge_temperature", [&](const PresetValue& v) { o.q.edge.temperature = number(v); }},
      {"edge_k", [&](const PresetValue& v) { o.q.edge.k = number(v); }},
  };
  for (const auto& [name, value] : preset_settings(o.preset, given)) field.at(name)(value);
}

// An option of another method is an error, not silently ignored (the table is the
// library's: misplaced_option).
void check_method_options(const SmoothRequest& q, const CLI::App& cmd) {
  const auto given = given_options(cmd);
  std::vector<std::string> names;
  for (const auto& [name, spelled] : given) names.push_back(name);
  const auto bad = misplaced_option(q.method, q.edges, names);
  if (!bad) return;
  const std::string spelled = std::find_if(given.begin(), given.end(), [&](const auto& g) { return g.first == bad->option; })->second;
  if (bad->belongs_to.empty()) throw UsageError(fmt::format("{} needs an edge process: give --edges METHOD", spelled));
  throw UsageError(fmt::format("{} applies to --method {}, not to --method {}", spelled, bad->belongs_to, q.method));
}

}  // namespace

void add_smooth(CLI::App& root, Globals& g) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "smooth",
      "Denoise a mesh while keeping its sharp features. Default (auto, no parameters needed): the noise is "
      "measured; the coupled MRF on face normals with an edge process is used where it explains the data within "
      "the noise, else a Taubin low-pass whose filter and iterations minimise SURE (docs/defaults.md). --method metropolis runs the thesis's vertex process (ch. 6) with the "
      "typical parameters of 7.1 as defaults; lengths are in mean edge lengths of the input, alpha is for the "
      "mesh scaled to mean edge length 1");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--method", o->q.method,
                  "auto (default: normal-field or low-pass, chosen by the discrepancy), normal-field, low-pass or "
                  "metropolis")
      ->check(CLI::IsMember(smooth_method_names()))
      ->capture_default_str();
  cmd->add_option("--phi0", o->phi0_deg,
                  "Feature angle in degrees: normal-field: a fixed ridge threshold instead of the automatic one; "
                  "metropolis: the threshold of the thresholded prior")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 179.0));
  // normal-field
  cmd->add_option("--rounds", o->q.normal_field.rounds, "normal-field: rounds of normal smoothing and "
                                                                    "vertex fitting")
                               ->check(integer_at_least(1))
                               ->capture_default_str();
  cmd->add_option("--lambda", o->q.normal_field.lambda, "normal-field: data weight on the face normals")
                               ->check(finite_at_least(0))
                               ->capture_default_str();
  // metropolis
  cmd->add_option("--prior", o->q.prior, "metropolis: smoothness prior f(e): curvature (6.3), "
                                                              "angle (6.4), quadratic, sqrt (6.4.1), thresholded (6.4.2)")
                             ->check(CLI::IsMember(prior_names()))
                             ->capture_default_str();
  
      cmd->add_option("--alpha", o->q.vertex.alpha, "metropolis: data weight alpha (6.5)")->check(finite_at_least(0))->capture_default_str();
  cmd->add_option("--iterations", o->q.vertex.iterations, "metropolis: number of sweeps at most")
                             ->check(integer_at_least(1))
                             ->capture_default_str();
  cmd->add_option("--k", o->q.vertex.k, "metropolis: annealing constant, T_i = k T_(i-1) (6.7.2)")
                             ->check(finite_positive())
                             ->check(CLI::Range(0.0, 1.0))
                             ->capture_default_str();
  auto* t0 = cmd->add_option("--t0", o->t0, "metropolis: initial temperature (0 = greedy); default: estimated with --p0")
                 ->check(finite_at_least(0));
  auto* p0 = cmd->add_option("--p0", o->q.vertex.p0, "metropolis: estimate T0 so that the worst move of a dummy sweep is "
                                              "accepted with this probability (6.7.2)")
                 ->check(finite_positive())
                 ->check(CLI::Range(0.0, 1.0))
                 ->capture_default_str();
  t0->excludes(p0);
  cmd->add_option("--sigma-n", o->q.vertex.sigma_n, "metropolis: proposal step along the vertex "
                                                                    "normal, in mean edge lengths")
                             ->check(finite_positive())
                             ->capture_default_str();
  cmd->add_option("--sigma-t", o->q.vertex.sigma_t, "metropolis: proposal step in the tangent plane, "
                                                                    "in mean edge lengths")
                             ->check(finite_at_least(0))
                             ->capture_default_str();
  cmd->add_option("--proposal", o->q.proposal,
                                         "metropolis: normal: Gaussian elongated along the vertex normal (6.7.1); "
                                         "iso: isotropic with sigma-n; face: per-face variant of Fig. 6.8")
                             ->check(CLI::IsMember(proposal_names()))
                             ->capture_default_str();
  cmd->add_option("--sweep", o->q.sweep,
                                         "metropolis: colored: exact, vertices with disjoint stencils move together; "
                                         "synchronous: the thesis's, scored against the previous sweep")
                             ->check(CLI::IsMember(sweep_names()))
                             ->capture_default_str();
  cmd->add_option("--stop-fraction", o->q.vertex.stop_fraction,
                                         "metropolis: stop when a sweep accepts fewer than this fraction of vertices")
                             ->check(finite_at_least(0))
                             ->check(CLI::Range(0.0, 1.0))
                             ->capture_default_str();
  cmd->add_flag("--no-early-stop", o->no_early_stop, "metropolis: run exactly --iterations sweeps");
  
      cmd->add_option("--seed", o->q.vertex.seed, "metropolis: random seed; the same seed gives the same output")->capture_default_str();
  cmd->add_option("--trace", o->trace, "metropolis: per-sweep energies and accepted moves as CSV "
                                                              "(with --edges: also edge energies, changed labels, T_V, T_E)");
  cmd->add_flag("--auto-alpha", o->q.auto_alpha,
                                       "metropolis: data weight = mean initial edge potential f(e) of the input "
                                       "(thesis 7.5)")
                             ->excludes("--alpha");
  // the coupled model
  cmd->add_option("--edges", o->q.edges,
                                         "metropolis: couple the vertex process with this edge process (thesis ch. "
                                         "10), same names as `ridges --method` (e.g. linear, the thesis's choice); "
                                         "none: the pure vertex process")
                             ->check(CLI::IsMember([] {
                               std::vector<std::string> v{"none"};
                               for (const auto& n : edge_method_names()) v.push_back(n);
                               return v;
                             }()))
                             ->capture_default_str();
  cmd->add_option("--edge-phi0", o->q.edge_phi0_deg, "--edges: sharpness threshold phi_0, degrees")
                       ->check(finite_positive())
                       ->check(CLI::Range(0.0, 180.0))
                       ->capture_default_str();
  cmd->add_option("--theta0", o->q.theta0_deg, "--edges: support threshold theta_0, degrees")
                       ->check(finite_at_least(0))
                       ->check(CLI::Range(0.0, 180.0))
                       ->capture_default_str();
  cmd->add_option("--beta", o->q.edge.beta, "--edges: support weight beta (8.5)")
                       ->check(finite_at_least(0))
                       ->capture_default_str();
  cmd->add_option("--edge-temperature", o->q.edge.temperature,
                                   "--edges: edge temperature T_E of the first edge sweep (0 = greedy)")
                       ->check(finite_at_least(0))
                       ->capture_default_str();
  cmd->add_option("--edge-k", o->q.edge.k, "--edges: edge cooling, T_E,j = k T_E,(j-1)")
                       ->check(finite_positive())
                       ->check(CLI::Range(0.0, 1.0))
                       ->capture_default_str();
  cmd->add_option("--vertex-only-sweeps", o->q.vertex_only_sweeps,
                                   "--edges: sweeps of the vertex process alone before the edge process starts "
                                   "(11.2: for very noisy input)")
                       ->check(integer_at_least(0))
                       ->capture_default_str();
  cmd->add_option("--edges-off-sweeps", o->q.edges_off_sweeps,
                                   "--edges: final sweeps with the edge process off (labels frozen at their last "
                                   "values, 11.2)")
                       ->check(integer_at_least(0))
                       ->capture_default_str();
  cmd->add_option("--preset", o->preset,
                  "Parameters of a thesis figure (implies --method metropolis; explicit options override): "
                  "thesis-11.5 (cube), 11.6, 11.7 (fandisk), 11.8 (edgy, phi_0 85), 11.9 (thresholded prior, no "
                  "edge process, phi0 65)")
      ->check(CLI::IsMember(smooth_preset_names()));
  // common
  cmd->add_option("--pin", o->q.pin, "Vertices (0-based indices) that must not move")->delimiter(',');
  cmd->add_flag("--pin-boundary", o->q.pin_boundary, "Keep boundary vertices in place (default: they are smoothed "
                                                   "like the others)");
  cmd->add_option("--labels", o->labels, "auto, normal-field or --edges: write the final edge labels as CSV 'v0,v1,label' (auto: all 1 when the low-pass was chosen) "
                                         "(0 = ridge)");
  cmd->add_option("--ridges", o->ridges, "auto, normal-field or --edges: write the smoothed mesh's detected ridges as OBJ "
                                         "'l' lines");
  cmd->add_option("--threads", o->q.threads, "Threads (0 = all cores); the output does not depend on it")
      ->check(integer_at_least(0))
      ->capture_default_str();
  add_encoding_flags(*cmd, o->encoding);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, t0, cmd, &g] {
    if (!o->preset.empty()) {
      if (cmd->get_option("--method")->count() && o->q.method != "metropolis")
        throw UsageError(fmt::format("--preset {} runs the thesis's model: use it with --method metropolis", o->preset));
      o->q.method = "metropolis";
      apply_preset(*o, *cmd);
    }
    SmoothRequest q = o->q;
    check_method_options(q, *cmd);
    const bool want_labels = !o->labels.empty() || !o->ridges.empty();
    if (want_labels && q.method == "metropolis" && q.edges == "none")
      throw UsageError("--labels and --ridges need an edge process: give --edges METHOD or use --method auto or normal-field");
    if (want_labels && q.method == "low-pass")
      throw UsageError("--labels and --ridges need an edge process: the low-pass has none (use --method auto)");
    if (cmd->get_option("--phi0")->count()) q.phi0_deg = o->phi0_deg;
    if (t0->count()) q.vertex.t0 = o->t0;
    if (o->no_early_stop) q.vertex.stop_fraction = 0;
    Progress progress(g.quiet || q.method != "metropolis", q.vertex.iterations);
    if (q.method == "metropolis") q.vertex.on_sweep = [&progress](const SweepRecord& r) { progress(r); };

    const Mesh mesh = load_mesh(o->input, g);
    const Topology topo = build_topology(mesh.F, mesh.num_vertices());
    const auto start = std::chrono::steady_clock::now();
    const SmoothOutcome r = run_smooth(mesh, topo, q);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!o->trace.empty()) {  // a metropolis option: the vertex or the coupled trace
      if (q.edges != "none") write_coupled_trace_csv(o->trace, r.coupled_trace);
      else write_trace_csv(o->trace, r.vertex_trace);
    }
    const Mesh out{r.V, mesh.F};
    save_mesh(o->output, out, o->encoding);
    if (!r.labels.empty()) {
      const EdgeLabels el = to_edge_labels(topo, r.labels);
      if (!o->labels.empty()) write_edge_labels(o->labels, el);
      if (!o->ridges.empty()) write_ridges_obj(o->ridges, out.V, el);
    }
    info(g, fmt::format("{}: {} in {:.3f} s", o->output, r.summary, seconds));
  });
}

}  // namespace mrfmesh::cli
