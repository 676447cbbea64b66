#include "cli/report.h"

#include <fmt/format.h>

namespace mrfmesh::cli {
namespace {

nlohmann::json distances_json(const OneSidedDistance& d, double l) {
  const double unit = l > 0 ? l : 1.0;
  return {{"hausdorff", d.hausdorff}, {"mean", d.mean},          {"rms", d.rms},
          {"hausdorff_l", d.hausdorff / unit}, {"mean_l", d.mean / unit}, {"rms_l", d.rms / unit}};
}

}  // namespace

nlohmann::json comparison_json(const Comparison& c) {
  nlohmann::json j = distances_json(c.symmetric, c.reference_mean_edge);
  j["reference_mean_edge"] = c.reference_mean_edge;
  j["result_to_reference"] = distances_json(c.result_to_reference, c.reference_mean_edge);
  j["reference_to_result"] = distances_json(c.reference_to_result, c.reference_mean_edge);
  if (c.normal_error_deg) j["normal_error_deg"] = *c.normal_error_deg;
  if (c.flipped_faces) j["flipped_faces"] = *c.flipped_faces;
  return j;
}

std::string comparison_table(const Comparison& c) {
  const double l = c.reference_mean_edge > 0 ? c.reference_mean_edge : 1.0;
  std::string s = fmt::format("{:<22} {:>12} {:>12} {:>12}   (in mean edge lengths l = {:.6g})\n", "distance",
                              "hausdorff", "mean", "rms", c.reference_mean_edge);
  auto row = [&](const char* name, const OneSidedDistance& d) {
    s += fmt::format("{:<22} {:>12.6g} {:>12.6g} {:>12.6g}   ({:.4f} {:.4f} {:.4f})\n", name, d.hausdorff, d.mean,
                     d.rms, d.hausdorff / l, d.mean / l, d.rms / l);
  };
  row("result -> reference", c.result_to_reference);
  row("reference -> result", c.reference_to_result);
  row("symmetric", c.symmetric);
  if (c.normal_error_deg) s += fmt::format("mean normal error      {:.4f} deg\n", *c.normal_error_deg);
  if (c.flipped_faces) s += fmt::format("flipped faces          {}\n", *c.flipped_faces);
  return s;
}

}  // namespace mrfmesh::cli
