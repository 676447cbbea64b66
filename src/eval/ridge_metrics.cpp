// Precision, recall and F1 of a ridge labeling (issue 4; thesis ch. 9 compares by eye).
#include "mrfmesh/ridge_metrics.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "model/edge_potentials.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {
namespace {

std::uint64_t key(const std::array<int, 2>& e) {
  return (std::uint64_t{static_cast<std::uint32_t>(e[0])} << 32) | static_cast<std::uint32_t>(e[1]);
}

}  // namespace

RidgeScore score_ridges(const EdgeLabels& labels, const EdgeLabels& truth) {
  std::vector<std::uint64_t> edges(labels.edges.size());
  for (size_t i = 0; i < edges.size(); ++i) edges[i] = key(labels.edges[i]);
  std::vector<size_t> order(edges.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return edges[a] < edges[b]; });
  std::vector<std::uint64_t> sorted(edges.size());
  for (size_t i = 0; i < order.size(); ++i) sorted[i] = edges[order[i]];

  std::vector<std::uint8_t> is_truth(edges.size(), 0);
  for (size_t i = 0; i < truth.edges.size(); ++i) {
    if (!model::is_detected(truth.labels[i])) continue;
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), key(truth.edges[i]));
    if (it == sorted.end() || *it != key(truth.edges[i]))
      throw InputError(fmt::format("truth ridge edge ({}, {}) is not an edge of the labeled mesh: the labels and the "
                                   "truth describe different meshes",
                                   truth.edges[i][0], truth.edges[i][1]));
    is_truth[order[it - sorted.begin()]] = 1;
  }
  RidgeScore s;
  for (size_t i = 0; i < edges.size(); ++i) {
    const bool d = model::is_detected(labels.labels[i]), t = is_truth[i];
    s.detected += d;
    s.truth += t;
    s.true_positives += d && t;
    s.false_positives += d && !t;
    s.false_negatives += !d && t;
  }
  s.precision = s.detected ? static_cast<double>(s.true_positives) / s.detected : 1.0;
  s.recall = s.truth ? static_cast<double>(s.true_positives) / s.truth : 1.0;
  s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  return s;
}

EdgeLabels threshold_truth(const Mesh& clean, double phi0) {
  const Topology topo = build_topology(clean.F, clean.num_vertices());
  const std::vector<double> phi = dihedral_angles(topo, clean.V);
  EdgeLabels l;
  for (int e = 0; e < topo.num_edges; ++e) {
    const auto [a, b] = topo.edge_vertices[e];
    l.edges.push_back({std::min(a, b), std::max(a, b)});
    l.labels.push_back(model::threshold_label(phi[e], phi0));
  }
  return l;
}

std::string format_score(const RidgeScore& s) {
  return fmt::format("precision {:.4f} recall {:.4f} F1 {:.4f} (detected {}, truth {}, TP {}, FP {}, FN {})",
                     s.precision, s.recall, s.f1, s.detected, s.truth, s.true_positives, s.false_positives,
                     s.false_negatives);
}

}  // namespace mrfmesh
