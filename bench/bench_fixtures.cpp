#include "bench/bench_fixtures.h"

#include <cstdio>
#include <cstdlib>

#include "workloads/mesh_loader.h"

namespace vpsim::bench {

Mesh LoadBenchMesh(const std::string& path) {
  Mesh mesh;
  const Status s = LoadMesh(path, &mesh);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    std::abort();
  }
  return mesh;
}

VPcontext* CreateMeshContext(const Mesh& mesh, bool normals) {
  VPcontext* context = vpCreateContext();
  vpMakeCurrent(context);
  VPuint buffers[2];
  vpGenBuffers(2, buffers);
  std::vector<float> vertices(mesh.positions);
  if (normals)
    vertices.insert(vertices.end(), mesh.normals.begin(), mesh.normals.end());
  vpBindBuffer(VP_ARRAY_BUFFER, buffers[0]);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(vertices.size() * 4),
               vertices.data(), VP_STATIC_DRAW);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[1]);
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER, VPsizeiptr(mesh.indices.size() * 4),
               mesh.indices.data(), VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  if (normals) {
    vpEnableClientState(VP_NORMAL_ARRAY);
    vpNormalPointer(VP_FLOAT, 0,
                    reinterpret_cast<const void*>(mesh.positions.size() * 4));
  }
  vpViewport(0, 0, 1024, 1024);
  return context;
}

void LoadMatrices(const double projection[16], const double modelview[16]) {
  vpMatrixMode(VP_PROJECTION);
  vpLoadMatrixd(projection);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadMatrixd(modelview);
}

void DrawFrames(benchmark::State& state, const Mesh& mesh) {
  for (auto _ : state) {
    vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT,
                   nullptr);
    vpSwapBuffers();
  }
  if (vpGetError() != VP_NO_ERROR) state.SkipWithError(vpGetErrorMessage());
}

void SetNsPerVertex(benchmark::State& state, size_t vertices) {
  state.counters["ns_per_vertex"] = benchmark::Counter(
      double(vertices) * double(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void FloatTransformLoop(benchmark::State& state, const Mesh& mesh,
                        const double projection[16],
                        const double modelview[16]) {
  float m[16];
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += projection[k * 4 + row] * modelview[col * 4 + k];
      m[col * 4 + row] = float(s);
    }
  }
  const size_t n = mesh.vertex_count();
  std::vector<float> out(4 * n);
  const float* v = mesh.positions.data();
  for (auto _ : state) {
    for (size_t i = 0; i < n; ++i) {
      const float x = v[3 * i], y = v[3 * i + 1], z = v[3 * i + 2];
      for (int row = 0; row < 4; ++row) {
        out[4 * i + row] =
            m[row] * x + m[4 + row] * y + m[8 + row] * z + m[12 + row];
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  SetNsPerVertex(state, n);
}

void MedianReporter::ReportRuns(const std::vector<Run>& runs) {
  ConsoleReporter::ReportRuns(runs);
  for (const Run& run : runs) {
    if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median")
      continue;
    const double unit = benchmark::GetTimeUnitMultiplier(run.time_unit);
    cpu_seconds_[run.run_name.function_name] = run.GetAdjustedCPUTime() / unit;
    real_seconds_[run.run_name.function_name] =
        run.GetAdjustedRealTime() / unit;
    Keep(run);
  }
}

int RunBenchmarks(benchmark::BenchmarkReporter* reporter) {
  benchmark::RunSpecifiedBenchmarks(reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace vpsim::bench
