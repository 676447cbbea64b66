// mrfmesh demo: the main job on an embedded default, needing no input file.
// Generates the thesis's 10x10x10 cube (Fig. 7.1), corrupts it with Gaussian noise of
// 0.3 mean edge lengths, smooths it with the default method, writes all three, and prints
// the distances of the noisy and the smoothed cube to the clean one.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/report.h"
#include "cli/view_page.h"
#include "io/atomic_file.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::cli {

void add_demo(CLI::App& root, Globals& g) {
  struct Opts {
    std::string dir = "mrfmesh-demo";
    double sigma = 0.3;
    std::uint64_t seed = 1;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("demo", "Run the thesis's cube experiment on built-in data (no input needed)");
  cmd->add_option("-o,--output", o->dir, "Directory for the demo's files")->capture_default_str();
  cmd->add_option("--sigma", o->sigma, "Noise in mean edge lengths")->check(finite_at_least(0))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  add_quiet_flag(*cmd, g);
  cmd->callback([o, &g] {
    std::error_code ec;
    std::filesystem::create_directories(o->dir, ec);
    if (ec) throw InputError(o->dir + ": cannot create directory: " + ec.message());
    const Shape cube = make_cube(10);
    Mesh noisy = cube.mesh;
    noisy.V = add_gaussian_noise(cube.mesh, o->sigma, o->seed);
    const auto path = [&](const char* name) { return (std::filesystem::path(o->dir) / name).string(); };
    save_mesh(path("cube.off"), cube.mesh, "");
    write_edge_labels(path("cube_ridges.csv"), ridge_truth(cube));
    save_mesh(path("cube_noisy.off"), noisy, "");
    Mesh smoothed = noisy;
    const Topology topo = build_topology(noisy.F, noisy.num_vertices());
    const DenoiseResult r = denoise(noisy, topo);  // the default of `smooth`
    smoothed.V = r.V;
    save_mesh(path("cube_smoothed.off"), smoothed, "");
    info(g, fmt::format("wrote {}, {}, {} and {}", path("cube.off"), path("cube_ridges.csv"), path("cube_noisy.off"),
                        path("cube_smoothed.off")));
    // The page of `mrfmesh view`: noisy and smoothed side by side, the default's ridges drawn.
    ViewPage page;
    page.meshes = {{path("cube_noisy.off"), noisy}, {path("cube_smoothed.off"), smoothed}};
    const EdgeLabels labels = to_edge_labels(topo, r.labels);
    for (size_t e = 0; e < labels.edges.size(); ++e)
      if (labels.labels[e] < 0.5) page.ridges.push_back({labels.edges[e][0], labels.edges[e][1]});
    page.ridges_source = "the default's ridge labels";
    page.comparison = compare_meshes(noisy, smoothed);
    try {
      const std::string html = view_html(page);
      io::write_file_atomically(path("view.html"), [&](std::ostream& os) { os << html; });
      info(g, fmt::format("wrote {}: open it in a browser", path("view.html")));
    } catch (const InputError& e) {
      info(g, fmt::format("{} not written: {}", path("view.html"), e.what()));
    }
    std::cout << fmt::format("noisy cube (sigma = {} mean edge lengths, seed {}) against the clean cube:\n",
                             o->sigma, o->seed)
              << comparison_table(compare_meshes(cube.mesh, noisy))
              << "\nsmoothed cube (mrfmesh smooth, default method) against the clean cube:\n"
              << comparison_table(compare_meshes(cube.mesh, smoothed));
  });
}

}  // namespace mrfmesh::cli
