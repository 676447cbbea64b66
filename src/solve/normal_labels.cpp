// The label step of the normal field (normal_field.h): thesis 8.3 cut-off labels on angles
// averaged along feature lines, isolated faces joined.
#include "solve/normal_field.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mrfmesh/geometry.h"
#include "model/edge_potentials.h"

namespace mrfmesh::normal_field {

void line_continuations(const Topology& t, const Positions& V, double straightness, int threads,
                        std::span<std::array<int, 2>> cont) {
  const double max_cos = std::cos(straightness);
  // Per vertex a, the unit vectors of its edges pointing away from a, then for each edge at
  // a the continuation at that end: every (edge, end) entry is written by one vertex, so the
  // loop is parallel and the same for any thread count. An edge's vector is computed at both
  // ends (no E-sized cache: 72 bytes per vertex of the peak). Seen from the other end it is
  // the exact negation: q - p = -(p - q), and the norm and the division are symmetric in
  // sign, so the cosines are the bits one cached vector per edge gave.
#pragma omp parallel num_threads(threads)
  {
    std::vector<Vec3> away;
#pragma omp for schedule(static)
    for (int a = 0; a < t.num_vertices; ++a) {
      const auto row = t.vertex_edges.row(a);
      away.resize(row.size());
      for (size_t i = 0; i < row.size(); ++i) {
        const auto [x, y] = t.edge_vertices[row[i]];
        away[i] = (Vec3(V.row(x == a ? y : x)) - Vec3(V.row(a))).normalized();
      }
      for (size_t i = 0; i < row.size(); ++i) {
        const int e = row[i];
        int best_edge = -1;
        double best = max_cos;
        for (size_t j = 0; j < row.size(); ++j) {
          const int c = row[j];
          if (c == e || t.is_boundary_edge(c)) continue;
          const double cos_c = away[i].dot(away[j]);
          if (cos_c < best) {
            best = cos_c;
            best_edge = c;
          }
        }
        cont[e][t.edge_vertices[e][0] == a ? 0 : 1] = best_edge;
      }
    }
  }
}

void NormalField::update_labels(double phi0, double s, bool binary, bool connect_isolated) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e) {
    if (t.is_boundary_edge(e)) {
      eps[e] = 1.0;
    } else if (binary) {
      eps[e] = model::threshold_label(phi[e], phi0);
    } else {
      eps[e] = model::cutoff_h(line_average(e), phi0, s);
    }
  }
  if (connect_isolated && !binary) join_isolated_faces();
}

double NormalField::line_average(int e) const {
  if (continuation.empty()) return phi[e];
  double sum = phi[e];
  int count = 1;
  for (int c : continuation[e])
    if (c >= 0) {
      sum += phi[c];
      ++count;
    }
  return sum / count;
}

void NormalField::join_isolated_faces() {
  candidate.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) {
    const auto& fe = t.face_edges[f];
    candidate[f] = model::is_detected(eps[fe[0]]) && model::is_detected(eps[fe[1]]) && model::is_detected(eps[fe[2]]);
  }
  for (int f = 0; f < t.num_faces; ++f) {
    if (!candidate[f]) continue;
    int nearest = -1;
    bool isolated = true;
    for (int e : t.face_edges[f]) {
      if (!model::is_detected(eps[e])) {
        isolated = false;
        break;
      }
      if (!t.is_boundary_edge(e) && (nearest < 0 || phi[e] < phi[nearest])) nearest = e;
    }
    if (!isolated) continue;
    if (undo_isolated_unfolds && unfolded[f]) {
      unfolded[f] = 0;  // once: the face is now joined in its original orientation
      m.row(f) = -m.row(f);
      n.row(f) = -n.row(f);
      nearest = -1;
      for (int e : t.face_edges[f]) {
        if (t.is_boundary_edge(e)) continue;
        phi[e] = std::numbers::pi - phi[e];
        if (nearest < 0 || phi[e] < phi[nearest]) nearest = e;
      }
    }
    if (nearest >= 0) eps[nearest] = 1.0;
  }
}

}  // namespace mrfmesh::normal_field
