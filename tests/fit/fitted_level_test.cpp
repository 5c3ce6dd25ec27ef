// The fitted fidelity level: `vpsim run --fidelity fitted` predicts each
// frame from the driver's statistics and the stream's headers alone, and
// what it reads off the stream is what the chip counts.
#include "fit/fitted_level.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "chip_model/chip_config.h"
#include "fit/model_file.h"
#include "tests/fit/fit_test_util.h"
#include "tools/run_command.h"

namespace vpsim {
namespace {

std::map<std::string, double> StatsOf(const FrameResult& frame) {
  return {frame.all_stats.begin(), frame.all_stats.end()};
}

struct Setting {
  const char* name;
  const char* chip;
  RunOptions options;
};

std::vector<Setting> Settings() {
  std::vector<Setting> s;
  auto add = [&](const char* name, const char* chip, auto edit) {
    RunOptions o;
    o.frames = 3;
    o.chip = chip;
    edit(o);
    s.push_back({name, chip, o});
  };
  add("uniform", "geforce2", [](RunOptions&) {});
  add("float32", "wide-simd", [](RunOptions& o) { o.mode = "float32"; });
  add("culled", "pci-bus-starved", [](RunOptions& o) {
    o.mode = "view-dependent";
    o.cull = "all";
  });
  add("spatial", "bit-sliced", [](RunOptions& o) {
    o.mode = "view-dependent";
    o.spatial = true;
  });
  add("temporal", "geforce2", [](RunOptions& o) {
    o.mode = "view-dependent";
    o.temporal = true;
  });
  add("lit", "bit-sliced", [](RunOptions& o) {
    o.lights = 3;
    o.colour_bits = 6;
  });
  return s;
}

TEST(FittedLevelTest, PredictsFromTheSameFeaturesTheChipsStatisticsGive) {
  const std::string model_path = WriteInitialModelFile(
      testing::TempDir() + "/vpsim_fitted_level_model.json");
  for (const Setting& setting : Settings()) {
    SCOPED_TRACE(setting.name);
    RunOptions simulated = setting.options;
    simulated.out_dir = "";
    simulated.quiet = true;
    simulated.timing_only = true;
    RunResult chip_run;
    Status s = vpsim::Run(simulated, &chip_run);
    ASSERT_TRUE(s.ok()) << s.message();
    RunOptions fitted = simulated;
    fitted.timing_only = false;
    fitted.fidelity = "fitted";
    fitted.model = model_path;
    RunResult fitted_run;
    s = vpsim::Run(fitted, &fitted_run);
    ASSERT_TRUE(s.ok()) << s.message();
    ChipConfig config;
    ASSERT_TRUE(ResolveChipConfig(setting.chip, ConfigsDir(), &config).ok());
    ASSERT_EQ(fitted_run.frames.size(), chip_run.frames.size());
    for (size_t f = 0; f < chip_run.frames.size(); ++f) {
      SCOPED_TRACE("frame " + std::to_string(f));
      const auto chip = StatsOf(chip_run.frames[f]);
      const auto predicted = StatsOf(fitted_run.frames[f]);
      // No chip ran: none of its statistics.
      EXPECT_EQ(predicted.count("timing.frame_cycles"), 0u);
      EXPECT_EQ(predicted.at("fitted.bus_bytes"), chip.at("bus.total_bytes"));
      EXPECT_EQ(predicted.at("fitted.packets"), chip.at("bus.packets"));
      EXPECT_EQ(predicted.at("fitted.index_bytes"), chip.at("bus.index_bytes"));
      // The driver's statistics are the same with and without the chip.
      EXPECT_EQ(predicted.at("driver.vertices_sent"),
                chip.at("driver.vertices_sent"));
      // The prediction is the model's on the features of the chip's
      // statistics: the level's lighting plan and light counts agree too.
      fit::FrameFeatures features;
      auto stat = [&](const std::string& name, double* value) {
        auto it = chip.find(name);
        if (it == chip.end()) return false;
        *value = it->second;
        return true;
      };
      ASSERT_TRUE(
          fit::FeaturesFromStats(stat, config, "chip run", &features).ok());
      EXPECT_EQ(predicted.at("fitted.frame_cycles"),
                double(std::llround(
                    fit::ThroughputModel::Initial().PredictCycles(features))));
      EXPECT_EQ(fitted_run.frames[f].stats.frame_cycles,
                VPuint64(predicted.at("fitted.frame_cycles")));
    }
  }
}

TEST(FittedLevelTest, BadModelFileIsAnErrorOfTheRun) {
  RunOptions o;
  o.frames = 1;
  o.out_dir = "";
  o.quiet = true;
  o.fidelity = "fitted";
  o.model = testing::TempDir() + "/vpsim_no_such_model.json";
  RunResult r;
  const Status s = vpsim::Run(o, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "vpsim run: --model: " + o.model + ": cannot open");
}

}  // namespace
}  // namespace vpsim
