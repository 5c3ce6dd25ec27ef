// The runs `vpsim report` makes, all in process through vpsim::Run
// (tools/run_command.h), once each; the sections (report/sections.h) only
// read them. Steady-state means leave out frame 0, which also uploads the
// index buffer (and, with temporal coherence, the kept vertices), when a
// run has more than one frame.
#ifndef VPSIM_REPORT_MEASUREMENTS_H_
#define VPSIM_REPORT_MEASUREMENTS_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "fit/throughput_model.h"
#include "tools/fidelity_levels.h"
#include "tools/run_command.h"

namespace vpsim::report {

struct ReportSettings {
  int frames = 8;  // per orbit
  int width = 1024, height = 1024;
  double tolerance_px = 1;  // the paper's "pixel-level position accuracy"
  int colour_bits = 8;      // "eight bits per R, G, and B color"
  int lights = 1;           // Table 1's runs; the paper does not say how many
  std::string chip = "geforce2";
  std::string mode = "view-dependent";
  // Figure 8: lights 1..8 on the first mesh, on these chips.
  std::vector<std::string> figure8_chips = {"geforce2", "bit-sliced"};
  // Tables 2 and 3: output precisions, as bits of the window width.
  std::vector<int> output_bits = {32, 16, 8, 4};
  // The fitted throughput model (fit/throughput_model.h): measured at cycle
  // fidelity over the report's meshes x the four shipped chips x the
  // report's grid (ReportFitSettings, tools/fit_command.h), fit_frames frames
  // each; 0 skips the fit.
  int fit_frames = 3;
  // The fidelity levels side by side (tools/fidelity_levels.h): cycle,
  // approximate and the fitted model above, on the first mesh with Table
  // 1's settings, at these tolerances (px).
  std::vector<double> fidelity_tolerances = {0.25, 1, 4};
};

// The throughput model fitted to the report's own runs, with its held-out
// error per split.
struct FitRuns {
  Status status;  // not ok: why there is no fit
  fit::FitResult result;
  size_t rows = 0;
  size_t meshes = 0, chips = 0, settings = 0;
  // The grid's settings in words (DescribeFitSetting), and why it is what
  // it is (one sentence for the page).
  std::vector<std::string> grid;
  std::string grid_rationale;
  double seconds = 0;  // measuring and fitting
};

// The fidelity levels' runs (tools/fidelity_levels.h), after the fit.
struct FidelityRuns {
  Status status;           // not ok: why there are no points
  std::string model_path;  // the fit.json the fitted level read
  std::vector<FidelityLevelPoint> points;
  double seconds = 0;
};

// A run and what it took.
struct TimedRun {
  RunOptions options;
  RunResult result;
  double seconds = 0;
  Status status;  // not ok: result is empty and status says why
};

struct MeshRuns {
  std::string path, name;  // name: the file name without folder and suffixes
  TimedRun fixed;          // settings.mode, lit, with image error
  TimedRun float32;        // the same with mode float32
  TimedRun histogram;      // view-dependent, unlit (Figure 9); with an
                           // out_dir also the bits picture and charts
};

struct CoherenceRun {
  int output_bits = 0;
  std::string method;  // conventional | spatial | spatio-temporal
  double tolerance_px = 0;
  TimedRun run;
};

struct LightsRun {
  std::string chip;
  int lights = 0;
  TimedRun run;
};

struct Measurements {
  ReportSettings settings;
  std::vector<MeshRuns> meshes;
  std::vector<CoherenceRun> coherence;  // on meshes[0]
  std::vector<LightsRun> lights;        // on meshes[0]
  FitRuns fit;
  FidelityRuns fidelity;                // on meshes[0]
  double seconds = 0;                   // all runs
};

// Runs everything. An error of a run that should always work (a mesh that
// does not load, a bad chip name) is returned; a run that cannot be made for
// a reason the page should state (an output precision beyond the chip) is
// kept with its status.
// out_dir: the report's folder; the Table 1 runs write their frames.csv,
// frames.json and (variable precision) the image-space error's pictures of
// the first steady-state frame into out_dir/runs/MESH-MODE/. "" writes nothing.
Status Measure(const std::vector<std::string>& meshes, const ReportSettings& settings,
               const std::string& out_dir, bool progress, Measurements* out);
// The folder of a Table 1 run, relative to the report's folder.
std::string RunFolder(const std::string& mesh_name, const std::string& mode);
// The first steady-state frame (the one whose pictures are written).
int PictureFrame(const ReportSettings& settings);

// Mean of a statistic ("group.name", FrameResult::all_stats) over the
// steady-state frames; NaN when the statistic is missing.
double MeanStat(const RunResult& run, const std::string& name);
// Sum over the steady-state frames.
double SumStat(const RunResult& run, const std::string& name);
// The steady-state frames: all but frame 0 when there are more than one.
std::vector<const FrameResult*> SteadyFrames(const RunResult& run);

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_MEASUREMENTS_H_
