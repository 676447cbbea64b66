// The normal step of the normal field (normal_field.h): sweeps, unfold, bias correction, energy.
#include "solve/normal_field.h"

#include <algorithm>
#include <cmath>

#include "mrfmesh/geometry.h"
#include "model/normal_energy.h"
#include "solve/median.h"

namespace mrfmesh::normal_field {

void NormalField::build_across() {
  across.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto [f0, f1] = t.edge_faces[t.face_edges[f][k]];
      across[f][k] = f0 == f ? f1 : f0;
    }
}

void NormalField::refresh_face_eps() {
  face_eps.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    for (int k = 0; k < 3; ++k) face_eps[f][k] = eps[t.face_edges[f][k]];
}

void NormalField::compute_angles() {
  phi.resize(t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [f0, f1] = t.edge_faces[e];
    // A boundary edge has no face across to smooth with, and it is no ridge either: label 1
    // (phi_e = 0 on the border, thesis 6.3), so that --labels and --ridges do not report the
    // border as a feature.
    phi[e] = f1 < 0 ? 0.0 : angle_between(n.row(f0), n.row(f1));
  }
}

void NormalField::restore_smoothing_bias(double gate, double scale, int sweeps, std::vector<double>& work) {
  d = m - n;
  x = d;
  y.resize(t.num_faces, 3);
  for (int it = 0; it < sweeps; ++it) {
    // Linear Jacobi sweep of (w + sum eps) x_f = w d_f + sum_g eps x_g: the smoothing of
    // the normal field without the unit-length constraint (a residual is not a direction).
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      Vec3 acc = w[f] * Vec3(d.row(f));
      double weight = w[f];
      for (int k = 0; k < 3; ++k) {
        const int g = across[f][k];
        if (g < 0) continue;
        acc += face_eps[f][k] * Vec3(x.row(g));
        weight += face_eps[f][k];
      }
      if (weight > 0) {
        y.row(f) = (acc / weight).transpose();
      } else {
        y.row(f) = x.row(f);
      }
    }
    x.swap(y);
  }
  work.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) work[f] = x.row(f).norm();
  const double floor = gate * median_of_nonnegative(work, [](int) { return true; }, threads, sorted);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) {
    if (!(work[f] > floor)) continue;
    double gain = scale * (1 - (floor / work[f]) * (floor / work[f]));
    double smallest = 1;
    for (double e : face_eps[f]) smallest = std::min(smallest, e);
    const Vec3 corrected = Vec3(n.row(f)) + gain * smallest * Vec3(x.row(f));
    if (corrected.norm() > 0) n.row(f) = corrected.normalized().transpose();
  }
}

void NormalField::sweep() {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) {
    Vec3 acc = w[f] * Vec3(m.row(f));
    for (int k = 0; k < 3; ++k) {
      const int g = across[f][k];
      if (g >= 0) acc += face_eps[f][k] * Vec3(n.row(g));
    }
    const double len = acc.norm();
    if (len > 0) {
      next.row(f) = (acc / len).transpose();
    } else {
      next.row(f) = n.row(f);
    }
  }
  n.swap(next);
}

int NormalField::unfold_data_normals() {
  unfolded.assign(t.num_faces, 0);
  next.resize(t.num_faces, 3);
  int count = 0;
  // Each face reads m and writes only its own rows (integer count: exact in any order).
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : count)
  for (int f = 0; f < t.num_faces; ++f) {
    Vec3 around = Vec3::Zero();
    for (int g : across[f])
      if (g >= 0) around += Vec3(m.row(g));
    if (Vec3(m.row(f)).dot(around) < 0) {
      next.row(f) = -m.row(f);
      unfolded[f] = 1;
      ++count;
    } else {
      next.row(f) = m.row(f);
    }
  }
  m.swap(next);  // next is scratch: the sweeps overwrite all of it
  return count;
}

double NormalField::energy(std::vector<double>& terms) const {
  terms.resize(static_cast<size_t>(t.num_faces) + t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) terms[f] = model::normal_data_term(w[f], n.row(f), m.row(f));
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e)
    terms[t.num_faces + e] = t.edge_faces[e][1] >= 0
                                 ? model::normal_smoothness_term(eps[e], n.row(t.edge_faces[e][0]), n.row(t.edge_faces[e][1]))
                                 : 0.0;
  double u = 0;  // boundary terms are +0.0: adding them leaves u's bits unchanged
  for (double term : terms) u += term;
  return u;
}

}  // namespace mrfmesh::normal_field
