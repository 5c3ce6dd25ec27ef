#include "tools/run_charts.h"

#include "tools/run_command.h"

namespace vpsim {

viz::FrameSeries FrameSeriesOf(const RunResult& result) {
  viz::FrameSeries f;
  for (const FrameResult& fr : result.frames) {
    f.frame.push_back(fr.frame);
    f.bus_bytes.push_back(double(fr.stats.bus_bytes));
    f.float32_bus_bytes.push_back(double(fr.stats.float32_bus_bytes));
    f.lane_occupancy.push_back(fr.stats.lane_occupancy);
    f.frame_cycles.push_back(double(fr.stats.frame_cycles));
    f.float32_frame_cycles.push_back(double(fr.stats.float32_frame_cycles));
  }
  return f;
}

Status WriteRunCharts(const RunResult& result, const std::string& subtitle,
                      const std::string& dir,
                      std::vector<std::string>* written) {
  return viz::WriteFrameCharts(FrameSeriesOf(result), subtitle, dir, written);
}

}  // namespace vpsim
