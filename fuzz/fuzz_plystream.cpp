// libFuzzer harness for the PLY reader by offsets (io/ply_stream.h), against the whole-file
// reader: whenever the file reads by offsets, parse_ply must read it too, with the same
// points and triangles; rows read by their ids must be those rows, and the blocks' code
// ranges from the file those from the positions (block/partition.h). Built and run by
// scripts/fuzz.sh ("plystream": the PLY seeds).
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "fuzz_common.h"
#include "block/partition.h"
#include "io/ply_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mrfmesh;
  if (size == 0) return 0;
  static const std::string path = "/tmp/fuzz-plystream-" + std::to_string(getpid()) + ".ply";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const std::optional<io::PlyLayout> layout = io::streamable_ply(path);
    if (!layout) return 0;
    const Positions V = io::read_ply_positions(*layout);
    const Triangles F = io::read_ply_triangles(*layout);
    const io::PolygonSoup soup = io::parse_ply(path, std::string(reinterpret_cast<const char*>(data), size), false);
    if (soup.points.size() != static_cast<size_t>(V.rows()) || soup.num_polygons() != F.rows()) __builtin_trap();
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      for (int k = 0; k < 3; ++k)
        if (std::memcmp(&soup.points[v][k], &V(v, k), sizeof(double)) != 0) __builtin_trap();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if (soup.indices[3 * f + k] != F(f, k)) __builtin_trap();
    std::vector<int> ids;
    for (int v = 0; v < V.rows(); v += 3) ids.push_back(v);
    if (V.rows() > 0 && ids.back() != V.rows() - 1) ids.push_back(static_cast<int>(V.rows() - 1));
    const Positions rows = io::read_ply_rows(*layout, ids);
    for (size_t i = 0; i < ids.size(); ++i)
      if (std::memcmp(rows.row(static_cast<Eigen::Index>(i)).data(), V.row(ids[i]).data(), 3 * sizeof(double)) != 0)
        __builtin_trap();
    block::Communicator one;
    if (block::code_ranges(*layout, 3, one).first != block::code_ranges(V, 3).first) __builtin_trap();
  } catch (const InputError&) {
    // a clear refusal (NotRunnableFromFile included)
  }
  return 0;
}
