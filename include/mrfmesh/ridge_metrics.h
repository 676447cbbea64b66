#pragma once
// Evaluating a ridge labeling against a ground truth (thesis ch. 9 judges detections by eye;
// here: precision, recall and F1 of the detected edges).

#include <string>

#include "mrfmesh/edge_labels.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh {

/// Counts and rates of one labeling. An edge is detected when its label is < 0.5 and a
/// truth ridge when its truth label is < 0.5. precision = TP / detected (1 when nothing is
/// detected), recall = TP / truth (1 when the truth has no ridge), F1 their harmonic mean
/// (0 when both are 0).
struct RidgeScore {
  int detected = 0;
  int truth = 0;
  int true_positives = 0;
  int false_positives = 0;
  int false_negatives = 0;
  double precision = 1;
  double recall = 1;
  double f1 = 1;
};

/// \brief Scores `labels` against `truth`, edges matched by (v0, v1). Edges that the truth
/// does not list count as non-ridges, so a truth may list every edge (generate --labels) or
/// only the ridges; a truth ridge that is not an edge of `labels` throws InputError (the two
/// describe different meshes).
RidgeScore score_ridges(const EdgeLabels& labels, const EdgeLabels& truth);

/// \brief Ground truth from a clean mesh: every edge, label 0 where its dihedral angle
/// exceeds phi0 radians (the threshold labeling of thesis 8.3), else 1.
EdgeLabels threshold_truth(const Mesh& clean, double phi0);

/// One line for people: "precision 0.9833 recall 0.9750 F1 0.9791 (detected 119, truth 120,
/// TP 117, FP 2, FN 3)".
std::string format_score(const RidgeScore& score);

}  // namespace mrfmesh
