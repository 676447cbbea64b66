// mrfmesh compare: vertex-to-surface distances of thesis App. B and the normal error.
#include <iostream>

#include "cli/commands.h"
#include "cli/report.h"

namespace mrfmesh::cli {

void add_compare(CLI::App& root, Globals& g) {
  struct Opts {
    std::string reference, result;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "compare",
      "Distances between a result and a reference mesh (thesis App. B): vertex-to-surface Hausdorff, mean and "
      "RMS in each direction and symmetric (max of the two), absolute and in mean edge lengths of the "
      "reference; with the same connectivity also the mean face-normal error in degrees");
  cmd->add_option("reference", o->reference, "Reference (e.g. noise-free) mesh")->required()->check(existing_file());
  cmd->add_option("result", o->result, "Mesh to evaluate")->required()->check(existing_file());
  cmd->add_flag("--json", o->json, "Print JSON (keys hausdorff, mean, rms, hausdorff_l, mean_l, rms_l, "
                                   "normal_error_deg, and both directions)");
  add_quiet_flag(*cmd, g);
  cmd->callback([o, &g] {
    const Mesh ref = load_mesh(o->reference, g);
    const Mesh res = load_mesh(o->result, g);
    const Comparison c = compare_meshes(ref, res);
    if (o->json)
      std::cout << comparison_json(c).dump(2) << '\n';
    else
      std::cout << comparison_table(c);
  });
}

}  // namespace mrfmesh::cli
