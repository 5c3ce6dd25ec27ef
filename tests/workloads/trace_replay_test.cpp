// Replay: the same statistics as the recorded run, bit for bit, every time;
// one trace through different chips and precision modes.
#include "workloads/trace_replay.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "tests/workloads/trace_test_util.h"

namespace vpsim {
namespace {

using testing::TraceBuilder;
using trace::CallId;
using trace::PointerKind;

std::string Config(const std::string& name) {
  return std::string(VPSIM_SOURCE_DIR) + "/configs/" + name + ".cfg";
}

class TraceReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = testing::TempPath("replay_small.vpt");
    program_ = testing::RecordSmallProgram(path_);
    Status s = ReadTrace(path_, &trace_);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  void TearDown() override { std::remove(path_.c_str()); }

  std::string path_;
  testing::SmallProgram program_;
  Trace trace_;
};

// Bit for bit: memcmp, not EXPECT_DOUBLE_EQ.
void ExpectSameStats(const VPframestats& a, const VPframestats& b,
                     uint64_t frame) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "frame " << frame;
}

TEST_F(TraceReplayTest, ReproducesTheRecordedStatisticsAndErrors) {
  ReplayResult result;
  Status s = ReplayTrace(trace_, ReplayOptions(), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(result.frames.size(), program_.frames.size());
  for (size_t f = 0; f < result.frames.size(); ++f) {
    ExpectSameStats(result.frames[f].stats, program_.frames[f].stats, f);
    ASSERT_EQ(result.frames[f].all_stats.size(),
              program_.frames[f].values.size());
    for (size_t i = 0; i < program_.frames[f].values.size(); ++i) {
      EXPECT_EQ(std::memcmp(&result.frames[f].all_stats[i].second,
                            &program_.frames[f].values[i], sizeof(double)),
                0)
          << result.frames[f].all_stats[i].first;
    }
  }
  EXPECT_GT(program_.frames.back().stats.draws,
            2u);  // the client-memory draws drew
  EXPECT_EQ(result.errors, program_.errors);
  EXPECT_EQ(program_.errors, 2u + 3u);
  EXPECT_EQ(result.error_mismatches, 0u) << result.first_mismatch;
}

TEST_F(TraceReplayTest, IsDeterministic) {
  ReplayOptions options;
  options.chip_config_path = Config("wide-simd");
  ReplayResult first, second;
  ASSERT_TRUE(ReplayTrace(trace_, options, &first).ok());
  ASSERT_TRUE(ReplayTrace(trace_, options, &second).ok());
  ASSERT_EQ(first.frames.size(), second.frames.size());
  for (size_t f = 0; f < first.frames.size(); ++f) {
    ExpectSameStats(first.frames[f].stats, second.frames[f].stats, f);
    ASSERT_EQ(first.frames[f].all_stats.size(),
              second.frames[f].all_stats.size());
    for (size_t i = 0; i < first.frames[f].all_stats.size(); ++i) {
      EXPECT_EQ(first.frames[f].all_stats[i].first,
                second.frames[f].all_stats[i].first);
      EXPECT_EQ(
          std::memcmp(&first.frames[f].all_stats[i].second,
                      &second.frames[f].all_stats[i].second, sizeof(double)),
          0);
    }
  }
}

TEST_F(TraceReplayTest, OneTraceThroughDifferentChipsAndModes) {
  ReplayResult geforce2, starved, float32;
  ReplayOptions options;
  options.chip_config_path = Config("geforce2");
  ASSERT_TRUE(ReplayTrace(trace_, options, &geforce2).ok());
  options.chip_config_path = Config("pci-bus-starved");
  ASSERT_TRUE(ReplayTrace(trace_, options, &starved).ok());
  options.chip_config_path = Config("geforce2");
  options.mode = "float32";
  ASSERT_TRUE(ReplayTrace(trace_, options, &float32).ok());
  ASSERT_EQ(starved.frames.size(), geforce2.frames.size());
  ASSERT_EQ(float32.frames.size(), geforce2.frames.size());
  // The same work on another chip: the same vertices, other cycles.
  const VPframestats& a = geforce2.frames[0].stats;
  const VPframestats& b = starved.frames[0].stats;
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_NE(a.frame_cycles, b.frame_cycles);
  // float32 sends what its baseline would.
  const VPframestats& f = float32.frames[0].stats;
  EXPECT_EQ(f.bus_bytes, f.float32_bus_bytes);
  EXPECT_LT(a.bus_bytes, f.bus_bytes);
  EXPECT_EQ(float32.error_mismatches, 0u) << float32.first_mismatch;
}

// A recorded vpHint(VP_FIDELITY_HINT) is replayed; ReplayOptions::fidelity
// replaces it.
TEST(TraceReplayFidelityTest, HonoursTheRecordedHintUnlessOverridden) {
  const std::string path = testing::TempPath("replay_fidelity.vpt");
  VPcontext* context = vpCreateContext();
  ASSERT_NE(context, nullptr);
  vpMakeCurrent(context);
  vpStartTrace(path.c_str());
  vpHint(VP_FIDELITY_HINT, VP_CYCLE_FIDELITY);
  const float triangle[9] = {-0.5f, -0.5f, -2, 0.5f, -0.5f, -2, 0, 0.5f, -2};
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-1, 1, -1, 1, 1, 10);
  vpMatrixMode(VP_MODELVIEW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, triangle);
  vpDrawArrays(VP_TRIANGLES, 0, 3);
  vpSwapBuffers();
  vpStopTrace();
  ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  vpDestroyContext(context);

  Trace trace;
  ASSERT_TRUE(ReadTrace(path, &trace).ok());
  std::remove(path.c_str());
  auto has_cycle_group = [](const ReplayResult& r) {
    for (const auto& [name, value] : r.frames.at(0).all_stats) {
      if (name.rfind("cycle_model.", 0) == 0) return true;
    }
    return false;
  };
  ReplayOptions options;
  ReplayResult as_recorded, approximate, cycle;
  ASSERT_TRUE(ReplayTrace(trace, options, &as_recorded).ok());
  EXPECT_TRUE(has_cycle_group(as_recorded));
  options.fidelity = "approximate";
  ASSERT_TRUE(ReplayTrace(trace, options, &approximate).ok());
  EXPECT_FALSE(has_cycle_group(approximate));
  EXPECT_EQ(approximate.frames[0].stats.bus_bytes, as_recorded.frames[0].stats.bus_bytes);
  options.fidelity = "cycle";
  ASSERT_TRUE(ReplayTrace(trace, options, &cycle).ok());
  EXPECT_TRUE(has_cycle_group(cycle));
  EXPECT_EQ(cycle.frames[0].stats.frame_cycles, as_recorded.frames[0].stats.frame_cycles);
  options.fidelity = "exact";
  const Status bad = ReplayTrace(trace, options, &cycle);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("exact"), std::string::npos);
}

TEST(TraceReplayCraftedTest, RefusesAnOffsetWithoutABuffer) {
  // vpVertexPointer with a buffer offset while no buffer is bound would make
  // the API read the address; replay refuses it.
  std::vector<uint8_t> p;
  TraceBuilder::U32(p, 3);
  TraceBuilder::U32(p, VP_FLOAT);
  TraceBuilder::U32(p, 0);
  TraceBuilder::Pointer(p, PointerKind::kOffset, 0x1000);
  const std::vector<uint8_t> bytes =
      TraceBuilder()
          .Begin()
          .Block(uint32_t(CallId::kVertexPointer), p)
          .End(1, 0)
          .bytes();
  Trace trace;
  trace.name = "crafted.vpt";
  ASSERT_TRUE(ParseTrace(bytes, "crafted.vpt", &trace).ok());
  ReplayResult result;
  Status s = ReplayTrace(trace, ReplayOptions(), &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(
      s.message().find(
          "crafted.vpt: offset 44: vpVertexPointer: a buffer offset with no "
          "array buffer bound"),
      std::string::npos)
      << s.message();
}

TEST(TraceReplayCraftedTest, HugeBufferIsTheApisOutOfMemoryNotAnAllocation) {
  // vpBufferData(2^40 bytes, no data): legal in a trace; the API refuses it
  // before allocating, and replay reports the error as the client saw it.
  std::vector<uint8_t> gen, bind, data, get_error;
  TraceBuilder::U32(gen, 1);
  TraceBuilder::Pointer(gen, PointerKind::kClient, 0);
  TraceBuilder::U32(bind, VP_ARRAY_BUFFER);
  TraceBuilder::U32(bind, 1);
  TraceBuilder::U32(data, VP_ARRAY_BUFFER);
  TraceBuilder::U64(data, uint64_t{1} << 40);
  TraceBuilder::Pointer(data, PointerKind::kNull, 0);
  TraceBuilder::U32(data, VP_STATIC_DRAW);
  TraceBuilder::U32(get_error, VP_OUT_OF_MEMORY);
  const std::vector<uint8_t> bytes =
      TraceBuilder()
          .Begin()
          .Block(uint32_t(CallId::kGenBuffers), gen)
          .Block(uint32_t(CallId::kBindBuffer), bind)
          .Block(uint32_t(CallId::kBufferData), data)
          .Block(uint32_t(CallId::kGetError), get_error)
          .End(4, 0)
          .bytes();
  Trace trace;
  ASSERT_TRUE(ParseTrace(bytes, "crafted.vpt", &trace).ok());
  ReplayResult result;
  ASSERT_TRUE(ReplayTrace(trace, ReplayOptions(), &result).ok());
  EXPECT_EQ(result.errors, 1u);
  EXPECT_EQ(result.error_mismatches, 0u) << result.first_mismatch;
}

}  // namespace
}  // namespace vpsim
