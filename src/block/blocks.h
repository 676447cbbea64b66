#pragma once
// Spatially coherent blocks of a mesh with halos (issue 16; docs/scale.md). Every vertex is
// owned by one block; a block's part of the mesh is its own vertices plus every vertex within
// `halo` rings of them, with the faces among those vertices. Local numbers keep the global
// order (vertices and faces sorted by their global index), so the block's topology lists
// every neighbourhood that lies inside it in the same order as the whole mesh's topology, and
// every step of the default computes the same bits on a block's own elements as on the whole
// mesh, as long as the halo is wider than the steps reach (halo_rings).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "block/partition.h"
#include "mesh/ownership.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::block {

/// Two faces of opposite orientation across an edge (read_mesh reorients such a file).
struct InconsistentOrientation : InputError {
  using InputError::InputError;
};

/// The faces of every vertex (#V rows), in face order: the adjacency the halos grow on.
/// Throws InputError, as build_topology does and with its messages, for a face with an
/// invalid or repeated corner, an edge of more than two faces, or two faces of opposite
/// orientation across an edge: a block would otherwise fail with its own local numbers.
/// `vertex_ids`, `face_ids` (when given): the global numbers the message names, for a part
/// of a mesh in local numbers (a block's region); the checks are the part's own.
Csr checked_vertex_faces(const Triangles& F, int num_vertices, std::span<const int> vertex_ids = {},
                         std::span<const int> face_ids = {});

/// \brief Throws InputError naming the first vertex or face that read_mesh would repair
/// (validate.h) rather than keep: a vertex no face uses, two faces on the same three vertices,
/// a vertex whose faces form more than one fan (a pinch point). A mesh read without those
/// repairs (io/ply_stream.h) is then the mesh read_mesh gives. `vf`: checked_vertex_faces.
/// `checked` (when given): only the vertices flagged 1 are checked (in a part of a mesh, those
/// whose faces are all in it); `vertex_ids`, `face_ids` as for checked_vertex_faces.
void check_needs_no_repair(const Triangles& F, const Csr& vf, int num_vertices, std::span<const std::uint8_t> checked = {},
                           std::span<const int> vertex_ids = {}, std::span<const int> face_ids = {});

/// The neighbours of v in increasing order (the order of a topology's vertex_edges rows),
/// from the faces around it (vf: checked_vertex_faces). Into `out`, cleared first.
void sorted_neighbours(const Csr& vf, const Triangles& F, int v, std::vector<int>& out);

/// One block's part of the mesh, in local numbers.
struct Block {
  int id = 0;
  Mesh mesh;                     ///< positions and faces of the part, in local numbers
  std::vector<int> vertex_ids;   ///< global index of every local vertex, increasing
  std::vector<int> face_ids;     ///< global index of every local face, increasing
  std::vector<int> vertex_blocks;  ///< the block that owns every local vertex (where its row comes from)
  Topology t;                    ///< of mesh.F
  std::vector<std::uint8_t> owned_vertices, owned_faces, owned_edges;  ///< 1 = this block's
  Ownership ownership() const { return {owned_vertices, owned_faces, owned_edges}; }
};

/// Reused between extractions: one entry per global vertex.
struct ExtractScratch {
  std::vector<int> local;  ///< local index of a global vertex in the block being built, else -1
};

/// Block b of `owner` (morton_blocks) with every vertex within `halo` rings (paths along
/// edges) of its own vertices, and every face whose three corners are among them. A vertex is
/// owned by its block; a face by the block of its lowest-numbered corner; an edge by the
/// block of its lower-numbered end. Throws InputError when the part is not a valid mesh
/// (the whole mesh's topology would have failed the same way).
Block extract_block(const Mesh& mesh, const Csr& vf, const std::vector<int>& owner, int b, int halo,
                    ExtractScratch& scratch);

/// Rings a block's halo needs so that one round of the normal field (normal_rounds.h)
/// computes the block's own elements exactly: the number of steps of the round that read a
/// neighbour (each reaches one ring further), plus one for the round's record.
int halo_rings(const NormalMrfOptions& o);

/// A Morton block of B vertices on a surface holds about B + c H sqrt(B) with its halo of H
/// rings; measured on the 1M cube, c = 3.7 in 4 blocks (1.60 vertices held per vertex) and
/// 5.6 in 5 (2.02): the blocks are not square, and the memory plans take the worst, c = 6.
inline constexpr double kHaloSides = 6;

/// The vertices a block of `own` vertices holds with a halo of `halo` rings, as the memory
/// plans estimate it: own + kHaloSides H sqrt(own), plus 3 H^2 (the disc of H rings around a
/// block too small to have a side), at most `vertices` (the whole mesh).
inline double held_vertices(double own, int halo, double vertices) {
  const double h = halo;
  return std::min(own + kHaloSides * h * std::sqrt(own) + 3 * h * h, vertices);
}

}  // namespace mrfmesh::block
