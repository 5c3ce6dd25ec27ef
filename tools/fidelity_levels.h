// The fidelity levels side by side (DESIGN.md, "Fidelity levels"; issue 7):
// the same workload run at each level and precision setting, with what each
// costs in simulator run time and what it gets wrong.
//
// A level's error is how far its frame cycles are from the cycle-level
// model's on the same frames (the cycle level is the reference, error 0);
// a precision setting's error is the largest screen error the chip's output
// makes against the double-precision reference. The timing levels share the
// driver and the chip's functional model, so approximate and cycle give the
// same screen error; the fitted level never computes vertices and has none.
//
// Used by `vpsim plot fidelity` (its CSVs and charts) and `vpsim report`
// (its fidelity-levels table).
#ifndef VPSIM_TOOLS_FIDELITY_LEVELS_H_
#define VPSIM_TOOLS_FIDELITY_LEVELS_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "viz/charts.h"

namespace vpsim {

struct FidelityLevelsSpec {
  std::string mesh;  // empty: the bundled bunny
  std::string chip = "geforce2";
  std::string mode = "view-dependent";
  int frames = 12;
  int width = 1024, height = 1024;
  int lights = 0;
  int colour_bits = 8;
  std::vector<double> tolerances = {0.25, 1, 4};  // px
  // fit.json of vpsim fit: adds the fitted level; empty leaves it out.
  std::string model;
};

struct FidelityLevelPoint {
  std::string level;  // approximate | cycle | fitted
  double tolerance_px = 0;
  // The median over frames of one frame's simulator CPU seconds (the
  // driver's and chip model's, draws to swap, on the calling thread:
  // FrameResult::simulator_cpu_seconds, so other processes on a shared
  // machine do not count): the first frame also builds the octree and
  // uploads the indices, so the median is what a frame costs.
  double seconds_per_frame = 0;
  // The largest screen error of any frame, px; NaN for the fitted level.
  double max_screen_error_px = 0;
  // Mean and largest |cycles - cycle-level cycles| / cycle-level cycles
  // over the frames, in percent; 0 for the cycle level.
  double cycle_error_pct = 0;
  double max_cycle_error_pct = 0;
  double mean_frame_cycles = 0;
};

// Runs every level at every tolerance, cycle first at each (the reference);
// points in the order tolerance, then approximate, cycle, fitted. An error
// names the level and tolerance of the run that failed.
Status MeasureFidelityLevels(const FidelityLevelsSpec& spec,
                             std::vector<FidelityLevelPoint>* points);

// The points as vpsim plot error-time reads them: label = level.
// Screen error: the levels that have one. Cycle error: the levels other
// than cycle (whose error is 0 by definition, which a log axis cannot show;
// nor can it show another level's point whose frames were all exact, so
// those are left out too).
std::vector<viz::ErrorTimePoint> ScreenErrorPoints(
    const std::vector<FidelityLevelPoint>& points);
std::vector<viz::ErrorTimePoint> CycleErrorPoints(
    const std::vector<FidelityLevelPoint>& points);

// One CSV of every point: level,seconds,screen_error_px,tolerance_px,
// cycle_error_pct,max_cycle_error_pct,mean_frame_cycles (screen error
// empty for the fitted level).
Status WriteFidelityLevelsCsv(const std::vector<FidelityLevelPoint>& points,
                              const std::string& path);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_FIDELITY_LEVELS_H_
