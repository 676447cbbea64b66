#pragma once
// Refusing a mesh that would not fit in memory (issue 7), with a clear message rather than
// being killed by the kernel half way through. The figures are in docs/limits.md.

#include <cstdint>
#include <string>

#include "mrfmesh/io.h"

namespace mrfmesh::io {

/// Bytes of memory the process may still use: the least of MemAvailable (/proc/meminfo,
/// else physical memory), the cgroup limit (memory.max minus memory.current) and
/// RLIMIT_AS / RLIMIT_DATA minus what is in use. The environment variable
/// MRFMESH_MEMORY_LIMIT (bytes) replaces the measurement (tests, and users who know better).
std::uint64_t available_memory_bytes();

/// Throws InputError("<path>: ... would need about X GB of memory, Y GB available ...") when
/// a mesh with these counts would not fit in available_memory_bytes(), at the command's bytes
/// per vertex and per face (MemoryNeed, io.h; its default is the heaviest command's).
void check_fits_in_memory(const std::string& path, std::uint64_t num_vertices, std::uint64_t num_faces,
                          const MemoryNeed& need = {});

}  // namespace mrfmesh::io
