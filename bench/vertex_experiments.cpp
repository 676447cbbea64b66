// Thesis ch. 7 experiments on the noisy 10x10x10 cube (sigma = 0.3 mean edge lengths):
// the runs of Figs. 7.2-7.11 and the prior comparisons of Figs. 7.13-7.15, as one table
// like Fig. 7.12. Usage: vertex_experiments [seed]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "mrfmesh/distance.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"

using namespace mrfmesh;

namespace {

struct Row {
  std::string name;
  std::function<void(SmoothOptions&)> set;
};

// Ridge statistics: median dihedral angle of the ground-truth ridge edges, the fraction of
// them above 75 degrees, and the largest angle anywhere.
struct RidgeStats {
  double median_deg, above75, max_deg;
};

RidgeStats ridge_stats(const Shape& s, const Topology& t, const Positions& V) {
  const auto phi = dihedral_angles(t, V);
  std::vector<double> ridge;
  for (int e = 0; e < t.num_edges; ++e) {
    std::array<int, 2> key{std::min(t.edge_vertices[e][0], t.edge_vertices[e][1]),
                           std::max(t.edge_vertices[e][0], t.edge_vertices[e][1])};
    if (std::find(s.ridge_edges.begin(), s.ridge_edges.end(), key) != s.ridge_edges.end()) ridge.push_back(phi[e]);
  }
  std::sort(ridge.begin(), ridge.end());
  const double above = std::count_if(ridge.begin(), ridge.end(), [](double p) { return p > 75 * kDeg; });
  return {ridge[ridge.size() / 2] / kDeg, above / ridge.size(), *std::max_element(phi.begin(), phi.end()) / kDeg};
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const Shape cube = make_cube(10);
  Mesh noisy = cube.mesh;
  noisy.V = add_gaussian_noise(cube.mesh, 0.3, seed);
  const Topology topo = build_topology(noisy.F, noisy.num_vertices());
  const double l = mean_edge_length(topo, noisy.V);

  auto prior = [](Prior p) { return [p](SmoothOptions& o) { o.prior.prior = p; }; };
  const std::vector<Row> rows = {
      {"typical (Fig 7.2)", [](SmoothOptions&) {}},
      {"typical, 200 sweeps", [](SmoothOptions& o) { o.iterations = 200; }},
      {"k=0.99, 500 sweeps (7.3)", [](SmoothOptions& o) { o.k = 0.99, o.iterations = 500; }},
      {"k=0.8 (7.4)", [](SmoothOptions& o) { o.k = 0.8; }},
      {"T=0 (7.5)", [](SmoothOptions& o) { o.t0 = 0.0; }},
      {"T0=50 (7.6)", [](SmoothOptions& o) { o.t0 = 50.0; }},
      {"step 1.0 (7.7)", [](SmoothOptions& o) { o.sigma_n = 1, o.sigma_t = 0.5; }},
      {"step 1.0, T=0 (7.8)", [](SmoothOptions& o) { o.sigma_n = 1, o.sigma_t = 0.5, o.t0 = 0.0; }},
      {"step 0.01 (7.9)", [](SmoothOptions& o) { o.sigma_n = 0.01, o.sigma_t = 0.005; }},
      {"alpha=20 (7.10)", [](SmoothOptions& o) { o.alpha = 20; }},
      {"alpha=0 (7.11)", [](SmoothOptions& o) { o.alpha = 0; }},
      {"synchronous sweep", [](SmoothOptions& o) { o.sweep = SweepOrder::Synchronous; }},
      {"isotropic proposal", [](SmoothOptions& o) { o.proposal = Proposal::Isotropic; }},
      {"face proposal (Fig 6.8)", [](SmoothOptions& o) { o.proposal = Proposal::Face; }},
      {"face proposal, T=0", [](SmoothOptions& o) { o.proposal = Proposal::Face, o.t0 = 0.0; }},
      {"prior curvature, 300 (7.15)", [](SmoothOptions& o) { o.iterations = 300; }},
      {"prior angle, 300", [](SmoothOptions& o) { o.prior.prior = Prior::Angle, o.iterations = 300; }},
      {"prior quadratic, 300", [](SmoothOptions& o) { o.prior.prior = Prior::Quadratic, o.iterations = 300; }},
      {"prior sqrt, 300", [](SmoothOptions& o) { o.prior.prior = Prior::Sqrt, o.iterations = 300; }},
      {"prior thresholded, 300", [](SmoothOptions& o) { o.prior.prior = Prior::Thresholded, o.iterations = 300; }},
      {"prior curvature T=0, 200", [](SmoothOptions& o) { o.t0 = 0.0, o.iterations = 200; }},
      {"prior angle T=0, 200", [prior](SmoothOptions& o) { prior(Prior::Angle)(o), o.t0 = 0.0, o.iterations = 200; }},
      {"prior quadratic T=0, 200", [prior](SmoothOptions& o) { prior(Prior::Quadratic)(o), o.t0 = 0.0, o.iterations = 200; }},
      {"prior sqrt T=0, 200", [prior](SmoothOptions& o) { prior(Prior::Sqrt)(o), o.t0 = 0.0, o.iterations = 200; }},
      {"prior thresh. T=0, 200", [prior](SmoothOptions& o) { prior(Prior::Thresholded)(o), o.t0 = 0.0, o.iterations = 200; }},
  };

  std::printf("noisy cube: 602 vertices, sigma 0.3 l, seed %llu; energies on the l = 1 scale, alpha 0.5 unless "
              "changed; distances in l\n\n",
              static_cast<unsigned long long>(seed));
  std::printf("%-28s %8s %8s %8s %6s %6s %7s %7s %7s %7s %6s %7s %7s\n", "run", "U_L", "U_V", "U", "T0", "acc",
              "H", "mean", "nerr", "ridge", ">75", "maxphi", "sec");
  auto print = [&](const char* name, const Positions& V, const EnergyTerms& e, double t0, int acc, double sec) {
    const Comparison c = compare_meshes(cube.mesh, Mesh{V, noisy.F});
    const RidgeStats r = ridge_stats(cube, topo, V);
    std::printf("%-28s %8.2f %8.2f %8.2f %6.2f %6d %7.4f %7.4f %7.2f %7.1f %6.2f %7.1f %7.3f\n", name, e.likelihood,
                e.smoothness, e.total(), t0, acc, c.symmetric.hausdorff / c.reference_mean_edge,
                c.symmetric.mean / c.reference_mean_edge, c.normal_error_deg.value_or(-1), r.median_deg, r.above75,
                r.max_deg, sec);
  };
  const Positions V0 = noisy.V / l;
  const PriorParams curvature{};
  print("clean cube", cube.mesh.V, vertex_energy(topo, noisy.F, V0, cube.mesh.V / l, curvature, 0.5, {}), 0, 0, 0);
  print("noisy cube", noisy.V, vertex_energy(topo, noisy.F, V0, V0, curvature, 0.5, {}), 0, 0, 0);
  for (const Row& row : rows) {
    SmoothOptions o;
    o.seed = seed;
    o.stop_fraction = 0;  // run the figure's number of sweeps
    row.set(o);
    const auto start = std::chrono::steady_clock::now();
    const SmoothResult r = smooth(noisy, topo, o);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print(row.name.c_str(), r.V, r.trace.back().energy, r.t0, r.trace.back().accepted, sec);
  }
  return 0;
}
