#pragma once
// The vertex step of the default's piecewise-flat model (normal_mrf.h), internal to
// src/solve: fit the mesh to target face normals, untangle folds, keep the data bound.

#include <cstdint>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::vertex_fit {

// Vertex update fitting the mesh to target normals N: each vertex moves to reduce
// sum_f (n_f . (c_f - v))^2 over its faces, i.e. v += 1/|F_v| sum_f n_f n_f^T (c_f - v)
// (the usual update of normal-filtering denoisers). Gathered per vertex: parallel and exact.
// The face centroids go first into `centroid` (each was computed three times, once per
// corner; the same expression gives the same bits). `next` (V's size) holds the iterate
// before it is copied into V: scratch the caller shares with other steps.
void fit_vertices(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                  const Positions& V0, double alpha, int threads, Positions& V, Eigen::Map<Positions> next, Positions& centroid);

// Folds: a face whose geometric normal points against its target normal is turned over in
// the tangent plane, which moves along the normals cannot undo. Each vertex of such a face
// moves to the centroid of its neighbours (an umbrella step), the standard untangling move;
// the following fits put it back on the target planes.
// The face test (run 60 times, finding folds in few of them) and the vertex moves, which
// read only `before` (V's size, scratch), are parallel; the flags are set serially from the few folded faces.
int untangle_folds(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                   int threads, Positions& V, std::vector<std::uint8_t>& folded, std::vector<std::uint8_t>& face_folded,
                   Eigen::Map<Positions> before);

// The data bound: every vertex is put back into the ball of radius `radius` around its input
// position (the nearest point of the ball), a set that holds the clean position with high
// probability when the radius is a high quantile of the noise (denoise.h).
void clamp_moves(const Positions& V0, double radius, int threads, Positions& V);

}  // namespace mrfmesh::vertex_fit
