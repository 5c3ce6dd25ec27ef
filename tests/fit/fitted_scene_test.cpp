// The fitted level beyond single meshes (tools/fitted_context.h): a scene
// run and a trace replay predict every frame from the same stream the chip
// would have executed, so their bus bytes are the chip's to the byte and
// vpGetFrameStats reports the fitted group's cycles.
#include <gtest/gtest.h>

#include <map>

#include "fit/model_file.h"
#include "tests/fit/fit_test_util.h"
#include "tools/run_command.h"
#include "tools/trace_commands.h"

namespace vpsim {
namespace {

std::string ModelFile() {
  return WriteInitialModelFile(testing::TempDir() + "/vpsim_fitted_scene.json");
}

double Stat(const std::vector<std::pair<std::string, double>>& stats,
            const std::string& name) {
  for (const auto& [n, v] : stats) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no statistic " << name;
  return -1;
}

const std::string kGolden = std::string(VPSIM_SOURCE_DIR) + "/tests/golden/";

TEST(FittedSceneTest, ASceneRunPredictsFromTheChipsOwnStream) {
  RunOptions o;
  o.scene = kGolden + "scene_small.yaml";
  o.out_dir = "";
  o.quiet = true;
  RunResult chip;
  ASSERT_TRUE(vpsim::Run(o, &chip).ok());
  o.fidelity = "fitted";
  o.model = ModelFile();
  o.flags_given = {"--fidelity", "--model"};
  RunResult fitted;
  const Status s = vpsim::Run(o, &fitted);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(fitted.frames.size(), chip.frames.size());
  ASSERT_FALSE(fitted.frames.empty());
  for (size_t f = 0; f < fitted.frames.size(); ++f) {
    SCOPED_TRACE(f);
    const FrameResult& fr = fitted.frames[f];
    EXPECT_EQ(fr.stats.bus_bytes, chip.frames[f].stats.bus_bytes);
    EXPECT_EQ(double(fr.stats.bus_bytes),
              Stat(fr.all_stats, "fitted.bus_bytes"));
    EXPECT_EQ(double(fr.stats.frame_cycles),
              Stat(fr.all_stats, "fitted.frame_cycles"));
    EXPECT_GT(fr.stats.frame_cycles, 0u);
    EXPECT_EQ(fr.stats.frame, uint64_t(f + 1));
    // No vertices computed: nothing was compared.
    EXPECT_EQ(fr.error.compared, 0u);
  }
}

TEST(FittedSceneTest, AReplayPredictsFromTheChipsOwnStream) {
  ReplayCommandOptions o;
  o.trace_path = kGolden + "scene_small_v1.vpt";
  o.out_dir = "";
  o.quiet = true;
  ReplayResult chip;
  ASSERT_TRUE(ReplayCommand(o, &chip).ok());
  o.fidelity = "fitted";
  o.model = ModelFile();
  ReplayResult fitted;
  const Status s = ReplayCommand(o, &fitted);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(fitted.frames.size(), chip.frames.size());
  for (size_t f = 0; f < fitted.frames.size(); ++f) {
    SCOPED_TRACE(f);
    EXPECT_EQ(fitted.frames[f].stats.bus_bytes, chip.frames[f].stats.bus_bytes);
    EXPECT_EQ(double(fitted.frames[f].stats.frame_cycles),
              Stat(fitted.frames[f].all_stats, "fitted.frame_cycles"));
  }
  // The trace reads its output vertices back; the fitted level has none.
  EXPECT_GT(fitted.error_mismatches, 0u);
}

TEST(FittedSceneTest, BadModelOptionsAreErrorsNamingThem) {
  ReplayCommandOptions r;
  bool help = false;
  const char* no_model[] = {"replay", "t.vpt", "--fidelity", "fitted"};
  Status s = ParseReplayOptions(4, no_model, &r, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "vpsim replay: --fidelity fitted needs --model FILE");
  const char* no_fitted[] = {"replay", "t.vpt", "--model", "fit.json"};
  s = ParseReplayOptions(4, no_fitted, &r, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "vpsim replay: --model needs --fidelity fitted");

  ReplayCommandOptions bad;
  bad.trace_path = kGolden + "scene_small_v1.vpt";
  bad.out_dir = "";
  bad.quiet = true;
  bad.fidelity = "fitted";
  bad.model = testing::TempDir() + "/vpsim_no_such_model.json";
  ReplayResult result;
  s = ReplayCommand(bad, &result);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "vpsim replay: --model: " + bad.model + ": cannot open");

  RunOptions scene;
  scene.scene = kGolden + "scene_small.yaml";
  scene.out_dir = "";
  scene.quiet = true;
  scene.fidelity = "fitted";
  scene.model = bad.model;
  RunResult run;
  s = vpsim::Run(scene, &run);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "vpsim run: --model: " + bad.model + ": cannot open");
}

}  // namespace
}  // namespace vpsim
