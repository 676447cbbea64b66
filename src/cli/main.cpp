// mrfmesh: feature-preserving mesh smoothing and ridge detection with Markov Random Fields.
// Exit codes: 0 success, 1 bad input or failed output, 2 usage error.
#include <signal.h>
#include <unistd.h>

#include <iostream>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "mrfmesh/errors.h"
#include "util/heap.h"

namespace {

// SIGINT / SIGTERM (issue 7): outputs are written only once a computation is done, through a
// temporary file renamed at the end, so stopping here leaves no partial output; a write in
// progress has its temporary file removed. Exit status 128 + signal (130, 143).
extern "C" void on_stop_signal(int sig) {
  mrfmesh::io::remove_pending_temporary_file();
  static const char int_msg[] = "\nerror: interrupted (SIGINT): stopped before writing any unfinished output\n";
  static const char term_msg[] = "\nerror: terminated (SIGTERM): stopped before writing any unfinished output\n";
  if (sig == SIGINT) {
    (void)!::write(2, int_msg, sizeof int_msg - 1);
  } else {
    (void)!::write(2, term_msg, sizeof term_msg - 1);
  }
  ::_exit(128 + sig);
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    // A signal ignored by the parent (nohup, background job of a non-interactive shell) stays ignored.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(sig, &action, nullptr);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mrfmesh;
  install_stop_handlers();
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
