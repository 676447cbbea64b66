#pragma once
// The normal field of the default's piecewise-flat model (normal_mrf.h), internal to
// src/solve: the MRF on the face normals with its edge labels. The normal step (sweeps,
// unfold, bias correction, energy) is in normal_field.cpp, the label step (thesis 8.3 cut-off
// labels on line-averaged angles, isolated faces) in normal_labels.cpp.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mesh/ownership.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"
#include "util/exact_sum.h"

namespace mrfmesh::normal_field {

// The edges continuing each edge along a line: at each end vertex a, the other edge of a
// most nearly opposite to e, if the two make at least `straightness` there (else -1).
// Boundary edges are never continuations (their angle is 0 by convention, not measured).
// Into `cont` (one entry per edge).
void line_continuations(const Topology& t, const Positions& V, double straightness, int threads,
                        std::span<std::array<int, 2>> cont);

/// One buffer for the arrays that the steps of a round use one after another and that none
/// of them keeps: the field's angles and line continuations (label step), the residual
/// field (bias correction), the vertex iterate and the round's start (vertex step). They
/// share it: 96 bytes per vertex less at the peak (docs/limits.md). Allocated once and kept
/// across rounds: fresh buffers every round were page faults (3% of the 1M-vertex run).
/// Each view is valid for the buffer's life; a step overwrites what the step before left.
class RoundBuffer {
 public:
  explicit RoundBuffer(const Topology& t);
  std::span<double> angles() const;                      ///< label step: one per edge
  std::span<std::array<int, 2>> continuations() const;   ///< label step: one per edge, after the angles
  Eigen::Map<Positions> face_rows() const;               ///< bias correction: 3 per face
  Eigen::Map<Positions> vertex_rows(int which) const;    ///< vertex step: 3 per vertex, which = 0 or 1

 private:
  const Topology& t_;
  std::unique_ptr<std::byte[]> bytes_;
};

/// The field n of unit face normals with its data normals m, weights w and edge labels eps.
struct NormalField {
  const Topology& t;
  Positions m{};              // data normals of this round
  std::vector<double> w{};    // lambda * a_f / mean a
  Positions n{}, next{};
  std::vector<double> eps{};
  int threads = 1;
  const RoundBuffer* buffer = nullptr;             // holds phi, continuation and the bias correction's residual field
  std::span<std::array<int, 2>> continuation{};    // line_continuations of this round, or empty
  std::span<double> phi{};                         // dihedral angles of the field n
  std::vector<std::uint8_t> unfolded{};            // faces whose data normal this round's unfold turned over
  bool undo_isolated_unfolds = false;            // turn such a face back when it comes out isolated

  std::vector<std::uint8_t> candidate{};  // byte per face: join_isolated_faces' scratch, then the vertex step's folded faces; kept across rounds

  // The face across edge k of f (-1 on the border) and that edge's label, read through the
  // topology. Per-face copies of both (36 bytes per face) made the sweeps 10% faster but
  // were 72 of the bytes per vertex at the peak (docs/limits.md).
  int across(int f, int k) const {
    const auto [f0, f1] = t.edge_faces[t.face_edges[f][k]];
    return f0 == f ? f1 : f0;
  }
  double label(int f, int k) const { return eps[t.face_edges[f][k]]; }

  // The dihedral angles phi of the field n (used by the median and by the labels).
  void compute_angles();

  // Labels from the field's dihedral angles phi (compute_angles first). `adaptive` labels use
  // the cut-off h of 8.3 on the line-averaged angle and join isolated faces; fixed-threshold
  // labels are binary on each edge's own angle (see NormalMrfOptions::phi0).
  void update_labels(double phi0, double s, bool binary, bool connect_isolated);

  // The mean angle of e and the edges continuing it. On fandisk (sigma 0.1) a 22-degree
  // crease edge read 4 degrees in the noisy field while its neighbours along the crease read
  // 20-45: alone it was smoothed away, and the crease next to it grew to 76 degrees instead.
  double line_average(int e) const;

  // A face with all three labels below 1/2 is smoothed with nothing and keeps its noisy
  // normal; at a cube corner (sigma 0.1, seed 1) such a face pulled the corner vertex 0.4 l
  // off. A real feature rarely cuts a single triangle out on all sides, so the edge to the
  // neighbour nearest in normal is made smooth. Serial: a face reads labels another face
  // may set, and the order must not depend on the thread count.
  //
  // An isolated face that the unfold turned over (undo_isolated_unfolds, the first round) is
  // turned back first: an unfolded face should agree with the neighbours it was turned
  // towards, and one that agrees with none of them was no fold. The unfold's reference, the
  // sum of three neighbours' normals, fails where they lie on different planes: at the cube
  // corner (5,5,-5) of sigma 0.1, seed 1, it turned a face 35 degrees off its plane to 145,
  // which was then joined to the bottom face and cut the corner (docs/defaults.md).
  //
  // Labels only ever rise to 1 in this loop, so a face with a label >= 1/2 before it stays
  // joined: a parallel pre-pass marks the few faces that may be isolated, and the serial
  // loop (unchanged, in face order) visits only those.
  void join_isolated_faces();

  // Twicing (Tukey) against the flattening of curved parts: the part of the residual
  // d = m - n that survives the same smoothing again is the signal the smoothing removed
  // (noise averages out, curvature does not); it is added back where it stands out from
  // the median face, which lies in a flat or evenly curved part where smoothing is unbiased.
  // In two steps around the median of |x_f| (a global statistic, solve/normal_rounds.h):
  // smooth_residual leaves the smoothed residual x, correct_bias adds it back above `floor`.
  void smooth_residual(int sweeps);
  double residual_size(int f) const;  // |x_f| after smooth_residual
  void correct_bias(double floor, double scale);

  // One Jacobi sweep: n_f <- normalise(w_f m_f + sum_g eps_fg n_g), the minimiser of U_N
  // in n_f with the neighbours fixed (up to the unit-length constraint).
  void sweep();

  // A face whose normal points against the sum of its neighbours' normals is folded over
  // (noise pushed a vertex through the surface; no feature turns the surface back on itself
  // across all three edges): its data normal is turned back, and the vertex fit unfolds it.
  int unfold_data_normals();

  // U_N of the field over the faces and interior edges `owned` reports: data terms plus
  // smoothness terms, summed exactly, so that it does not depend on threads or blocks.
  util::ExactSum energy(const Ownership& owned) const;

  const double* smoothed_residual = nullptr;  // x of smooth_residual: the round buffer's face rows or `next`
};

}  // namespace mrfmesh::normal_field
