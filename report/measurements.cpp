#include "report/measurements.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "fit/model_file.h"
#include "tools/fit_command.h"

namespace vpsim::report {
namespace {

std::string MeshName(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  const size_t dot = name.find('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

RunOptions Base(const std::string& mesh, const ReportSettings& s) {
  RunOptions o;
  o.mesh = mesh;
  o.frames = s.frames;
  o.width = s.width;
  o.height = s.height;
  o.tolerance_px = s.tolerance_px;
  o.colour_bits = s.colour_bits;
  o.chip = s.chip;
  o.mode = s.mode;
  o.out_dir = "";
  o.quiet = true;
  return o;
}

TimedRun Timed(const RunOptions& o, bool progress, const std::string& what) {
  TimedRun t;
  t.options = o;
  const auto start = std::chrono::steady_clock::now();
  t.status = Run(o, &t.result);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) {
    std::fprintf(stderr, "vpsim report: %-48s %6.2f s%s\n", what.c_str(), t.seconds,
                 t.status.ok() ? "" : (" (" + t.status.message() + ")").c_str());
  }
  return t;
}

}  // namespace

std::vector<const FrameResult*> SteadyFrames(const RunResult& run) {
  std::vector<const FrameResult*> frames;
  for (const FrameResult& f : run.frames) {
    if (run.frames.size() > 1 && f.frame == 0) continue;
    frames.push_back(&f);
  }
  return frames;
}

double SumStat(const RunResult& run, const std::string& name) {
  double sum = 0;
  for (const FrameResult* f : SteadyFrames(run)) {
    bool found = false;
    for (const auto& [n, v] : f->all_stats) {
      if (n == name) {
        sum += v;
        found = true;
        break;
      }
    }
    if (!found) return std::numeric_limits<double>::quiet_NaN();
  }
  return sum;
}

double MeanStat(const RunResult& run, const std::string& name) {
  const size_t n = SteadyFrames(run).size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return SumStat(run, name) / double(n);
}

std::string RunFolder(const std::string& mesh_name, const std::string& mode) {
  return "runs/" + mesh_name + "-" + mode;
}

int PictureFrame(const ReportSettings& settings) { return settings.frames > 1 ? 1 : 0; }

Status Measure(const std::vector<std::string>& meshes, const ReportSettings& s,
               const std::string& out_dir, bool progress, Measurements* out) {
  const auto start = std::chrono::steady_clock::now();
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir + "/runs", ec);
    if (ec) {
      return Status::Error("vpsim report: cannot create " + out_dir + "/runs: " + ec.message());
    }
  }
  out->settings = s;
  out->meshes.clear();
  out->coherence.clear();
  out->lights.clear();
  for (const std::string& path : meshes) {
    MeshRuns m;
    m.path = path;
    m.name = MeshName(path);
    RunOptions o = Base(path, s);
    o.lights = s.lights;
    o.image_error = true;
    if (!out_dir.empty()) {
      o.out_dir = out_dir + "/" + RunFolder(m.name, o.mode);
      o.image_error_picture_frame = PictureFrame(s);
    }
    m.fixed = Timed(o, progress, m.name + " " + s.mode + ", lit, image error");
    if (!m.fixed.status.ok()) return m.fixed.status;
    o.mode = "float32";
    if (!out_dir.empty()) o.out_dir = out_dir + "/" + RunFolder(m.name, o.mode);
    o.image_error_picture_frame = -1;  // 3 MB a picture at 1024x1024: the fixed run only
    m.float32 = Timed(o, progress, m.name + " float32, lit, image error");
    if (!m.float32.status.ok()) return m.float32.status;
    RunOptions h = Base(path, s);
    h.mode = "view-dependent";
    if (!out_dir.empty()) {
      // The bits-per-vertex picture (viz/bits_picture.h, with its .vtp) and
      // the per-frame charts; without a display the run says so in
      // RunResult::picture_message and writes the rest.
      h.out_dir = out_dir + "/" + RunFolder(m.name, "view-dependent-unlit");
      h.picture_frame = PictureFrame(s);
      h.charts = true;
    }
    m.histogram = Timed(h, progress, m.name + " view-dependent, unlit");
    if (!m.histogram.status.ok()) return m.histogram.status;
    out->meshes.push_back(std::move(m));
  }
  if (out->meshes.empty()) return Status::Error("vpsim report: no meshes to run");
  const std::string& first = out->meshes[0].path;
  const std::string& first_name = out->meshes[0].name;
  for (int bits : s.output_bits) {
    for (const char* method : {"conventional", "spatial", "spatio-temporal"}) {
      CoherenceRun c;
      c.output_bits = bits;
      c.method = method;
      // Output precision n bits: positions accurate to 1 part in 2^n of the
      // window width, i.e. a tolerance of width / 2^n pixels.
      c.tolerance_px = std::ldexp(double(s.width), -bits);
      RunOptions o = Base(first, s);
      o.tolerance_px = c.tolerance_px;
      o.timing_only = true;  // only the operation counts are read
      if (c.method == "conventional") {
        o.mode = "uniform";
      } else {
        o.mode = "view-dependent";
        o.spatial = true;
        o.temporal = c.method == "spatio-temporal";
      }
      c.run = Timed(o, progress,
                    first_name + " " + method + " at " + std::to_string(bits) + " output bits");
      out->coherence.push_back(std::move(c));
    }
  }
  for (const std::string& chip : s.figure8_chips) {
    for (int lights = 1; lights <= 8; ++lights) {
      LightsRun l;
      l.chip = chip;
      l.lights = lights;
      RunOptions o = Base(first, s);
      o.chip = chip;
      o.lights = lights;
      o.timing_only = true;
      l.run = Timed(o, progress,
                    first_name + " " + chip + ", " + std::to_string(lights) + " lights");
      if (!l.run.status.ok()) return l.run.status;
      out->lights.push_back(std::move(l));
    }
  }
  if (s.fit_frames > 0) {
    const auto fit_start = std::chrono::steady_clock::now();
    FitDataOptions data;
    data.meshes = meshes;
    data.frames = s.fit_frames;
    data.progress = progress;
    // Few meshes and frames: settings chosen so that each chip's frames decide
    // every parameter, so that a held-out chip is still predicted.
    data.settings = ReportFitSettings();
    fit::ResultsTable table;
    FitRuns& f = out->fit;
    f.meshes = meshes.size();
    f.chips = data.chips.size();
    f.settings = data.settings.size();
    for (const FitSetting& setting : data.settings) f.grid.push_back(DescribeFitSetting(setting));
    f.grid_rationale =
        "Client-set 6 and 3 bits reach the 8- and 4-bit lanes and 3 colour bits put the wide "
        "lighting operands on 16-bit lanes, so that chips with fixed lane widths, not only "
        "bit-sliced and wide-simd, tell the transform, output and lighting terms apart; the "
        "costs the chip's configuration gives are held to their nominal values where the frames "
        "leave them undecided (three of the four chips share one bus).";
    f.status = GenerateFitTable(data, &table);
    if (f.status.ok()) {
      f.rows = table.row_count();
      fit::FitOptions fo;
      fo.configs_dir = ConfigsDir();
      f.status = fit::FitThroughputModel(table, fo, &f.result);
    }
    f.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  }
  if (s.fit_frames > 0) {
    // The fitted level beside the timing levels (issue 7): the model just
    // fitted, read back from fit.json in the report's folder as `vpsim run
    // --fidelity fitted --model` would read it.
    const auto fidelity_start = std::chrono::steady_clock::now();
    FidelityRuns& fr = out->fidelity;
    if (!out->fit.status.ok()) {
      fr.status = Status::Error("no fitted model: " + out->fit.status.message());
    } else {
      fr.model_path = out_dir.empty()
                          ? (std::filesystem::temp_directory_path() /
                             ("vpsim_report_fit_" + std::to_string(getpid()) + ".json"))
                                .string()
                          : out_dir + "/fit.json";
      fit::FitProvenance provenance;
      provenance.source = "vpsim report's own cycle-fidelity runs";
      provenance.command = "vpsim report";
      fr.status = fit::WriteFitJson(out->fit.result, provenance, fr.model_path);
    }
    if (fr.status.ok()) {
      FidelityLevelsSpec spec;
      spec.mesh = meshes[0];
      spec.chip = s.chip;
      spec.mode = s.mode;
      spec.frames = s.frames;
      spec.width = s.width;
      spec.height = s.height;
      spec.lights = s.lights;
      spec.colour_bits = s.colour_bits;
      spec.tolerances = s.fidelity_tolerances;
      spec.model = fr.model_path;
      if (progress) std::fprintf(stderr, "vpsim report: fidelity levels on %s\n", meshes[0].c_str());
      fr.status = MeasureFidelityLevels(spec, &fr.points);
    }
    if (out_dir.empty() && !fr.model_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(fr.model_path, ec);
    }
    fr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                               fidelity_start).count();
  }
  out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace vpsim::report
