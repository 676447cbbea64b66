#pragma once
// The result of a run from the file on several processes, written in parts (issue 16,
// point 3; docs/scale.md): no rank gathers the whole result.
//
// Rank 0 opens the output's temporary file and writes the header. It hands the file's name to
// the other ranks, and each rank writes the rows of the vertices it owns and its share of the
// faces (an equal range of them, copied from the input as write_ply_streamed does) at their
// offsets and syncs them. Once all have done so, rank 0 syncs the file and renames it over
// the output. The bytes are write_ply_streamed's. A failure on any rank (a full disk, a NaN)
// is agreed on by all of them. Every rank then throws the lowest failing rank's error, and
// no output is left: rank 0 removes the temporary file. A rank killed meanwhile makes mpirun
// stop the others, and rank 0's signal handler removes the file.

#include <string>
#include <vector>

#include "block/communicator.h"
#include "block/held_rows.h"
#include "io/ply_stream.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh::block {

/// Collective. `mine`: the rows of the vertices this rank writes (ids increasing; each vertex
/// of the file written by exactly one rank); the file has faces_from's vertex count. Throws
/// InputError (the same on every rank) when any part could not be written.
void write_ply_in_parts(const std::string& output, const HeldRows& mine, const io::PlyLayout& faces_from, Communicator& comm);

}  // namespace mrfmesh::block
