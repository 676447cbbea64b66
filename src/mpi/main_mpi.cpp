// mrfmesh-mpi: the default denoiser (`mrfmesh smooth`) with its blocks spread over MPI ranks
// (issue 16; docs/scale.md):
//
//   mpirun -np N mrfmesh-mpi smooth in.ply -o out.ply [--blocks B] [--scratch DIR] [--labels labels.csv]
//
// Each rank runs the blocks it holds (block::rank_of_block) and the ranks combine the
// statistics and exchange positions between rounds; the output is the bytes `mrfmesh smooth`
// writes, for every N. Rank 0 writes it, atomically, at the end: a run that fails or loses a
// rank leaves no output. Every rank still reads the whole input and holds the whole mesh's
// positions (docs/scale.md says what is missing for meshes larger than one machine).
#include <algorithm>
#include <chrono>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include <sched.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <mpi.h>

#include "block/blocked_denoise.h"
#include "cli/common.h"
#include "io/mesh_format.h"
#include "io/ply_stream.h"
#include "mpi/mpi_communicator.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/topology.h"
#include "util/heap.h"

namespace {

using namespace mrfmesh;

struct Options {
  std::string input, output, labels, scratch;
  int blocks = 0, threads = 0;
  cli::Globals g;
};

// Whether every rank got here without an error; the first failing rank's message is
// printed by rank 0, so that a bad file gives one clear line, not one per rank.
bool all_ranks_ok(mpi::MpiCommunicator& comm, const std::string& error) {
  std::string message = error;
  comm.agree(message);
  if (message.empty()) return true;
  if (comm.leader()) std::cerr << "error: " << message << '\n';
  return false;
}

// The default's options on a rank, and its blocks: one team of threads per rank, the cores
// shared among the ranks of a machine and no more than the cores mpirun bound the rank to (by
// default one per rank when there are at most two ranks: run with --bind-to none to give a
// rank several); one block per rank unless --blocks.
struct RankRun {
  DenoiseOptions denoise;
  BlockedOptions blocks;
};

RankRun rank_run(const Options& o, const mpi::MpiCommunicator& comm) {
  cpu_set_t mask;
  const int bound = sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : 1 << 20;
  const int shared = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / comm.local_size());
  RankRun run;
  run.denoise.threads = o.threads > 0 ? o.threads : std::max(1, std::min(bound, shared));
  run.blocks.blocks = o.blocks > 0 ? o.blocks : comm.size();
  run.blocks.scratch = o.scratch;
  return run;
}

// `from_file`: what a run from the file read (run_from_file), else empty.
void report_run(const Options& o, const mpi::MpiCommunicator& comm, const DenoiseResult& r, const BlockedReport& report,
                double seconds, const std::string& from_file = "") {
  if (!o.g.quiet && comm.leader())
    std::cerr << fmt::format("{}: noise {:.3g} l; {}; {} ranks, {} blocks with {}-ring halos{} in {:.3f} s\n", o.output,
                             r.noise.sigma, model_name(r.model), comm.size(), report.blocks, report.halo, from_file, seconds);
}

// A binary PLY to a binary PLY without labels runs from the file (denoise_file_in_blocks):
// each rank cuts its own blocks out of it. The exit code, or nullopt when the file cannot be
// run from (the same on every rank): then it is read into memory.
std::optional<int> run_from_file(const Options& o, mpi::MpiCommunicator& comm) {
  using io::MeshFormat;
  // Why every rank reads the whole mesh instead of its share (said once, by rank 0).
  const auto whole = [&](const std::string& why) -> std::optional<int> {
    if (comm.leader() && !o.g.quiet)
      std::cerr << "note: " << why << ": every rank reads the whole mesh (a binary PLY of x y z written as binary PLY, "
                << "without --labels, is read by each rank in its share; `mrfmesh convert` makes one)\n";
    return std::nullopt;
  };
  if (!o.labels.empty()) return whole("--labels needs every edge");
  if (io::mesh_format_of(o.input) != MeshFormat::Ply) return whole(o.input + " is not a PLY");
  if (io::mesh_format_of(o.output) != MeshFormat::Ply) return whole(o.output + " is not a PLY");
  std::string error, why;
  std::optional<io::PlyLayout> layout;
  try {
    cli::check_outputs({o.input}, {{"-o", o.output}});
    layout = io::streamable_ply(o.input, &why);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!all_ranks_ok(comm, error)) return 1;
  if (!layout) return whole(o.input + " cannot be read by offsets (" + why + ")");
  const auto start = std::chrono::steady_clock::now();
  const RankRun run = rank_run(o, comm);
  BlockedReport report;
  DenoiseResult r;
  try {
    r = block::denoise_file_in_blocks(*layout, o.output, run.denoise, run.blocks, &report, comm);
  } catch (const NotRunnableFromFile& e) {
    if (comm.leader() && !o.g.quiet) std::cerr << "note: " << e.what() << "; reading the mesh into memory instead\n";
    return std::nullopt;
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!all_ranks_ok(comm, error)) return 1;
  // The most any rank read of the input (each reads its share, rank_share.h), and of its cuts
  // the most that read the whole file.
  std::vector<double> most{static_cast<double>(report.input_bytes_read), static_cast<double>(report.file_cuts)};
  comm.max(most);
  const double file_bytes = static_cast<double>(layout->face_offset) + static_cast<double>(layout->num_faces) * layout->face_stride();
  report_run(o, comm, r, report, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
             fmt::format(", cut from the file (at most {:.1f} MB read by a rank, {:.2f} times its share of the file; {} cuts of a "
                         "rank read all of it)",
                         most[0] / 1e6, most[0] / (file_bytes / comm.size()), static_cast<int>(most[1])));
  return 0;
}

int run(const Options& o, mpi::MpiCommunicator& comm) {
  if (const std::optional<int> rc = run_from_file(o, comm)) return *rc;
  MeshWithAttributes input;
  std::string error;
  try {
    cli::check_outputs({o.input}, {{"-o", o.output}, {"--labels", o.labels}});
    input = cli::load_mesh_with_attributes(o.input, comm.leader() ? o.g : cli::Globals{true}, kBlockedReaderNeed);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!all_ranks_ok(comm, error)) return 1;

  const auto start = std::chrono::steady_clock::now();
  const RankRun run = rank_run(o, comm);
  BlockedReport report;
  DenoiseResult r;
  try {
    r = block::denoise_in_blocks(input.mesh, run.denoise, run.blocks, &report, comm);
  } catch (const std::exception& e) {
    error = e.what();  // the same on every rank: the mesh and options are
  }
  if (!all_ranks_ok(comm, error)) return 1;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!comm.leader()) return 0;
  try {
    const Mesh out{r.V, input.mesh.F};
    cli::save_mesh(o.output, out, "", input.attributes, o.g);
    if (!o.labels.empty()) write_edge_labels(o.labels, EdgeLabels{unique_edges(input.mesh.F), r.labels});
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  report_run(o, comm, r, report, seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const mrfmesh::util::KeepFreedMemory keep_freed_memory(mrfmesh::util::HeapPolicy::SmallArrays);  // as mrfmesh's main
  MPI_Init(&argc, &argv);
  // mpirun stops the other ranks with SIGTERM when one dies: rank 0 then removes the output's
  // temporary file, which the ranks may be writing in parts (block/write_parts.h).
  mrfmesh::cli::install_stop_handlers();
  int rc = 0;
  {
    mpi::MpiCommunicator comm;
    CLI::App app{"mrfmesh-mpi - the default of `mrfmesh smooth` on MPI ranks: run with mpirun -np N", "mrfmesh-mpi"};
    app.require_subcommand(1);
    Options o;
    auto* smooth = app.add_subcommand("smooth", "Denoise a mesh with the default (auto) model, its blocks spread over the "
                                                "ranks; the same output as `mrfmesh smooth` for any number of ranks");
    smooth->add_option("input", o.input, "Input mesh")->required()->check(CLI::ExistingFile);
    smooth->add_option("-o,--output", o.output, "Output mesh (written by rank 0)")->required();
    smooth->add_option("--blocks", o.blocks, "Blocks over all ranks (default: one per rank; ranks may hold none)")
        ->check(CLI::Range(1, 1 << 20));
    smooth->add_option("--labels", o.labels, "Write the final edge labels as CSV 'v0,v1,label' (0 = ridge)");
    smooth->add_option("--scratch", o.scratch,
                       "Directory for the blocks of a rank waiting on disk between the steps of a round (each rank "
                       "makes its own directory in it; default: every rank keeps its blocks in memory)");
    smooth->add_option("--threads", o.threads, "Threads per rank (default: the machine's cores / its ranks)")
        ->check(CLI::Range(1, 1024));
    cli::add_quiet_flag(*smooth, o.g);
    try {
      app.parse(argc, argv);
      rc = run(o, comm);
    } catch (const CLI::ParseError& e) {
      rc = comm.leader() ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
      if (rc != 0) rc = 2;
    } catch (const std::exception& e) {
      // Unexpected on one rank only: the others would wait for it forever.
      std::cerr << "error: rank " << comm.rank() << ": " << e.what() << '\n';
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  MPI_Finalize();
  return rc;
}
