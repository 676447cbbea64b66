// mrfmesh generate: the thesis's synthetic models and their ground-truth ridges.
#include <fmt/format.h>

#include "cli/commands.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/shapes.h"

namespace mrfmesh::cli {

void add_generate(CLI::App& root, Globals& g) {
  struct Opts {
    std::string model, output, labels, encoding;
    int n = 10;
    double angle = 60.0;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("generate", "Write a thesis test model: cube (Fig. 7.1), ridge (Figs. 7.13/7.14), "
                                              "edgy (Fig. 11.8), zigzag (Fig. 9.3) or sphere (smooth, no ridges)");
  cmd->add_option("model", o->model, "cube, ridge, edgy, zigzag or sphere")
      ->required()
      ->check(CLI::IsMember({"cube", "ridge", "edgy", "zigzag", "sphere"}));
  cmd->add_option("-o,--output", o->output, "Output mesh (.obj .off .ply .stl)")->required();
  cmd->add_option("--n", o->n, "Cube: cells per side (10 gives the thesis's 602-vertex cube)")
      ->check(CLI::Range(1, 2000));  // 2000: 24M vertices, for the scale benchmarks (docs/limits.md)
  cmd->add_option("--angle", o->angle, "Ridge model: dihedral angle of the ridge in degrees (0 = flat)")
      ->check(finite_at_least(0))
      ->check(CLI::Range(0.0, 179.0));
  cmd->add_option("--labels", o->labels,
                  "Also write the ground truth as CSV 'v0,v1,label' for every edge (label 0 = ridge)");
  add_encoding_flags(*cmd, o->encoding);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, &g] {
    check_outputs({}, {{"-o", o->output}, {"--labels", o->labels}});
    const Shape s = make_shape(o->model, o->n, o->angle);
    save_mesh(o->output, s.mesh, o->encoding);
    if (!o->labels.empty()) write_edge_labels(o->labels, ridge_truth(s));
    info(g, fmt::format("{}: {} vertices, {} faces, {} ridge edges", o->output, s.mesh.num_vertices(),
                        s.mesh.num_faces(), s.ridge_edges.size()));
  });
}

}  // namespace mrfmesh::cli
