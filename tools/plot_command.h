// `vpsim plot`: VTK charts to PNG (issue 7, viz/charts.h).
//   vpsim plot frames FRAMES.csv [--out DIR] [--title T]
//   vpsim plot error-time DATA.csv --out FILE.png [--title T] [--y-title T]
//   vpsim plot fidelity [--mesh M] [--chip C] [--mode M] [--frames N]
//                       [--tolerances A,B,...] [--model fit.json] [--out DIR]
#ifndef VPSIM_TOOLS_PLOT_COMMAND_H_
#define VPSIM_TOOLS_PLOT_COMMAND_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "tools/fidelity_levels.h"
#include "viz/charts.h"

namespace vpsim {

struct PlotOptions {
  std::string what;   // frames | error-time | fidelity
  std::string input;  // the CSV of frames and error-time
  std::string out;    // frames, fidelity: a folder; error-time: the PNG
  std::string title;
  std::string y_title = "error";
  // fidelity: what to run (defaults: the bundled bunny, geforce2,
  // view-dependent, 12 frames, 0.25, 1 and 4 px, no fitted level).
  FidelityLevelsSpec levels;
};

struct PlotResult {
  std::vector<std::string> written;  // CSVs and PNGs
  // Without a display: what was not drawn and why (the CSV of `fidelity`
  // is still written); empty otherwise.
  std::string picture_message;
  std::vector<FidelityLevelPoint> levels;  // fidelity: the measured points
};

Status ParsePlotOptions(int argc, const char* const* argv, PlotOptions* options,
                        bool* help);
std::string PlotUsage();
Status Plot(const PlotOptions& options, PlotResult* result);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_PLOT_COMMAND_H_
