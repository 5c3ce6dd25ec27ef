#include "tools/fidelity_levels.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "fit/model_file.h"
#include "tools/run_command.h"

namespace vpsim {

namespace {

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t m = values.size() / 2;
  return values.size() % 2 == 1 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

std::string ToleranceText(double tolerance_px) {
  std::ostringstream text;
  text << tolerance_px << " px";
  return text.str();
}

}  // namespace

Status MeasureFidelityLevels(const FidelityLevelsSpec& spec,
                             std::vector<FidelityLevelPoint>* points) {
  points->clear();
  if (!spec.model.empty()) {
    // Before any run: a bad file should not cost the other levels' runs.
    fit::ThroughputModel model;
    if (Status s = fit::ReadModelFile(spec.model, &model); !s.ok()) {
      return Status::Error("--model: " + s.message());
    }
  }
  std::vector<std::string> levels = {"cycle", "approximate"};
  if (!spec.model.empty()) levels.push_back("fitted");
  for (const double tolerance : spec.tolerances) {
    std::vector<uint64_t> reference;  // the cycle level's frame cycles
    std::vector<FidelityLevelPoint> at_tolerance;
    for (const std::string& level : levels) {
      RunOptions run;
      run.mesh = spec.mesh;
      run.chip = spec.chip;
      run.mode = spec.mode;
      run.frames = spec.frames;
      run.width = spec.width;
      run.height = spec.height;
      run.lights = spec.lights;
      run.colour_bits = spec.colour_bits;
      run.tolerance_px = tolerance;
      run.fidelity = level;
      if (level == "fitted") run.model = spec.model;
      run.out_dir = "";
      run.quiet = true;
      RunResult r;
      if (Status s = Run(run, &r); !s.ok()) {
        return Status::Error(level + " level at " + ToleranceText(tolerance) +
                             ": " + s.message());
      }
      FidelityLevelPoint p;
      p.level = level;
      p.tolerance_px = tolerance;
      std::vector<double> seconds;
      double cycles = 0, error_sum = 0, error_max = 0;
      for (size_t f = 0; f < r.frames.size(); ++f) {
        const FrameResult& frame = r.frames[f];
        seconds.push_back(frame.simulator_cpu_seconds);
        cycles += double(frame.stats.frame_cycles);
        if (level == "cycle") {
          reference.push_back(frame.stats.frame_cycles);
          continue;
        }
        // The runs are deterministic and see the same frames, so frame f
        // of this level and of the cycle level are the same frame.
        if (f >= reference.size() || reference[f] == 0) {
          return Status::Error(level + " level at " +
                               ToleranceText(tolerance) + ": frame " +
                               std::to_string(f) +
                               " has no cycle-level cycles to compare with");
        }
        const double e = 100.0 *
                         std::fabs(double(frame.stats.frame_cycles) -
                                   double(reference[f])) /
                         double(reference[f]);
        error_sum += e;
        error_max = std::max(error_max, e);
      }
      const double frames = double(std::max<size_t>(r.frames.size(), 1));
      p.seconds_per_frame = Median(seconds);
      p.max_screen_error_px = level == "fitted"
                                  ? std::numeric_limits<double>::quiet_NaN()
                                  : r.max_error_px();
      p.cycle_error_pct = error_sum / frames;
      p.max_cycle_error_pct = error_max;
      p.mean_frame_cycles = cycles / frames;
      at_tolerance.push_back(p);
    }
    // The documented order: approximate, cycle, fitted.
    std::swap(at_tolerance[0], at_tolerance[1]);
    points->insert(points->end(), at_tolerance.begin(), at_tolerance.end());
  }
  return Status::Ok();
}

std::vector<viz::ErrorTimePoint> ScreenErrorPoints(
    const std::vector<FidelityLevelPoint>& points) {
  std::vector<viz::ErrorTimePoint> out;
  for (const FidelityLevelPoint& p : points) {
    if (std::isnan(p.max_screen_error_px)) continue;
    out.push_back({p.level, p.seconds_per_frame, p.max_screen_error_px});
  }
  return out;
}

std::vector<viz::ErrorTimePoint> CycleErrorPoints(
    const std::vector<FidelityLevelPoint>& points) {
  std::vector<viz::ErrorTimePoint> out;
  for (const FidelityLevelPoint& p : points) {
    // An exact prediction has no place on a log axis either.
    if (p.level == "cycle" || !(p.cycle_error_pct > 0)) continue;
    out.push_back({p.level, p.seconds_per_frame, p.cycle_error_pct});
  }
  return out;
}

Status WriteFidelityLevelsCsv(const std::vector<FidelityLevelPoint>& points,
                              const std::string& path) {
  std::ofstream csv(path);
  if (!csv) return Status::Error(path + ": cannot write");
  csv.precision(9);
  csv << "level,seconds,screen_error_px,tolerance_px,cycle_error_pct,"
         "max_cycle_error_pct,mean_frame_cycles\n";
  for (const FidelityLevelPoint& p : points) {
    csv << p.level << ',' << p.seconds_per_frame << ',';
    if (!std::isnan(p.max_screen_error_px)) csv << p.max_screen_error_px;
    csv << ',' << p.tolerance_px << ',' << p.cycle_error_pct << ','
        << p.max_cycle_error_pct << ',' << p.mean_frame_cycles << '\n';
  }
  csv.close();
  if (!csv) return Status::Error(path + ": writing failed");
  return Status::Ok();
}

}  // namespace vpsim
