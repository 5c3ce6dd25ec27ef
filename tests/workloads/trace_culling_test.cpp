// Face and node culling state in traces: vpCullFace, vpFrontFace (their own
// records) and vpPrecisioni(VP_NODE_CULLING) replay to the same culled
// frames, statistics bit for bit, and the same errors.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "tests/workloads/trace_test_util.h"
#include "workloads/trace_replay.h"

namespace vpsim {
namespace {

double Stat(const char* group, const char* name) {
  for (VPuint i = 0; i < vpGetStatCount(); ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    if (std::strcmp(info.group, group) == 0 &&
        std::strcmp(info.name, name) == 0) {
      return info.value;
    }
  }
  return -1;
}

TEST(TraceCulling, CulledFramesReplayBitForBit) {
  const std::string path = testing::TempPath("culling.vpt");
  constexpr int kGrid = 32;
  std::vector<float> grid;
  std::vector<uint32_t> indices;
  for (int y = 0; y < kGrid; ++y) {
    for (int x = 0; x < kGrid; ++x) {
      grid.push_back(float(x) / (kGrid - 1) - 0.5f);
      grid.push_back(float(y) / (kGrid - 1) - 0.5f);
      grid.push_back(0.05f * std::sin(float(x * y)));
    }
  }
  for (int y = 0; y + 1 < kGrid; ++y) {
    for (int x = 0; x + 1 < kGrid; ++x) {
      const uint32_t a = uint32_t(y * kGrid + x), b = a + 1, c = a + kGrid,
                     d = c + 1;
      for (uint32_t i : {a, b, d, a, d, c}) indices.push_back(i);
    }
  }

  VPcontext* context = vpCreateContext();
  vpMakeCurrent(context);
  vpStartTrace(path.c_str());
  VPuint buffer;
  vpGenBuffers(1, &buffer);
  vpBindBuffer(VP_ARRAY_BUFFER, buffer);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(grid.size() * 4), grid.data(),
               VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  vpHint(VP_PRECISION_MODE, VP_VIEW_DEPENDENT);
  vpPrecisioni(VP_NODE_CULLING, VP_NODE_CULL_FRUSTUM | VP_NODE_CULL_BACK_FACE);
  vpCullFace(VP_FRONT);
  vpFrontFace(VP_CW);
  vpCullFace(VP_CW);  // bad: recorded, and replay must see the error too
  uint64_t errors = vpGetError() != VP_NO_ERROR ? 1 : 0;
  vpPrecisioni(VP_NODE_CULLING, 8);  // bad
  errors += vpGetError() != VP_NO_ERROR ? 1 : 0;
  vpViewport(0, 0, 256, 256);
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-0.1, 0.1, -0.1, 0.1, 1, 20);
  vpMatrixMode(VP_MODELVIEW);
  std::vector<std::vector<double>> live;
  uint64_t culled = 0;
  for (int frame = 0; frame < 3; ++frame) {
    vpLoadIdentity();
    // Most of the grid beside the view: its nodes are culled.
    vpTranslated(0.4 + 0.02 * frame, 0.4, -2);
    vpDrawElements(VP_TRIANGLES, VPsizei(indices.size()), VP_UNSIGNED_INT,
                   indices.data());
    vpSwapBuffers();
    culled += uint64_t(Stat("driver", "culled_draws"));
    std::vector<double> values;
    for (VPuint i = 0; i < vpGetStatCount(); ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      values.push_back(info.value);
    }
    live.push_back(values);
  }
  vpStopTrace();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  vpDestroyContext(context);
  EXPECT_EQ(errors, 2u);
  EXPECT_EQ(culled, 3u) << "the frames must exercise culling";

  Trace trace;
  ASSERT_TRUE(ReadTrace(path, &trace).ok());
  ReplayResult result;
  ASSERT_TRUE(ReplayTrace(trace, ReplayOptions(), &result).ok());
  ASSERT_EQ(result.frames.size(), live.size());
  for (size_t f = 0; f < live.size(); ++f) {
    ASSERT_EQ(result.frames[f].all_stats.size(), live[f].size());
    for (size_t i = 0; i < live[f].size(); ++i) {
      EXPECT_EQ(std::memcmp(&result.frames[f].all_stats[i].second, &live[f][i],
                            sizeof(double)),
                0)
          << result.frames[f].all_stats[i].first;
    }
  }
  EXPECT_EQ(result.errors, errors);
  EXPECT_EQ(result.error_mismatches, 0u) << result.first_mismatch;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vpsim
