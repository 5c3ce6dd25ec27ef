// The driver's per-vertex plan through the API context (api/context.h,
// SetVertexPlanRecording / LastFrameVertexPlans): recorded only when asked,
// indexed by array position (vpDrawArrays' first included), and read-only:
// the frame's bytes and output are the same with it on.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "api/context.h"
#include "tests/api/api_test_util.h"

namespace vpsim {
namespace {

using api_test::MakeCurrentContext;

// A small grid of triangles, 3 vertices each, in front of the camera.
std::vector<float> Triangles(int n) {
  std::vector<float> p;
  for (int i = 0; i < n; ++i) {
    const float x = -0.8f + 0.1f * float(i % 16),
                y = -0.8f + 0.1f * float(i / 16);
    const float t[9] = {x, y, -2, x + 0.05f, y, -2, x, y + 0.05f, -2};
    p.insert(p.end(), t, t + 9);
  }
  return p;
}

void DrawFrame(const std::vector<float>& p, int first, int count) {
  vpViewport(0, 0, 512, 512);
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-1, 1, -1, 1, 1, 100);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadIdentity();
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, p.data());
  vpDrawArrays(VP_TRIANGLES, first, count);
  vpSwapBuffers();
}

TEST(VertexPlan, RecordedOnlyWhenAskedAndIndexedByArrayPosition) {
  auto context = MakeCurrentContext();
  const std::vector<float> p = Triangles(40);
  DrawFrame(p, 6, 60);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  ASSERT_NE(LastFrameVertexPlans(), nullptr);
  EXPECT_TRUE(LastFrameVertexPlans()->empty());

  SetVertexPlanRecording(true);
  DrawFrame(p, 6, 60);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  const std::vector<DrawVertexPlan>& plans = *LastFrameVertexPlans();
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].first, 6u);
  ASSERT_EQ(plans[0].vertices.size(), 60u);
  std::vector<VPoutputvertex> out(vpGetOutputVertexCount());
  ASSERT_EQ(out.size(), 60u);
  vpReadOutputVertices(0, VPuint(out.size()), out.data());
  for (size_t i = 0; i < out.size(); ++i) {
    const VertexPlan& v = plans[0].vertices[out[i].vertex - plans[0].first];
    EXPECT_EQ(v.planned_bits, out[i].bits);  // uniform: the draw's one width
    EXPECT_EQ(v.octree_level, -1);           // not planned per node
    EXPECT_EQ(v.fate, VertexFate::kSent);
  }
}

TEST(VertexPlan, RecordingChangesNoStatistic) {
  const std::vector<float> p = Triangles(100);
  std::vector<double> stats[2];
  std::vector<VPoutputvertex> out[2];
  for (int on = 0; on < 2; ++on) {
    auto context = MakeCurrentContext();
    SetVertexPlanRecording(on == 1);
    DrawFrame(p, 0, 300);
    ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
    for (VPuint i = 0; i < vpGetStatCount(); ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      stats[on].push_back(info.value);
    }
    out[on].resize(vpGetOutputVertexCount());
    vpReadOutputVertices(0, VPuint(out[on].size()), out[on].data());
  }
  EXPECT_EQ(stats[0], stats[1]);
  ASSERT_EQ(out[0].size(), out[1].size());
  EXPECT_EQ(std::memcmp(out[0].data(), out[1].data(),
                        out[0].size() * sizeof(VPoutputvertex)),
            0);
}

TEST(VertexPlan, NoCurrentContextIsNull) {
  vpMakeCurrent(nullptr);
  EXPECT_EQ(LastFrameVertexPlans(), nullptr);
  SetVertexPlanRecording(true);  // no effect, no crash
  EXPECT_EQ(LastFrameVertexPlans(), nullptr);
}

}  // namespace
}  // namespace vpsim
