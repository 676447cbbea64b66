// mrfmesh convert: read, validate and repair a mesh, and write it in another format.
#include "cli/commands.h"

namespace mrfmesh::cli {

void add_convert(CLI::App& root, Globals& g) {
  struct Opts {
    std::string input, output, encoding;
    bool in_place = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("convert", "Validate (and repair) a mesh and write it in the format of OUT's extension");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  add_encoding_flags(*cmd, o->encoding);
  add_in_place_flag(*cmd, o->in_place);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, &g] {
    check_outputs({o->input}, {{"-o", o->output, o->in_place}});
    const MeshWithAttributes m = load_mesh_with_attributes(o->input, g, kReaderNeed);
    save_mesh(o->output, m.mesh, o->encoding, m.attributes, g);
  });
}

}  // namespace mrfmesh::cli
