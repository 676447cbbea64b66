// The normal step of the normal field (normal_field.h): sweeps, unfold, bias correction, energy.
#include "solve/normal_field.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mrfmesh/geometry.h"
#include "model/normal_energy.h"
#include "util/exact_sum.h"

namespace mrfmesh::normal_field {

// Sized for the largest view: 2E doubles' worth for the angles and the continuations (an
// int pair is 8 bytes), 3F for the residual field, 6V for the vertex step. For a closed
// mesh these are 6V - 12, 6V - 12 and 6V; 2E >= 3F on every mesh. The storage is bytes:
// each step's view implicitly begins the lifetime of its own objects there (C++20).
RoundBuffer::RoundBuffer(const Topology& t) : t_(t) {
  const size_t doubles = std::max({2 * static_cast<size_t>(t.num_edges), 3 * static_cast<size_t>(t.num_faces),
                                   6 * static_cast<size_t>(t.num_vertices), size_t{1}});
  bytes_ = std::make_unique_for_overwrite<std::byte[]>(doubles * sizeof(double));
}

std::span<double> RoundBuffer::angles() const {
  return {reinterpret_cast<double*>(bytes_.get()), static_cast<size_t>(t_.num_edges)};
}

std::span<std::array<int, 2>> RoundBuffer::continuations() const {
  static_assert(sizeof(std::array<int, 2>) == sizeof(double) && alignof(std::array<int, 2>) <= alignof(double));
  return {reinterpret_cast<std::array<int, 2>*>(bytes_.get() + t_.num_edges * sizeof(double)),
          static_cast<size_t>(t_.num_edges)};
}

Eigen::Map<Positions> RoundBuffer::face_rows() const {
  return {reinterpret_cast<double*>(bytes_.get()), t_.num_faces, 3};
}

Eigen::Map<Positions> RoundBuffer::vertex_rows(int which) const {
  return {reinterpret_cast<double*>(bytes_.get()) + 3 * static_cast<size_t>(which) * t_.num_vertices, t_.num_vertices, 3};
}

void NormalField::compute_angles() {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [f0, f1] = t.edge_faces[e];
    // A boundary edge has no face across to smooth with, and it is no ridge either: label 1
    // (phi_e = 0 on the border, thesis 6.3), so that --labels and --ridges do not report the
    // border as a feature.
    phi[e] = f1 < 0 ? 0.0 : angle_between(n.row(f0), n.row(f1));
  }
}

void NormalField::smooth_residual(int sweeps) {
  // The residual d = m - n is formed where it is read (n does not change until the end):
  // the same bits as a stored copy, 48 bytes per vertex less at the peak. The sweeps go back
  // and forth between the round buffer's face rows and `next`, as sweep() does with n.
  const auto residual = [&](int f) -> Vec3 { return Vec3(m.row(f)) - Vec3(n.row(f)); };
  const auto rows = [&](double* data) { return Eigen::Map<Positions>(data, t.num_faces, 3); };
  double* from = buffer->face_rows().data();
  double* to = next.data();
  {
    auto x = rows(from);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) x.row(f) = residual(f).transpose();
  }
  for (int it = 0; it < sweeps; ++it) {
    // Linear Jacobi sweep of (w + sum eps) x_f = w d_f + sum_g eps x_g: the smoothing of
    // the normal field without the unit-length constraint (a residual is not a direction).
    const auto x = rows(from);
    auto y = rows(to);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      Vec3 acc = w[f] * residual(f);
      double weight = w[f];
      for (int k = 0; k < 3; ++k) {
        const int g = across(f, k);
        if (g < 0) continue;
        const double eps_g = label(f, k);
        acc += eps_g * Vec3(x.row(g));
        weight += eps_g;
      }
      if (weight > 0) {
        y.row(f) = (acc / weight).transpose();
      } else {
        y.row(f) = x.row(f);
      }
    }
    std::swap(from, to);
  }
  smoothed_residual = from;
}

// Each face's |x_f| where it is read (the same expression, the same bits), not stored.
double NormalField::residual_size(int f) const {
  return Eigen::Map<const Positions>(smoothed_residual, t.num_faces, 3).row(f).norm();
}

void NormalField::correct_bias(double floor, double scale) {
  const Eigen::Map<const Positions> x(smoothed_residual, t.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) {
    const double size_f = residual_size(f);
    if (!(size_f > floor)) continue;
    double gain = scale * (1 - (floor / size_f) * (floor / size_f));
    double smallest = 1;
    for (int k = 0; k < 3; ++k) smallest = std::min(smallest, label(f, k));
    const Vec3 corrected = Vec3(n.row(f)) + gain * smallest * Vec3(x.row(f));
    if (corrected.norm() > 0) n.row(f) = corrected.normalized().transpose();
  }
}

void NormalField::sweep() {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f) {
    Vec3 acc = w[f] * Vec3(m.row(f));
    for (int k = 0; k < 3; ++k) {
      const int g = across(f, k);
      if (g >= 0) acc += label(f, k) * Vec3(n.row(g));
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
    for (int k = 0; k < 3; ++k)
      if (const int g = across(f, k); g >= 0) around += Vec3(m.row(g));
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

util::ExactSum NormalField::energy(const Ownership& owned) const {
  // Faces, then edges; boundary edges and elements of other parts add +0.0.
  const auto term = [&](long long item) {
    if (item < t.num_faces) {
      const int f = static_cast<int>(item);
      return owned.face(f) ? model::normal_data_term(w[f], n.row(f), m.row(f)) : 0.0;
    }
    const int e = static_cast<int>(item - t.num_faces);
    return t.edge_faces[e][1] >= 0 && owned.edge(e)
               ? model::normal_smoothness_term(eps[e], n.row(t.edge_faces[e][0]), n.row(t.edge_faces[e][1]))
               : 0.0;
  };
  return util::exact_sum_of(static_cast<long long>(t.num_faces) + t.num_edges, term, threads);
}

}  // namespace mrfmesh::normal_field
