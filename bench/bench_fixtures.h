// What the benchmark programs share besides the view (bench_view.h): the
// mesh, a context drawing it from static buffers, the draw loop, the ns per
// vertex counter, the plain float loop the simulator is measured against,
// and a reporter base that keeps each benchmark's median for the ratios
// printed at the end (bench/CMakeLists.txt: ratios against a baseline in the
// same run).
#ifndef VPSIM_BENCH_BENCH_FIXTURES_H_
#define VPSIM_BENCH_BENCH_FIXTURES_H_

#include <benchmark/benchmark.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "vpsim/vp.h"
#include "workloads/mesh.h"

namespace vpsim::bench {

// The mesh at path; one that does not load is fatal (its message, then
// abort): a benchmark has no caller to return it to.
Mesh LoadBenchMesh(const std::string& path);

// A new context, made current, that draws `mesh` with vpDrawElements from
// static buffers: its positions (and after them its normals, with the
// normal array on, when `normals`) in the array buffer, its 32-bit indices
// in the element buffer, at a 1024 x 1024 viewport. The matrices are the
// caller's (LoadMatrices), so that what it sets first is set under the
// identity (vpLightfv's positions: fixed to the camera).
VPcontext* CreateMeshContext(const Mesh& mesh, bool normals = false);
void LoadMatrices(const double projection[16], const double modelview[16]);

// The benchmark loop: one frame of the whole mesh per iteration; an API
// error skips the benchmark with its message.
void DrawFrames(benchmark::State& state, const Mesh& mesh);

// The "ns_per_vertex" counter, `vertices` per iteration.
void SetNsPerVertex(benchmark::State& state, size_t vertices);

// The baseline: a plain float 4x4 transform of the mesh's vertices by
// projection x modelview, per iteration, with its ns_per_vertex.
void FloatTransformLoop(benchmark::State& state, const Mesh& mesh,
                        const double projection[16],
                        const double modelview[16]);

// Keeps, of each benchmark, the run a ratio is taken of: the median of its
// repetitions, or its one run without them: its CPU and wall-clock seconds
// per iteration by function name ("BM_Frame/full_uniform_cycle"), and
// whatever else a subclass stores in Keep. Subclasses print the ratios in
// Finalize.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override;

 protected:
  virtual void Keep(const Run& /*run*/) {}

  std::map<std::string, double> cpu_seconds_;
  std::map<std::string, double> real_seconds_;
};

// Runs the benchmarks with `reporter` and shuts the library down; main's
// return value.
int RunBenchmarks(benchmark::BenchmarkReporter* reporter);

}  // namespace vpsim::bench

#endif  // VPSIM_BENCH_BENCH_FIXTURES_H_
