#include "mrfmesh/trace.h"

#include <fmt/format.h>

#include "io/atomic_file.h"

namespace mrfmesh {

const std::vector<TraceColumn<SweepRecord>>& vertex_trace_columns() {
  using R = SweepRecord;
  static const std::vector<TraceColumn<R>> columns = {
      {"sweep", [](const R& r) { return double(r.sweep); }},
      {"temperature", [](const R& r) { return r.temperature; }},
      {"likelihood", [](const R& r) { return r.energy.likelihood; }},
      {"smoothness", [](const R& r) { return r.energy.smoothness; }},
      {"total", [](const R& r) { return r.energy.total(); }},
      {"accepted", [](const R& r) { return double(r.accepted); }},
      {"accepted_fraction", [](const R& r) { return r.accepted_fraction; }}};
  return columns;
}

const std::vector<TraceColumn<CoupledSweepRecord>>& coupled_trace_columns() {
  using R = CoupledSweepRecord;
  static const std::vector<TraceColumn<R>> columns = {
      {"sweep", [](const R& r) { return double(r.sweep); }},
      {"likelihood", [](const R& r) { return r.likelihood; }},
      {"smoothness", [](const R& r) { return r.smoothness; }},
      {"sharpness", [](const R& r) { return r.sharpness; }},
      {"support", [](const R& r) { return r.support; }},
      {"total", [](const R& r) { return r.total(); }},
      {"updated_vertices", [](const R& r) { return double(r.updated_vertices); }},
      {"changed_edges", [](const R& r) { return double(r.changed_edges); }},
      {"detected", [](const R& r) { return double(r.detected); }},
      {"t_v", [](const R& r) { return r.t_v; }},
      {"t_e", [](const R& r) { return r.t_e; }}};
  return columns;
}

const std::vector<TraceColumn<NormalMrfRound>>& normal_field_trace_columns() {
  using R = NormalMrfRound;
  static const std::vector<TraceColumn<R>> columns = {
      {"round", [](const R& x) { return double(x.round); }},
      {"phi0", [](const R& x) { return x.phi0; }},
      {"normal_energy", [](const R& x) { return x.normal_energy; }},
      {"ridge_edges", [](const R& x) { return double(x.ridge_edges); }},
      {"mean_displacement", [](const R& x) { return x.mean_displacement; }},
      {"normal_move", [](const R& x) { return x.normal_move; }},
      {"ridge_vertices", [](const R& x) { return double(x.ridge_vertices); }},
      {"curve_vertices", [](const R& x) { return double(x.curve_vertices); }},
  };
  return columns;
}

const std::vector<TraceColumn<EdgeSweepStats>>& ridge_trace_columns() {
  using R = EdgeSweepStats;
  static const std::vector<TraceColumn<R>> columns = {
      {"sweep", [](const R& r) { return double(r.sweep); }},
      {"temperature", [](const R& r) { return r.temperature; }},
      {"sharpness", [](const R& r) { return r.energy.sharpness; }},
      {"support", [](const R& r) { return r.energy.support; }},
      {"total", [](const R& r) { return r.energy.total(); }},
      {"changed", [](const R& r) { return double(r.changed); }},
      {"flipped", [](const R& r) { return double(r.flipped); }},
      {"detected", [](const R& r) { return double(r.detected); }}};
  return columns;
}

template <class Row>
void write_trace_csv(const std::string& path, const std::vector<Row>& rows, const std::vector<TraceColumn<Row>>& columns) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c].name;
    out << '\n';
    for (const Row& r : rows) {
      // {:.17g} writes integral values (sweeps, counts) as plain integers.
      for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << fmt::format("{:.17g}", columns[c].value(r));
      out << '\n';
    }
  });
}

template void write_trace_csv(const std::string&, const std::vector<SweepRecord>&,
                              const std::vector<TraceColumn<SweepRecord>>&);
template void write_trace_csv(const std::string&, const std::vector<CoupledSweepRecord>&,
                              const std::vector<TraceColumn<CoupledSweepRecord>>&);
template void write_trace_csv(const std::string&, const std::vector<NormalMrfRound>&,
                              const std::vector<TraceColumn<NormalMrfRound>>&);
template void write_trace_csv(const std::string&, const std::vector<EdgeSweepStats>&,
                              const std::vector<TraceColumn<EdgeSweepStats>>&);

void write_trace_csv(const std::string& path, const std::vector<SweepRecord>& trace) {
  write_trace_csv(path, trace, vertex_trace_columns());
}

void write_coupled_trace_csv(const std::string& path, const std::vector<CoupledSweepRecord>& trace) {
  write_trace_csv(path, trace, coupled_trace_columns());
}

void write_ridge_trace_csv(const std::string& path, const std::vector<EdgeSweepStats>& trace) {
  write_trace_csv(path, trace, ridge_trace_columns());
}

}  // namespace mrfmesh
