// Available memory from /proc/meminfo, the cgroup v2 files and the resource limits.

#include "io/memory_limit.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "io/io_common.h"

namespace mrfmesh::io {

namespace {

constexpr std::uint64_t kUnknown = std::numeric_limits<std::uint64_t>::max();

// "MemAvailable:   123456 kB" -> bytes.
std::uint64_t meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::uint64_t kb = 0;
  while (in >> key >> kb) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kb * 1024;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  return kUnknown;
}

std::uint64_t read_number(const std::string& file) {
  std::ifstream in(file);
  std::string text;
  if (!(in >> text) || text == "max") return kUnknown;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  return end && *end == '\0' ? v : kUnknown;
}

// cgroup v2 of this process: its memory.max minus memory.current.
std::uint64_t cgroup_available() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) != 0) continue;
    const std::string dir = "/sys/fs/cgroup" + line.substr(3);
    const std::uint64_t max = read_number(dir + "/memory.max");
    if (max == kUnknown) return kUnknown;
    const std::uint64_t current = read_number(dir + "/memory.current");
    return current == kUnknown ? max : (max > current ? max - current : 0);
  }
  return kUnknown;
}

// Bytes the process uses now (VmSize for RLIMIT_AS).
std::uint64_t vm_size() {
  std::ifstream in("/proc/self/status");
  std::string key, unit;
  std::uint64_t kb = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (s >> key >> kb && key == "VmSize:") return kb * 1024;
  }
  return 0;
}

std::uint64_t rlimit_available() {
  std::uint64_t result = kUnknown;
  for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit limit {};
    if (::getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) continue;
    const std::uint64_t used = vm_size();
    const std::uint64_t cur = limit.rlim_cur;
    result = std::min(result, cur > used ? cur - used : 0);
  }
  return result;
}

std::string gigabytes(std::uint64_t bytes) { return fmt::format("{:.2f} GB", static_cast<double>(bytes) / 1e9); }

}  // namespace

std::uint64_t available_memory_bytes() {
  if (const char* forced = std::getenv("MRFMESH_MEMORY_LIMIT"); forced && *forced) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(forced, &end, 10);
    if (end && *end == '\0') return v;
  }
  return std::min({meminfo_available(), cgroup_available(), rlimit_available()});
}

void check_fits_in_memory(const std::string& path, std::uint64_t num_vertices, std::uint64_t num_faces,
                          const MemoryNeed& need) {
  // Saturating: a count read from a hostile header cannot overflow the estimate.
  constexpr std::uint64_t cap = std::numeric_limits<std::uint64_t>::max() / 4;
  const std::uint64_t per_vertex = std::max<std::uint64_t>(need.per_vertex, 1);
  const std::uint64_t per_face = std::max<std::uint64_t>(need.per_face, 1);
  const std::uint64_t need_v = num_vertices > cap / per_vertex ? cap : num_vertices * per_vertex;
  const std::uint64_t need_f = num_faces > cap / per_face ? cap : num_faces * per_face;
  const std::uint64_t bytes = need_v + need_f;
  const std::uint64_t available = available_memory_bytes();
  if (available == kUnknown || bytes <= available) return;
  fail(path, fmt::format("too large for the memory available: {} and {} would need about {}, and {} is "
                         "available (see docs/limits.md)",
                         count_of(num_vertices, "vertex", "vertices"), count_of(num_faces, "face", "faces"),
                         gigabytes(bytes), gigabytes(available)));
}

}  // namespace mrfmesh::io
