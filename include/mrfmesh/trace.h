#pragma once
// Per-sweep traces, like the plots of thesis Figs. 7.2-7.11, 9.1-9.2 and 11.6. Each trace has
// one column table (name + value); the CSV writers and the Python module both read it, so a
// column is named and computed in one place.

#include <string>
#include <vector>

#include "mrfmesh/model_types.h"

namespace mrfmesh {

template <class Row>
struct TraceColumn {
  const char* name;
  double (*value)(const Row&);
};

/// sweep,temperature,likelihood,smoothness,total,accepted,accepted_fraction (vertex process).
const std::vector<TraceColumn<SweepRecord>>& vertex_trace_columns();
/// sweep,likelihood,smoothness,sharpness,support,total,updated_vertices,changed_edges,detected,t_v,t_e.
const std::vector<TraceColumn<CoupledSweepRecord>>& coupled_trace_columns();
/// round,phi0,normal_energy,ridge_edges,mean_displacement,normal_move,ridge_vertices,curve_vertices (the normal field,
/// the default's piecewise-flat model; normal_move: RMS move along the normals, l).
const std::vector<TraceColumn<NormalMrfRound>>& normal_field_trace_columns();
/// sweep,temperature,sharpness,support,total,changed,flipped,detected (edge process).
const std::vector<TraceColumn<EdgeSweepStats>>& ridge_trace_columns();

/// Writes rows as CSV with a header line, every value with 17 significant digits (counts print
/// as integers). Atomic; throws InputError on failure.
template <class Row>
void write_trace_csv(const std::string& path, const std::vector<Row>& rows, const std::vector<TraceColumn<Row>>& columns);

/// Trace as CSV: sweep,likelihood,smoothness,sharpness,support,total,updated_vertices,
/// changed_edges,detected,t_v,t_e. Atomic (io::write_file_atomically); InputError on failure.
void write_coupled_trace_csv(const std::string& path, const std::vector<CoupledSweepRecord>& trace);

/// Trace as CSV: sweep,temperature,sharpness,support,total,changed,flipped,detected. Atomic.
void write_ridge_trace_csv(const std::string& path, const std::vector<EdgeSweepStats>& trace);

/// The vertex-process trace as CSV (vertex_trace_columns). Row 0 is the input state.
void write_trace_csv(const std::string& path, const std::vector<SweepRecord>& trace);

}  // namespace mrfmesh
