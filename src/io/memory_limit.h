#pragma once
// Refusing a mesh that would not fit in memory (issue 7), with a clear message rather than
// being killed by the kernel half way through. The figures are in docs/limits.md.

#include <cstdint>
#include <string>

namespace mrfmesh::io {

/// Peak memory of the heaviest command (smooth --edges, the coupled model: ~1960 bytes per
/// vertex of a closed mesh) per vertex and per face of the input, measured on generated
/// cubes (docs/limits.md), with a 20% margin: 1200 + 2 x 575 = 2350 bytes per vertex.
inline constexpr std::uint64_t kBytesPerVertex = 1200;
inline constexpr std::uint64_t kBytesPerFace = 575;

/// Bytes of memory the process may still use: the least of MemAvailable (/proc/meminfo,
/// else physical memory), the cgroup limit (memory.max minus memory.current) and
/// RLIMIT_AS / RLIMIT_DATA minus what is in use. The environment variable
/// MRFMESH_MEMORY_LIMIT (bytes) replaces the measurement (tests, and users who know better).
std::uint64_t available_memory_bytes();

/// Throws InputError("<path>: ... would need about X GB of memory, Y GB available ...") when
/// a mesh with these counts would not fit in available_memory_bytes(), at the given bytes
/// per vertex and per face (the command's need: mrfmesh::MemoryNeed, io.h).
void check_fits_in_memory(const std::string& path, std::uint64_t num_vertices, std::uint64_t num_faces,
                          std::uint64_t per_vertex = kBytesPerVertex, std::uint64_t per_face = kBytesPerFace);

}  // namespace mrfmesh::io
