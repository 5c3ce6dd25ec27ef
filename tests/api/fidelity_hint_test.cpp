// vpHint(VP_FIDELITY_HINT) and vpHint(VP_OUTPUT_HINT): per context, queried
// by vpGetIntegerv, applied to the frame the next vpSwapBuffers ends; the
// cycle fidelity adds its statistics group without changing a byte or an
// output vertex; timing-only keeps every statistic bit for bit and refuses
// vpReadOutputVertices. Bad values are in errors_test.cpp's InvalidEnum
// table (with the no-state-change snapshot).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tests/api/api_test_util.h"
#include "vpsim/vp.h"

namespace vpsim {
namespace {

using api_test::ContextPtr;
using api_test::GetInteger;

// A grid of 20 x 20 vertices, partly outside the view, drawn by index.
struct Grid {
  std::vector<float> xyz;
  std::vector<VPuint> indices;
  Grid() {
    constexpr int n = 20;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        xyz.push_back(3.0f * float(x) / (n - 1) - 1.2f);
        xyz.push_back(2.0f * float(y) / (n - 1) - 1.0f);
        xyz.push_back(0.2f * std::sin(float(x * y)));
      }
    }
    for (int y = 0; y + 1 < n; ++y) {
      for (int x = 0; x + 1 < n; ++x) {
        const VPuint a = VPuint(y * n + x), b = a + 1, c = a + n, d = c + 1;
        for (VPuint i : {a, b, d, a, d, c}) indices.push_back(i);
      }
    }
  }
};

// One frame of the grid in the current context.
void DrawFrame(const Grid& g) {
  vpViewport(0, 0, 640, 480);
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-0.5, 0.5, -0.4, 0.4, 1, 30);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadIdentity();
  vpTranslated(0, 0, -3);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, g.xyz.data());
  vpDrawElements(VP_TRIANGLES, VPsizei(g.indices.size()), VP_UNSIGNED_INT, g.indices.data());
  vpSwapBuffers();
}

std::vector<std::pair<std::string, double>> AllStats() {
  std::vector<std::pair<std::string, double>> rows;
  for (VPuint i = 0; i < vpGetStatCount(); ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    rows.emplace_back(std::string(info.group) + "." + info.name, info.value);
  }
  return rows;
}

bool HasGroup(const std::vector<std::pair<std::string, double>>& rows, const std::string& g) {
  for (const auto& r : rows) {
    if (r.first.rfind(g + ".", 0) == 0) return true;
  }
  return false;
}

TEST(FidelityHint, DefaultsAndQueries) {
  ContextPtr c = api_test::MakeCurrentContext();
  EXPECT_EQ(GetInteger(VP_FIDELITY_HINT), VP_APPROXIMATE_FIDELITY);
  EXPECT_EQ(GetInteger(VP_OUTPUT_HINT), VP_FULL_OUTPUT);
  vpHint(VP_FIDELITY_HINT, VP_CYCLE_FIDELITY);
  vpHint(VP_OUTPUT_HINT, VP_TIMING_ONLY);
  EXPECT_EQ(vpGetError(), VPenum(VP_NO_ERROR));
  EXPECT_EQ(GetInteger(VP_FIDELITY_HINT), VP_CYCLE_FIDELITY);
  EXPECT_EQ(GetInteger(VP_OUTPUT_HINT), VP_TIMING_ONLY);
  vpHint(VP_FIDELITY_HINT, VP_APPROXIMATE_FIDELITY);
  vpHint(VP_OUTPUT_HINT, VP_FULL_OUTPUT);
  EXPECT_EQ(GetInteger(VP_FIDELITY_HINT), VP_APPROXIMATE_FIDELITY);
  EXPECT_EQ(GetInteger(VP_OUTPUT_HINT), VP_FULL_OUTPUT);
  // The enums are in vpsim's range.
  for (VPenum e : {VP_FIDELITY_HINT, VP_APPROXIMATE_FIDELITY, VP_CYCLE_FIDELITY, VP_OUTPUT_HINT,
                   VP_FULL_OUTPUT, VP_TIMING_ONLY}) {
    EXPECT_GE(e, 0x10200u);
    EXPECT_LE(e, 0x102FFu);
  }
}

TEST(FidelityHint, PerContextAndSameBytesAndOutputs) {
  const Grid grid;
  ContextPtr approximate(vpCreateContext()), cycle(vpCreateContext());
  vpMakeCurrent(cycle.get());
  vpHint(VP_FIDELITY_HINT, VP_CYCLE_FIDELITY);
  DrawFrame(grid);
  ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  VPframestats cs;
  vpGetFrameStats(&cs);
  const auto cycle_rows = AllStats();
  const auto cycle_out = api_test::ReadAllOutput();

  vpMakeCurrent(approximate.get());
  EXPECT_EQ(GetInteger(VP_FIDELITY_HINT), VP_APPROXIMATE_FIDELITY);  // not shared
  DrawFrame(grid);
  ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  VPframestats as;
  vpGetFrameStats(&as);
  const auto approximate_rows = AllStats();
  api_test::ExpectSameOutput(api_test::ReadAllOutput(), cycle_out);

  EXPECT_TRUE(HasGroup(cycle_rows, "cycle_model"));
  EXPECT_FALSE(HasGroup(approximate_rows, "cycle_model"));
  EXPECT_EQ(as.bus_bytes, cs.bus_bytes);
  EXPECT_EQ(as.vertices, cs.vertices);
  EXPECT_GT(cs.frame_cycles, 0u);
  for (const auto& [name, value] : cycle_rows) {
    if (name == "cycle_model.approximate_frame_cycles") {
      EXPECT_EQ(value, double(as.frame_cycles));
    }
  }
}

TEST(FidelityHint, TimingOnlyKeepsEveryStatisticAndRefusesOutputs) {
  const Grid grid;
  for (VPenum fidelity : {VP_APPROXIMATE_FIDELITY, VP_CYCLE_FIDELITY}) {
    SCOPED_TRACE(fidelity);
    ContextPtr full(vpCreateContext()), timing(vpCreateContext());
    vpMakeCurrent(full.get());
    vpHint(VP_FIDELITY_HINT, fidelity);
    DrawFrame(grid);
    VPframestats fs;
    vpGetFrameStats(&fs);
    const auto full_rows = AllStats();
    EXPECT_GT(fs.clipped_vertices, 0u);  // the clip decision matters here

    vpMakeCurrent(timing.get());
    vpHint(VP_FIDELITY_HINT, fidelity);
    vpHint(VP_OUTPUT_HINT, VP_TIMING_ONLY);
    DrawFrame(grid);
    ASSERT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
    VPframestats ts;
    vpGetFrameStats(&ts);
    api_test::ExpectSameStats(fs, ts);
    const auto timing_rows = AllStats();
    ASSERT_EQ(timing_rows.size(), full_rows.size());
    for (size_t i = 0; i < full_rows.size(); ++i) {
      EXPECT_EQ(timing_rows[i].first, full_rows[i].first);
      EXPECT_TRUE(api_test::SameBits(timing_rows[i].second, full_rows[i].second))
          << full_rows[i].first;
    }
    VPoutputvertex v;
    vpReadOutputVertices(0, 1, &v);
    EXPECT_EQ(vpGetError(), VPenum(VP_INVALID_OPERATION));
    // Back to full output: from the next frame on.
    vpHint(VP_OUTPUT_HINT, VP_FULL_OUTPUT);
    DrawFrame(grid);
    vpReadOutputVertices(0, 1, &v);
    EXPECT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  }
}

TEST(FidelityHint, ReadingOutputsOfATimingOnlyFrameNamesTheHint) {
  const Grid grid;
  ContextPtr c = api_test::MakeCurrentContext();
  vpHint(VP_OUTPUT_HINT, VP_TIMING_ONLY);
  DrawFrame(grid);
  VPoutputvertex v;
  vpReadOutputVertices(0, 1, &v);
  const std::string message = vpGetErrorMessage();
  EXPECT_EQ(vpGetError(), VPenum(VP_INVALID_OPERATION));
  EXPECT_NE(message.find("vpReadOutputVertices"), std::string::npos) << message;
  EXPECT_NE(message.find("VP_TIMING_ONLY"), std::string::npos) << message;
}

}  // namespace
}  // namespace vpsim
