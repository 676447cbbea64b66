// The default denoiser on the six benchmark cases of issue 5 (cube and fandisk, sigma 0.1,
// 0.2, 0.3), for several noise seeds, against the published reference numbers; then the
// false ridges it labels on noisy spheres (642, 2562 and 10242 vertices, noise seed 5 as
// in tests/test_default_denoiser.cpp), which a default must not invent.
// Usage: default_quality FANDISK.off [seed ...]   (bench/quality.py runs the peers too)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mrfmesh/distance.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: default_quality FANDISK.off [seed ...]\n");
    return 2;
  }
  const Mesh cube = make_cube(10).mesh;
  const Mesh fandisk = read_mesh(argv[1]);
  std::vector<std::uint64_t> seeds;
  for (int i = 2; i < argc; ++i) seeds.push_back(std::strtoull(argv[i], nullptr, 10));
  if (seeds.empty()) seeds = {1, 2, 3};
  struct Case {
    const char* name;
    const Mesh* mesh;
    double sigma, target_nerr, target_mean;
  };
  const Case cases[] = {{"cube", &cube, 0.1, 0.49, 0.018},       {"cube", &cube, 0.2, 2.18, 0.048},
                        {"cube", &cube, 0.3, 12.1, 0.095},       {"fandisk", &fandisk, 0.1, 1.62, 0.025},
                        {"fandisk", &fandisk, 0.2, 3.79, 0.047}, {"fandisk", &fandisk, 0.3, 10.3, 0.072}};
  std::printf("%-8s %5s %5s | %8s %8s %6s %5s %8s | %8s %8s | %s\n", "model", "sigma", "seed", "nerr", "mean_l",
              "H_l", "flip", "ms", "ref nerr", "ref mean", "beats both");
  int wins = 0, runs = 0;
  for (const Case& c : cases)
    for (std::uint64_t seed : seeds) {
      Mesh noisy = *c.mesh;
      noisy.V = add_gaussian_noise(*c.mesh, c.sigma, seed);
      const auto start = std::chrono::steady_clock::now();
      const Topology t = build_topology(noisy.F, noisy.num_vertices());
      const Positions V = smooth_normal_mrf(noisy, t, {}).V;
      const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const Comparison r = compare_meshes(*c.mesh, Mesh{V, c.mesh->F});
      const double nerr = *r.normal_error_deg, mean = r.symmetric.mean / r.reference_mean_edge;
      const bool win = nerr < c.target_nerr && mean < c.target_mean;
      wins += win;
      ++runs;
      std::printf("%-8s %5.1f %5llu | %8.3f %8.4f %6.3f %5d %8.1f | %8.2f %8.3f | %s\n", c.name, c.sigma,
                  static_cast<unsigned long long>(seed), nerr, mean, r.symmetric.hausdorff / r.reference_mean_edge,
                  *r.flipped_faces, ms, c.target_nerr, c.target_mean, win ? "yes" : "no");
    }
  std::printf("beats both reference numbers in %d of %d runs\n", wins, runs);
  std::printf("\nridge labels (< 0.5) on the noisy sphere, noise seed 5\n%8s %6s %6s %6s\n", "vertices", "0.1", "0.2", "0.3");
  for (int levels : {3, 4, 5}) {
    const Mesh sphere = make_sphere(levels).mesh;
    std::printf("%8d", sphere.num_vertices());
    for (double sigma : {0.1, 0.2, 0.3}) {
      Mesh noisy = sphere;
      noisy.V = add_gaussian_noise(sphere, sigma, 5);
      const auto labels = smooth_normal_mrf(noisy, build_topology(noisy.F, noisy.num_vertices()), {}).labels;
      std::printf(" %6d", static_cast<int>(std::count_if(labels.begin(), labels.end(), [](double e) { return e < 0.5; })));
    }
    std::printf("\n");
  }
  return 0;
}
