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

// Client-memory vertices indexed through a bound element buffer (static, so
// resident on the chip, and dynamic): the replay must send what the live run
// sent, bit for bit, in every statistic.
TEST(TraceReplayClientVerticesTest, ElementBufferIndicesReplayIdentically) {
  const std::string path = testing::TempPath("client_vertices_elements.vpt");
  std::vector<float> vertices;
  for (int i = 0; i < 40; ++i) {
    vertices.insert(vertices.end(), {0.05f * float(i % 8) - 0.2f,
                                     0.07f * float(i / 8) - 0.2f,
                                     0.01f * float(i)});
  }
  std::vector<uint32_t> indices;
  for (uint32_t i = 0; i + 9 < 40; ++i) {
    indices.insert(indices.end(), {i, i + 1, i + 9});
  }
  std::vector<testing::LiveFrame> live;
  VPcontext* context = vpCreateContext();
  ASSERT_NE(context, nullptr);
  vpMakeCurrent(context);
  vpStartTrace(path.c_str());
  vpViewport(0, 0, 512, 512);
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-0.5, 0.5, -0.5, 0.5, 1, 20);
  vpMatrixMode(VP_MODELVIEW);
  VPuint ids[2];
  vpGenBuffers(2, ids);
  vpEnableClientState(VP_VERTEX_ARRAY);
  for (int frame = 0; frame < 3; ++frame) {
    vpLoadIdentity();
    vpTranslatef(0, 0, -2.5f);
    vpRotatef(15.0f * float(frame), 0, 1, 0);
    vpBindBuffer(VP_ARRAY_BUFFER, 0);
    vpVertexPointer(3, VP_FLOAT, 0, vertices.data());
    vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, ids[0]);
    if (frame == 0) {
      vpBufferData(VP_ELEMENT_ARRAY_BUFFER, VPsizeiptr(indices.size() * 4),
                   indices.data(), VP_STATIC_DRAW);
    }
    vpDrawElements(VP_TRIANGLES, VPsizei(indices.size()), VP_UNSIGNED_INT,
                   nullptr);
    // An offset into the buffer, and a dynamic buffer rewritten each frame.
    vpDrawElements(VP_TRIANGLES, 30, VP_UNSIGNED_INT,
                   reinterpret_cast<const void*>(uintptr_t(24)));
    vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, ids[1]);
    vpBufferData(VP_ELEMENT_ARRAY_BUFFER, 12 * 4, indices.data() + 3 * frame,
                 VP_DYNAMIC_DRAW);
    vpDrawElements(VP_TRIANGLES, 12, VP_UNSIGNED_INT, nullptr);
    vpSwapBuffers();
    ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
    testing::LiveFrame f;
    vpGetFrameStats(&f.stats);
    for (VPuint i = 0; i < vpGetStatCount(); ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      f.values.push_back(info.value);
    }
    live.push_back(f);
  }
  vpStopTrace();
  ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  vpDestroyContext(context);
  EXPECT_EQ(live.back().stats.draws, 3u);

  Trace trace;
  ASSERT_TRUE(ReadTrace(path, &trace).ok());
  ReplayResult result;
  const Status s = ReplayTrace(trace, ReplayOptions(), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(result.frames.size(), live.size());
  for (size_t f = 0; f < live.size(); ++f) {
    ExpectSameStats(result.frames[f].stats, live[f].stats, f);
    ASSERT_EQ(result.frames[f].all_stats.size(), live[f].values.size());
    for (size_t i = 0; i < live[f].values.size(); ++i) {
      EXPECT_EQ(std::memcmp(&result.frames[f].all_stats[i].second,
                            &live[f].values[i], sizeof(double)),
                0)
          << "frame " << f << " " << result.frames[f].all_stats[i].first
          << ": replay " << result.frames[f].all_stats[i].second << ", live "
          << live[f].values[i];
    }
  }
  EXPECT_EQ(result.error_mismatches, 0u) << result.first_mismatch;
  std::remove(path.c_str());
}

// A crafted trace: the element buffer's data names a vertex beyond the
// client vertices recorded with the draw (whose own recorded indices are
// consistent). Replay must not read past its copy: the API refuses the
// draw, and replay reports the error the live run did not have.
TEST(TraceReplayClientVerticesTest, ElementBufferBeyondTheCopyFailsTheDraw) {
  const std::string path = testing::TempPath("client_vertices_crafted.vpt");
  const float vertices[9] = {0, 0, -2, 0.5f, 0, -2, 0, 0.5f, -2};
  const uint32_t indices[3] = {0x0A0B0C00u, 0x0A0B0C01u, 0x0A0B0C02u};
  const uint32_t small[3] = {0, 1, 2};
  VPcontext* context = vpCreateContext();
  ASSERT_NE(context, nullptr);
  vpMakeCurrent(context);
  vpStartTrace(path.c_str());
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-1, 1, -1, 1, 1, 10);
  VPuint id;
  vpGenBuffers(1, &id);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, id);
  // A marker pattern to find in the trace, then the real indices.
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER, 12, indices, VP_STATIC_DRAW);
  vpBufferSubData(VP_ELEMENT_ARRAY_BUFFER, 0, 12, small);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, vertices);
  vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_INT, nullptr);
  vpSwapBuffers();
  ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  vpStopTrace();
  vpDestroyContext(context);

  std::vector<uint8_t> bytes = testing::ReadBytes(path);
  std::remove(path.c_str());
  // The vpBufferSubData payload holds {0, 1, 2} right after the marker
  // block; make its last index 1000, far beyond the 3 recorded vertices.
  const uint8_t pattern[12] = {0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  size_t at = 0;
  for (size_t i = 0; i + 12 <= bytes.size() && at == 0; ++i) {
    if (std::memcmp(bytes.data() + i, pattern, 12) == 0) at = i;
  }
  ASSERT_NE(at, 0u);
  const uint32_t far = 1000;
  std::memcpy(bytes.data() + at + 8, &far, 4);
  testing::FixChecksums(&bytes);
  Trace trace;
  const Status parsed = ParseTrace(bytes, "crafted.vpt", &trace);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  ReplayResult result;
  const Status s = ReplayTrace(trace, ReplayOptions(), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(result.errors, 1u);
  EXPECT_EQ(result.error_mismatches, 1u);
  EXPECT_NE(result.first_mismatch.find("0x0502"), std::string::npos)
      << result.first_mismatch;
}

}  // namespace
}  // namespace vpsim
