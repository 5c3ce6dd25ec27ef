// Simulator speed: nanoseconds per simulated vertex for a whole bunny frame
// (API draw, planning, quantisation, bit packing, the chip's unpack,
// fixed-point transform, clip/divide/viewport and statistics), beside a plain
// float 4x4 transform loop over the same vertices in the same run. The ratio
// of the two medians is printed at the end.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "driver/bounding_cube.h"
#include "driver/octree.h"
#include "driver/view_planner.h"
#include "vpsim/vp.h"

namespace {

const vpsim::Mesh& BenchMesh() {
  static const vpsim::Mesh mesh =
      vpsim::bench::LoadBenchMesh(vpsim::bench::DefaultBenchMesh());
  return mesh;
}

void BM_PlainFloatTransform(benchmark::State& state) {
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  vpsim::bench::FloatTransformLoop(state, mesh, p, mv);
}

// spatial: VP_SPATIAL_COHERENCE (§5.1), temporal: VP_TEMPORAL_COHERENCE
// (§5.2), with view-dependent precision. The view is the same every frame,
// so with temporal coherence every frame after the first reuses the kept
// vertices (dM = 0): the simulator's cost of that path.
void BM_SimulatedFrame(benchmark::State& state, VPenum mode, bool spatial = false,
                       bool temporal = false) {
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  VPcontext* context = vpsim::bench::CreateMeshContext(mesh);
  vpHint(VP_PRECISION_MODE, mode);
  vpPrecisioni(VP_SPATIAL_COHERENCE, spatial ? 1 : 0);
  vpPrecisioni(VP_TEMPORAL_COHERENCE, temporal ? 1 : 0);
  vpsim::bench::LoadMatrices(p, mv);
  vpsim::bench::DrawFrames(state, mesh);
  VPframestats s;
  vpGetFrameStats(&s);
  state.counters["bits"] = s.bits_per_coordinate;
  vpsim::bench::SetNsPerVertex(state, mesh.vertex_count());
  vpDestroyContext(context);
}

BENCHMARK(BM_PlainFloatTransform)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimulatedFrame, uniform_fixed, VPenum(VP_UNIFORM_FIXED))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimulatedFrame, float32, VPenum(VP_FLOAT32))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimulatedFrame, view_dependent, VPenum(VP_VIEW_DEPENDENT))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimulatedFrame, view_dependent_spatial, VPenum(VP_VIEW_DEPENDENT), true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimulatedFrame, view_dependent_temporal, VPenum(VP_VIEW_DEPENDENT), false,
                  true)
    ->Unit(benchmark::kMicrosecond);

// The §4.4 planner alone for the same view: its share of a whole frame.
void BM_ViewDependentPlanner(benchmark::State& state) {
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  vpsim::BoundingCube cube;
  if (!vpsim::ComputeBoundingCube(mesh.positions.data(), 3, mesh.vertex_count(), &cube).ok()) {
    state.SkipWithError("bad mesh");
    return;
  }
  const vpsim::Octree tree =
      vpsim::BuildOctree(mesh.positions.data(), 3, mesh.vertex_count(), cube);
  double object_from_normalized[16], clip_from_object[16], m[16];
  cube.ObjectFromNormalized(object_from_normalized);
  auto multiply = [](const double* a, const double* b, double* c) {
    for (int col = 0; col < 4; ++col) {
      for (int row = 0; row < 4; ++row) {
        double sum = 0;
        for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[col * 4 + k];
        c[col * 4 + row] = sum;
      }
    }
  };
  multiply(p, mv, clip_from_object);
  multiply(clip_from_object, object_from_normalized, m);
  const vpsim::Viewport viewport{0, 0, 1024, 1024, 0, 1};
  vpsim::ViewPlan plan;
  for (auto _ : state) {
    vpsim::PlanViewDependent(tree, p, m, viewport, 1.0, &plan);
    benchmark::DoNotOptimize(plan.ranges.data());
  }
  state.counters["nodes_visited"] = plan.nodes_visited;
  state.counters["ranges"] = double(plan.ranges.size());
  vpsim::bench::SetNsPerVertex(state, mesh.vertex_count());
}
BENCHMARK(BM_ViewDependentPlanner)->Unit(benchmark::kMicrosecond);

// Collects the median ns/vertex of each benchmark and prints the ratios.
class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto base = medians_.find("BM_PlainFloatTransform");
    if (base == medians_.end()) return;
    std::printf("\nns per vertex (median) and ratio to the plain float loop:\n");
    for (const auto& [name, ns] : medians_) {
      std::printf("  %-40s %9.2f ns  %7.2fx\n", name.c_str(), ns, ns / base->second);
    }
  }

 private:
  void Keep(const Run& run) override {
    auto it = run.counters.find("ns_per_vertex");
    if (it != run.counters.end())
      medians_[run.run_name.str()] = it->second.value * 1e9;
  }

  std::map<std::string, double> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
