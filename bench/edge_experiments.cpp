// Thesis ch. 9 experiments: the edge process as a ridge detector on fixed meshes, with numbers
// where the thesis shows pictures. Tables: Fig. 9.3 (zigzag model), Figs. 9.1/9.2/9.4 (noisy
// cube, sigma = 0.1, 0.2, 0.3), Fig. 9.2 (noisy fandisk, sigma = 0.1) and sweep speed.
// Usage: edge_experiments [FANDISK.off] [noise seeds (default 5)]
// bench/README.md ("Edge process as a ridge detector") shows the output and reads it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mrfmesh/denoise.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/ridge_metrics.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;

namespace {

struct Setting {
  std::string name;
  EdgeOptions o;
};

// An edge-process setting: method name, phi_0, theta_0 (empty: the method's default), beta,
// temperature, sweeps, cooling.
EdgeOptions opts(const std::string& method, double phi0, std::optional<double> theta0, double beta, double T,
                 int iterations = 10, double k = 1) {
  EdgeOptions o;
  o.formulation = parse_edge_method(method);
  o.phi0 = phi0 * kDeg;
  if (theta0) o.theta0 = *theta0 * kDeg;
  o.beta = beta;
  o.temperature = T;
  o.iterations = iterations;
  o.k = k;
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The settings compared on noisy meshes: thresholds (Fig. 9.4 top), the two support settings of
// Fig. 9.4 (bottom) with continuous and binary labels, at T = 0.05 (Fig. 11.5's T_E) and T = 0,
// Fig. 9.2's setting, Fig. 9.1's annealed Gibbs sampler, and the other formulations of ch. 8.
std::vector<Setting> noisy_settings(double th1, double th2, double th3) {
  auto thr = [](double phi0) { return opts("threshold", phi0, {}, 0, 0); };
  return {
      {"threshold " + std::to_string(int(th1)), thr(th1)},
      {"threshold " + std::to_string(int(th2)), thr(th2)},
      {"threshold " + std::to_string(int(th3)), thr(th3)},
      {"cutoff 70 (= threshold 70)", opts("cutoff", 70, {}, 0, 0)},
      {"linear 90/90/0.8 T.05 (9.4 L)", opts("linear", 90, 90, 0.8, 0.05)},
      {"linear 90/90/0.8 T0", opts("linear", 90, 90, 0.8, 0)},
      {"linear-binary 90/90/0.8 T.05", opts("linear-binary", 90, 90, 0.8, 0.05)},
      {"linear-binary 90/90/0.8 T0", opts("linear-binary", 90, 90, 0.8, 0)},
      {"linear 80/90/0.5 T.05 (9.4 R)", opts("linear", 80, 90, 0.5, 0.05)},
      {"linear 80/90/0.5 T0", opts("linear", 80, 90, 0.5, 0)},
      {"linear-binary 80/90/0.5 T.05", opts("linear-binary", 80, 90, 0.5, 0.05)},
      {"linear-binary 80/90/0.5 T0", opts("linear-binary", 80, 90, 0.5, 0)},
      {"linear 90/90/1 T.05 (9.2)", opts("linear", 90, 90, 1, 0.05)},
      {"linear 60/90/0.5 T.05 (11.5)", opts("linear", 60, 90, 0.5, 0.05)},
      {"lin-bin 120/90/1 T1 k.95 x100 (9.1)", opts("linear-binary", 120, 90, 1, 1, 100, 0.95)},
      {"support 90/90/0.8 (8.6)", opts("support", 90, 90, 0.8, 0)},
      {"quadratic 70 T0", opts("quadratic", 70, {}, 0, 0)},
      {"quadratic 70 T.05", opts("quadratic", 70, {}, 0, 0.05)},
      {"quadratic-linear 90/90/0.8 T0", opts("quadratic-linear", 90, 90, 0.8, 0)},
      {"linear-difference 70/40/0.5 T0", opts("linear-difference", 70, {}, 0.5, 0)},
      {"quadratic-difference 70/40/0.5 T0", opts("quadratic-difference", 70, {}, 0.5, 0)},
      {"lin-diff-binary 70/40/0.5 T0", opts("linear-difference-binary", 70, {}, 0.5, 0)},
  };
}

void clean_cube_table() {
  const Shape cube = make_cube(10);
  const EdgeLabels truth = ridge_truth(cube);
  std::printf("\n## Clean cube, phi_0 = 60, other parameters at their defaults (120 ridge edges)\n\n");
  std::printf("| method | detected T=0 | F1 T=0 | detected T=0.05 | F1 T=0.05 |\n|---|---|---|---|---|\n");
  for (size_t i = 0; i < edge_method_names().size() - 4; ++i) {  // canonical names only
    const std::string& m = edge_method_names()[i];
    EdgeOptions o;
    o.formulation = parse_edge_method(m);
    o.temperature = 0;
    const RidgeScore a = score_ridges(detect_ridges(cube.mesh, o).labels, truth);
    o.temperature = 0.05;
    const RidgeScore b = score_ridges(detect_ridges(cube.mesh, o).labels, truth);
    std::printf("| %s | %d | %.3f | %d | %.3f |\n", m.c_str(), a.detected, a.f1, b.detected, b.f1);
  }
}

void zigzag_table() {
  const Shape z = make_zigzag();
  const Topology topo = build_topology(z.mesh.F, z.mesh.num_vertices());
  std::printf("\n## Fig. 9.3: straight ridge 55 deg vs zigzag ridge 65 deg (12 edges each)\n\n");
  std::printf("| setting | straight | zigzag | other detected |\n|---|---|---|---|\n");
  const std::vector<Setting> settings = {
      {"threshold 60 (Fig. 9.3 left)", opts("threshold", 60, {}, 0, 0)},
      {"threshold 50", opts("threshold", 50, {}, 0, 0)},
      {"linear 50/60/1 T0 (Fig. 9.3 right)", opts("linear", 50, 60, 1, 0)},
      {"linear 50/60/1 T.05", opts("linear", 50, 60, 1, 0.05)},
      {"linear-binary 50/60/1 T0", opts("linear-binary", 50, 60, 1, 0)},
      {"linear-binary 50/60/1 T.05", opts("linear-binary", 50, 60, 1, 0.05)},
      {"support 50/60/1 (8.6)", opts("support", 50, 60, 1, 0)},
      {"quadratic-linear 50/60/1 T0", opts("quadratic-linear", 50, 60, 1, 0)},
      {"linear-difference 50/40/1 T0", opts("linear-difference", 50, {}, 1, 0)},
  };
  for (const Setting& s : settings) {
    const RidgeResult r = detect_ridges(z.mesh, topo, s.o);
    int on_line[2] = {0, 0}, other = 0;
    for (size_t i = 0; i < r.labels.edges.size(); ++i) {
      if (r.labels.labels[i] >= 0.5) continue;
      const auto it = std::find(z.ridge_edges.begin(), z.ridge_edges.end(), r.labels.edges[i]);
      if (it == z.ridge_edges.end())
        ++other;
      else
        ++on_line[z.ridge_line[it - z.ridge_edges.begin()]];
    }
    std::printf("| %s | %d/12 | %d/12 | %d |%s\n", s.name.c_str(), on_line[0], on_line[1], other,
                r.flickering ? " flickers" : "");
  }
}

// Mean precision, recall and F1 over noise seeds.
struct Mean {
  double p = 0, r = 0, f = 0, detected = 0, ms = 0;
};

void noisy_cube_table(int seeds) {
  const Shape cube = make_cube(10);
  const Topology topo = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  const EdgeLabels truth = ridge_truth(cube);
  const std::vector<Setting> settings = noisy_settings(60, 70, 80);
  const double sigmas[] = {0.1, 0.2, 0.3};
  std::vector<std::array<Mean, 3>> table(settings.size());
  for (int si = 0; si < 3; ++si)
    for (int seed = 1; seed <= seeds; ++seed) {
      Mesh noisy = cube.mesh;
      noisy.V = add_gaussian_noise(cube.mesh, sigmas[si], static_cast<std::uint64_t>(seed));
      for (size_t k = 0; k < settings.size(); ++k) {
        const RidgeScore s = score_ridges(detect_ridges(noisy, topo, settings[k].o).labels, truth);
        Mean& m = table[k][si];
        m.p += s.precision / seeds, m.r += s.recall / seeds, m.f += s.f1 / seeds, m.detected += double(s.detected) / seeds;
      }
    }
  std::printf("\n## Figs. 9.1, 9.2, 9.4: noisy 10x10x10 cube, truth = the 120 cube edges, mean of %d noise seeds\n\n",
              seeds);
  std::printf("setting = method phi_0/theta_0/beta, T = temperature, 10 sweeps unless noted\n\n");
  std::printf("| setting | s=0.1 P | R | F1 | s=0.2 P | R | F1 | s=0.3 P | R | F1 | detected (s=0.2) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t k = 0; k < settings.size(); ++k) {
    std::printf("| %s ", settings[k].name.c_str());
    for (const Mean& m : table[k]) std::printf("| %.2f | %.2f | **%.2f** ", m.p, m.r, m.f);
    std::printf("| %.0f |\n", table[k][1].detected);
  }
}

// A formulation with its free parameters: phi_0 always, beta when it has support.
struct Family {
  std::string name, method;
  double T;
  bool has_beta;
  int iterations = 20;
  double k = 1;
};

const std::vector<Family>& families() {
  static const std::vector<Family> f = {
      {"threshold (8.3)", "threshold", 0, false},
      {"support, deterministic (8.6)", "support", 0, true},
      {"linear, T=0", "linear", 0, true},
      {"linear, T=0.05", "linear", 0.05, true},
      {"linear-binary, T=0", "linear-binary", 0, true},
      {"linear-binary, T=0.05", "linear-binary", 0.05, true},
      {"linear-binary annealed T0=1 k=.95 x100 (9.1)", "linear-binary", 1, true, 100, 0.95},
      {"quadratic, T=0 (= cutoff)", "quadratic", 0, false},
      {"quadratic-linear, T=0", "quadratic-linear", 0, true},
      {"linear-difference, T=0", "linear-difference", 0, true},
      {"linear-difference-binary, T=0", "linear-difference-binary", 0, true},
      {"quadratic-difference, T=0", "quadratic-difference", 0, true},
  };
  return f;
}

// Mean score of one setting over meshes.
Mean mean_score(const std::vector<Mesh>& meshes, const Topology& topo, const EdgeLabels& truth, const EdgeOptions& o) {
  Mean m;
  for (const Mesh& mesh : meshes) {
    const RidgeScore s = score_ridges(detect_ridges(mesh, topo, o).labels, truth);
    const double w = 1.0 / static_cast<double>(meshes.size());
    m.p += s.precision * w, m.r += s.recall * w, m.f += s.f1 * w, m.detected += s.detected * w;
  }
  return m;
}

// Each family at its best phi_0 (and beta) by mean F1 on the `tune` meshes, scored on the
// held-out `test` meshes (other noise seeds), so that no family wins by fitting the noise.
void tuned_table(const std::vector<Mesh>& tune, const std::vector<Mesh>& test, const Topology& topo,
                 const EdgeLabels& truth) {
  std::printf("| formulation | phi_0 | beta | P | R | F1 (held out) |\n|---|---|---|---|---|---|\n");
  for (const Family& fam : families()) {
    double best_f = -1, best_phi = 0, best_beta = 0;
    for (double phi0 = 50; phi0 <= 150; phi0 += 10)
      for (double beta : fam.has_beta ? std::vector<double>{0.25, 0.5, 1, 2} : std::vector<double>{0}) {
        const Mean m = mean_score(tune, topo, truth, opts(fam.method, phi0, {}, beta, fam.T, fam.iterations, fam.k));
        if (m.f > best_f) best_f = m.f, best_phi = phi0, best_beta = beta;
      }
    const Mean m = mean_score(test, topo, truth, opts(fam.method, best_phi, {}, best_beta, fam.T, fam.iterations, fam.k));
    std::printf("| %s | %.0f | %s | %.2f | %.2f | **%.2f** |\n", fam.name.c_str(), best_phi,
                fam.has_beta ? std::to_string(best_beta).substr(0, 4).c_str() : "-", m.p, m.r, m.f);
  }
}

std::vector<Mesh> noisy_copies(const Mesh& clean, double sigma, int first_seed, int count) {
  std::vector<Mesh> out;
  for (int seed = first_seed; seed < first_seed + count; ++seed) {
    Mesh m = clean;
    m.V = add_gaussian_noise(clean, sigma, static_cast<std::uint64_t>(seed));
    out.push_back(std::move(m));
  }
  return out;
}

void tuned_cube_tables() {
  const Shape cube = make_cube(10);
  const Topology topo = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  const EdgeLabels truth = ridge_truth(cube);
  for (double sigma : {0.1, 0.2, 0.3}) {
    std::printf("\n## Noisy cube, sigma = %.1f: each formulation at its best phi_0/beta (tuned on noise seeds 1-3, "
                "scored on seeds 101-105; theta_0 default, 20 sweeps)\n\n",
                sigma);
    tuned_table(noisy_copies(cube.mesh, sigma, 1, 3), noisy_copies(cube.mesh, sigma, 101, 5), topo, truth);
  }
}

void fandisk_table(const std::string& path, int seeds) {
  const Mesh clean = read_mesh(path);
  const Topology topo = build_topology(clean.F, clean.num_vertices());
  constexpr double kTruthPhi0 = 30;
  const EdgeLabels truth = threshold_truth(clean, kTruthPhi0 * kDeg);
  int truth_count = 0;
  for (double x : truth.labels) truth_count += x < 0.5;
  const std::vector<Setting> settings = noisy_settings(30, 40, 60);
  std::vector<Mean> table(settings.size());
  for (int seed = 1; seed <= seeds; ++seed) {
    Mesh noisy = clean;
    noisy.V = add_gaussian_noise(clean, 0.1, static_cast<std::uint64_t>(seed));
    for (size_t k = 0; k < settings.size(); ++k) {
      const auto start = std::chrono::steady_clock::now();
      const RidgeResult r = detect_ridges(noisy, topo, settings[k].o);
      const double ms = 1000 * seconds_since(start);
      const RidgeScore s = score_ridges(r.labels, truth);
      Mean& m = table[k];
      m.p += s.precision / seeds, m.r += s.recall / seeds, m.f += s.f1 / seeds;
      m.detected += double(s.detected) / seeds, m.ms += ms / seeds;
    }
  }
  std::printf("\n## Fig. 9.2: fandisk (%d vertices, %d edges), sigma = 0.1, truth = clean edges sharper than %.0f deg "
              "(%d), mean of %d noise seeds\n\n",
              clean.num_vertices(), topo.num_edges, kTruthPhi0, truth_count, seeds);
  std::printf("| setting | P | R | F1 | detected | ms |\n|---|---|---|---|---|---|\n");
  for (size_t k = 0; k < settings.size(); ++k)
    std::printf("| %s | %.2f | %.2f | **%.2f** | %.0f | %.1f |\n", settings[k].name.c_str(), table[k].p, table[k].r,
                table[k].f, table[k].detected, table[k].ms);

  std::printf("\n## Fandisk, sigma = 0.1: each formulation at its best phi_0/beta (tuned on noise seeds 1-2, scored "
              "on seeds 101-103)\n\n");
  tuned_table(noisy_copies(clean, 0.1, 1, 2), noisy_copies(clean, 0.1, 101, 3), topo, truth);

  // Sweep speed: sweeps only (init excluded), one thread.
  Mesh noisy = clean;
  noisy.V = add_gaussian_noise(clean, 0.1, 1);
  std::printf("\n## Sweep speed on fandisk (one thread, %d edges, %zu neighbour pairs)\n\n", topo.num_edges,
              build_edge_neighbors(topo).indices.size());
  std::printf("| method | sweeps/s | edge updates/s | set_geometry (phi, theta) ms |\n|---|---|---|---|\n");
  for (const char* m : {"linear", "linear-binary", "linear-difference", "quadratic", "support"}) {
    EdgeOptions o = opts(m, 90, {}, 1, 0.05);
    EdgeProcess p(topo, o);
    p.init(noisy.V);
    constexpr int kSweeps = 200;
    auto start = std::chrono::steady_clock::now();
    for (int i = 1; i <= kSweeps; ++i) p.sweep(static_cast<std::uint64_t>(i), 0.05);
    const double per_sweep = seconds_since(start) / kSweeps;
    start = std::chrono::steady_clock::now();
    for (int i = 0; i < 20; ++i) p.set_geometry(noisy.V);
    const double geometry_ms = 1000 * seconds_since(start) / 20;
    std::printf("| %s | %.0f | %.1fM | %.2f |\n", m, 1 / per_sweep, topo.num_edges / per_sweep / 1e6, geometry_ms);
  }
}

}  // namespace

// The default detector (`mrfmesh ridges` without --method, issue 15) against the edge process
// with its defaults (Fig. 11.5) and the plain 60 deg threshold, on the noisy cube and fandisk:
// truth = the clean mesh's edges sharper than 30 deg, mean of `seeds` noise seeds.
void default_detector_table(const std::string& fandisk, int seeds) {
  std::vector<std::pair<std::string, Mesh>> models{{"cube", make_cube(10).mesh}};
  if (!fandisk.empty()) models.emplace_back("fandisk", read_mesh(fandisk));
  std::printf("\n## The default detector: truth = clean edges sharper than 30 deg, mean of %d noise seeds\n\n", seeds);
  std::printf("| model | sigma | default P | R | **F1** | edge process (linear, Fig. 11.5) F1 | threshold 60 deg F1 |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& [name, clean] : models) {
    const Topology topo = build_topology(clean.F, clean.num_vertices());
    const EdgeLabels truth = threshold_truth(clean, 30 * kDeg);
    for (double sigma : {0.1, 0.2, 0.3}) {
      Mean d, lin, thr;
      for (int seed = 1; seed <= seeds; ++seed) {
        Mesh noisy = clean;
        noisy.V = add_gaussian_noise(clean, sigma, static_cast<std::uint64_t>(100 + seed));
        const RidgeScore sd = score_ridges(to_edge_labels(topo, detect_default_ridges(noisy, topo).labels), truth);
        const RidgeScore sl = score_ridges(detect_ridges(noisy, topo, EdgeOptions{}).labels, truth);
        EdgeOptions t;
        t.formulation = parse_edge_method("threshold");
        const RidgeScore st = score_ridges(detect_ridges(noisy, topo, t).labels, truth);
        d.p += sd.precision / seeds, d.r += sd.recall / seeds, d.f += sd.f1 / seeds;
        lin.f += sl.f1 / seeds, thr.f += st.f1 / seeds;
      }
      std::printf("| %s | %.1f | %.3f | %.3f | **%.3f** | %.3f | %.3f |\n", name.c_str(), sigma, d.p, d.r, d.f, lin.f, thr.f);
    }
  }
}

int main(int argc, char** argv) {
  const std::string fandisk = argc > 1 ? argv[1] : "";
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  std::printf("# Edge process experiments (thesis ch. 9)\n");
  if (argc > 3 && std::string(argv[3]) == "--default-only") {
    default_detector_table(fandisk, seeds);
    return 0;
  }
  default_detector_table(fandisk, seeds);
  clean_cube_table();
  zigzag_table();
  noisy_cube_table(seeds);
  tuned_cube_tables();
  if (!fandisk.empty())
    fandisk_table(fandisk, seeds);
  else
    std::printf("\n(fandisk skipped: pass the path of fandisk.off as the first argument)\n");
  return 0;
}
