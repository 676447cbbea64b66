// Halo sizes of the two partitions the issue asks to compare (issue 16): the Morton curve
// that mrfmesh uses (block::morton_blocks) against METIS's k-way partition of the vertex
// graph. For each mesh, number of blocks K and halo H: the vertices all blocks hold with
// their halos per vertex of the mesh, the largest block with its halo, the edges cut, and
// the time to partition. Not a test: bench/README.md ("Partition: Morton curve or METIS").
//
//   build/partition_halo MESH... [--blocks 4,16] [--halo 17,82]
#include <metis.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "block/blocks.h"
#include "mrfmesh/io.h"

using namespace mrfmesh;

namespace {

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stoi(item));
  return out;
}

// The vertex graph (each vertex's neighbours, increasing) in METIS's CSR arrays.
void vertex_graph(const Mesh& m, const Csr& vf, std::vector<idx_t>& xadj, std::vector<idx_t>& adjncy) {
  xadj.assign(1, 0);
  adjncy.clear();
  std::vector<int> around;
  for (int v = 0; v < m.num_vertices(); ++v) {
    block::sorted_neighbours(vf, m.F, v, around);
    adjncy.insert(adjncy.end(), around.begin(), around.end());
    xadj.push_back(static_cast<idx_t>(adjncy.size()));
  }
}

long long edge_cut(const std::vector<idx_t>& xadj, const std::vector<idx_t>& adjncy, const std::vector<int>& owner) {
  long long cut = 0;
  for (size_t v = 0; v + 1 < xadj.size(); ++v)
    for (idx_t i = xadj[v]; i < xadj[v + 1]; ++i)
      if (adjncy[i] > static_cast<idx_t>(v) && owner[v] != owner[adjncy[i]]) ++cut;
  return cut;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  std::vector<int> blocks{4, 16}, halos{17, 82};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--blocks" && i + 1 < argc) blocks = parse_list(argv[++i]);
    else if (a == "--halo" && i + 1 < argc) halos = parse_list(argv[++i]);
    else meshes.push_back(a);
  }
  std::printf("| mesh | vertices | blocks | halo rings | partition | seconds | edges cut | held per vertex | largest block held |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : meshes) {
    const Mesh m = read_mesh(path);
    const Csr vf = block::checked_vertex_faces(m.F, m.num_vertices());
    std::vector<idx_t> xadj, adjncy;
    vertex_graph(m, vf, xadj, adjncy);
    const std::string name = path.substr(path.find_last_of('/') + 1);
    for (int k : blocks) {
      for (const char* method : {"Morton", "METIS"}) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<int> owner;
        if (std::string(method) == "Morton") {
          owner = block::morton_blocks(m.V, k);
        } else {
          idx_t n = m.num_vertices(), ncon = 1, parts = k, objval = 0;
          std::vector<idx_t> part(n);
          idx_t options[METIS_NOPTIONS];
          METIS_SetDefaultOptions(options);
          options[METIS_OPTION_SEED] = 1;
          if (k > 1 && METIS_PartGraphKway(&n, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr, nullptr, &parts, nullptr,
                                           nullptr, options, &objval, part.data()) != METIS_OK) {
            std::fprintf(stderr, "METIS failed on %s\n", path.c_str());
            return 1;
          }
          owner.assign(part.begin(), part.end());
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (int h : halos) {
          block::ExtractScratch ex;
          long long held = 0, largest = 0;
          for (int b = 0; b < k; ++b) {
            const block::Block blk = block::extract_block(m, vf, owner, b, h, ex);
            held += static_cast<long long>(blk.vertex_ids.size());
            largest = std::max(largest, static_cast<long long>(blk.vertex_ids.size()));
          }
          std::printf("| %s | %d | %d | %d | %s | %.2f | %lld | %.2f | %lld |\n", name.c_str(), m.num_vertices(), k, h, method,
                      seconds, edge_cut(xadj, adjncy, owner), static_cast<double>(held) / m.num_vertices(), largest);
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
