// The fidelity levels side by side (tools/fidelity_levels.h): each level's
// frame-cycle error is measured against the cycle level on the same frames,
// the fitted level has no screen error, and a bad model file fails before
// any run.
#include "tools/fidelity_levels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "fit/model_file.h"
#include "tests/fit/fit_test_util.h"
#include "tools/run_command.h"

namespace vpsim {
namespace {

FidelityLevelsSpec SmallSpec() {
  FidelityLevelsSpec spec;
  spec.frames = 3;
  spec.tolerances = {1, 4};
  spec.model =
      WriteInitialModelFile(testing::TempDir() + "/vpsim_fidelity_levels.json");
  return spec;
}

TEST(FidelityLevelsTest, ErrorsAreAgainstTheCycleLevelOnTheSameFrames) {
  const FidelityLevelsSpec spec = SmallSpec();
  std::vector<FidelityLevelPoint> points;
  const Status s = MeasureFidelityLevels(spec, &points);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(points.size(), 6u);
  for (size_t t = 0; t < 2; ++t) {
    const FidelityLevelPoint& approximate = points[3 * t];
    const FidelityLevelPoint& cycle = points[3 * t + 1];
    const FidelityLevelPoint& fitted = points[3 * t + 2];
    EXPECT_EQ(approximate.level, "approximate");
    EXPECT_EQ(cycle.level, "cycle");
    EXPECT_EQ(fitted.level, "fitted");
    for (const FidelityLevelPoint* p : {&approximate, &cycle, &fitted}) {
      EXPECT_EQ(p->tolerance_px, spec.tolerances[t]);
      EXPECT_GT(p->seconds_per_frame, 0);
      EXPECT_GT(p->mean_frame_cycles, 0);
    }
    EXPECT_EQ(cycle.cycle_error_pct, 0);
    EXPECT_EQ(cycle.max_cycle_error_pct, 0);
    // The timing levels share the functional model: the same vertices.
    EXPECT_EQ(approximate.max_screen_error_px, cycle.max_screen_error_px);
    EXPECT_LE(cycle.max_screen_error_px, spec.tolerances[t]);
    EXPECT_TRUE(std::isnan(fitted.max_screen_error_px));

    // Independently: a cycle-fidelity run also reports the approximate
    // model's cycles of each frame, so one run gives the approximate
    // level's error without pairing two runs' frames.
    RunOptions o;
    o.frames = spec.frames;
    o.mode = spec.mode;
    o.tolerance_px = spec.tolerances[t];
    o.fidelity = "cycle";
    o.out_dir = "";
    o.quiet = true;
    RunResult r;
    ASSERT_TRUE(vpsim::Run(o, &r).ok());
    double sum = 0, cycles = 0;
    for (const FrameResult& f : r.frames) {
      sum += 100.0 *
             std::fabs(double(f.approximate_frame_cycles) -
                       double(f.stats.frame_cycles)) /
             double(f.stats.frame_cycles);
      cycles += double(f.stats.frame_cycles);
    }
    EXPECT_DOUBLE_EQ(approximate.cycle_error_pct,
                     sum / double(r.frames.size()));
    EXPECT_DOUBLE_EQ(cycle.mean_frame_cycles, cycles / double(r.frames.size()));
    EXPECT_GE(approximate.max_cycle_error_pct, approximate.cycle_error_pct);
    EXPECT_GE(fitted.max_cycle_error_pct, fitted.cycle_error_pct);
  }

  // The charts' points: no cycle level on the cycle-error axis, no fitted
  // level on the screen-error axis.
  for (const viz::ErrorTimePoint& p : CycleErrorPoints(points)) {
    EXPECT_NE(p.label, "cycle");
    EXPECT_GT(p.error, 0);
  }
  EXPECT_EQ(ScreenErrorPoints(points).size(), 4u);

  const std::string csv = testing::TempDir() + "/vpsim_fidelity_levels.csv";
  ASSERT_TRUE(WriteFidelityLevelsCsv(points, csv).ok());
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line,
            "level,seconds,screen_error_px,tolerance_px,cycle_error_pct,"
            "max_cycle_error_pct,mean_frame_cycles");
  int rows = 0, empty_screen = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.rfind("fitted,", 0) == 0) {
      std::istringstream fields(line);
      std::string level, seconds, screen;
      std::getline(fields, level, ',');
      std::getline(fields, seconds, ',');
      std::getline(fields, screen, ',');
      if (screen.empty()) ++empty_screen;
    }
  }
  EXPECT_EQ(rows, 6);
  EXPECT_EQ(empty_screen, 2);
}

TEST(FidelityLevelsTest, WithoutAModelTheFittedLevelIsLeftOut) {
  FidelityLevelsSpec spec = SmallSpec();
  spec.model.clear();
  spec.frames = 1;
  spec.tolerances = {1};
  std::vector<FidelityLevelPoint> points;
  ASSERT_TRUE(MeasureFidelityLevels(spec, &points).ok());
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].level, "approximate");
  EXPECT_EQ(points[1].level, "cycle");
}

TEST(FidelityLevelsTest, BadModelFileFailsBeforeAnyRun) {
  FidelityLevelsSpec spec = SmallSpec();
  spec.model = testing::TempDir() + "/vpsim_no_such_fit.json";
  spec.mesh = "/no/such/mesh.ply";  // would fail the first run
  std::vector<FidelityLevelPoint> points;
  const Status s = MeasureFidelityLevels(spec, &points);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "--model: " + spec.model + ": cannot open");
  EXPECT_TRUE(points.empty());
}

TEST(FidelityLevelsTest, AFailedRunNamesItsLevelAndTolerance) {
  FidelityLevelsSpec spec = SmallSpec();
  spec.chip = "no-such-chip";
  std::vector<FidelityLevelPoint> points;
  const Status s = MeasureFidelityLevels(spec, &points);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("cycle level at 1 px: ", 0), 0u) << s.message();
}

}  // namespace
}  // namespace vpsim
