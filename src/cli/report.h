#pragma once
// Distances as JSON and as a table: one format for `compare` and for `demo`.

#include <nlohmann/json.hpp>
#include <string>

#include "mrfmesh/distance.h"

namespace mrfmesh::cli {

/// Keys hausdorff, mean, rms (symmetric, absolute) and *_l (divided by the reference's mean
/// edge length); the two directions as nested objects; normal_error_deg when defined.
nlohmann::json comparison_json(const Comparison& c);

/// A short human-readable table of the same numbers.
std::string comparison_table(const Comparison& c);

}  // namespace mrfmesh::cli
