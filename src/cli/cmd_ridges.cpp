// mrfmesh ridges: the edge process of thesis ch. 8 as a ridge detector on a fixed mesh (ch. 9).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <iostream>
#include <numbers>

#include <fmt/format.h>

#include "cli/commands.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/ridge_metrics.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/trace.h"

namespace mrfmesh::cli {
namespace {


bool ends_with_csv(std::string path) {
  std::transform(path.begin(), path.end(), path.begin(), [](unsigned char c) { return std::tolower(c); });
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
}

}  // namespace

void add_ridges(CLI::App& root, Globals& g) {
  struct Opts {
    std::string input, output, labels, trace, truth, method = "auto";
    EdgeOptions e;
    double phi0_deg = 60, theta0_deg = 0, truth_phi0_deg = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "ridges",
      "Detect ridges. Default (auto, no parameters): the ridges of the default denoiser's result (the edges "
      "its normal field labels ridges along which the denoised surface bends more than the field's feature "
      "threshold; none when it finds the surface smooth), drawn on the input's vertices. --method THRESHOLD or an "
      "MRF formulation labels the fixed noisy mesh with the thesis's edge process (chs. 8-9; defaults of Fig. "
      "11.5, the settings of Figs. 9.2-9.4 in bench/README.md, \"Edge process as a ridge detector\"). Labels "
      "are 0 = ridge; an edge is detected when its label is < 0.5");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output OBJ: the mesh's vertices and the detected edges as 'l' lines")
      ->required();
  cmd->add_option("--labels", o->labels, "Also write every edge's label as CSV 'v0,v1,label' (v0 < v1, 0-based)");
  cmd->add_option("--trace", o->trace, "Write the trace as CSV: per sweep energies and label changes; auto: the normal field's rounds");
  cmd->add_option("--method", o->method,
                  "auto (default: the default denoiser's ridges), threshold (8.3), cutoff (h, 8.3), support (g, 8.6), or a stochastic MRF SHARPNESS-SUPPORT"
                  "[-binary] with SHARPNESS linear|quadratic, SUPPORT none|linear|difference (8.3-8.5): continuous "
                  "labels by Metropolis, -binary by Gibbs; aliases linear[-binary] = linear-linear[-binary], quadratic[-binary] = quadratic-none[-binary]")
      ->check(CLI::IsMember([] {
        std::vector<std::string> v{"auto"};
        for (const auto& n : edge_method_names()) v.push_back(n);
        return v;
      }()))
      ->capture_default_str();
  cmd->add_option("--phi0", o->phi0_deg, "Sharpness threshold phi_0, degrees (0 = flat)")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  auto* theta0 = cmd->add_option("--theta0", o->theta0_deg,
                                  "Support threshold theta_0, degrees (0 = straight on); default: 90 for linear "
                                  "support, 40 for difference support")
                     ->check(finite_at_least(0))
                     ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--beta", o->e.beta, "Support weight beta (8.5)")->check(finite_at_least(0))->capture_default_str();
  cmd->add_option("--s", o->e.s, "Steepness s of the cut-off h (8.3)")->check(finite_positive())->capture_default_str();
  cmd->add_option("--gamma", o->e.gamma, "Steepness gamma of g (8.6)")->check(finite_positive())->capture_default_str();
  cmd->add_option("--temperature", o->e.temperature, "Edge temperature T_E of the first sweep (0 = greedy)")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->add_option("--k", o->e.k, "Cooling: T_i = k T_(i-1)")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--iterations", o->e.iterations, "Sweeps after the initial threshold labeling, at most")
      ->check(integer_at_least(0))
      ->capture_default_str();
  cmd->add_option("--step", o->e.step, "Continuous labels: standard deviation of the Metropolis proposal")
      ->check(finite_positive())
      ->capture_default_str();
  cmd->add_option("--seed", o->e.seed, "Random seed; the same seed gives the same output")->capture_default_str();
  cmd->add_option("--threads", o->e.threads, "Threads (0 = all cores); the output does not depend on it")
      ->check(integer_at_least(0))
      ->capture_default_str();
  cmd->add_option("--truth", o->truth,
                  "Score the labeling: a clean mesh with the same vertices (truth = its edges sharper than "
                  "--truth-phi0) or a labels CSV (label < 0.5 = ridge); prints precision, recall and F1 on stdout")
      ->check(existing_file());
  cmd->add_option("--truth-phi0", o->truth_phi0_deg, "Threshold for a --truth mesh, degrees; default: --phi0")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 180.0));
  add_quiet_flag(*cmd, g);
  cmd->callback([o, theta0, cmd, &g] {
    check_outputs({o->input, o->truth}, {{"-o", o->output}, {"--labels", o->labels}, {"--trace", o->trace}});
    if (o->method == "auto") {
      for (const char* name : {"--phi0", "--theta0", "--beta", "--s", "--gamma", "--temperature", "--k", "--iterations",
                               "--step", "--seed"})
        if (cmd->get_option(name)->count())
          throw UsageError(fmt::format("{} applies to the edge process (--method threshold, linear, ...), not to --method auto", name));
    }
    EdgeOptions e = o->e;
    e.formulation = parse_edge_method(o->method == "auto" ? "linear" : o->method);
    e.phi0 = o->phi0_deg * kDeg;
    if (theta0->count()) e.theta0 = o->theta0_deg * kDeg;
    validate_edge_options(e);
    const Mesh mesh = load_mesh(o->input, g);
    // Read the truth before any work or output, so that a bad truth file writes nothing.
    EdgeLabels truth;
    if (!o->truth.empty()) {
      if (ends_with_csv(o->truth)) {
        truth = read_edge_labels(o->truth);
      } else {
        const Mesh clean = load_mesh(o->truth, g);
        if (clean.num_vertices() != mesh.num_vertices())
          throw InputError(fmt::format("{}: {} vertices, but {} has {}: the truth must be the same mesh", o->truth,
                                       clean.num_vertices(), o->input, mesh.num_vertices()));
        truth = threshold_truth(clean, (o->truth_phi0_deg > 0 ? o->truth_phi0_deg : o->phi0_deg) * kDeg);
      }
    }
    const auto start = std::chrono::steady_clock::now();
    if (o->method == "auto") {
      DenoiseOptions d;
      d.threads = e.threads;
      const Topology topo = build_topology(mesh.F, mesh.num_vertices());
      const DefaultRidges dr = detect_default_ridges(mesh, topo, d);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const EdgeLabels labels = to_edge_labels(topo, dr.labels);
      write_ridges_obj(o->output, mesh.V, labels);
      if (!o->labels.empty()) write_edge_labels(o->labels, labels);
      if (!o->trace.empty()) write_trace_csv(o->trace, dr.denoised.normal_field.trace, normal_field_trace_columns());
      const auto ridges = std::count(dr.labels.begin(), dr.labels.end(), 0.0);
      info(g, fmt::format("{}: default detector: {} of {} edges are ridges ({}{}) in {:.3f} s", o->output, ridges,
                          dr.labels.size(), model_name(dr.denoised.model),
                          dr.phi0 > 0 ? fmt::format(", feature threshold {:.1f} deg", dr.phi0 / kDeg) : "", seconds));
      if (!o->truth.empty()) std::cout << format_score(score_ridges(labels, truth)) << '\n';
      return;
    }
    const RidgeResult r = detect_ridges(mesh, e);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const RidgeScore score = o->truth.empty() ? RidgeScore{} : score_ridges(r.labels, truth);

    write_ridges_obj(o->output, mesh.V, r.labels);
    if (!o->labels.empty()) write_edge_labels(o->labels, r.labels);
    if (!o->trace.empty()) write_ridge_trace_csv(o->trace, r.trace);
    const EdgeSweepStats& last = r.trace.back();
    info(g, fmt::format("{}: method {}, {} of {} edges detected after {} sweeps in {:.3f} s{}; energy {:.6g} -> {:.6g}",
                        o->output, o->method, last.detected, r.labels.edges.size(), last.sweep, seconds,
                        r.converged ? " (converged)" : "", r.trace.front().energy.total(), last.energy.total()));
    if (r.flickering)
      info(g, "warning: the labeling alternates between two configurations (thesis 9.2); the last one is written");
    if (!o->truth.empty()) std::cout << format_score(score) << '\n';
  });
}

}  // namespace mrfmesh::cli
