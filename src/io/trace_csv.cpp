#include "mrfmesh/trace.h"

#include <fmt/format.h>

#include "io/atomic_file.h"

namespace mrfmesh {

void write_trace_csv(const std::string& path, const std::vector<SweepRecord>& trace) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "sweep,temperature,likelihood,smoothness,total,accepted,accepted_fraction\n";
    for (const SweepRecord& r : trace)
      out << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g}\n", r.sweep, r.temperature, r.energy.likelihood,
                         r.energy.smoothness, r.energy.total(), r.accepted, r.accepted_fraction);
  });
}

}  // namespace mrfmesh
