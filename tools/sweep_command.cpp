#include "tools/sweep_command.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "sweep/sweep.h"

namespace vpsim {
namespace {

struct SweepCommandOptions {
  std::string spec;
  std::string out_dir = "vpsim-sweep";
  bool restart = false;
  bool quiet = false;
  bool list = false;
  int stop_after = 0;
};

// A progress bar redrawn in place on a terminal; a line per point otherwise.
class Progress {
 public:
  Progress(bool quiet, int rank, bool mpi)
      : quiet_(quiet),
        bar_(!quiet && rank == 0 && isatty(2) != 0),
        rank_(rank),
        mpi_(mpi) {}
  ~Progress() { Finish(); }
  // Ends the bar's line, so messages after it start on their own.
  void Finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }
  void Point(const sweep::PointEvent& e) {
    if (quiet_) return;
    if (bar_) {
      constexpr int kWidth = 30;
      const int filled = e.total > 0 ? kWidth * e.done / e.total : kWidth;
      std::string bar(size_t(filled), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r\033[K[%s] %d/%d %s%s", bar.c_str(), e.done,
                   e.total, e.point.key.c_str(), e.reused ? " (reused)" : "");
      std::fflush(stderr);
      drawn_ = true;
      return;
    }
    std::string who = mpi_ ? " [rank " + std::to_string(rank_) + "]" : "";
    std::fprintf(stderr, "vpsim sweep%s: %d/%d point %d %s: %s\n", who.c_str(),
                 e.done, e.total, e.point.index, e.point.key.c_str(),
                 e.reused
                     ? "reused from the journal"
                     : (std::to_string(e.result.rows.size()) + " frames, " +
                        std::to_string(e.result.wall_seconds) + " s")
                           .c_str());
  }

 private:
  bool quiet_, bar_;
  int rank_;
  bool mpi_;
  bool drawn_ = false;
};

int Parse(int argc, const char* const* argv, SweepCommandOptions* o,
          bool* help) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return 0;
    }
    if (flag == "--restart") {
      o->restart = true;
    } else if (flag == "--quiet") {
      o->quiet = true;
    } else if (flag == "--list") {
      o->list = true;
    } else if (flag == "--out" || flag == "--stop-after") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "vpsim sweep: %s needs a value\n", flag.c_str());
        return 2;
      }
      const std::string value = argv[++i];
      if (flag == "--out") {
        o->out_dir = value;
      } else {
        // A test hook, not in --help: stop after N points run in this process,
        // as a kill between two points would (tests/sweep/resume_test.cpp).
        char* end = nullptr;
        errno = 0;
        const long n = std::strtol(value.c_str(), &end, 10);
        if (value.empty() || *end != '\0' || errno != 0 || n < 1 ||
            n > 1000000) {
          std::fprintf(stderr,
                       "vpsim sweep: --stop-after %s: expected an integer in "
                       "[1, 1000000]\n",
                       value.c_str());
          return 2;
        }
        o->stop_after = int(n);
      }
    } else if (flag.starts_with("-")) {
      std::fprintf(stderr,
                   "vpsim sweep: unknown option %s (see vpsim sweep --help)\n",
                   flag.c_str());
      return 2;
    } else if (!o->spec.empty()) {
      std::fprintf(stderr, "vpsim sweep: a second spec %s (one at a time)\n",
                   flag.c_str());
      return 2;
    } else {
      o->spec = flag;
    }
  }
  if (o->spec.empty()) {
    std::fprintf(stderr,
                 "vpsim sweep: no spec file (see vpsim sweep --help)\n");
    return 2;
  }
  if (o->out_dir.empty()) {
    std::fprintf(stderr,
                 "vpsim sweep: --out \"\": a sweep needs an output folder\n");
    return 2;
  }
  return 0;
}

}  // namespace

std::string SweepUsage() {
  return R"(usage: vpsim sweep SPEC [options]
       mpirun -n N vpsim sweep SPEC [options]

Runs every point of a grid of `vpsim run`s (workloads x chips x precision
settings) in this process, or spread over MPI ranks when launched by mpirun
(point i on rank i mod N), and writes one table with a row per point and
frame: the point's id and axis values, the screen, object-space and colour
errors, and every per-frame statistic (the same bytes from 1 or N ranks).
SPEC is a YAML or JSON file (sweep/README.md; examples in sweeps/):

  workloads: [bundled, ../meshes/x.ply.xz, scenes/y.yaml]   # required
  chips: [geforce2, wide-simd]      modes: [uniform, view-dependent, float32]
  coherence: [none, spatial, temporal, spatial+temporal]    cull: [none, all]
  lights: [0, 2]   colour_bits: 8   tolerances_px: [0.5, 1]
  fidelity: approximate   width: 1024   height: 1024   distance_scale: [1, 4]
  frames: 36   max_points: 4096

Combinations that make no sense are skipped and counted (coherence or cull
without view-dependent mode; a scene's own lights, viewport, tolerance and
distance); a grid over max_points is refused before anything runs.

Finished points are journalled in DIR/points/ as they finish: running the
same command again resumes, reusing them (it says how many), and writes the
same table as an uninterrupted run. A folder of another spec is refused,
naming what differs.

options:
  --out DIR    output folder (default vpsim-sweep): results.csv,
               results.json, timings.csv (host seconds per point, not
               deterministic), sweep-spec.txt and points/
  --restart    delete DIR's journal and results first, and run afresh
  --list       print the points (index and key) and the skips, run nothing
  --quiet      no progress (by default a bar on a terminal, else a line per
               point on stderr)
  --help       this text
)";
}

int SweepCommand(int argc, const char* const* argv) {
  SweepCommandOptions o;
  bool help = false;
  if (int code = Parse(argc, argv, &o, &help); code != 0) return code;
  if (help) {
    std::fputs(SweepUsage().c_str(), stdout);
    return 0;
  }
  // Under mpirun every rank reads and expands the spec; only rank 0 speaks
  // (the others' errors reach it with their results).
  const sweep::MpiSession mpi;
  const bool root = mpi.rank() == 0;
  sweep::Spec spec;
  sweep::Grid grid;
  Status s = sweep::ReadSpec(o.spec, &spec);
  if (s.ok()) s = sweep::ExpandGrid(spec, &grid);
  if (!s.ok()) {
    if (root) std::fprintf(stderr, "vpsim sweep: %s\n", s.message().c_str());
    return 1;
  }
  std::string skips;
  for (const auto& [reason, n] : grid.skipped) {
    skips += (skips.empty() ? "" : ", ") + std::to_string(n) + " " + reason;
  }
  if (o.list) {
    if (!root) return 0;
    std::printf("%zu points of %lld combinations (%lld skipped%s%s)\n",
                grid.points.size(), (long long)grid.combinations,
                (long long)grid.skipped_total(), skips.empty() ? "" : ": ",
                skips.c_str());
    for (const sweep::Point& p : grid.points)
      std::printf("%6d %s\n", p.index, p.key.c_str());
    return 0;
  }
  if (root && !o.quiet) {
    std::fprintf(
        stderr,
        "vpsim sweep: %s: %zu points of %lld combinations (%lld "
        "skipped%s%s)%s\n",
        o.spec.c_str(), grid.points.size(), (long long)grid.combinations,
        (long long)grid.skipped_total(), skips.empty() ? "" : ": ",
        skips.c_str(),
        mpi.active()
            ? (" over " + std::to_string(mpi.size()) + " ranks").c_str()
            : "");
  }
  Progress progress(o.quiet, mpi.rank(), mpi.active());
  sweep::SweepOptions options;
  options.out_dir = o.out_dir;
  options.restart = o.restart;
  options.stop_after = o.stop_after;
  options.mpi = &mpi;
  options.on_point = [&](const sweep::PointEvent& e) { progress.Point(e); };
  const auto start = std::chrono::steady_clock::now();
  sweep::SweepResult result;
  s = sweep::RunSweep(spec, options, &result);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  progress.Finish();
  if (!s.ok()) {
    if (root) std::fprintf(stderr, "vpsim sweep: %s\n", s.message().c_str());
    return 1;
  }
  if (!root) return result.stopped ? 3 : 0;
  if (result.stopped) {
    std::fprintf(
        stderr,
        "vpsim sweep: stopped by --stop-after after %d points run (%d reused); "
        "run again to resume\n",
        result.points_run, result.points_reused);
    return 3;
  }
  // Always printed (also with --quiet): what the resume did.
  std::printf(
      "vpsim sweep: %zu points: %d run, %d reused from %s/points; %zu rows in "
      "%s/results.csv (%.2f s)\n",
      grid.points.size(), result.points_run, result.points_reused,
      o.out_dir.c_str(), result.table.row_count(), o.out_dir.c_str(), seconds);
  return 0;
}

}  // namespace vpsim
