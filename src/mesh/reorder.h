#pragma once
// Vertex orders that keep neighbours close in memory. Mesh files often list vertices in scan
// or shuffled order (bunny00: the median index distance across an edge is 8687 of 37706), so
// every gather of a neighbour's position misses the cache; in breadth-first order most
// neighbours are a few rows away. Used inside solvers whose cost is such gathers; results
// are returned in the caller's order.

#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::reorder {

/// order[new] = old: a breadth-first order over the vertex adjacency (Cuthill-McKee without
/// the degree sort), each connected component from its lowest-numbered vertex; isolated
/// vertices keep their place in the sequence. Deterministic.
std::vector<int> breadth_first_order(const Topology& t);

/// rank[old] = new, the inverse of order.
std::vector<int> inverse(const std::vector<int>& order);

/// The mesh with vertex order[i] as vertex i (faces renumbered by rank = inverse(order),
/// their order kept).
Mesh permuted(const Mesh& mesh, const std::vector<int>& order, const std::vector<int>& rank);

}  // namespace mrfmesh::reorder
