// vpsim sweeps: the public API (`vpsim sweep`, tools/sweep_command.h, is one
// caller; the report and the throughput fits are others).
//
//   Spec spec;  ReadSpec("sweeps/ci.yaml", &spec);      // sweep/spec.h
//   Grid grid;  ExpandGrid(spec, &grid);                 // sweep/grid.h
//   SweepOptions o;  o.out_dir = "out";
//   SweepResult r;  RunSweep(spec, o, &r);               // r.table
//   ResultsTable t;  ReadResultsCsv("out/results.csv", &t);
//   t.Value(row, "timing.frame_cycles");                  //
//   sweep/results_table.h
//
// The results table has one row per (point, frame), in point index order
// then frame order, and these columns:
//   point, key               the point's index and key (sweep/grid.h)
//   AxisColumns()            workload ... distance_scale, "" where an axis
//                            does not apply to the point
//   frame, WorkloadColumns(), ErrorColumns()   sweep/point_result.h
//   statistics               every FrameResult::all_stats "group.name": the
//                            union over the points, in the order they first
//                            appear (point index order, then the chip's
//                            order); a point without one has an empty cell
//                            (null in JSON)
// timings.csv and any other CSV read back with ReadResultsCsv.
// The table is deterministic: the same spec gives the same bytes, from one
// process or many ranks, in one go or resumed. Host times are not, and go to
// timings.csv (point, key, rank, frames, simulator_seconds, wall_seconds,
// reused: 1 when the time is an earlier run's, read from the journal).
#ifndef VPSIM_SWEEP_SWEEP_H_
#define VPSIM_SWEEP_SWEEP_H_

#include <functional>
#include <string>
#include <vector>

#include "core/status.h"
#include "sweep/grid.h"
#include "sweep/mpi_session.h"
#include "sweep/point_result.h"
#include "sweep/results_table.h"
#include "sweep/spec.h"

namespace vpsim::sweep {

// A point finished in this process: run now, or read back from the journal.
struct PointEvent {
  const Point& point;
  const PointResult& result;
  bool reused = false;
  int done = 0;   // points this process has finished, this one included
  int total = 0;  // points this process has to finish
  int rank = 0;
};

struct SweepOptions {
  // The output folder (sweep/journal.h): journal, results.csv, results.json,
  // timings.csv. "" runs every point in memory, writes nothing and cannot
  // resume.
  std::string out_dir;
  // Delete the folder's journal and results first, even of another spec.
  bool restart = false;
  // Test hook: stop (SweepResult::stopped) after this many points run in
  // this process (0: never), as if killed between two points.
  int stop_after = 0;
  // Spread the points over the session's ranks (nullptr or an inactive
  // session: this process runs them all). Point i runs on rank i mod size:
  // a static round-robin in canonical order. Every rank must call RunSweep.
  const MpiSession* mpi = nullptr;
  // Called in this process as each of its points finishes.
  std::function<void(const PointEvent&)> on_point;
};

struct SweepResult {
  Grid grid;
  std::string spec_hash;  // CanonicalHash(CanonicalText(spec))
  // Over every rank (on rank 0; this process's own on the others).
  int points_run = 0;
  int points_reused = 0;
  // A rank stopped early (SweepOptions::stop_after): the table is not
  // complete and was not written.
  bool stopped = false;
  // Rank 0 only: the table, and every point's result in index order.
  ResultsTable table;
  std::vector<PointResult> points;
};

Status RunSweep(const Spec& spec, const SweepOptions& options,
                SweepResult* result);

// The results table of the given points (any subset, in index order).
ResultsTable AssembleTable(const Grid& grid,
                           const std::vector<PointResult>& points);
// The columns written as JSON strings in results.json; the others are
// numbers.
const std::vector<std::string>& TextColumns();

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_SWEEP_H_
