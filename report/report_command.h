// `vpsim report`: one command that runs the workloads (report/measurements.h)
// and writes DIR/index.html (self-contained) and DIR/report.json: the
// paper's Table 1 per mesh, Tables 2 and 3, Figures 8 and 9, bus bytes per
// frame, the fitted models and the pictures (report/sections.h), every
// number from the runs it makes except the paper's, which are labelled.
#ifndef VPSIM_REPORT_REPORT_COMMAND_H_
#define VPSIM_REPORT_REPORT_COMMAND_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "report/measurements.h"

namespace vpsim::report {

struct ReportOptions {
  // Empty: the shared meshes when ../shared/data/meshes exists (bunny,
  // dragon, DHFR surface: the paper's Table 1 models we have), else the
  // bundled bunny.
  std::vector<std::string> meshes;
  std::string out_dir = "vpsim-report";
  bool small = false;  // CI: bundled bunny, 2 frames, 256x256
  bool quiet = false;  // no progress lines on stderr
  ReportSettings settings;
  std::string command_line;  // as typed, shown on the page
};

// argv[0] is "report". --help prints the usage to stdout and sets *help.
Status ParseReportOptions(int argc, const char* const* argv, ReportOptions* options,
                          bool* help);
std::string ReportUsage();
// The meshes a report without --meshes uses.
std::vector<std::string> DefaultReportMeshes(bool small);

struct ReportResult {
  std::string index_html, report_json;  // paths written
  double seconds = 0;                   // the whole command
  Measurements measurements;
};

Status Report(const ReportOptions& options, ReportResult* result);

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_REPORT_COMMAND_H_
