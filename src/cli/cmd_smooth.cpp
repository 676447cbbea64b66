// mrfmesh smooth: feature-preserving denoising. Methods:
//   auto (default)          measured noise; the normal field below where it explains the data
//                           within the noise, else the SURE low-pass (denoise.h)
//   low-pass                Taubin's filter, filter and iterations chosen by SURE (low_pass.h)
//   normal-field            the coupled MRF on face normals with an edge process, then a
//                           vertex fit (normal_mrf.h): the best results, in milliseconds
//   metropolis              the thesis's vertex process (ch. 6-7): Metropolis sampling with
//                           simulated annealing of one of the five smoothness priors; with
//                           --edges METHOD the coupled model of ch. 10 (vertex process with the
//                           piecewise smoothness prior, alternated with the edge process of ch. 8)
// --preset thesis-11.N sets the parameters of the thesis's Fig. 11.N (mrfmesh/presets.h).
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "block/blocks.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "io/memory_limit.h"
#include "io/mesh_format.h"
#include "io/ply_stream.h"
#include "mrfmesh/blocked.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/coupled.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/presets.h"
#include "mrfmesh/request.h"
#include "mrfmesh/request_options.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/trace.h"

namespace mrfmesh::cli {
namespace {

struct Opts {
  std::string input, output, trace, labels, ridges, encoding, preset, method, memory, scratch;
  int blocks = 0;
  bool in_place = false;
  // The library's options (request_options.h) as typed, by their names there.
  std::map<std::string, std::string> text;
  std::map<std::string, std::vector<std::string>> lists;
  std::map<std::string, bool> flags;
};

// How the command line spells the request's names in messages.
const RequestSyntax& cli_syntax() {
  static const RequestSyntax s{[](const SmoothOption& o) { return o.flag; },
                               [](const std::string& method) { return "--method " + method; }, "give --edges METHOD"};
  return s;
}

// The help line's prefix: the method an option belongs to.
std::string group_prefix(OptionGroup group) {
  switch (group) {
    case OptionGroup::Common: return "";
    case OptionGroup::NormalField: return "auto, normal-field: ";
    case OptionGroup::Metropolis: return "metropolis: ";
    case OptionGroup::Edges: return "--edges: ";
  }
  return "";
}

template <class T>
T parse_integer(const SmoothOption& o, const std::string& s) {
  T x{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw UsageError(fmt::format("{}: '{}' is not an integer{}", o.flag, s, std::is_unsigned_v<T> ? " in [0, 2^64)" : ""));
  return x;
}

// A typed value as the command line reads it; the library checks its domain.
OptionValue parse_value(const SmoothOption& o, const std::string& s) {
  switch (o.kind) {
    case OptionKind::Integer: return parse_integer<long long>(o, s);
    case OptionKind::Seed: return parse_integer<std::uint64_t>(o, s);
    case OptionKind::Number:
    case OptionKind::OptionalNumber: {
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size()) throw UsageError(fmt::format("{}: '{}' is not a number", o.flag, s));
      return x;
    }
    default: return s;
  }
}

// "2G", "500M", "64K" or a plain count of bytes (K, M, G, T: powers of 1024).
std::uint64_t parse_bytes(const std::string& s) {
  std::uint64_t x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  const std::string unit(r.ptr, s.data() + s.size());
  static const std::map<std::string, int> shifts{{"", 0}, {"K", 10}, {"M", 20}, {"G", 30}, {"T", 40}};
  const auto it = shifts.find(unit);
  if (r.ec != std::errc() || r.ptr == s.data() || it == shifts.end() || x == 0 || x > (std::uint64_t{1} << (63 - it->second)))
    throw UsageError(fmt::format("--memory: '{}' is not a size in bytes such as 2G, 500M or 1000000", s));
  return x << it->second;
}


// One command-line option per row of the library's table.
void add_request_options(CLI::App& cmd, Opts& o) {
  const SmoothRequest defaults;
  for (const SmoothOption& row : smooth_options()) {
    const std::string domain = option_domain_text(row);
    const std::string help = group_prefix(row.group) + row.help + (domain.empty() ? "" : " (" + domain + ")");
    if (row.kind == OptionKind::Flag) {
      cmd.add_flag(row.flag, o.flags[row.name], help);
      continue;
    }
    CLI::Option* opt = row.kind == OptionKind::VertexList
                           ? cmd.add_option(row.flag, o.lists[row.name], help)->delimiter(',')
                           : cmd.add_option(row.flag, o.text[row.name], help);
    if (!row.choices.empty()) opt->type_name("{" + fmt::format("{}", fmt::join(row.choices, ",")) + "}");
    else if (row.kind == OptionKind::Integer || row.kind == OptionKind::Seed) opt->type_name("INT");
    else if (row.kind == OptionKind::VertexList) opt->type_name("INT,...");
    else opt->type_name("NUMBER");
    const std::string def = option_value_text(row.get(defaults));
    if (def != "none") opt->default_str(def);
  }
}

// The options the user gave, as the library's request reads them.
// The blocks of a run that keeps `whole` bytes beside them and needs `least` in all (at least
// a block of a thousand vertices, kBlockBytesPerVertex each): refused below a --memory budget,
// with `needs` saying why. On disk with --scratch or --memory, or when the mesh is too large;
// --blocks alone keeps them in memory.
// --blocks N alone keeps all N blocks in memory, each with its halo: a request whose blocks
// would not fit is refused instead of running out of memory (many blocks on a small mesh:
// every block's halo is the whole mesh). Each holds block::held_vertices, kBlockBytesPerVertex
// each.
BlockedOptions blocked_options(const Opts& o, std::uint64_t budget, std::uint64_t available, std::uint64_t whole,
                               std::uint64_t least, const std::string& needs, std::uint64_t vertices) {
  if (budget > 0 && budget < least)
    throw UsageError(fmt::format("--memory {}: {}; give at least {:.0f} MB", o.memory, needs, least / 1e6 + 1));
  BlockedOptions b;
  b.blocks = o.blocks;
  b.memory = available > least ? available - whole : 1000 * kBlockBytesPerVertex;
  if (!o.scratch.empty() || budget > 0 || o.blocks == 0)
    b.scratch = o.scratch.empty() ? std::filesystem::temp_directory_path().string() : o.scratch;
  if (b.scratch.empty() && o.blocks > 0) {
    const double own = static_cast<double>(vertices) / o.blocks;
    const double held = o.blocks *
                        block::held_vertices(own, block::halo_rings(NormalMrfOptions{}), static_cast<double>(vertices)) *
                        kBlockBytesPerVertex;
    if (whole + held > static_cast<double>(available))
      throw UsageError(fmt::format("--blocks {}: the blocks, all in memory with their halos, would need about {:.0f} MB "
                                   "of the {:.0f} MB available; give fewer blocks, or --scratch DIR to keep them on disk",
                                   o.blocks, (whole + held) / 1e6, available / 1e6));
  }
  return b;
}

// What a run in blocks did, for the command's last line.
std::string blocks_summary(const BlockedReport& r, int num_vertices) {
  return fmt::format("{} blocks with {}-ring halos ({:.2f} vertices per vertex, largest {}){}, {:.1f} MB written and "
                     "{:.1f} MB read{}",
                     r.blocks, r.halo, static_cast<double>(r.part_vertices) / std::max(1, num_vertices), r.largest_part,
                     r.from_file ? fmt::format(", cut from the file in {} passes over its faces ({:.1f} MB read from it)", r.face_passes,
                                                           static_cast<double>(r.input_bytes_read) / 1e6)
                                 : "",
                     r.bytes_written / 1e6, r.bytes_read / 1e6, r.low_pass_batches > 0 ? fmt::format("; low-pass in {} batches", r.low_pass_batches) : "");
}

std::vector<GivenOption> given_options(const CLI::App& cmd, const Opts& o) {
  std::vector<GivenOption> given;
  for (const SmoothOption& row : smooth_options()) {
    if (cmd.get_option(row.flag)->count() == 0) continue;
    if (row.kind == OptionKind::Flag) {
      given.push_back({row.name, !row.flag_negates});
    } else if (row.kind == OptionKind::VertexList) {
      std::vector<int> v;
      for (const std::string& s : o.lists.at(row.name)) v.push_back(static_cast<int>(parse_integer<long long>(row, s)));
      given.push_back({row.name, v});
    } else {
      given.push_back({row.name, parse_value(row, o.text.at(row.name))});
    }
  }
  return given;
}

}  // namespace

void add_smooth(CLI::App& root, Globals& g) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "smooth",
      "Denoise a mesh while keeping its sharp features. Default (auto, no parameters needed): the noise is "
      "measured, outliers (impulsive noise) are moved back onto their neighbours' surface, then the coupled MRF on face normals with an edge process is used where it explains the data within "
      "the noise, else a Taubin low-pass whose filter and iterations minimise SURE (docs/defaults.md). --method metropolis runs the thesis's vertex process (ch. 6) with the "
      "typical parameters of 7.1 as defaults; lengths are in mean edge lengths of the input, alpha is for the "
      "mesh scaled to mean edge length 1. Only the default scales beyond memory (--memory, --blocks; "
      "mpirun -np N mrfmesh-mpi smooth across machines; docs/scale.md): both its models (the normal field and the "
      "low-pass) run in blocks; the other methods in core");
  cmd->add_option("input", o->input, "Input mesh")->required()->check(existing_file());
  cmd->add_option("-o,--output", o->output, "Output mesh")->required();
  cmd->add_option("--method", o->method,
                  "auto (default: normal-field or low-pass, chosen by the discrepancy), normal-field, low-pass or "
                  "metropolis")
      ->type_name("{" + fmt::format("{}", fmt::join(smooth_method_names(), ",")) + "}")
      ->default_str("auto");
  add_request_options(*cmd, *o);
  cmd->add_option("--trace", o->trace, "metropolis: per-sweep energies and accepted moves as CSV "
                                       "(with --edges: also edge energies, changed labels, T_V, T_E)");
  cmd->add_option("--preset", o->preset,
                  "Parameters of a thesis figure (implies --method metropolis; explicit options override): "
                  "thesis-11.5 (cube), 11.6, 11.7 (fandisk), 11.8 (edgy, phi_0 85), 11.9 (thresholded prior, no "
                  "edge process, phi0 65)")
      ->check(CLI::IsMember(smooth_preset_names()));
  cmd->add_option("--labels", o->labels, "auto, normal-field or --edges: write the final edge labels as CSV 'v0,v1,label' (auto: all 1 when the low-pass was chosen) "
                                         "(0 = ridge)");
  cmd->add_option("--ridges", o->ridges, "auto, normal-field or --edges: write the smoothed mesh's detected ridges as OBJ "
                                         "'l' lines");
  cmd->add_option("--memory", o->memory,
                  "auto: the memory the run may use, e.g. 2G (K, M, G: powers of 1024). A mesh that needs more is "
                  "smoothed in blocks with halos, one at a time, the others waiting on disk in --scratch: the same "
                  "result bit for bit (docs/scale.md). Without it, a mesh too large for the memory available is "
                  "smoothed in blocks as well. A binary PLY written to a binary PLY runs from the file: read and "
                  "written by offsets, never loaded whole")
      ->type_name("SIZE");
  cmd->add_option("--blocks", o->blocks, "auto: smooth in this many blocks (default: as few as --memory allows)")
      ->type_name("INT")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--scratch", o->scratch, "auto in blocks: directory for the blocks waiting on disk (default: $TMPDIR "
                                           "or /tmp with --memory; in memory with --blocks alone)")
      ->type_name("DIR");
  add_encoding_flags(*cmd, o->encoding);
  add_in_place_flag(*cmd, o->in_place);
  add_quiet_flag(*cmd, g);
  cmd->callback([o, cmd, &g] {
    check_outputs({o->input}, {{"-o", o->output, o->in_place}, {"--labels", o->labels}, {"--ridges", o->ridges},
                               {"--trace", o->trace}});
    SmoothRequest q = make_smooth_request(o->method, o->preset, given_options(*cmd, *o), cli_syntax());
    if (!o->trace.empty() && q.method != "metropolis")
      throw UsageError(fmt::format("--trace applies to --method metropolis, not to --method {}", q.method));
    if ((!o->labels.empty() || !o->ridges.empty()) && !has_edge_process(q))
      throw UsageError(q.method == "low-pass"
                           ? "--labels and --ridges need an edge process: the low-pass has none (use --method auto)"
                           : "--labels and --ridges need an edge process: give --edges METHOD or use --method auto or normal-field");
    Progress progress(g.quiet || q.method != "metropolis", q.vertex.iterations);
    if (q.method == "metropolis") q.vertex.on_sweep = [&progress](const SweepRecord& r) { progress(r); };

    const bool by_request = cmd->get_option("--memory")->count() > 0 || o->blocks > 0;
    if ((by_request || !o->scratch.empty()) && q.method != "auto")
      throw UsageError(fmt::format("--memory, --blocks and --scratch apply to --method auto, not --method {}", q.method));
    if (!o->scratch.empty() && !by_request) throw UsageError("--scratch needs --memory or --blocks");
    const std::uint64_t budget =
        o->memory.empty() && cmd->get_option("--memory")->count() == 0 ? 0 : parse_bytes(o->memory);
    const std::uint64_t available = budget > 0 ? budget : io::available_memory_bytes();
    // A binary PLY the default must smooth in blocks is run from the file: the whole mesh is
    // never loaded (docs/scale.md). Only for what that run writes: a binary PLY, no labels.
    if (q.method == "auto" && o->labels.empty() && o->ridges.empty() && !q.pin_boundary && o->encoding != "ascii" &&
        io::mesh_format_of(o->input) == io::MeshFormat::Ply && io::mesh_format_of(o->output) == io::MeshFormat::Ply) {
      if (const std::optional<io::PlyLayout> layout = io::streamable_ply(o->input)) {
        const auto n = static_cast<std::uint64_t>(layout->num_vertices);
        if (o->blocks > 0 || n * kInCoreBytesPerVertex > available) {
          const std::uint64_t whole = n * kFileBlockedBytesPerVertex;
          const std::uint64_t least = whole + 1000 * kBlockBytesPerVertex;
          const BlockedOptions b = blocked_options(
              *o, budget, available, whole, least,
              fmt::format("a run in blocks from {} ({} vertices) needs about {:.0f} MB beside its blocks", o->input, n,
                          whole / 1e6),
              n);
          const auto start_time = std::chrono::steady_clock::now();
          BlockedReport report;
          try {
            SmoothOutcome r = run_smooth_file_in_blocks(o->input, o->output, q, b, &report);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
            info(g, fmt::format("{}: {}; {} in {:.3f} s", o->output, r.summary, blocks_summary(report, layout->num_vertices),
                                seconds));
            return;
          } catch (const NotRunnableFromFile& e) {
            info(g, fmt::format("note: {}; reading the mesh into memory instead", e.what()));
          }
        }
      }
    }
    MeshWithAttributes input = load_mesh_with_attributes(o->input, g, q.method == "auto" ? kBlockedReaderNeed : MemoryNeed{});
    Mesh& mesh = input.mesh;  // lent to the run (run_smooth_consuming), back as it was read
    // In blocks when asked for, or when the mesh would not fit in core (docs/scale.md).
    const std::uint64_t in_core = static_cast<std::uint64_t>(mesh.num_vertices()) * kInCoreBytesPerVertex;
    const bool blocked = q.method == "auto" && (o->blocks > 0 || in_core > available);
    const auto start = std::chrono::steady_clock::now();
    SmoothOutcome r;
    BlockedReport blocks_report;
    if (blocked) {
      // The arrays over the whole mesh stay in memory beside the blocks (kBlockedBytesPerVertex:
      // V, F, adjacency, positions, labels).
      const std::uint64_t whole = static_cast<std::uint64_t>(mesh.num_vertices()) * kBlockedBytesPerVertex;
      const BlockedOptions b = blocked_options(
          *o, budget, available, whole, whole + 1000 * kBlockBytesPerVertex,
          fmt::format("a run in blocks keeps about {:.0f} MB of arrays over the whole mesh ({} vertices) beside its blocks",
                      whole / 1e6, mesh.num_vertices()),
          static_cast<std::uint64_t>(mesh.num_vertices()));
      r = run_smooth_in_blocks(mesh, q, b, &blocks_report);
    } else {
      // The topology is handed over: the default frees it before it reorders a mesh in
      // scattered order (denoise_consuming); the labels below come from the faces.
      r = run_smooth_consuming(mesh, build_topology(mesh.F, mesh.num_vertices()), q);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!o->trace.empty()) {  // a metropolis option: the vertex or the coupled trace
      if (q.edges != "none") write_coupled_trace_csv(o->trace, r.coupled_trace);
      else write_trace_csv(o->trace, r.vertex_trace);
    }
    const Mesh out{r.V, mesh.F};
    save_mesh(o->output, out, o->encoding, input.attributes, g);
    if (!r.labels.empty() && (!o->labels.empty() || !o->ridges.empty())) {
      const EdgeLabels el{unique_edges(mesh.F), r.labels};  // build_topology's edge order
      if (!o->labels.empty()) write_edge_labels(o->labels, el);
      if (!o->ridges.empty()) write_ridges_obj(o->ridges, out.V, el);
    }
    if (blocked) r.summary += "; " + blocks_summary(blocks_report, mesh.num_vertices());
    info(g, fmt::format("{}: {} in {:.3f} s", o->output, r.summary, seconds));
  });
}

}  // namespace mrfmesh::cli
