// One sweep point's results: a row per frame of its own columns (frame, the
// workload's size, the error fields, every FrameResult::all_stats "group.name"
// in the order the chip lists them), as text cells in FormatNumber form, and
// the host time it took. The text form (SerializePoint) is the journal file of
// a finished point and what MPI ranks send to rank 0, so a point read back from
// either gives the table the same bytes as the run that made it.
#ifndef VPSIM_SWEEP_POINT_RESULT_H_
#define VPSIM_SWEEP_POINT_RESULT_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "sweep/grid.h"

namespace vpsim::sweep {

// The workload's size, after "frame": workload_vertices and
// workload_triangles (RunResult: a mesh's counts, or what a scene draws per
// frame, instances included).
const std::vector<std::string>& WorkloadColumns();

// The per-frame error fields, after WorkloadColumns() and before the
// statistics:
// max_error_px, rms_error_px, violations (vertices over the tolerance),
// object_rms, object_max (Table 1's object-space error), max_colour_lsb,
// colour_violations (lit points; 0 otherwise), kept_bits, limit_bits (mean
// bits sent per coordinate of the kept vertices, and the representation-only
// limit).
const std::vector<std::string>& ErrorColumns();

struct PointResult {
  int index = 0;
  std::string key;
  // "frame", WorkloadColumns(), ErrorColumns(), statistics.
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // one per frame
  // Host time, not deterministic (timings.csv only): the simulator's draw to
  // swap summed over the frames (FrameResult::simulator_seconds), and the
  // wall time of the whole vpsim::Run (loading, reference, checks).
  double simulator_seconds = 0;
  double wall_seconds = 0;
  int rank = 0;  // the MPI rank that ran it (0 without MPI)
  // Read back from the journal, not run by this sweep (not serialised).
  bool reused = false;
};

// Runs the point through vpsim::Run in this process (out_dir "", quiet).
// The error names the point's index and key.
Status RunPoint(const Point& point, int rank, PointResult* result);

// The journal text of a point: a header naming the point and the spec hash,
// the timings, the columns and the rows as CSV, and a closing "end" line (a
// file without it is incomplete).
std::string SerializePoint(const PointResult& result,
                           const std::string& spec_hash);
// Parses SerializePoint's text; `where` names the file (or rank) for errors.
// A different spec hash is an error.
Status ParsePoint(const std::string& text, const std::string& where,
                  const std::string& spec_hash, PointResult* result);

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_POINT_RESULT_H_
