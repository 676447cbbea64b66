// mrfmesh view: one self-contained HTML page to look at one or two meshes (view_page.h).
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/view_page.h"
#include "io/atomic_file.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/errors.h"

namespace mrfmesh::cli {
namespace {

// The 'l a b' lines of a ridges OBJ (`ridges -o`, `smooth --ridges`): 1-based vertex pairs.
std::vector<std::array<int, 2>> read_ridge_lines(const std::string& path, int num_vertices) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  std::vector<std::array<int, 2>> edges;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("l ", 0) != 0) continue;
    std::istringstream fields(line.substr(2));
    long long a = 0, b = 0;
    if (!(fields >> a >> b) || a < 1 || b < 1 || a > num_vertices || b > num_vertices)
      throw InputError(fmt::format("{}: line {}: not an edge between two of the mesh's {} vertices", path, number, num_vertices));
    edges.push_back({static_cast<int>(a - 1), static_cast<int>(b - 1)});
  }
  return edges;
}

}  // namespace

void add_view(CLI::App& root, Globals& g) {
  struct Opts {
    std::string a, b, output, ridges, labels;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "view",
      "Write one self-contained HTML page (no network needed) showing mesh A, or A and B side by side with linked "
      "cameras, flat-shaded, with ridge edges as lines; drag to orbit, wheel to zoom, right-drag to pan. Shows the "
      "vertex and face counts, and the compare numbers when A and B share their faces");
  cmd->add_option("a", o->a, "Mesh A")->required()->check(existing_file());
  cmd->add_option("b", o->b, "Mesh B (e.g. the smoothed A)")->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output page (.html)")->required();
  auto* ridges = cmd->add_option("--ridges", o->ridges, "Ridges OBJ ('l' lines, as ridges -o or smooth --ridges write)")
                     ->check(existing_file());
  cmd->add_option("--labels", o->labels, "Edge labels CSV (label < 0.5 is drawn as a ridge)")
      ->check(existing_file())
      ->excludes(ridges);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, &g] {
    check_outputs({o->a, o->b, o->ridges, o->labels}, {{"-o", o->output}});
    ViewPage page;
    page.meshes.push_back({o->a, load_mesh(o->a, g)});
    if (!o->b.empty()) page.meshes.push_back({o->b, load_mesh(o->b, g)});
    const Mesh& a = page.meshes[0].mesh;
    if (!o->ridges.empty()) {
      page.ridges = read_ridge_lines(o->ridges, a.num_vertices());
      page.ridges_source = o->ridges;
    } else if (!o->labels.empty()) {
      const EdgeLabels labels = read_edge_labels(o->labels);
      for (size_t e = 0; e < labels.edges.size(); ++e) {
        const auto& [u, v] = labels.edges[e];
        if (u < 0 || v < 0 || u >= a.num_vertices() || v >= a.num_vertices())
          throw InputError(fmt::format("{}: edge ({}, {}) is not between two of {}'s {} vertices", o->labels, u, v, o->a,
                                       a.num_vertices()));
        if (labels.labels[e] < 0.5) page.ridges.push_back({u, v});
      }
      page.ridges_source = o->labels;
    }
    if (page.meshes.size() == 2) {
      const Mesh& b = page.meshes[1].mesh;
      if (b.num_vertices() == a.num_vertices() && b.F == a.F) page.comparison = compare_meshes(a, b);
    }
    const std::string html = view_html(page);
    io::write_file_atomically(o->output, [&](std::ostream& os) { os << html; });
    info(g, fmt::format("{}: {} mesh(es), {} ridge edges", o->output, page.meshes.size(), page.ridges.size()));
  });
}

}  // namespace mrfmesh::cli
