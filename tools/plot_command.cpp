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

#include "tools/run_command.h"
#include "viz/display.h"

namespace vpsim {

std::string PlotUsage() {
  return R"(usage: vpsim plot frames FRAMES.csv [--out DIR] [--title T]
       vpsim plot error-time DATA.csv --out FILE.png [--title T] [--y-title T]
       vpsim plot fidelity [--mesh M] [--mode M] [--frames N]
                           [--tolerances A,B,...] [--out DIR]

VTK charts to PNG, drawn off screen (viz/README.md).

  frames       from vpsim run's frames.csv: DIR/bus_bytes.png (float32 and
               fixed point), DIR/lane_occupancy.png and DIR/cycles.png (float32
               and fixed point) per frame; DIR defaults to the CSV's folder
  error-time   from a CSV whose header starts label,seconds,error (further
               columns are ignored): one series per label, a log-log scatter
               of error against simulator run time in seconds; --y-title names
               the error and its unit (default "error")
  fidelity     runs the fidelity levels approximate and cycle at each
               tolerance (default 0.25,1,4 px) on the mesh (default the
               bundled bunny, --mode view-dependent, 12 frames, 1024x1024) and
               writes DIR/error_time.csv (label = fidelity level, seconds =
               median simulator seconds per frame, error = the run's largest
               screen error in pixels, tolerance_px, cycle_error_pct = mean
               |approximate - cycle| / cycle frame cycles in percent, measured
               in the cycle run) and DIR/error_time.png (default DIR
               vpsim-plot)

Charts need an X display (VTK renders off screen through one): run under
`xvfb-run -a vpsim plot ...`. Without one, frames and error-time fail (exit
status 1: a chart is all they make); fidelity writes its CSV, says the chart
needs a display and exits 0.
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
      o.mesh = value;
    } else if (flag == "--mode" && fidelity) {
      if (value != "uniform" && value != "view-dependent" &&
          value != "float32") {
        return Status::Error("vpsim plot: --mode " + value +
                             ": expected uniform, view-dependent or float32");
      }
      o.mode = value;
    } else if (flag == "--frames" && fidelity) {
      char* end = nullptr;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || v < 1 || v > 100000) {
        return Status::Error("vpsim plot: --frames " + value +
                             ": expected 1..100000");
      }
      o.frames = int(v);
    } else if (flag == "--tolerances" && fidelity) {
      if (Status s = ParseList(value, &o.tolerances); !s.ok()) return s;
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
  struct Row {
    std::string label;
    double seconds, error, tolerance, cycle_error_pct;
  };
  std::vector<Row> rows;
  for (const double tolerance : options.tolerances) {
    double cycle_error_pct = 0;
    std::vector<Row> level_rows;
    for (const char* level : {"approximate", "cycle"}) {
      RunOptions run;
      run.mesh = options.mesh;
      run.mode = options.mode;
      run.frames = options.frames;
      run.tolerance_px = tolerance;
      run.fidelity = level;
      run.out_dir = "";
      run.quiet = true;
      RunResult r;
      if (Status s = Run(run, &r); !s.ok()) {
        return Status::Error("vpsim plot fidelity: " + std::string(level) +
                             " at " + std::to_string(tolerance) +
                             " px: " + s.message());
      }
      // The median frame: frame 0 also builds the octree and uploads the
      // indices, and the host is shared; the median is what a frame costs.
      std::vector<double> seconds;
      double diff = 0;
      for (const FrameResult& f : r.frames) {
        seconds.push_back(f.simulator_seconds);
        if (f.stats.frame_cycles > 0 && f.approximate_frame_cycles > 0) {
          diff += std::fabs(double(f.approximate_frame_cycles) -
                            double(f.stats.frame_cycles)) /
                  double(f.stats.frame_cycles);
        }
      }
      const double frames = double(r.frames.size());
      if (std::string(level) == "cycle")
        cycle_error_pct = 100.0 * diff / frames;
      std::sort(seconds.begin(), seconds.end());
      const size_t m = seconds.size() / 2;
      const double median = seconds.size() % 2 == 1
                                ? seconds[m]
                                : 0.5 * (seconds[m - 1] + seconds[m]);
      level_rows.push_back({level, median, r.max_error_px(), tolerance, 0});
    }
    for (Row& row : level_rows) {
      row.cycle_error_pct = row.label == "approximate" ? cycle_error_pct : 0.0;
      rows.push_back(row);
    }
  }
  const std::string csv_path = options.out + "/error_time.csv";
  {
    std::ofstream csv(csv_path);
    if (!csv)
      return Status::Error("vpsim plot fidelity: cannot write " + csv_path);
    csv.precision(9);
    csv << "label,seconds,error,tolerance_px,cycle_error_pct\n";
    for (const Row& row : rows) {
      csv << row.label << ',' << row.seconds << ',' << row.error << ','
          << row.tolerance << ',' << row.cycle_error_pct << '\n';
      result->points.push_back({row.label, row.seconds, row.error});
    }
    if (!csv)
      return Status::Error("vpsim plot fidelity: writing " + csv_path +
                           " failed");
  }
  result->written.push_back(csv_path);
  std::string why;
  const std::string png = options.out + "/error_time.png";
  if (!viz::DisplayAvailable(&why)) {
    result->picture_message = "vpsim plot fidelity: " + png +
                              " not written: " + viz::NoDisplayMessage(why) +
                              " (" + csv_path + " was written)";
    return Status::Ok();
  }
  const std::string title =
      options.title.empty()
          ? "Screen error against simulator time per frame (" + options.mode +
                ", tolerances as given)"
          : options.title;
  if (Status s = viz::WriteErrorTimeChart(result->points, title,
                                          "max screen error (px)", png);
      !s.ok()) {
    return Status::Error("vpsim plot fidelity: " + s.message());
  }
  result->written.push_back(png);
  return Status::Ok();
}

}  // namespace vpsim
