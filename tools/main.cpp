// vpsim: the command-line program. `vpsim run` is the main job.
#include <cstdio>
#include <cstring>
#include <string>

#include "report/report_command.h"
#include "tools/fit_command.h"
#include "tools/plot_command.h"
#include "tools/run_command.h"
#include "tools/sweep_command.h"
#include "tools/trace_commands.h"

namespace {

const char kUsage[] = R"(usage: vpsim COMMAND [options]

commands:
  run      simulate an orbiting camera around a mesh on the chip model and
           report bus bytes, lanes, cycles and screen error per frame
           (vpsim run --help), or draw a scene file: vpsim run SCENE.yaml
           (scenes/README.md)
  record   do what `vpsim run` does and record its driver API calls to a
           trace file (vpsim record --help)
  replay   play a trace back through any chip configuration and report the
           same statistics per frame (vpsim replay --help)
  report   run the paper's experiments and write an HTML page with its Tables
           1-3 and Figures 8-9 reproduced on the chip model, beside the
           paper's numbers (vpsim report --help)
  sweep    run a grid of workloads x chips x precision settings into one
           results table, resumable, over MPI ranks under mpirun
           (vpsim sweep --help, sweep/README.md)
  fit      fit a throughput model of frame cycles (Ceres) to a sweep's
           results table or to runs it makes itself; parameters with
           errors, held-out error, fit.json (vpsim fit --help)
  plot     VTK charts to PNG: a run's bus bytes, lanes and cycles per frame,
           error against simulator run time (vpsim plot --help); pictures
           of the bits per vertex are vpsim run --picture-frame K
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "run") {
    vpsim::RunOptions options;
    bool help = false;
    vpsim::Status s = vpsim::ParseRunOptions(argc - 1, argv + 1, &options, &help);
    if (help) {
      std::fputs(vpsim::RunUsage().c_str(), stdout);
      return 0;
    }
    if (s.ok()) {
      vpsim::RunResult result;
      s = vpsim::Run(options, &result);
    }
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    return 0;
  }
  if (command == "report") {
    vpsim::report::ReportOptions options;
    bool help = false;
    vpsim::Status s = vpsim::report::ParseReportOptions(argc - 1, argv + 1, &options, &help);
    if (help) {
      std::fputs(vpsim::report::ReportUsage().c_str(), stdout);
      return 0;
    }
    vpsim::report::ReportResult result;
    if (s.ok()) s = vpsim::report::Report(options, &result);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    std::printf("vpsim report: wrote %s and %s in %.1f s\n", result.index_html.c_str(),
                result.report_json.c_str(), result.seconds);
    return 0;
  }
  if (command == "sweep") return vpsim::SweepCommand(argc - 1, argv + 1);
  if (command == "plot") {
    vpsim::PlotOptions options;
    bool help = false;
    vpsim::Status s = vpsim::ParsePlotOptions(argc - 1, argv + 1, &options, &help);
    if (help) {
      std::fputs(vpsim::PlotUsage().c_str(), stdout);
      return 0;
    }
    vpsim::PlotResult result;
    if (s.ok()) s = vpsim::Plot(options, &result);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    if (!result.levels.empty()) {
      std::printf("%-12s %9s %14s %16s %13s %13s\n", "level", "tol px", "s/frame (med)",
                  "max screen px", "cycle err %", "max err %");
      for (const vpsim::FidelityLevelPoint& p : result.levels) {
        std::printf("%-12s %9.4g %14.4g %16.4g %13.4g %13.4g\n", p.level.c_str(),
                    p.tolerance_px, p.seconds_per_frame, p.max_screen_error_px,
                    p.cycle_error_pct, p.max_cycle_error_pct);
      }
    }
    for (const std::string& path : result.written) std::printf("wrote %s\n", path.c_str());
    if (!result.picture_message.empty()) {
      std::fprintf(stderr, "%s\n", result.picture_message.c_str());
    }
    return 0;
  }
  if (command == "record" || command == "replay") {
    bool help = false;
    vpsim::Status s;
    if (command == "record") {
      vpsim::RecordOptions options;
      s = vpsim::ParseRecordOptions(argc - 1, argv + 1, &options, &help);
      if (help) {
        std::fputs(vpsim::RecordUsage().c_str(), stdout);
        return 0;
      }
      vpsim::RecordResult result;
      if (s.ok()) s = vpsim::Record(options, &result);
    } else {
      vpsim::ReplayCommandOptions options;
      s = vpsim::ParseReplayOptions(argc - 1, argv + 1, &options, &help);
      if (help) {
        std::fputs(vpsim::ReplayUsage().c_str(), stdout);
        return 0;
      }
      vpsim::ReplayResult result;
      if (s.ok()) s = vpsim::ReplayCommand(options, &result);
    }
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    return 0;
  }
  if (command == "fit") {
    vpsim::FitCommandOptions options;
    bool help = false;
    vpsim::Status s = vpsim::ParseFitOptions(argc - 1, argv + 1, &options, &help);
    if (help) {
      std::fputs(vpsim::FitUsage().c_str(), stdout);
      return 0;
    }
    vpsim::fit::FitResult result;
    if (s.ok()) s = vpsim::FitCommand(options, &result);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    return 0;
  }
  std::fprintf(stderr, "vpsim: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 2;
}
