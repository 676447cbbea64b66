#pragma once
// One function per subcommand; each adds itself to the root app with its callback.

#include "cli/common.h"

namespace mrfmesh::cli {

void add_generate(CLI::App& root, Globals& g);
void add_noise(CLI::App& root, Globals& g);
void add_compare(CLI::App& root, Globals& g);
void add_convert(CLI::App& root, Globals& g);
void add_demo(CLI::App& root, Globals& g);
void add_smooth(CLI::App& root, Globals& g);
void add_ridges(CLI::App& root, Globals& g);
void add_view(CLI::App& root, Globals& g);

}  // namespace mrfmesh::cli
