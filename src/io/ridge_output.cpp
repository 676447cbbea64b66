// Output of `mrfmesh ridges`: the detected edges as OBJ polylines (the trace: trace_csv.cpp).
#include <charconv>
#include <string>

#include <fmt/format.h>

#include "mrfmesh/edge_labels.h"

#include "io/atomic_file.h"
#include "model/edge_potentials.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

void write_ridges_obj(const std::string& path, const Positions& V, const EdgeLabels& labels) {
  for (const auto& [a, b] : labels.edges)
    if (a < 0 || b < 0 || a >= V.rows() || b >= V.rows())
      throw InputError(path + ": edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is not on the mesh");
  int detected = 0;
  for (double x : labels.labels) detected += model::is_detected(x);
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "# mrfmesh ridges: " << V.rows() << " vertices, " << detected << " detected edges (label < 0.5)\n";
    std::string line;
    char buf[32];
    // Shortest round-trip form, as write_mesh: the vertices read back bit-identical.
    auto number = [&](double x) { line.append(buf, std::to_chars(buf, buf + sizeof buf, x).ptr); };
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      line.clear();  // not line = "v": GCC 12 warns falsely (-Wrestrict) on that assignment
      line.push_back('v');
      for (int c = 0; c < 3; ++c) line += ' ', number(V(v, c));
      out << line << '\n';
    }
    for (size_t i = 0; i < labels.edges.size(); ++i)
      if (model::is_detected(labels.labels[i])) out << "l " << labels.edges[i][0] + 1 << ' ' << labels.edges[i][1] + 1 << '\n';
  });
}

}  // namespace mrfmesh
