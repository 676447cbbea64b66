#pragma once
// The per-sweep trace as CSV, like the plots of thesis Figs. 7.2-7.11.

#include <string>
#include <vector>

#include "mrfmesh/smooth.h"

namespace mrfmesh {

/// Columns: sweep,temperature,likelihood,smoothness,total,accepted,accepted_fraction.
/// Row 0 is the input state. Written atomically; throws InputError on failure.
void write_trace_csv(const std::string& path, const std::vector<SweepRecord>& trace);

}  // namespace mrfmesh
