// The grid of a sweep spec (sweep/spec.h): the Cartesian product of its axes
// in one canonical order, outermost first:
//   workloads, chips, modes, coherence, cull, lights, colour_bits,
//   tolerances_px, fidelity, width, height, distance_scale
// (the last varies fastest). Each point that runs gets an index (0, 1, ...
// in that order) and a key naming its values, e.g.
//   bundled/geforce2/view-dependent/spatial/cull-none/l0/c8/t1/approximate/128x128/d1
// Both are the same for the same spec on every machine and every rank.
//
// Combinations that make no sense are skipped, not refused, and counted by
// reason (Grid::skipped; `vpsim sweep` prints the counts):
//  - coherence or cull other than none with a mode other than view-dependent
//    (the driver only codes octree nodes in that mode): the point runs once,
//    as coherence none and cull none, and the other combinations are skips;
//  - a scene workload sets its own lights, viewport, tolerance, camera
//    distance, culling and coherence: those axes do not apply to it, its
//    point runs once per chip, mode and fidelity, and its cells of the other
//    axes are empty in the results table ('-' in the key).
// The limit (Spec::max_points) counts every combination, skipped or not.
#ifndef VPSIM_SWEEP_GRID_H_
#define VPSIM_SWEEP_GRID_H_

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "sweep/spec.h"
#include "tools/run_command.h"

namespace vpsim::sweep {

// The axis columns of the results table, in the canonical order.
const std::vector<std::string>& AxisColumns();

struct Point {
  int index = 0;
  std::string key;
  // The cells of AxisColumns() for this point: values as the spec wrote
  // them (workload, chip) or in FormatNumber form; "" where the axis does
  // not apply (a scene's lights, ...).
  std::vector<std::string> axis_cells;
  // What vpsim::Run gets: out_dir "" (nothing written), quiet.
  RunOptions options;
};

struct Grid {
  std::vector<Point> points;
  int64_t combinations = 0;  // the full Cartesian product
  // Reason -> how many combinations were skipped for it, in first-seen order.
  std::vector<std::pair<std::string, int64_t>> skipped;
  int64_t skipped_total() const;
};

// Refuses (naming the spec file and max_points) a product over
// spec.max_points before expanding anything.
Status ExpandGrid(const Spec& spec, Grid* grid);

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_GRID_H_
