// What a sweep costs beyond its points (sweep/sweep.h), on the CI spec
// (sweeps/ci.yaml: 32 points of the bundled bunny, 2 frames each), as ratios
// against the same points run in memory (nothing written) in the same run:
//   Journalled           a fresh sweep into a folder: each point's journal
//                        file, then results.csv, results.json, timings.csv
//   InterruptedResumed   stopped after half its points (the --stop-after
//                        hook), then resumed: what an interruption costs
//   AllReused            every point in the journal: reading it back and
//                        writing the table (a resume with nothing to run)
// Rows per second are the "items" counter. The MPI spread is measured by
// wall time from the command line (sweep/README.md), not here.
//
//   sweep_bench [benchmark flags] [SPEC]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sweep/sweep.h"

namespace {

std::string g_spec_path = std::string(VPSIM_SOURCE_DIR) + "/sweeps/ci.yaml";

const vpsim::sweep::Spec& BenchSpec() {
  static const vpsim::sweep::Spec spec = [] {
    vpsim::sweep::Spec s;
    if (const vpsim::Status st = vpsim::sweep::ReadSpec(g_spec_path, &s);
        !st.ok()) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      std::abort();
    }
    return s;
  }();
  return spec;
}

std::string BenchDir(const char* name) {
  return (std::filesystem::temp_directory_path() /
          ("vpsim_sweep_bench_" + std::to_string(getpid()) + "_" + name))
      .string();
}

vpsim::sweep::SweepResult RunOrDie(const vpsim::sweep::SweepOptions& options) {
  vpsim::sweep::SweepResult r;
  if (const vpsim::Status s = vpsim::sweep::RunSweep(BenchSpec(), options, &r);
      !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    std::abort();
  }
  return r;
}

void BM_SweepInMemory(benchmark::State& state) {
  size_t rows = 0;
  for (auto _ : state)
    rows += RunOrDie(vpsim::sweep::SweepOptions()).table.row_count();
  state.SetItemsProcessed(int64_t(rows));
}

void BM_SweepJournalled(benchmark::State& state) {
  vpsim::sweep::SweepOptions o;
  o.out_dir = BenchDir("journalled");
  o.restart = true;
  size_t rows = 0;
  for (auto _ : state) rows += RunOrDie(o).table.row_count();
  state.SetItemsProcessed(int64_t(rows));
  std::filesystem::remove_all(o.out_dir);
}

void BM_SweepInterruptedResumed(benchmark::State& state) {
  vpsim::sweep::SweepOptions first;
  first.out_dir = BenchDir("resumed");
  first.restart = true;
  vpsim::sweep::Grid grid;
  if (!vpsim::sweep::ExpandGrid(BenchSpec(), &grid).ok()) std::abort();
  first.stop_after = int(grid.points.size() / 2);
  vpsim::sweep::SweepOptions resume;
  resume.out_dir = first.out_dir;
  size_t rows = 0;
  for (auto _ : state) {
    if (!RunOrDie(first).stopped) std::abort();
    const vpsim::sweep::SweepResult r = RunOrDie(resume);
    if (r.points_reused != first.stop_after) std::abort();
    rows += r.table.row_count();
  }
  state.SetItemsProcessed(int64_t(rows));
  std::filesystem::remove_all(first.out_dir);
}

void BM_SweepAllReused(benchmark::State& state) {
  vpsim::sweep::SweepOptions o;
  o.out_dir = BenchDir("reused");
  o.restart = true;
  RunOrDie(o);
  o.restart = false;
  size_t rows = 0;
  for (auto _ : state) {
    const vpsim::sweep::SweepResult r = RunOrDie(o);
    if (r.points_run != 0) std::abort();
    rows += r.table.row_count();
  }
  state.SetItemsProcessed(int64_t(rows));
  std::filesystem::remove_all(o.out_dir);
}

BENCHMARK(BM_SweepInMemory)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepJournalled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepInterruptedResumed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepAllReused)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc > 1) g_spec_path = argv[1];
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
