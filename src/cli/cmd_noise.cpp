// mrfmesh noise: Gaussian noise in units of the mean edge length (thesis 7.1).
#include <fmt/format.h>

#include "cli/commands.h"
#include "mrfmesh/noise.h"

namespace mrfmesh::cli {

void add_noise(CLI::App& root, Globals& g) {
  struct Opts {
    std::string input, output, direction = "iso", encoding;
    double sigma = 0;
    std::uint64_t seed = 1;
    bool in_place = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("noise", "Add Gaussian noise of sigma mean edge lengths to every vertex");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--sigma", o->sigma, "Standard deviation in mean edge lengths of the input")
      ->required()
      ->check(finite_at_least(0));
  cmd->add_option("--seed", o->seed, "Random seed; the same seed gives the same output")->capture_default_str();
  cmd->add_option("--direction", o->direction,
                  "iso: independent noise on each coordinate; normal: along the vertex normal")
      ->check(CLI::IsMember({"iso", "normal"}))
      ->capture_default_str();
  add_encoding_flags(*cmd, o->encoding);
  add_in_place_flag(*cmd, o->in_place);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, &g] {
    check_outputs({o->input}, {{"-o", o->output, o->in_place}});
    MeshWithAttributes m = load_mesh_with_attributes(o->input, g, kReaderNeed);
    m.mesh.V = add_gaussian_noise(m.mesh, o->sigma, o->seed,
                                  o->direction == "normal" ? NoiseDirection::Normal : NoiseDirection::Isotropic);
    save_mesh(o->output, m.mesh, o->encoding, m.attributes, g);
  });
}

}  // namespace mrfmesh::cli
