// What `vpsim run --image-error` costs (analysis/image_error.h: two OSMesa
// rasterisations and a compare per frame): the same lit, view-dependent
// orbit of 4 frames at 1024x1024 through vpsim::Run with and without it, in
// the same run. Mesa's llvmpipe draws on worker threads, so the times are
// wall-clock (UseRealTime), not CPU. At the end: the medians' ratio and the
// added milliseconds per frame.
//
//   image_error_bench [benchmark flags] [MESH]
// MESH defaults to the full Stanford bunny from ../shared/data/meshes, or the
// bundled one without it.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "tools/run_command.h"

namespace {

constexpr int kFrames = 4;
std::string g_mesh_path;

void BM_Run(benchmark::State& state, bool image_error) {
  vpsim::RunOptions o;
  o.mesh = g_mesh_path;
  o.frames = kFrames;
  o.lights = 1;
  o.mode = "view-dependent";
  o.out_dir = "";
  o.quiet = true;
  o.image_error = image_error;
  double rms = 0;
  for (auto _ : state) {
    vpsim::RunResult result;
    const vpsim::Status s = vpsim::Run(o, &result);
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    if (image_error && !result.frames[0].image_error.available) {
      state.SkipWithError(result.frames[0].image_error.unavailable_reason.c_str());
      return;
    }
    rms = image_error ? result.frames[0].image_error.rms : 0;
  }
  state.counters["frame0_e_rms"] = rms;
}

class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto with = real_seconds_.find("BM_Run/with_image_error");
    const auto without = real_seconds_.find("BM_Run/without_image_error");
    if (with == real_seconds_.end() || without == real_seconds_.end()) return;
    std::printf("\n%d-frame lit run, wall clock: without %.1f ms, with image error %.1f ms, "
                "ratio %.2fx, +%.1f ms per frame\n",
                kFrames, without->second * 1e3, with->second * 1e3,
                with->second / without->second,
                (with->second - without->second) * 1e3 / kFrames);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  g_mesh_path = argc > 1 ? argv[1] : vpsim::bench::DefaultBenchMesh();
  benchmark::RegisterBenchmark("BM_Run/without_image_error", BM_Run, false)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_Run/with_image_error", BM_Run, true)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  RatioReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
