// Simulator speed and error of the fitted fidelity level (fit/fitted_level.h)
// beside the approximate and cycle levels, on the same frames. Each level
// draws the same whole frame through the API (planning and packing
// included); the approximate and cycle levels run the chip (unpack,
// transform, clip, divide, output and their timing model), the fitted level
// hands the stream to the throughput model instead. At the end it prints per
// precision mode the medians' CPU time of each level, the ratio approximate /
// fitted and cycle / fitted, and the error of the fitted and approximate
// levels' frame cycles against the cycle level's over a 36-frame orbit of
// the same mesh (vpsim::Run, mean and largest absolute percentage error).
//
//   fitted_bench [benchmark flags] [MESH [FIT.json]]
// MESH defaults to the full Stanford bunny from ../shared/data/meshes, or the
// bundled one without it. Without FIT.json the model is fitted first on the
// bundled bunny's frames over the shipped chips (vpsim fit --generate's
// data, 3 frames per run): the mesh timed is then a held-out mesh.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "api/context.h"
#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "chip_model/chip_config.h"
#include "fit/fitted_level.h"
#include "fit/model_file.h"
#include "tools/fit_command.h"
#include "tools/run_command.h"
#include "vpsim/vp.h"

namespace {

std::string g_mesh_path;
vpsim::fit::ThroughputModel g_model;

const vpsim::Mesh& BenchMesh() {
  static const vpsim::Mesh mesh = vpsim::bench::LoadBenchMesh(g_mesh_path);
  return mesh;
}

enum class Level { kApproximate, kCycle, kFitted };

struct Case {
  const char* name;  // level_mode
  VPenum mode;
  Level level;
};

std::map<std::string, VPuint64> g_frame_cycles;

void BM_Frame(benchmark::State& state, Case k) {
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  VPcontext* context = vpsim::bench::CreateMeshContext(mesh);
  std::shared_ptr<vpsim::fit::FittedLevel> level;
  if (k.level == Level::kFitted) {
    level =
        std::make_shared<vpsim::fit::FittedLevel>(g_model, vpsim::ChipConfig());
    reinterpret_cast<vpsim::Context*>(context)->SetFramePredictor(
        [level](std::span<const uint8_t> stream,
                const std::vector<vpsim::StatValue>& driver,
                std::vector<vpsim::StatValue>* stats) {
          return level->PredictFrame(stream, driver, stats);
        });
  }
  vpHint(VP_PRECISION_MODE, k.mode);
  vpHint(VP_FIDELITY_HINT, k.level == Level::kCycle ? VP_CYCLE_FIDELITY
                                                    : VP_APPROXIMATE_FIDELITY);
  vpsim::bench::LoadMatrices(p, mv);
  vpsim::bench::DrawFrames(state, mesh);
  VPuint64 cycles = 0;
  for (VPuint i = 0; i < vpGetStatCount(); ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    const std::string name = std::string(info.group) + "." + info.name;
    if (name == (level ? "fitted.frame_cycles" : "timing.frame_cycles")) {
      cycles = VPuint64(info.value);
    }
  }
  g_frame_cycles[k.name] = cycles;
  state.counters["frame_cycles"] = double(cycles);
  vpsim::bench::SetNsPerVertex(state, mesh.vertex_count());
  vpDestroyContext(context);
}

// Over an orbit: the cycle level's frames, the approximate model's cycles of
// the same frames (cycle_model group), and the fitted level's.
struct OrbitError {
  double fitted_mape = 0, fitted_max = 0, approximate_mape = 0,
         approximate_max = 0;
};

OrbitError MeasureOrbit(const std::string& mode,
                        const std::string& model_path) {
  vpsim::RunOptions o;
  o.mesh = g_mesh_path;
  o.mode = mode;
  o.out_dir = "";
  o.quiet = true;
  o.timing_only = true;
  o.fidelity = "cycle";
  vpsim::RunResult cycle, fitted;
  vpsim::Status s = vpsim::Run(o, &cycle);
  if (s.ok()) {
    o.timing_only = false;
    o.fidelity = "fitted";
    o.model = model_path;
    s = vpsim::Run(o, &fitted);
  }
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    std::abort();
  }
  OrbitError e;
  for (size_t f = 0; f < cycle.frames.size(); ++f) {
    const double ref = double(cycle.frames[f].stats.frame_cycles);
    const double fit =
        100 * std::fabs(double(fitted.frames[f].stats.frame_cycles) - ref) /
        ref;
    const double approx =
        100 *
        std::fabs(double(cycle.frames[f].approximate_frame_cycles) - ref) / ref;
    e.fitted_mape += fit / double(cycle.frames.size());
    e.approximate_mape += approx / double(cycle.frames.size());
    e.fitted_max = std::max(e.fitted_max, fit);
    e.approximate_max = std::max(e.approximate_max, approx);
  }
  return e;
}

std::map<std::string, OrbitError> g_orbit;

class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\nCPU time per frame (medians), ratio to the fitted level; frame "
        "cycles of "
        "the bench view; error vs the cycle level over a 36-frame orbit\n");
    std::printf("%-15s %11s %11s %11s %9s %9s %22s %22s\n", "mode", "approx_us",
                "cycle_us", "fitted_us", "approx/f", "cycle/f",
                "fitted MAPE (max) %", "approx MAPE (max) %");
    for (const char* mode : {"uniform", "view-dependent"}) {
      const std::string m = mode;
      const double a = cpu_seconds_["BM_Frame/approximate_" + m];
      const double c = cpu_seconds_["BM_Frame/cycle_" + m];
      const double f = cpu_seconds_["BM_Frame/fitted_" + m];
      if (f <= 0) continue;
      const OrbitError& e = g_orbit[m];
      std::printf(
          "%-15s %11.1f %11.1f %11.1f %8.1fx %8.1fx %12.3f (%6.2f) %12.3f "
          "(%6.2f)\n",
          mode, a * 1e6, c * 1e6, f * 1e6, a / f, c / f, e.fitted_mape,
          e.fitted_max, e.approximate_mape, e.approximate_max);
      std::printf(
          "%-15s frame cycles: approximate %llu, cycle %llu, fitted %llu\n", "",
          (unsigned long long)g_frame_cycles["approximate_" + m],
          (unsigned long long)g_frame_cycles["cycle_" + m],
          (unsigned long long)g_frame_cycles["fitted_" + m]);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  g_mesh_path = argc > 1 ? argv[1] : vpsim::bench::DefaultBenchMesh();
  std::string model_path = argc > 2 ? argv[2] : "";
  if (model_path.empty()) {
    vpsim::FitCommandOptions fit;
    fit.generate = true;
    fit.data.frames = 3;
    fit.quiet = true;
    fit.fit.splits.clear();
    fit.out_dir = "fitted_bench_model";
    fit.command_line = "fitted_bench (vpsim fit --generate --frames 3)";
    vpsim::fit::FitResult result;
    if (vpsim::Status s = vpsim::FitCommand(fit, &result); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    model_path = fit.out_dir + "/fit.json";
    std::printf(
        "model fitted on the bundled bunny over the shipped chips: %s\n",
        model_path.c_str());
  }
  if (vpsim::Status s = vpsim::fit::ReadModelFile(model_path, &g_model);
      !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  for (const char* mode : {"uniform", "view-dependent"})
    g_orbit[mode] = MeasureOrbit(mode, model_path);
  static const Case kCases[] = {
      {"approximate_uniform", VP_UNIFORM_FIXED, Level::kApproximate},
      {"cycle_uniform", VP_UNIFORM_FIXED, Level::kCycle},
      {"fitted_uniform", VP_UNIFORM_FIXED, Level::kFitted},
      {"approximate_view-dependent", VP_VIEW_DEPENDENT, Level::kApproximate},
      {"cycle_view-dependent", VP_VIEW_DEPENDENT, Level::kCycle},
      {"fitted_view-dependent", VP_VIEW_DEPENDENT, Level::kFitted},
  };
  for (const Case& k : kCases) {
    benchmark::RegisterBenchmark((std::string("BM_Frame/") + k.name).c_str(),
                                 BM_Frame, k)
        ->Unit(benchmark::kMicrosecond);
  }
  RatioReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
