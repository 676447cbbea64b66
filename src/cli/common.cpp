#include "cli/common.h"

#include "mrfmesh/errors.h"

#include <signal.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "io/atomic_file.h"

namespace mrfmesh::cli {

void add_quiet_flag(CLI::App& cmd, Globals& g) {
  cmd.add_flag("-q,--quiet", g.quiet, "Print nothing but errors");
}

void info(const Globals& g, const std::string& message) {
  if (!g.quiet) std::cerr << message << '\n';
}

namespace {

void report_repairs(const std::string& path, const ReadReport& report, const Globals& g) {
  for (const auto& r : report.repairs) info(g, fmt::format("warning: {}: {}", path, r));
  if (report.vertices_renumbered)
    info(g, fmt::format("warning: {}: vertex indices changed; the output does not correspond "
                        "vertex by vertex to the input", path));
}

}  // namespace

Mesh load_mesh(const std::string& path, const Globals& g) {
  ReadReport report;
  Mesh mesh = read_mesh(path, &report);
  report_repairs(path, report, g);
  return mesh;
}

MeshWithAttributes load_mesh_with_attributes(const std::string& path, const Globals& g, const MemoryNeed& need) {
  ReadReport report;
  MeshWithAttributes m = read_mesh_with_attributes(path, &report, need);
  report_repairs(path, report, g);
  return m;
}

void add_encoding_flags(CLI::App& cmd, std::string& encoding) {
  auto* a = cmd.add_flag_callback("--ascii", [&] { encoding = "ascii"; },
                                  "Write PLY/STL output as text");
  auto* b = cmd.add_flag_callback("--binary", [&] { encoding = "binary"; },
                                  "Write PLY/STL output as binary (the default; binary STL holds float32 only)");
  a->excludes(b);
}

void save_mesh(const std::string& path, const Mesh& mesh, const std::string& encoding, const MeshAttributes& attributes,
               const Globals& g) {
  const Encoding e = encoding == "ascii" ? Encoding::Ascii : encoding == "binary" ? Encoding::Binary : Encoding::Default;
  write_mesh(path, mesh, e, attributes);
  const std::string dropped = attributes_dropped(path, attributes);
  if (!dropped.empty()) info(g, fmt::format("warning: {}: attributes this format cannot hold were not written (PLY holds every one): {}", path, dropped));
}

void save_mesh(const std::string& path, const Mesh& mesh, const std::string& encoding) {
  save_mesh(path, mesh, encoding, MeshAttributes{}, Globals{});
}

namespace {

// A numeric option checked by `ok` after parsing; CLI11's own ranges let NaN through.
CLI::Validator finite_number(std::function<bool(double)> ok, const std::string& what) {
  return CLI::Validator(
      [ok, what](std::string& s) -> std::string {
        double x = 0;
        size_t used = 0;
        try {
          x = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != s.size()) return "'" + s + "' is not a number";
        if (!std::isfinite(x) || !ok(x)) return s + " is out of range: must be a finite number " + what;
        return {};
      },
      "FINITE " + what);
}

}  // namespace

CLI::Validator finite_at_least(double lo) {
  return finite_number([lo](double x) { return x >= lo; }, fmt::format(">= {}", lo));
}

CLI::Validator finite_positive() {
  return finite_number([](double x) { return x > 0; }, "> 0");
}

CLI::Validator integer_at_least(long long lo) {
  return CLI::Validator(
      [lo](std::string& s) -> std::string {
        long long x = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
        if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return "'" + s + "' is not an integer";
        if (x < lo) return s + " is out of range: must be an integer >= " + std::to_string(lo);
        return {};
      },
      fmt::format("INTEGER >= {}", lo));
}

namespace {

// The same file: one inode when both exist (links included), else the same normalised path.
bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  const fs::path ca = fs::weakly_canonical(a, ec), cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

}  // namespace

void check_outputs(const std::vector<std::string>& inputs, const std::vector<Output>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    const Output& out = outputs[i];
    if (out.path.empty()) continue;
    for (const std::string& in : inputs)
      if (!in.empty() && !out.may_replace_input && same_file(in, out.path))
        throw UsageError(fmt::format("{} {} is the input file {}: it would be replaced{}", out.option, out.path, in,
                                     out.option == "-o" ? " (give --in-place to overwrite it)" : ""));
    for (size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && same_file(outputs[j].path, out.path))
        throw UsageError(fmt::format("{} and {} name the same file {}", outputs[j].option, out.option, out.path));
  }
}

void add_in_place_flag(CLI::App& cmd, bool& in_place) {
  cmd.add_flag("--in-place", in_place, "Allow -o to be the input file and replace it (written atomically)");
}

CLI::Validator existing_file() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::error_code ec;
        if (!std::filesystem::exists(s, ec)) return "input file '" + s + "' does not exist";
        if (std::filesystem::is_directory(s, ec)) return "input '" + s + "' is a directory, not a mesh file";
        return {};
      },
      "FILE");
}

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

}  // namespace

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

}  // namespace mrfmesh::cli
