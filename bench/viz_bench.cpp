// .vtp export speed (viz/frame_export.h) on the full bunny's frame (the
// bundled one without ../shared), beside writing the same payload with one
// fwrite per array (positions, indices, the six per-vertex arrays) in the
// same run, and beside simulating that frame through the API (vpsim run's
// one frame, reference comparison included). The ratios of the medians are
// printed at the end. Both writes go to the same folder (TMPDIR or /tmp), so
// the page cache, not the disk, is what they mostly measure.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>

#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "tools/run_command.h"
#include "viz/frame_export.h"
#include "workloads/mesh_loader.h"

namespace {

struct Frame {
  vpsim::Mesh mesh;
  vpsim::RunResult run;
};

vpsim::RunOptions FrameOptions() {
  vpsim::RunOptions o;
  o.mesh = vpsim::bench::DefaultBenchMesh();
  o.mode = "view-dependent";
  o.frames = 1;
  o.vtp_frame = 0;
  o.out_dir = "";
  o.quiet = true;
  return o;
}

const Frame& BenchFrame() {
  static Frame frame = [] {
    Frame f;
    vpsim::Status s =
        vpsim::LoadMesh(vpsim::bench::DefaultBenchMesh(), &f.mesh);
    if (s.ok()) s = vpsim::Run(FrameOptions(), &f.run);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      std::abort();
    }
    return f;
  }();
  return frame;
}

std::string OutPath(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/vpsim_viz_bench_" +
         name;
}

template <typename T>
void Put(std::FILE* f, const std::vector<T>& v) {
  std::fwrite(v.data(), sizeof(T), v.size(), f);
}

void BM_RawArraysFwrite(benchmark::State& state) {
  const Frame& f = BenchFrame();
  const vpsim::viz::FrameVertexData& d = f.run.vertex_data;
  const std::string path = OutPath("raw.bin");
  for (auto _ : state) {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    Put(out, f.mesh.positions);
    Put(out, f.mesh.indices);
    Put(out, d.bits);
    Put(out, d.planned_bits);
    Put(out, d.error_px);
    Put(out, d.cull_reason);
    Put(out, d.cull_reason);  // the .vtp's "culled" is one more byte each
    Put(out, d.octree_level);
    std::fclose(out);
  }
  state.counters["vertices"] = double(f.mesh.vertex_count());
}
BENCHMARK(BM_RawArraysFwrite)->Unit(benchmark::kMillisecond);

void BM_WriteFrameVtp(benchmark::State& state) {
  const Frame& f = BenchFrame();
  const vpsim::viz::MeshView view{f.mesh.positions.data(),
                                  f.mesh.vertex_count(), f.mesh.indices.data(),
                                  f.mesh.indices.size()};
  const std::string path = OutPath("frame.vtp");
  for (auto _ : state) {
    const vpsim::Status s =
        vpsim::viz::WriteFrameVtp(view, f.run.vertex_data, path);
    if (!s.ok()) state.SkipWithError(s.message().c_str());
  }
}
BENCHMARK(BM_WriteFrameVtp)->Unit(benchmark::kMillisecond);

void BM_SimulateTheFrame(benchmark::State& state) {
  BenchFrame();
  vpsim::RunOptions o = FrameOptions();
  o.vtp_frame = -1;
  for (auto _ : state) {
    vpsim::RunResult r;
    const vpsim::Status s = vpsim::Run(o, &r);
    if (!s.ok()) state.SkipWithError(s.message().c_str());
  }
}
BENCHMARK(BM_SimulateTheFrame)->Unit(benchmark::kMillisecond);

class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto base = medians_.find("BM_RawArraysFwrite");
    if (base == medians_.end()) return;
    // CPU time too: on a shared host the real time is mostly waiting.
    std::printf(
        "\nmedians and ratios to one fwrite per array:   real            "
        "cpu\n");
    for (const auto& [name, t] : medians_) {
      std::printf("  %-24s %9.3f ms %7.2fx  %9.3f ms %7.2fx\n", name.c_str(),
                  t.first, t.first / base->second.first, t.second,
                  t.second / base->second.second);
    }
  }

 private:
  void Keep(const Run& run) override {
    medians_[run.run_name.function_name] = {run.GetAdjustedRealTime(),
                                            run.GetAdjustedCPUTime()};
  }

  std::map<std::string, std::pair<double, double>> medians_;  // real, cpu
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
