// CSV edge labels shared by `generate --labels`, `ridges --labels` and `smooth --labels`.
#include "mrfmesh/edge_labels.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/polygon_soup.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

void write_edge_labels(const std::string& path, const EdgeLabels& l) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "v0,v1,label\n";
    char buf[64];
    for (size_t i = 0; i < l.edges.size(); ++i) {
      const auto r = std::to_chars(buf, buf + sizeof buf, l.labels[i]);
      out << l.edges[i][0] << ',' << l.edges[i][1] << ',' << std::string_view(buf, r.ptr - buf) << '\n';
    }
  });
}

EdgeLabels read_edge_labels(const std::string& path) {
  const std::string bytes = io::read_file_bytes(path);
  std::istringstream in(bytes);
  std::string line;
  EdgeLabels l;
  int number = 0;
  auto fail = [&](const std::string& what) {
    throw InputError(path + ": line " + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (line != "v0,v1,label") fail("expected the header 'v0,v1,label'");
      continue;
    }
    if (line.empty()) continue;
    int a = 0, b = 0;
    double x = 0;
    const char* p = line.data();
    const char* end = p + line.size();
    auto r1 = std::from_chars(p, end, a);
    if (r1.ec != std::errc() || r1.ptr == end || *r1.ptr != ',') fail("expected 'v0,v1,label'");
    auto r2 = std::from_chars(r1.ptr + 1, end, b);
    if (r2.ec != std::errc() || r2.ptr == end || *r2.ptr != ',') fail("expected 'v0,v1,label'");
    auto r3 = std::from_chars(r2.ptr + 1, end, x);
    if (r3.ec != std::errc() || r3.ptr != end) fail("expected 'v0,v1,label'");
    if (a < 0 || b < 0 || a >= b) fail("vertex indices must satisfy 0 <= v0 < v1");
    if (!(x >= 0 && x <= 1)) fail("label must be in [0, 1]");
    l.edges.push_back({a, b});
    l.labels.push_back(x);
  }
  if (number == 0) throw InputError(path + ": empty labels file");
  return l;
}

EdgeLabels ridge_truth(const Shape& shape) {
  EdgeLabels l;
  l.edges = unique_edges(shape.mesh.F);
  l.labels.assign(l.edges.size(), 1.0);
  for (const auto& r : shape.ridge_edges) {
    const auto it = std::lower_bound(l.edges.begin(), l.edges.end(), r);
    if (it != l.edges.end() && *it == r) l.labels[it - l.edges.begin()] = 0.0;
  }
  return l;
}

}  // namespace mrfmesh
