// Error metrics on constructed data whose answers are known exactly. Offsets
// are chosen to be exact in binary, so most expectations are equalities.
#include "analysis/error_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/reference_pipeline.h"

namespace vpsim::analysis {
namespace {

// The viewport every constructed test uses: 200 x 100 pixels at the origin,
// depth range [0, 1].
constexpr double kWidth = 200, kHeight = 100, kNear = 0, kFar = 1;

// A reference vertex at NDC (nx, ny, nz) with w = 1; inside follows §2.12.
WindowVertex Ref(double nx, double ny, double nz, double w = 1) {
  WindowVertex v;
  v.ndc_x = nx;
  v.ndc_y = ny;
  v.ndc_z = nz;
  v.w = w;
  v.x = (nx + 1) * kWidth / 2;
  v.y = (ny + 1) * kHeight / 2;
  v.z = kNear + (kFar - kNear) * (nz + 1) / 2;
  v.inside =
      w > 0 && std::fabs(nx) <= 1 && std::fabs(ny) <= 1 && std::fabs(nz) <= 1;
  return v;
}

ChipVertex Chip(const WindowVertex& ref, double dx, double dy, double dz = 0,
                bool clipped = false) {
  return ChipVertex{ref.x + dx, ref.y + dy, ref.z + dz, ref.w, clipped};
}

ScreenError Compare(const std::vector<WindowVertex>& ref,
                    const std::vector<ChipVertex>& chip, double tolerance_px) {
  return CompareScreen(ref, chip.data(), chip.size(), kWidth, kHeight, kNear,
                       kFar, tolerance_px);
}

TEST(ErrorMetricsTest, KnownOffsetsGiveKnownMaxAndRms) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0), Ref(0.5, 0.5, 0),
                                         Ref(-0.5, 0.25, 0), Ref(0, -0.5, 0)};
  // Distances 5 (3-4-5), 0, 1, 2 pixels.
  const std::vector<ChipVertex> chip = {Chip(ref[0], 3, 4), Chip(ref[1], 0, 0),
                                        Chip(ref[2], -1, 0),
                                        Chip(ref[3], 0, 2)};
  const ScreenError e = Compare(ref, chip, 1.0);
  EXPECT_EQ(e.compared, 4u);
  EXPECT_EQ(e.clip_mismatches, 0u);
  EXPECT_EQ(e.max_px, 5.0);
  EXPECT_DOUBLE_EQ(e.rms_px, std::sqrt((25.0 + 0 + 1 + 4) / 4));
  EXPECT_EQ(e.over_tolerance, 2u);  // 5 and 2; 1 is at the tolerance
  EXPECT_EQ(e.max_depth_error, 0.0);
}

TEST(ErrorMetricsTest, ExactlyAtToleranceIsNotOverJustAboveIs) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0)};  // x_w = 100
  ScreenError e = Compare(ref, {Chip(ref[0], 1.0, 0)}, 1.0);
  EXPECT_EQ(e.max_px, 1.0);
  EXPECT_EQ(e.over_tolerance, 0u);

  // The next double above 101 is 101 + 2^-46: 1 + 2^-46 pixels away, exactly.
  ChipVertex above = Chip(ref[0], 0, 0);
  above.x = std::nextafter(101.0, 200.0);
  e = Compare(ref, {above}, 1.0);
  EXPECT_GT(e.max_px, 1.0);
  EXPECT_EQ(e.over_tolerance, 1u);

  // The 3-4-5 triangle at tolerance 5: exact, not over.
  e = Compare(ref, {Chip(ref[0], 3, -4)}, 5.0);
  EXPECT_EQ(e.max_px, 5.0);
  EXPECT_EQ(e.over_tolerance, 0u);
}

TEST(ErrorMetricsTest, ClipMismatchesAwayFromPlanes) {
  const std::vector<WindowVertex> ref = {
      Ref(0, 0, 0),            // inside, chip clips it: mismatch
      Ref(3, 0, 0),            // outside, chip keeps it: mismatch
      Ref(1.0, 3.0, 0),        // on the x = 1 plane but far out in y: mismatch
      Ref(0.1, 0.1, 0.1, -1),  // behind the eye, chip keeps it: mismatch
      Ref(0.5, 0.5, 0),        // inside, kept: compared
      Ref(-4, 0, 0),           // outside, clipped: agreement, nothing counted
  };
  ASSERT_TRUE(ref[0].inside);
  ASSERT_FALSE(ref[2].inside);
  ASSERT_FALSE(ref[3].inside);
  const std::vector<ChipVertex> chip = {
      Chip(ref[0], 0, 0, 0, true), Chip(ref[1], 0, 0),
      Chip(ref[2], 0, 0),          Chip(ref[3], 0, 0),
      Chip(ref[4], 0, 0),          Chip(ref[5], 0, 0, 0, true)};
  const ScreenError e = Compare(ref, chip, 1.0);
  EXPECT_EQ(e.clip_mismatches, 4u);
  EXPECT_EQ(e.clip_boundary_disagreements, 0u);
  EXPECT_EQ(e.compared, 1u);
}

// eps_x = 2 * 1 px / 200 = 0.01, eps_y = 0.02, eps_z = 0.02 in NDC.
TEST(ErrorMetricsTest, DisagreementWithinEpsilonOfPlaneIsNotMismatch) {
  const std::vector<WindowVertex> ref = {
      Ref(0.995, 0, 0),   // inside, 0.5 px from the right edge; chip clips
      Ref(1.005, 0, 0),   // outside by 0.5 px; chip keeps
      Ref(0, -1.015, 0),  // outside by 0.75 px (bottom); chip keeps
      Ref(0, 0, 1.015),   // beyond the far plane by 0.015 < eps_z; chip keeps
      Ref(1.02, 0, 0),    // outside by 2 px: beyond eps_x; chip keeps
      Ref(0.98, 0, 0),    // inside by 2 px: beyond eps_x; chip clips
  };
  const std::vector<ChipVertex> chip = {
      Chip(ref[0], 0, 0, 0, true), Chip(ref[1], 0, 0),
      Chip(ref[2], 0, 0),          Chip(ref[3], 0, 0),
      Chip(ref[4], 0, 0),          Chip(ref[5], 0, 0, 0, true)};
  const ScreenError e = Compare(ref, chip, 1.0);
  EXPECT_EQ(e.clip_boundary_disagreements, 4u);
  EXPECT_EQ(e.clip_mismatches, 2u);
  EXPECT_EQ(e.compared, 0u);
}

TEST(ErrorMetricsTest, ClippedAndOutsideVerticesAreNotCompared) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0), Ref(0.995, 0, 0),
                                         Ref(1.005, 0, 0)};
  // Huge offsets on vertices that are not compared must not show.
  const std::vector<ChipVertex> chip = {Chip(ref[0], 0.5, 0),
                                        Chip(ref[1], 1e6, 0, 0, true),
                                        Chip(ref[2], 1e6, 0)};
  const ScreenError e = Compare(ref, chip, 1.0);
  EXPECT_EQ(e.compared, 1u);
  EXPECT_EQ(e.max_px, 0.5);
}

// Window -> NDC: 2 / 200 per pixel in x, 2 / 100 in y, 2 per depth unit.
TEST(ErrorMetricsTest, ObjectSpaceDistanceIsInNdc) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0), Ref(0, 0, 0),
                                         Ref(0, 0, 0), Ref(0, 0, 0)};
  const std::vector<ChipVertex> chip = {
      Chip(ref[0], 1, 0, 0),       // 0.01
      Chip(ref[1], 0, 1, 0),       // 0.02
      Chip(ref[2], 0, 0, 0.0625),  // 0.125
      Chip(ref[3], 3, 2, 0)};      // (0.03, 0.04) -> 0.05
  const ScreenError e = Compare(ref, chip, 10.0);
  EXPECT_DOUBLE_EQ(e.object_max, 0.125);
  EXPECT_DOUBLE_EQ(
      e.object_rms,
      std::sqrt((0.01 * 0.01 + 0.02 * 0.02 + 0.125 * 0.125 + 0.05 * 0.05) / 4));
  EXPECT_EQ(e.max_depth_error, 0.0625);
  EXPECT_DOUBLE_EQ(e.max_px, std::sqrt(13.0));
}

TEST(ErrorMetricsTest, ObjectSpaceDepthScaleFollowsDepthRange) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0)};
  const std::vector<ChipVertex> chip = {Chip(ref[0], 0, 0, 0.0625)};
  // Depth range [1, 0.5]: half the span, reversed: twice the NDC per unit.
  ScreenError e =
      CompareScreen(ref, chip.data(), 1, kWidth, kHeight, 1.0, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(e.object_max, 0.25);
  // n == f: window z holds no NDC z; the z term is 0, depth error stays.
  e = CompareScreen(ref, chip.data(), 1, kWidth, kHeight, 0.5, 0.5, 1.0);
  EXPECT_EQ(e.object_max, 0.0);
  EXPECT_EQ(e.max_depth_error, 0.0625);
}

// The frame's rms is over all compared vertices, not the mean of per-draw
// rms: draw 1 has one vertex 3 px off, draw 2 three vertices 1 px off, so the
// frame rms is sqrt((9 + 3) / 4) = sqrt(3), not (3 + 1) / 2.
TEST(ErrorMetricsTest, AccumulatorSumsDrawsOfAFrame) {
  const std::vector<WindowVertex> ref1 = {Ref(0, 0, 0)};
  const std::vector<ChipVertex> chip1 = {Chip(ref1[0], 3, 0)};
  const std::vector<WindowVertex> ref2 = {Ref(0, 0, 0), Ref(0.5, 0, 0),
                                          Ref(3, 0, 0)};
  const std::vector<ChipVertex> chip2 = {
      Chip(ref2[0], 0, 1), Chip(ref2[1], 0, -1), Chip(ref2[2], 0, 0)};
  ErrorAccumulator frame;
  frame.Add(ref1, chip1.data(), 1, kWidth, kHeight, kNear, kFar, 1.0);
  frame.Add(ref2, chip2.data(), 3, kWidth, kHeight, kNear, kFar, 1.0);
  const ScreenError e = frame.Result();
  EXPECT_EQ(e.compared, 3u);
  EXPECT_EQ(e.clip_mismatches, 1u);  // ref2[2]: outside, kept
  EXPECT_EQ(e.max_px, 3.0);
  EXPECT_DOUBLE_EQ(e.rms_px, std::sqrt((9.0 + 1 + 1) / 3));
  EXPECT_EQ(e.over_tolerance, 1u);

  frame.Reset();  // frame boundary
  const ScreenError empty = frame.Result();
  EXPECT_EQ(empty.compared, 0u);
  EXPECT_EQ(empty.rms_px, 0.0);
  EXPECT_EQ(empty.max_px, 0.0);
}

TEST(ErrorMetricsTest, NonFiniteChipOutputIsAnInfiniteError) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0), Ref(0.5, 0, 0)};
  ChipVertex bad = Chip(ref[0], 0, 0);
  bad.x = std::numeric_limits<double>::quiet_NaN();
  bad.z = std::numeric_limits<double>::quiet_NaN();
  const std::vector<ChipVertex> chip = {bad, Chip(ref[1], 0.25, 0)};
  const ScreenError e = Compare(ref, chip, 1.0);
  EXPECT_EQ(e.compared, 2u);
  EXPECT_EQ(e.over_tolerance, 1u);
  EXPECT_TRUE(std::isinf(e.max_px));
  EXPECT_TRUE(std::isinf(e.rms_px));
  EXPECT_TRUE(std::isinf(e.max_depth_error));
  EXPECT_TRUE(std::isinf(e.object_max));
}

// The two modules together: the chip output the reference itself predicts
// has no error; one vertex moved by 0.5 px shows exactly that.
TEST(ErrorMetricsTest, AgainstReferencePipeline) {
  ReferencePipeline p;
  p.MatrixMode(MatrixStack::kProjection);
  p.Frustum(-1, 1, -0.75, 0.75, 1, 100);
  p.MatrixMode(MatrixStack::kModelview);
  p.Translate(0, 0, -5);
  p.Rotate(30, 0, 1, 0);
  p.Viewport(0, 0, 640, 480);
  const float xyz[] = {0, 0, 0, 1, 1, 1, -1, 0.5f, 0.25f, 0, 0, 10};
  std::vector<WindowVertex> ref;
  p.Transform(xyz, 4, &ref);
  ASSERT_FALSE(ref[3].inside);  // behind the eye

  std::vector<ChipVertex> chip;
  for (const WindowVertex& v : ref) {
    chip.push_back({v.x, v.y, v.z, v.w, !v.inside});
  }
  chip[1].y += 0.5;
  const ScreenError e =
      CompareScreen(ref, chip.data(), chip.size(), 640, 480, 0, 1, 1.0);
  EXPECT_EQ(e.compared, 3u);
  EXPECT_EQ(e.clip_mismatches, 0u);
  // Adding 0.5 to a window y below 480 rounds by at most half an ulp of 512.
  const double rounding = 512 * std::numeric_limits<double>::epsilon();
  EXPECT_NEAR(e.max_px, 0.5, rounding);
  EXPECT_NEAR(e.object_max, 0.5 * 2 / 480, rounding * 2 / 480);
  EXPECT_EQ(e.over_tolerance, 0u);
}

TEST(ErrorMetricsTest, Reports) {
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0)};
  const ScreenError e = Compare(ref, {Chip(ref[0], 3, 4)}, 1.0);
  EXPECT_NE(e.BriefReport().find("compared 1"), std::string::npos);
  EXPECT_NE(e.BriefReport().find("max 5 px"), std::string::npos);
  const std::string full = e.FullReport();
  EXPECT_NE(full.find("over tolerance:"), std::string::npos);
  EXPECT_NE(full.find("object-space error max:"), std::string::npos);
  EXPECT_EQ(full.back(), '\n');
}

using ErrorMetricsDeathTest = ::testing::Test;

TEST(ErrorMetricsDeathTest, BadArgumentsAreBugs) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::vector<WindowVertex> ref = {Ref(0, 0, 0)};
  const ChipVertex chip[2] = {};
  EXPECT_DEATH(CompareScreen(ref, chip, 2, kWidth, kHeight, 0, 1, 1),
               "counts differ");
  EXPECT_DEATH(CompareScreen(ref, chip, 1, 0, kHeight, 0, 1, 1),
               "non-empty viewport");
}

}  // namespace
}  // namespace vpsim::analysis
