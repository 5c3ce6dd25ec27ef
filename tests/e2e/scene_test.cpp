// End to end with scene files: `vpsim run SCENE` meets the accuracy
// contract on every shipped scene (screen error, and for a lit scene every
// colour within 1 LSB of the double lighting reference); a scene recorded to a trace replays with
// the same statistics bit for bit; a golden trace's replay statistics stay
// bit-identical across changes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tools/run_command.h"
#include "tools/trace_commands.h"
#include "workloads/trace_reader.h"
#include "workloads/trace_replay.h"

namespace vpsim {
namespace {

std::string Source(const std::string& relative) {
  return std::string(VPSIM_SOURCE_DIR) + "/" + relative;
}

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/vpsim_" + std::to_string(getpid()) + "_" +
         name;
}

RunOptions SceneOptions(const std::string& scene, int frames) {
  RunOptions o;
  o.scene = scene;
  o.out_dir = "";
  o.quiet = true;
  if (frames > 0) {
    o.frames = frames;
    o.flags_given.push_back("--frames");
  }
  return o;
}

void ExpectContract(const RunResult& result, uint64_t draws) {
  ASSERT_FALSE(result.frames.empty());
  for (const FrameResult& f : result.frames) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    EXPECT_EQ(f.stats.draws, draws);
    EXPECT_EQ(f.error.over_tolerance, 0u);
    EXPECT_EQ(f.error.clip_mismatches, 0u);
    EXPECT_GT(f.error.compared, 0u);
    EXPECT_LT(f.stats.bus_bytes, f.stats.float32_bus_bytes);
    // Lit scenes: the lighting unit's 1-LSB guarantee; unlit ones check no
    // colours and count none.
    EXPECT_EQ(f.colour_violations, 0u) << "max " << f.max_colour_lsb << " LSB";
  }
}

// The scene is lit: the lighting unit issued work and colours were compared
// (an exact match of every channel with the unrounded reference is not
// possible at 8 colour bits, so an unchecked run would show 0).
void ExpectLit(const RunResult& result) {
  for (const FrameResult& f : result.frames) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    EXPECT_GT(f.stats.lighting_issues, 0u);
    EXPECT_GT(f.max_colour_lsb, 0.0);
    EXPECT_LE(f.max_colour_lsb, 1.0);
  }
}

TEST(SceneRunE2E, BundledBunnyScene) {
  RunResult result;
  const Status s =
      vpsim::Run(SceneOptions(Source("scenes/bunny_orbit.yaml"), 3), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(result.frames.size(), 3u);
  EXPECT_EQ(result.triangles, 2u * 3851);
  ExpectContract(result, 2);
  ExpectLit(result);
}

// Directional, point and spot lights, three materials and GL's default one,
// over a whole orbit (the lights stay in the world as the camera moves).
TEST(SceneRunE2E, LitSceneMeetsTheColourContract) {
  for (const char* mode : {"uniform", "view-dependent", "float32"}) {
    SCOPED_TRACE(mode);
    RunOptions o = SceneOptions(Source("scenes/lit_small.yaml"), 0);
    o.mode = mode;
    o.flags_given.push_back("--mode");
    RunResult result;
    const Status s = vpsim::Run(o, &result);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(result.frames.size(), 12u);
    if (std::string(mode) == "float32") {
      for (const FrameResult& f : result.frames) {
        EXPECT_EQ(f.colour_violations, 0u) << "frame " << f.frame;
      }
    } else {
      ExpectContract(result, 1 + 8 + 6 + 6);
    }
    ExpectLit(result);
  }
}

// Frame 0 only (test time). molecule.yaml's light is exactly perpendicular
// to its spheres' equator normals, GL's specular switch exactly at N.L = 0;
// the contract takes either side there (analysis/lighting_reference.h; the
// grazing case is tests/api/lighting_plan_test.cpp), and `vpsim run` of all
// 24 frames has 0 colour violations.
TEST(SceneRunE2E, ProceduralScenesMeetTheContract) {
  for (const char* name : {"terrain.yaml", "assembly.json", "molecule.yaml"}) {
    SCOPED_TRACE(name);
    RunResult result;
    const Status s = vpsim::Run(
        SceneOptions(Source(std::string("scenes/") + name), 1), &result);
    ASSERT_TRUE(s.ok()) << s.message();
    ExpectContract(result, result.frames[0].stats.draws);
    ExpectLit(result);
    EXPECT_GT(result.triangles, 10000u);
  }
}

TEST(SceneRunE2E, PaperModelsWhereTheSharedMeshesAreAtHand) {
  const std::string shared = VPSIM_SHARED_MESHES;
  if (!std::filesystem::exists(shared + "/stanford_bunny_bun_zipper.ply.xz")) {
    GTEST_SKIP() << shared << " has no paper models: scenes/paper_models.yaml "
                 << "skips what is absent";
  }
  RunResult result;
  const Status s =
      vpsim::Run(SceneOptions(Source("scenes/paper_models.yaml"), 1), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  ExpectContract(result, result.frames[0].stats.draws);
}

TEST(SceneRunE2E, CommandLineFormsAndErrors) {
  const char* ok[] = {"run", "scenes/x.yaml", "--chip", "wide-simd", "--quiet"};
  RunOptions o;
  bool help = false;
  ASSERT_TRUE(ParseRunOptions(5, ok, &o, &help).ok());
  EXPECT_EQ(o.scene, "scenes/x.yaml");
  const char* record[] = {"record", "scenes/x.yaml", "-o", "t.vpt"};
  RecordOptions ro;
  ASSERT_TRUE(ParseRecordOptions(4, record, &ro, &help).ok());
  EXPECT_EQ(ro.run.scene, "scenes/x.yaml");
  EXPECT_EQ(ro.trace_path, "t.vpt");
  const char* two[] = {"run", "a.yaml", "b.yaml"};
  EXPECT_FALSE(ParseRunOptions(3, two, &o, &help).ok());

  RunOptions bad = SceneOptions(Source("scenes/bunny_orbit.yaml"), 0);
  bad.flags_given.push_back("--width");
  RunResult result;
  const Status s = vpsim::Run(bad, &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--width with a scene"), std::string::npos)
      << s.message();

  const std::string broken = Temp("broken.yaml");
  std::ofstream(broken) << "camera: {path: {type: orbit, frames: 2}}\n"
                           "objects:\n  - {mesh: nothing}\n";
  const Status e = vpsim::Run(SceneOptions(broken, 0), &result);
  std::remove(broken.c_str());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(
      e.message().find(broken + ":3: objects[0].mesh: no mesh named 'nothing'"),
      std::string::npos)
      << e.message();
}

void ExpectSameStatistics(const RunResult& live, const ReplayResult& replay) {
  ASSERT_EQ(replay.frames.size(), live.frames.size());
  for (size_t f = 0; f < live.frames.size(); ++f) {
    EXPECT_EQ(std::memcmp(&live.frames[f].stats, &replay.frames[f].stats,
                          sizeof(VPframestats)),
              0)
        << "frame " << f;
    ASSERT_EQ(live.frames[f].all_stats.size(),
              replay.frames[f].all_stats.size());
    for (size_t i = 0; i < live.frames[f].all_stats.size(); ++i) {
      EXPECT_EQ(live.frames[f].all_stats[i].first,
                replay.frames[f].all_stats[i].first);
      EXPECT_EQ(
          std::memcmp(&live.frames[f].all_stats[i].second,
                      &replay.frames[f].all_stats[i].second, sizeof(double)),
          0)
          << "frame " << f << " " << live.frames[f].all_stats[i].first;
    }
  }
}

// Replays the trace at trace_path (then removes it) on the chip it was
// recorded on: no output vertex differs from the recording's, and every
// statistic is the recorded run's bit for bit.
void ReplayAndCompare(const std::string& trace_path, const RunResult& recorded,
                      ReplayResult* result) {
  Trace trace;
  ASSERT_TRUE(ReadTrace(trace_path, &trace).ok());
  std::remove(trace_path.c_str());
  ReplayOptions replay;
  replay.chip_config_path = Source("configs/geforce2.cfg");
  const Status r = ReplayTrace(trace, replay, result);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(result->error_mismatches, 0u) << result->first_mismatch;
  ExpectSameStatistics(recorded, *result);
}

TEST(SceneRunE2E, RecordThenReplayGivesIdenticalStatistics) {
  for (const char* mode : {"uniform", "view-dependent"}) {
    SCOPED_TRACE(mode);
    RecordOptions record;
    record.run = SceneOptions(Source("tests/golden/scene_small.yaml"), 0);
    record.run.mode = mode;
    record.run.flags_given.push_back("--mode");
    record.trace_path = Temp("scene_round_trip.vpt");
    RecordResult recorded;
    const Status s = Record(record, &recorded);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_GT(recorded.trace_bytes, 0u);
    ExpectContract(recorded.run, 1 + 6 + 5);

    ReplayResult result;
    ReplayAndCompare(record.trace_path, recorded.run, &result);
    if (HasFatalFailure()) return;
  }
}

// A lit scene's trace carries the lighting calls, normals and materials:
// its replay gives the same statistics, lighting counters included.
TEST(SceneRunE2E, LitSceneRecordsAndReplaysIdentically) {
  for (const char* mode : {"uniform", "view-dependent"}) {
    SCOPED_TRACE(mode);
    RecordOptions record;
    record.run = SceneOptions(Source("scenes/lit_small.yaml"), 3);
    record.run.mode = mode;
    record.run.flags_given.push_back("--mode");
    record.trace_path = Temp("lit_round_trip.vpt");
    RecordResult recorded;
    const Status s = Record(record, &recorded);
    ASSERT_TRUE(s.ok()) << s.message();
    ExpectContract(recorded.run, 1 + 8 + 6 + 6);
    ExpectLit(recorded.run);

    ReplayResult result;
    ReplayAndCompare(record.trace_path, recorded.run, &result);
    if (HasFatalFailure()) return;
    bool lighting_counted = false;
    for (const auto& [name, value] : result.frames[0].all_stats) {
      if (name.find("light") != std::string::npos && value > 0) {
        lighting_counted = true;
      }
    }
    EXPECT_TRUE(lighting_counted);
  }
}

// Per frame, "name hex-bits" lines: exact, portable, diffable.
std::string StatsText(const ReplayResult& result) {
  std::ostringstream out;
  for (const ReplayFrame& f : result.frames) {
    out << "frame " << f.frame << "\n";
    for (const auto& [name, value] : f.all_stats) {
      uint64_t bits;
      std::memcpy(&bits, &value, 8);
      char hex[24];
      std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)bits);
      out << name << " " << hex << "\n";
    }
  }
  return out.str();
}

// tests/golden/scene_small_v1.vpt was recorded from scene_small.yaml and its
// replay statistics written to scene_small_v1.stats. The replay must give
// every statistic listed there with the same bits: a change to the chip
// model, the driver or the trace format that moves any of them fails here.
// Statistics added later (not in the file) are allowed. After an intended
// change, regenerate both files with
//   VPSIM_UPDATE_GOLDEN=1 build/tests/e2e_tests --gtest_filter='*Golden*'
// and say why in the commit.
TEST(SceneRunE2E, GoldenTraceReplaysBitIdentically) {
  const std::string trace_path = Source("tests/golden/scene_small_v1.vpt");
  const std::string stats_path = Source("tests/golden/scene_small_v1.stats");
  if (std::getenv("VPSIM_UPDATE_GOLDEN") != nullptr) {
    RecordOptions record;
    record.run = SceneOptions(Source("tests/golden/scene_small.yaml"), 0);
    record.trace_path = trace_path;
    RecordResult recorded;
    ASSERT_TRUE(Record(record, &recorded).ok());
  }
  Trace trace;
  const Status read = ReadTrace(trace_path, &trace);
  ASSERT_TRUE(read.ok()) << read.message();
  ReplayOptions replay;
  replay.chip_config_path = Source("configs/geforce2.cfg");
  ReplayResult result;
  const Status s = ReplayTrace(trace, replay, &result);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(result.frames.size(), 3u);
  EXPECT_EQ(result.error_mismatches, 0u) << result.first_mismatch;
  const std::string text = StatsText(result);
  if (std::getenv("VPSIM_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(stats_path) << text;
  }
  std::ifstream golden(stats_path);
  ASSERT_TRUE(golden) << stats_path;
  std::map<std::string, std::string> now;
  {
    std::istringstream in(text);
    std::string line, frame;
    while (std::getline(in, line)) {
      if (line.starts_with("frame ")) {
        frame = line;
      } else {
        const size_t space = line.find(' ');
        now[frame + " " + line.substr(0, space)] = line.substr(space + 1);
      }
    }
  }
  std::string line, frame;
  size_t checked = 0;
  while (std::getline(golden, line)) {
    if (line.starts_with("frame ")) {
      frame = line;
      continue;
    }
    const size_t space = line.find(' ');
    const std::string key = frame + " " + line.substr(0, space);
    const auto it = now.find(key);
    ASSERT_NE(it, now.end()) << key << " is gone";
    EXPECT_EQ(it->second, line.substr(space + 1)) << key;
    ++checked;
  }
  EXPECT_GT(checked, 3u * 20);
}

}  // namespace
}  // namespace vpsim
