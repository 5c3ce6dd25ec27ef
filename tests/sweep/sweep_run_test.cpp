// Running sweeps in process (sweep/sweep.h): the table is the same bytes run
// twice, in memory or from files; an interrupted sweep (the stop_after test
// hook) resumes without re-running its finished points and writes the same
// bytes; a changed spec is refused unless restarted; a damaged journal is an
// error naming its file. Tiny: the bundled bunny, 1-2 frames, 128x128.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "sweep/journal.h"
#include "sweep/sweep.h"

namespace vpsim::sweep {
namespace {

namespace fs = std::filesystem;

const std::string kPath = std::string(VPSIM_SOURCE_DIR) + "/sweeps/test.yaml";

// 2 modes x 2 tolerances, with view-dependent spatial coherence: 6 points.
constexpr const char* kSpec =
    "workloads: bundled\nmodes: [uniform, view-dependent]\ncoherence: [none, "
    "spatial]\n"
    "tolerances_px: [0.5, 1]\nframes: 2\nwidth: 128\nheight: 128\n";

Spec ParseOrDie(const std::string& text) {
  Spec spec;
  const Status s = ParseSpec(text, kPath, &spec);
  EXPECT_TRUE(s.ok()) << s.message();
  return spec;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class SweepRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vpsim_sweep_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Dir(const std::string& name) const {
    return (dir_ / name).string();
  }
  fs::path dir_;
};

SweepResult RunOrDie(const Spec& spec, SweepOptions options) {
  SweepResult r;
  const Status s = RunSweep(spec, options, &r);
  EXPECT_TRUE(s.ok()) << s.message();
  return r;
}

TEST_F(SweepRun, SameSpecSameBytesInMemoryAndOnDisk) {
  const Spec spec = ParseOrDie(kSpec);
  SweepOptions a, b, memory;
  a.out_dir = Dir("a");
  b.out_dir = Dir("b");
  int events = 0;
  a.on_point = [&](const PointEvent& e) {
    ++events;
    EXPECT_FALSE(e.reused);
    EXPECT_EQ(e.total, 6);
    EXPECT_EQ(e.done, events);
  };
  const SweepResult ra = RunOrDie(spec, a);
  RunOrDie(spec, b);
  const SweepResult rm = RunOrDie(spec, memory);
  EXPECT_EQ(events, 6);
  EXPECT_EQ(ra.points_run, 6);
  EXPECT_EQ(ra.grid.skipped_total(), 2);  // uniform with spatial
  ASSERT_EQ(ra.table.row_count(), 12u);   // 6 points x 2 frames
  const std::string csv = Slurp(Dir("a") + "/results.csv");
  EXPECT_EQ(csv, ra.table.ToCsv());
  EXPECT_EQ(csv, Slurp(Dir("b") + "/results.csv"));
  EXPECT_EQ(Slurp(Dir("a") + "/results.json"),
            Slurp(Dir("b") + "/results.json"));
  EXPECT_EQ(rm.table.ToCsv(), csv);
  EXPECT_FALSE(fs::exists(Dir("memory")));

  // Read back: columns by name, every statistic of every frame.
  ResultsTable t;
  ASSERT_TRUE(ReadResultsCsv(Dir("a") + "/results.csv", &t).ok());
  EXPECT_EQ(t.ToCsv(), csv);
  EXPECT_EQ(t.columns()[0], "point");
  EXPECT_EQ(t.Text(11, "key"), ra.grid.points[5].key);
  EXPECT_EQ(t.Text(11, "coherence"), "spatial");
  EXPECT_EQ(t.Value(11, "frame"), 1);
  for (size_t row = 0; row < t.row_count(); ++row) {
    EXPECT_GT(t.Value(row, "timing.frame_cycles"), 0);
    EXPECT_EQ(t.Value(row, "violations"), 0);
    EXPECT_GT(t.Value(row, "float32_baseline.frame_cycles"),
              t.Value(row, "timing.frame_cycles"));
  }
  // One statistic per "group.name", as all_stats lists them (168 at least).
  EXPECT_GT(t.columns().size(), 2 + AxisColumns().size() + 1 +
                                    WorkloadColumns().size() +
                                    ErrorColumns().size() + 150);
  EXPECT_EQ(t.Value(0, "workload_vertices"), 1889);  // data/meshes/README.md
  EXPECT_EQ(t.Value(0, "workload_triangles"), 3851);
  EXPECT_EQ(Slurp(Dir("a") + "/timings.csv").substr(0, 61),
            "point,key,rank,frames,simulator_seconds,wall_seconds,reused\n0");
}

TEST_F(SweepRun, InterruptedSweepResumesWithTheSameBytes) {
  const Spec spec = ParseOrDie(kSpec);
  SweepOptions whole;
  whole.out_dir = Dir("whole");
  RunOrDie(spec, whole);

  SweepOptions part;
  part.out_dir = Dir("part");
  part.stop_after = 4;  // test hook: as if killed after the 4th point
  SweepResult stopped = RunOrDie(spec, part);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.points_run, 4);
  EXPECT_FALSE(fs::exists(Dir("part") + "/results.csv"));
  // A temporary left by a kill mid-write is not a finished point.
  std::ofstream(PointJournalPath(Dir("part"), 4) + ".tmp.1")
      << "vpsim-sweep-point 1\nind";

  part.stop_after = 0;
  int reused_events = 0;
  part.on_point = [&](const PointEvent& e) {
    reused_events += e.reused ? 1 : 0;
  };
  const SweepResult resumed = RunOrDie(spec, part);
  EXPECT_FALSE(resumed.stopped);
  EXPECT_EQ(resumed.points_reused, 4);
  EXPECT_EQ(resumed.points_run, 2);
  EXPECT_EQ(reused_events, 4);
  EXPECT_EQ(Slurp(Dir("part") + "/results.csv"),
            Slurp(Dir("whole") + "/results.csv"));
  EXPECT_EQ(Slurp(Dir("part") + "/results.json"),
            Slurp(Dir("whole") + "/results.json"));
  // timings.csv says which times are an earlier run's.
  const std::string timings = Slurp(Dir("part") + "/timings.csv");
  EXPECT_NE(timings.find(",1\n4,"), std::string::npos) << timings;

  // Everything finished: a third run runs nothing.
  const SweepResult again = RunOrDie(spec, part);
  EXPECT_EQ(again.points_run, 0);
  EXPECT_EQ(again.points_reused, 6);
}

TEST_F(SweepRun, ChangedSpecIsRefusedNamingTheDifferenceUnlessRestarted) {
  SweepOptions o;
  o.out_dir = Dir("out");
  o.stop_after = 1;
  RunOrDie(ParseOrDie(kSpec), o);
  o.stop_after = 0;
  const Spec changed = ParseOrDie(std::string(kSpec) + "lights: 2\n");
  SweepResult r;
  const Status s = RunSweep(changed, o, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(
                "holds a sweep of another spec (lights: was '0', now '2')"),
            std::string::npos)
      << s.message();
  o.restart = true;
  const SweepResult restarted = RunOrDie(changed, o);
  EXPECT_EQ(restarted.points_reused, 0);
  EXPECT_EQ(restarted.points_run, 6);
}

TEST_F(SweepRun, DamagedJournalIsAnErrorNamingTheFile) {
  const Spec spec = ParseOrDie(
      "workloads: bundled\ntolerances_px: [0.5, 1]\nframes: 1\nwidth: 128\n"
      "height: 128\n");
  SweepOptions o;
  o.out_dir = Dir("out");
  o.stop_after = 1;
  RunOrDie(spec, o);
  const std::string journal = PointJournalPath(Dir("out"), 0);
  std::string text = Slurp(journal);
  ASSERT_TRUE(text.ends_with("\nend\n"));
  std::ofstream(journal, std::ios::trunc) << text.substr(0, text.size() - 4);
  o.stop_after = 0;
  SweepResult r;
  const Status s = RunSweep(spec, o, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            journal +
                ": incomplete point journal (no closing 'end' line) (--restart "
                "runs the sweep afresh)");
}

TEST_F(SweepRun, AStatisticAPointLacksIsAnEmptyCell) {
  // The cycle model's statistics exist only at fidelity cycle.
  const Spec spec = ParseOrDie(
      "workloads: bundled\nfidelity: [approximate, cycle]\nframes: 1\nwidth: "
      "128\n"
      "height: 128\n");
  const SweepResult r = RunOrDie(spec, SweepOptions());
  ASSERT_EQ(r.table.row_count(), 2u);
  EXPECT_EQ(r.table.Text(0, "cycle_model.bus_bursts"), "");
  EXPECT_GT(r.table.Value(1, "cycle_model.bus_bursts"), 0);
  EXPECT_NE(
      r.table.ToJson(TextColumns()).find("\"cycle_model.bus_bursts\":null"),
      std::string::npos);
}

TEST_F(SweepRun, AScenePointRunsWithItsOwnLights) {
  // lit_small lights itself; the spec's lights axis does not apply to it.
  const Spec spec = ParseOrDie(
      "workloads: ../scenes/lit_small.yaml\nmodes: [uniform, float32]\nlights: "
      "[0, 3]\n"
      "frames: 1\n");
  const SweepResult r = RunOrDie(spec, SweepOptions());
  EXPECT_EQ(r.grid.skipped_total(), 2);
  ASSERT_EQ(r.table.row_count(), 2u);
  for (size_t row = 0; row < 2; ++row) {
    EXPECT_EQ(r.table.Text(row, "lights"), "");
    EXPECT_EQ(r.table.Text(row, "workload"), "../scenes/lit_small.yaml");
    EXPECT_EQ(r.table.Value(row, "colour_violations"), 0);
    EXPECT_EQ(r.table.Value(row, "violations"), 0);
    EXPECT_GT(r.table.Value(row, "lighting.lit_vertices"), 0);
  }
  EXPECT_EQ(r.table.Text(1, "mode"), "float32");
}

}  // namespace
}  // namespace vpsim::sweep
