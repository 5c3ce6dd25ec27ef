#include "tools/plot_command.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tools/fidelity_levels.h"
#include "tools/run_command.h"
#include "viz/display.h"

namespace vpsim {

std::string PlotUsage() {
  return R"(usage: vpsim plot frames FRAMES.csv [--out DIR] [--title T]
       vpsim plot error-time DATA.csv --out FILE.png [--title T] [--y-title T]
       vpsim plot fidelity [--mesh M] [--chip C] [--mode M] [--frames N]
                           [--tolerances A,B,...] [--model fit.json] [--out DIR]

VTK charts to PNG, drawn off screen (viz/README.md).

  frames       from vpsim run's frames.csv: DIR/bus_bytes.png (float32 and
               fixed point), DIR/lane_occupancy.png and DIR/cycles.png (float32
               and fixed point) per frame; DIR defaults to the CSV's folder
  error-time   from a CSV whose header starts label,seconds,error (further
               columns are ignored): one series per label, a log-log scatter
               of error against simulator run time in seconds; --y-title names
               the error and its unit (default "error")
  fidelity     runs the fidelity levels cycle, approximate and, with --model
               (a fit.json of vpsim fit), fitted, at each tolerance (default
               0.25,1,4 px) on the mesh (default the bundled bunny, --chip
               geforce2, --mode view-dependent, 12 frames, 1024x1024), and
               writes (default DIR vpsim-plot):
                 DIR/fidelity_levels.csv: per level and tolerance, seconds =
                   the median simulator CPU seconds per frame (draws to
                   swap, this thread only), screen_error_px =
                   the run's largest screen error (empty for fitted, which
                   computes no vertices), cycle_error_pct and
                   max_cycle_error_pct = mean and largest |level - cycle| /
                   cycle frame cycles over the frames (0 for cycle, the
                   reference), mean_frame_cycles
                 DIR/cycle_error_time.png: cycle error against run time, a
                   series per level other than cycle, a point per tolerance
                 DIR/screen_error_time.png: screen error against run time,
                   approximate and cycle

Charts need an X display (VTK renders off screen through one): run under
`xvfb-run -a vpsim plot ...`. Without one, frames and error-time fail (exit
status 1: a chart is all they make); fidelity writes its CSV, says the charts
need a display and exits 0.
)";
}

namespace {

Status ParseList(const std::string& value, std::vector<double>* out) {
  out->clear();
  std::stringstream in(value);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || errno != 0 ||
        !(v >= 1.0 / 65536 && v <= 1e6)) {
      return Status::Error("vpsim plot: --tolerances " + value + ": '" + item +
                           "' is not a tolerance in [2^-16, 1e6] px");
    }
    out->push_back(v);
  }
  if (out->empty())
    return Status::Error("vpsim plot: --tolerances: empty list");
  return Status::Ok();
}

std::string FolderOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

Status ParsePlotOptions(int argc, const char* const* argv, PlotOptions* options,
                        bool* help) {
  PlotOptions o;
  *help = false;
  int i = 1;
  if (argc < 2)
    return Status::Error(
        "vpsim plot: which plot? frames, error-time or fidelity");
  o.what = argv[i++];
  if (o.what == "--help" || o.what == "-h") {
    *help = true;
    return Status::Ok();
  }
  if (o.what != "frames" && o.what != "error-time" && o.what != "fidelity") {
    return Status::Error("vpsim plot: unknown plot '" + o.what +
                         "' (frames, error-time or fidelity)");
  }
  for (; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return Status::Ok();
    }
    if (!flag.starts_with("-")) {
      if (o.what == "fidelity" || !o.input.empty()) {
        return Status::Error("vpsim plot " + o.what + ": unexpected argument " +
                             flag);
      }
      o.input = flag;
      continue;
    }
    if (i + 1 >= argc)
      return Status::Error("vpsim plot: " + flag + " needs a value");
    const std::string value = argv[++i];
    const bool fidelity = o.what == "fidelity";
    if (flag == "--out") {
      o.out = value;
    } else if (flag == "--title") {
      o.title = value;
    } else if (flag == "--y-title" && o.what == "error-time") {
      o.y_title = value;
    } else if (flag == "--mesh" && fidelity) {
      o.levels.mesh = value;
    } else if (flag == "--chip" && fidelity) {
      o.levels.chip = value;
    } else if (flag == "--model" && fidelity) {
      o.levels.model = value;
    } else if (flag == "--mode" && fidelity) {
      if (value != "uniform" && value != "view-dependent" &&
          value != "float32") {
        return Status::Error("vpsim plot: --mode " + value +
                             ": expected uniform, view-dependent or float32");
      }
      o.levels.mode = value;
    } else if (flag == "--frames" && fidelity) {
      char* end = nullptr;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || v < 1 || v > 100000) {
        return Status::Error("vpsim plot: --frames " + value +
                             ": expected 1..100000");
      }
      o.levels.frames = int(v);
    } else if (flag == "--tolerances" && fidelity) {
      if (Status s = ParseList(value, &o.levels.tolerances); !s.ok()) return s;
    } else {
      return Status::Error("vpsim plot " + o.what + ": unknown option " + flag +
                           " (see vpsim plot --help)");
    }
  }
  if (o.what != "fidelity" && o.input.empty()) {
    return Status::Error("vpsim plot " + o.what +
                         ": which CSV? (see vpsim plot --help)");
  }
  if (o.what == "error-time" && o.out.empty()) {
    return Status::Error("vpsim plot error-time: --out FILE.png is required");
  }
  if (o.what == "frames" && o.out.empty()) o.out = FolderOf(o.input);
  if (o.what == "fidelity" && o.out.empty()) o.out = "vpsim-plot";
  *options = o;
  return Status::Ok();
}

Status Plot(const PlotOptions& options, PlotResult* result) {
  result->written.clear();
  result->picture_message.clear();
  if (options.what == "frames") {
    viz::FrameSeries frames;
    if (Status s = viz::ReadFramesCsv(options.input, &frames); !s.ok()) {
      return Status::Error("vpsim plot frames: " + s.message());
    }
    if (Status s = viz::WriteFrameCharts(frames, options.title, options.out,
                                         &result->written);
        !s.ok()) {
      return Status::Error("vpsim plot frames: " + s.message());
    }
    return Status::Ok();
  }
  if (options.what == "error-time") {
    std::vector<viz::ErrorTimePoint> points;
    if (Status s = viz::ReadErrorTimeCsv(options.input, &points); !s.ok()) {
      return Status::Error("vpsim plot error-time: " + s.message());
    }
    const std::string title = options.title.empty()
                                  ? "Error against simulator run time"
                                  : options.title;
    if (Status s = viz::WriteErrorTimeChart(points, title, options.y_title,
                                            options.out);
        !s.ok()) {
      return Status::Error("vpsim plot error-time: " + s.message());
    }
    result->written.push_back(options.out);
    return Status::Ok();
  }
  // fidelity: the same runs at each level and tolerance.
  if (mkdir(options.out.c_str(), 0755) != 0 && errno != EEXIST) {
    return Status::Error("vpsim plot fidelity: cannot create " + options.out +
                         ": " + std::strerror(errno));
  }
  const FidelityLevelsSpec& spec = options.levels;
  if (Status s = MeasureFidelityLevels(spec, &result->levels); !s.ok()) {
    return Status::Error("vpsim plot fidelity: " + s.message());
  }
  const std::string csv_path = options.out + "/fidelity_levels.csv";
  if (Status s = WriteFidelityLevelsCsv(result->levels, csv_path); !s.ok()) {
    return Status::Error("vpsim plot fidelity: " + s.message());
  }
  result->written.push_back(csv_path);
  const std::string cycle_png = options.out + "/cycle_error_time.png";
  const std::string screen_png = options.out + "/screen_error_time.png";
  std::string why;
  if (!viz::DisplayAvailable(&why)) {
    result->picture_message = "vpsim plot fidelity: " + cycle_png + " and " +
                              screen_png + " not written: " +
                              viz::NoDisplayMessage(why) + " (" + csv_path +
                              " was written)";
    return Status::Ok();
  }
  const std::string setting = spec.mode + ", " + spec.chip + ", " +
                              std::to_string(spec.frames) + " frames";
  const std::vector<viz::ErrorTimePoint> cycle_points =
      CycleErrorPoints(result->levels);
  if (!cycle_points.empty()) {
    // The reference cannot sit on a log error axis; its run time goes in
    // the title instead.
    double lo = 0, hi = 0;
    for (const FidelityLevelPoint& p : result->levels) {
      if (p.level != "cycle") continue;
      lo = lo == 0 ? p.seconds_per_frame : std::min(lo, p.seconds_per_frame);
      hi = std::max(hi, p.seconds_per_frame);
    }
    char reference[96];
    std::snprintf(reference, sizeof reference,
                  "; cycle level, the reference: %.3g-%.3g s", lo, hi);
    const std::string title =
        options.title.empty()
            ? "Frame-cycle error against the cycle level (" + setting +
                  reference + ")"
            : options.title;
    if (Status s = viz::WriteErrorTimeChart(
            cycle_points, title, "mean |cycles - cycle level| (%)", cycle_png);
        !s.ok()) {
      return Status::Error("vpsim plot fidelity: " + s.message());
    }
    result->written.push_back(cycle_png);
  }
  const std::string title =
      options.title.empty() ? "Screen error against simulator time per frame (" +
                                  setting + ")"
                            : options.title;
  if (Status s = viz::WriteErrorTimeChart(ScreenErrorPoints(result->levels),
                                          title, "max screen error (px)",
                                          screen_png);
      !s.ok()) {
    return Status::Error("vpsim plot fidelity: " + s.message());
  }
  result->written.push_back(screen_png);
  return Status::Ok();
}

}  // namespace vpsim
