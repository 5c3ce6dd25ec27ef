// Simulator speed of a run that asks only for cycles and bytes
// (vpHint(VP_OUTPUT_HINT, VP_TIMING_ONLY): the chip clip-tests exactly but
// skips divide, viewport and output storage) against the full run, on the
// same whole frame in the same run: API draw, planning, packing, the chip's
// unpack, transform, clip (and in the full run divide/viewport and output)
// and statistics. Per precision mode and fidelity; at the end it prints the
// medians' ratio full / timing-only (CPU time) and checks that the two runs
// gave the same frame cycles and bus bytes.
//
//   timing_only_bench [benchmark flags] [MESH]
// MESH defaults to the full Stanford bunny from ../shared/data/meshes, or the
// bundled one without it.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "vpsim/vp.h"

namespace {

std::string g_mesh_path;

const vpsim::Mesh& BenchMesh() {
  static const vpsim::Mesh mesh = vpsim::bench::LoadBenchMesh(g_mesh_path);
  return mesh;
}

struct Case {
  const char* name;
  VPenum mode, fidelity, output;
};

// Frame cycles and bus bytes each case ended with: equal across outputs.
std::map<std::string, std::pair<VPuint64, VPuint64>> g_results;

void BM_Frame(benchmark::State& state, Case k) {
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  VPcontext* context = vpsim::bench::CreateMeshContext(mesh);
  vpHint(VP_PRECISION_MODE, k.mode);
  vpHint(VP_FIDELITY_HINT, k.fidelity);
  vpHint(VP_OUTPUT_HINT, k.output);
  vpsim::bench::LoadMatrices(p, mv);
  vpsim::bench::DrawFrames(state, mesh);
  VPframestats s;
  vpGetFrameStats(&s);
  g_results[k.name] = {s.frame_cycles, s.bus_bytes};
  state.counters["frame_cycles"] = double(s.frame_cycles);
  vpsim::bench::SetNsPerVertex(state, mesh.vertex_count());
  vpDestroyContext(context);
}

class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-34s %12s %14s %8s %s\n", "case", "full_cpu_us", "timing_cpu_us",
                "ratio", "same cycles and bytes");
    for (const auto& [name, full] : cpu_seconds_) {
      const std::string prefix = "BM_Frame/full_";
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string rest = name.substr(prefix.size());
      const auto timing = cpu_seconds_.find("BM_Frame/timing_only_" + rest);
      if (timing == cpu_seconds_.end()) continue;
      const bool same =
          g_results["full_" + rest] == g_results["timing_only_" + rest];
      std::printf("%-34s %12.1f %14.1f %7.2fx %s\n", rest.c_str(), full * 1e6,
                  timing->second * 1e6, full / timing->second, same ? "yes" : "NO");
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  g_mesh_path = argc > 1 ? argv[1] : vpsim::bench::DefaultBenchMesh();
  static const Case kCases[] = {
      {"full_uniform_approximate", VP_UNIFORM_FIXED, VP_APPROXIMATE_FIDELITY, VP_FULL_OUTPUT},
      {"timing_only_uniform_approximate", VP_UNIFORM_FIXED, VP_APPROXIMATE_FIDELITY,
       VP_TIMING_ONLY},
      {"full_float32_approximate", VP_FLOAT32, VP_APPROXIMATE_FIDELITY, VP_FULL_OUTPUT},
      {"timing_only_float32_approximate", VP_FLOAT32, VP_APPROXIMATE_FIDELITY, VP_TIMING_ONLY},
      {"full_uniform_cycle", VP_UNIFORM_FIXED, VP_CYCLE_FIDELITY, VP_FULL_OUTPUT},
      {"timing_only_uniform_cycle", VP_UNIFORM_FIXED, VP_CYCLE_FIDELITY, VP_TIMING_ONLY},
  };
  for (const Case& k : kCases) {
    benchmark::RegisterBenchmark((std::string("BM_Frame/") + k.name).c_str(), BM_Frame, k)
        ->Unit(benchmark::kMicrosecond);
  }
  RatioReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
