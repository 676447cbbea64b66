// mrfmesh smooth: the vertex process of thesis ch. 6 (MAP-MRF smoothing, annealed Metropolis).
#include <chrono>
#include <iostream>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "cli/commands.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/trace.h"

namespace mrfmesh::cli {

void add_smooth(CLI::App& root, Globals& g) {
  struct Opts {
    std::string input, output, trace, encoding;
    std::string prior = "curvature", proposal = "normal", sweep = "colored";
    SmoothOptions s;
    double t0 = 0, phi0_deg = 60;
    bool no_early_stop = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "smooth",
      "Smooth a mesh with the MRF vertex process (thesis ch. 6). Defaults are the thesis's typical smoothing "
      "(7.1, Fig. 7.2); lengths are in mean edge lengths of the input, alpha is for the mesh scaled to mean edge "
      "length 1");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--prior", o->prior, "Smoothness prior f(e): curvature (6.3), angle (6.4), quadratic, sqrt "
                                       "(6.4.1), thresholded (6.4.2)")
      ->check(CLI::IsMember({"curvature", "angle", "quadratic", "sqrt", "thresholded"}))
      ->capture_default_str();
  cmd->add_option("--alpha", o->s.alpha, "Data weight alpha (6.5)")->check(finite_at_least(0))->capture_default_str();
  cmd->add_option("--iterations", o->s.iterations, "Number of sweeps at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--k", o->s.k, "Annealing constant: T_i = k T_(i-1) (6.7.2)")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* t0 = cmd->add_option("--t0", o->t0, "Initial temperature (0 = greedy); default: estimated with --p0")
                 ->check(finite_at_least(0));
  auto* p0 = cmd->add_option("--p0", o->s.p0, "Estimate T0 so that the worst move of a dummy sweep is accepted "
                                              "with this probability (6.7.2)")
                 ->check(finite_positive())
                 ->check(CLI::Range(0.0, 1.0))
                 ->capture_default_str();
  t0->excludes(p0);
  cmd->add_option("--sigma-n", o->s.sigma_n, "Proposal step along the vertex normal, in mean edge lengths")
      ->check(finite_positive())
      ->capture_default_str();
  cmd->add_option("--sigma-t", o->s.sigma_t, "Proposal step in the tangent plane, in mean edge lengths")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->add_option("--proposal", o->proposal, "normal: Gaussian elongated along the vertex normal (6.7.1); iso: "
                                             "isotropic with sigma-n; face: per-face variant of Fig. 6.8")
      ->check(CLI::IsMember({"normal", "iso", "face"}))
      ->capture_default_str();
  cmd->add_option("--sweep", o->sweep, "colored: exact Metropolis, vertices with disjoint stencils move together; "
                                       "synchronous: the thesis's, scored against the previous sweep")
      ->check(CLI::IsMember({"colored", "synchronous"}))
      ->capture_default_str();
  cmd->add_option("--phi0", o->phi0_deg, "Threshold angle of the thresholded prior, degrees")
      ->check(finite_positive())
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd->add_option("--stop-fraction", o->s.stop_fraction, "Stop when a sweep accepts fewer than this fraction of "
                                                         "the vertices")
      ->check(finite_at_least(0))
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--no-early-stop", o->no_early_stop, "Run exactly --iterations sweeps");
  cmd->add_option("--seed", o->s.seed, "Random seed; the same seed gives the same output")->capture_default_str();
  cmd->add_option("--threads", o->s.threads, "Threads (0 = all cores); the output does not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--trace", o->trace, "Write per-sweep energies and accepted moves as CSV");
  add_encoding_flags(*cmd, o->encoding);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, t0, &g] {
    static const std::map<std::string, Prior> priors{{"curvature", Prior::Curvature}, {"angle", Prior::Angle},
                                                     {"quadratic", Prior::Quadratic}, {"sqrt", Prior::Sqrt},
                                                     {"thresholded", Prior::Thresholded}};
    static const std::map<std::string, Proposal> proposals{
        {"normal", Proposal::Normal}, {"iso", Proposal::Isotropic}, {"face", Proposal::Face}};
    SmoothOptions s = o->s;
    s.prior = {priors.at(o->prior), o->phi0_deg * std::numbers::pi / 180.0};
    s.proposal = proposals.at(o->proposal);
    s.sweep = o->sweep == "synchronous" ? SweepOrder::Synchronous : SweepOrder::Colored;
    if (t0->count()) s.t0 = o->t0;
    if (o->no_early_stop) s.stop_fraction = 0;
    const Mesh mesh = load_mesh(o->input, g);
    const auto start = std::chrono::steady_clock::now();
    const SmoothResult r = smooth(mesh, s);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Mesh out = mesh;
    out.V = r.V;
    save_mesh(o->output, out, o->encoding);
    if (!o->trace.empty()) write_trace_csv(o->trace, r.trace);
    const SweepRecord& last = r.trace.back();
    info(g, fmt::format("{}: {} sweeps in {:.3f} s (T0 = {:.4g}{}), energy {:.6g} -> {:.6g}, last sweep accepted {} "
                        "({:.1f}%)",
                        o->output, last.sweep, seconds, r.t0, r.stopped_early ? ", stopped early" : "",
                        r.trace.front().energy.total(), last.energy.total(), last.accepted,
                        100 * last.accepted_fraction));
  });
}

}  // namespace mrfmesh::cli
