// Charts to PNG (issue 7), drawn by VTK's charts (vtkChartXY in a
// vtkContextView) off screen: the per-frame figures of a run (bus bytes,
// lane occupancy, cycles, float32 against fixed point) and error against
// simulator run time for fidelity levels and precision settings.
// Each needs a display (viz/display.h); without one it returns an error
// with NoDisplayMessage and writes nothing.
#ifndef VPSIM_VIZ_CHARTS_H_
#define VPSIM_VIZ_CHARTS_H_

#include <string>
#include <vector>

#include "core/status.h"

namespace vpsim::viz {

struct ChartSeries {
  std::string name;          // the legend's
  std::vector<double> x, y;  // same length; non-finite values are an error
};

struct ChartOptions {
  std::string title, x_title, y_title;
  int width = 900, height = 560;  // pixels
  bool points = false;            // markers and no lines (scatter), else lines
  bool log_x = false, log_y = false;  // then every value must be > 0
};

// One chart of the series (at least one, each with a point), colours in
// series order from a fixed palette.
Status WriteChart(const std::vector<ChartSeries>& series,
                  const ChartOptions& options, const std::string& png_path);

// vpsim run's frames.csv (tools/run_command.cpp), the columns charts use.
struct FrameSeries {
  std::vector<double> frame, bus_bytes, float32_bus_bytes, lane_occupancy,
      frame_cycles, float32_frame_cycles;
};
// Finds the columns by the header's names; a missing column, a short row or
// a value that is not a number is an error naming the file, line and column.
Status ReadFramesCsv(const std::string& path, FrameSeries* out);

// DIR/bus_bytes.png (float32 and fixed point), DIR/lane_occupancy.png and
// DIR/cycles.png (float32 and fixed point) per frame; `subtitle` (e.g. the
// mesh and mode) goes in each title. *written gets the paths.
Status WriteFrameCharts(const FrameSeries& frames, const std::string& subtitle,
                        const std::string& dir,
                        std::vector<std::string>* written);

// (simulator run time, error) pairs, one series per label: e.g. label the
// fidelity level, one point per tolerance. From a CSV whose header starts
// label,seconds,error (more columns are allowed and ignored).
struct ErrorTimePoint {
  std::string label;
  double seconds = 0;  // > 0
  double error = 0;    // > 0 (log axis)
};
Status ReadErrorTimeCsv(const std::string& path,
                        std::vector<ErrorTimePoint>* out);
// Log-log scatter, seconds across, error up; the axis titles name the units
// (y_title, e.g. "max screen error (px)").
Status WriteErrorTimeChart(const std::vector<ErrorTimePoint>& points,
                           const std::string& title, const std::string& y_title,
                           const std::string& png_path);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_CHARTS_H_
