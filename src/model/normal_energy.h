#pragma once
// The energy U_N of the normal field (normal_mrf.h), term by term: the quadratic prior f2 of
// thesis 6.4.1 between the normals of two faces, weighted by the edge label of 8.3, and the
// data term of 6.5 moved to the normals. The normal field's sweep is the minimiser of their sum
// in one normal with the others fixed (normal_field.cpp).

#include "mrfmesh/mesh.h"

namespace mrfmesh::model {

/// Data term of one face: w_f |n_f - m_f|^2, w_f = lambda a_f / mean a.
template <class A, class B>
double normal_data_term(double w, const A& n, const B& m) {
  return w * (n - m).squaredNorm();
}

/// Smoothness term of one interior edge: eps_e |n_f - n_g|^2 (f2 with the edge label).
template <class A, class B>
double normal_smoothness_term(double eps, const A& n_f, const B& n_g) {
  return eps * (n_f - n_g).squaredNorm();
}

}  // namespace mrfmesh::model
