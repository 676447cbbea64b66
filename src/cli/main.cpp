// mrfmesh: feature-preserving mesh smoothing and ridge detection with Markov Random Fields.
// Exit codes: 0 success, 1 bad input or failed output, 2 usage error.
#include <iostream>

#include "cli/commands.h"
#include "mrfmesh/errors.h"
#include "util/heap.h"

int main(int argc, char** argv) {
  using namespace mrfmesh;
  cli::install_stop_handlers();
  // The process is ours: freed arrays up to 16 MB stay in the heap for the next step
  // (util/heap.h; bunny00 0.2 0.65 -> 0.58 s).
  const util::KeepFreedMemory keep_freed_memory(util::HeapPolicy::SmallArrays);
  CLI::App app{"mrfmesh " MRFMESH_VERSION
               " - denoise triangle meshes while keeping their sharp features, and detect ridges,\n"
               "with the Markov Random Field model of V. Andersen (2007).\n"
               "Run 'mrfmesh COMMAND --help' for the options of a command.",
               "mrfmesh"};
  app.set_version_flag("--version", MRFMESH_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  cli::Globals g;
  cli::add_smooth(app, g);
  cli::add_ridges(app, g);
  cli::add_generate(app, g);
  cli::add_noise(app, g);
  cli::add_compare(app, g);
  cli::add_convert(app, g);
  cli::add_demo(app, g);
  cli::add_view(app, g);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and the usage line
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
