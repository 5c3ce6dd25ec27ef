// The per-frame charts of a run (viz/charts.h) from its RunResult: what
// `vpsim run --charts` and the report call.
#ifndef VPSIM_TOOLS_RUN_CHARTS_H_
#define VPSIM_TOOLS_RUN_CHARTS_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "viz/charts.h"

namespace vpsim {

struct RunResult;

viz::FrameSeries FrameSeriesOf(const RunResult& result);

// DIR/bus_bytes.png, lane_occupancy.png, cycles.png (viz::WriteFrameCharts);
// needs a display (viz/display.h).
Status WriteRunCharts(const RunResult& result, const std::string& subtitle,
                      const std::string& dir,
                      std::vector<std::string>* written);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_RUN_CHARTS_H_
