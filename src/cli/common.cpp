#include "cli/common.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

namespace mrfmesh::cli {

void add_quiet_flag(CLI::App& cmd, Globals& g) {
  cmd.add_flag("-q,--quiet", g.quiet, "Print nothing but errors");
}

void info(const Globals& g, const std::string& message) {
  if (!g.quiet) std::cerr << message << '\n';
}

Mesh load_mesh(const std::string& path, const Globals& g) {
  ReadReport report;
  Mesh mesh = read_mesh(path, &report);
  for (const auto& r : report.repairs) info(g, fmt::format("warning: {}: {}", path, r));
  if (report.vertices_renumbered)
    info(g, fmt::format("warning: {}: vertex indices changed; the output does not correspond "
                        "vertex by vertex to the input", path));
  return mesh;
}

void add_encoding_flags(CLI::App& cmd, std::string& encoding) {
  auto* a = cmd.add_flag_callback("--ascii", [&] { encoding = "ascii"; },
                                  "Write PLY/STL output as text");
  auto* b = cmd.add_flag_callback("--binary", [&] { encoding = "binary"; },
                                  "Write PLY/STL output as binary (the default; binary STL holds float32 only)");
  a->excludes(b);
}

void save_mesh(const std::string& path, const Mesh& mesh, const std::string& encoding) {
  const Encoding e = encoding == "ascii" ? Encoding::Ascii : encoding == "binary" ? Encoding::Binary : Encoding::Default;
  write_mesh(path, mesh, e);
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

}  // namespace mrfmesh::cli
