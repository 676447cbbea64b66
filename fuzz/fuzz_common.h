#pragma once
// Shared body of the libFuzzer harnesses (issue 7): one reader, then the validation that
// read_mesh runs after it. The only exception a reader or the validation may throw on bad
// bytes is InputError; anything else (std::out_of_range, bad_alloc, ...) escapes and
// libFuzzer reports it as a crash, as it does for sanitizer findings.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/polygon_soup.h"
#include "io/validate.h"
#include "mrfmesh/errors.h"

namespace mrfmesh::fuzz {

using Parser = io::PolygonSoup (*)(const std::string&, const std::string&);  // with the attributes kept

inline int run_one(Parser parse, const char* path, int vertex_base, const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.empty()) return 0;  // read_mesh rejects an empty file before any parser runs
  try {
    io::PolygonSoup soup = parse(path, bytes);
    // The attributes follow the repairs as read_mesh_with_attributes makes them follow.
    const MeshAttributes raw = soup.attributes;
    ReadReport report;
    io::SourceMap sources;
    Mesh mesh = io::soup_to_mesh(std::move(soup), path, vertex_base, &report, &sources);
    for (const Attribute& a : raw.vertex)
      if (reindexed(a, sources.vertex).size() != mesh.num_vertices()) __builtin_trap();
    for (const Attribute& a : raw.face)
      if (reindexed(a, sources.face).size() != mesh.num_faces()) __builtin_trap();
  } catch (const InputError&) {
    // a clear refusal is the expected outcome for most inputs
  }
  return 0;
}

}  // namespace mrfmesh::fuzz
