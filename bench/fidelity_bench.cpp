// Simulator speed of the two timing fidelities on the same recorded frame:
// the driver and the chip run a bunny frame once (planning, packing and the
// bit-exact arithmetic), the chip records the frame's work items, and each
// benchmark times only the timing model over them: the approximate model
// (TimeFrameApproximate, per batch) and the cycle model (RunCycleModel, per
// cycle). One pair per shipped chip configuration. At the end it prints, per
// configuration, both models' frame cycles, their difference and the speed
// ratio of the medians (CPU time).
//
//   fidelity_bench [benchmark flags] [--lighting-issues-per-vertex=N] [MESH...]
// MESH defaults to the full Stanford bunny from ../shared/data/meshes, or the
// bundled data/meshes/stanford_bunny_bun_zipper_res3.ply.xz without it.
//
// Lighting-bound frames: until the lighting unit (issue 4) fills
// BatchWork::lit_vertices and lighting_issues, the first mesh's geforce2
// frame is also timed with N synthetic lighting issues per vertex (default
// 8, 0 = none; label ".../geforce2+lit8"), which makes it lighting-bound.
// Once the recorded frames carry real lighting work (a lit run), the
// synthetic variant is not added: it never overwrites real lighting work.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "chip_model/chip.h"
#include "chip_model/chip_config.h"
#include "chip_model/cycle_model.h"
#include "chip_model/timing_model.h"
#include "driver/driver.h"
#include "workloads/mesh_loader.h"

namespace {

constexpr const char* kConfigs[] = {"geforce2", "pci-bus-starved", "wide-simd", "bit-sliced"};



// One frame's recorded work on one chip.
struct Recorded {
  std::string label;
  vpsim::ChipConfig config;
  std::vector<vpsim::FrameWorkItem> items;
  std::vector<uint8_t> clipped;
  uint64_t vertices = 0;
  uint64_t approximate_cycles = 0;
  uint64_t cycle_cycles = 0;
  vpsim::Stage cycle_bottleneck = vpsim::Stage::kCommand;
};

// The second frame of two: the first uploads the static index buffer, the
// second is the steady state a camera path repeats.
bool Record(const vpsim::Mesh& mesh, const std::string& mesh_name, const char* chip,
            Recorded* out) {
  vpsim::ChipConfig config;
  const vpsim::Status s = vpsim::ResolveChipConfig(
      chip, std::string(VPSIM_SOURCE_DIR) + "/configs", &config);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return false;
  }
  vpsim::Driver driver(config);
  vpsim::DrawCall call;
  vpsim::bench::ViewMatrices(mesh, call.projection, call.modelview);
  call.viewport = {0, 0, 1024, 1024, 0.0, 1.0};
  call.positions = mesh.positions.data();
  call.vertex_count = mesh.vertex_count();
  // Indices from a static element buffer, resident on the chip after the
  // first frame, as `vpsim run` draws them.
  vpsim::ResidentIndexData resident;
  resident.buffer_id = 1;
  resident.version = 1;
  resident.indices = mesh.indices.data();
  resident.count = mesh.indices.size();
  for (uint32_t i : mesh.indices) resident.max_index = std::max(resident.max_index, i);
  call.resident = &resident;
  call.first_index = 0;
  call.index_count = mesh.indices.size();
  call.index_min = 0;
  call.index_max = resident.max_index;
  for (int frame = 0; frame < 2; ++frame) {
    if (vpsim::Status d = driver.Draw(call); !d.ok()) {
      std::fprintf(stderr, "%s\n", d.message().c_str());
      return false;
    }
    if (vpsim::Status e = driver.EndFrame(); !e.ok()) {
      std::fprintf(stderr, "%s\n", e.message().c_str());
      return false;
    }
  }
  const vpsim::Chip& c = driver.chip();
  out->label = mesh_name + "/" + chip;
  out->config = config;
  out->items = c.last_frame_work();
  const vpsim::FrameOutput& o = c.last_frame_output();
  out->clipped.assign(o.clipped.begin(), o.clipped.begin() + std::ptrdiff_t(o.vertex_count()));
  out->vertices = o.vertex_count();
  out->approximate_cycles = vpsim::TimeFrameApproximate(config, out->items).frame_cycles;
  const vpsim::CycleTiming t = vpsim::RunCycleModel(config, out->items, out->clipped);
  out->cycle_cycles = t.timing.frame_cycles;
  out->cycle_bottleneck = t.timing.bottleneck();
  return true;
}

// The same frame with `issues_per_vertex` synthetic lighting issues on every
// transformed vertex, if it has no lighting work of its own.
bool AddSyntheticLighting(const Recorded& r, uint64_t issues_per_vertex, Recorded* out) {
  for (const vpsim::FrameWorkItem& item : r.items) {
    if (item.work.lighting_issues > 0) return false;
  }
  *out = r;
  out->label += "+lit" + std::to_string(issues_per_vertex);
  for (vpsim::FrameWorkItem& item : out->items) {
    for (vpsim::BatchWork* w : {&item.work, &item.baseline}) {
      w->lit_vertices = w->vertices;
      w->lighting_issues = w->vertices * issues_per_vertex;
    }
  }
  out->approximate_cycles = vpsim::TimeFrameApproximate(out->config, out->items).frame_cycles;
  const vpsim::CycleTiming t = vpsim::RunCycleModel(out->config, out->items, out->clipped);
  out->cycle_cycles = t.timing.frame_cycles;
  out->cycle_bottleneck = t.timing.bottleneck();
  return true;
}

void SetCounters(benchmark::State& state, const Recorded& r, uint64_t cycles) {
  state.counters["frame_cycles"] = double(cycles);
  vpsim::bench::SetNsPerVertex(state, r.vertices);
}

void BM_Approximate(benchmark::State& state, const Recorded* r) {
  uint64_t cycles = 0;
  for (auto _ : state) {
    cycles = vpsim::TimeFrameApproximate(r->config, r->items).frame_cycles;
    benchmark::DoNotOptimize(cycles);
  }
  SetCounters(state, *r, cycles);
}

void BM_Cycle(benchmark::State& state, const Recorded* r) {
  uint64_t cycles = 0;
  for (auto _ : state) {
    cycles = vpsim::RunCycleModel(r->config, r->items, r->clipped).timing.frame_cycles;
    benchmark::DoNotOptimize(cycles);
  }
  SetCounters(state, *r, cycles);
}

// Collects the median time of each benchmark and prints, per recorded frame,
// both fidelities' cycles and the speed ratio.
class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  explicit RatioReporter(const std::vector<Recorded>* recorded)
      : recorded_(recorded) {}
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-44s %12s %12s %8s %13s %13s %8s %10s\n", "frame", "approx_cyc", "cycle_cyc",
                "diff_%", "approx_cpu_us", "cycle_cpu_us", "ratio", "bottleneck");
    // CPU time: on a shared host the wall clock also counts the time the
    // benchmark was not scheduled, which is noise in a ratio.
    for (const Recorded& r : *recorded_) {
      const auto a = cpu_seconds_.find("BM_Approximate/" + r.label);
      const auto c = cpu_seconds_.find("BM_Cycle/" + r.label);
      if (a == cpu_seconds_.end() || c == cpu_seconds_.end()) continue;
      const double diff = 100.0 * (double(r.approximate_cycles) - double(r.cycle_cycles)) /
                          double(r.cycle_cycles);
      std::printf("%-44s %12llu %12llu %+8.3f %13.2f %13.2f %7.0fx %10s\n", r.label.c_str(),
                  (unsigned long long)r.approximate_cycles,
                  (unsigned long long)r.cycle_cycles, diff, a->second * 1e6, c->second * 1e6,
                  c->second / a->second, vpsim::ToString(r.cycle_bottleneck));
    }
  }

 private:
  const std::vector<Recorded>* recorded_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::vector<std::string> meshes;
  uint64_t lighting_issues_per_vertex = 8;
  const std::string lit_flag = "--lighting-issues-per-vertex=";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(lit_flag, 0) == 0) {
      lighting_issues_per_vertex = std::stoull(arg.substr(lit_flag.size()));
    } else {
      meshes.push_back(arg);
    }
  }
  if (meshes.empty()) meshes.push_back(vpsim::bench::DefaultBenchMesh());

  std::vector<Recorded> recorded;
  recorded.reserve(meshes.size() * std::size(kConfigs) + 1);
  for (const std::string& path : meshes) {
    vpsim::Mesh mesh;
    if (vpsim::Status s = vpsim::LoadMesh(path, &mesh); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
    std::string name = std::filesystem::path(path).filename().string();
    name = name.substr(0, name.find('.'));
    for (const char* chip : kConfigs) {
      Recorded r;
      if (!Record(mesh, name, chip, &r)) return 1;
      recorded.push_back(std::move(r));
    }
  }
  Recorded lit;
  if (lighting_issues_per_vertex > 0 && !recorded.empty() &&
      AddSyntheticLighting(recorded.front(), lighting_issues_per_vertex, &lit)) {
    recorded.push_back(std::move(lit));
  }
  for (const Recorded& r : recorded) {
    benchmark::RegisterBenchmark(("BM_Approximate/" + r.label).c_str(), BM_Approximate, &r)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Cycle/" + r.label).c_str(), BM_Cycle, &r)
        ->Unit(benchmark::kMicrosecond);
  }
  RatioReporter reporter(&recorded);
  return vpsim::bench::RunBenchmarks(&reporter);
}
