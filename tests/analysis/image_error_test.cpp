#include "analysis/image_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vpsim::analysis {
namespace {

constexpr int kSize = 64;

std::vector<uint8_t> Black(int w, int h) { return std::vector<uint8_t>(size_t(w) * h * 4, 0); }

TEST(CompareImagesTest, PoolsTheThreeChannelsOverEveryPixel) {
  std::vector<uint8_t> a = Black(4, 2), b = Black(4, 2);
  a[0] = 51;   // pixel 0, R
  a[4 * 5 + 2] = 255;  // pixel 5, B
  b[4 * 5 + 3] = 200;  // alpha is not compared
  const ImageError e = CompareImages(a, b, 4, 2);
  ASSERT_TRUE(e.available);
  // (51^2 + 255^2) / (3 channels x 8 pixels), in units of 1/255.
  EXPECT_DOUBLE_EQ(e.rms, std::sqrt((51.0 * 51 + 255.0 * 255) / 24.0) / 255.0);
  EXPECT_DOUBLE_EQ(e.max_channel_difference, 1.0);
  EXPECT_EQ(e.differing_pixels, 2u);
  EXPECT_EQ(e.pixels, 8u);
  EXPECT_EQ(e.covered_pixels, 0u);  // b's pixels are all black in R, G, B
}

TEST(CompareImagesTest, IdenticalPicturesHaveNoError) {
  std::vector<uint8_t> a = Black(3, 3);
  for (size_t i = 0; i < a.size(); ++i) a[i] = uint8_t(i * 7);
  const ImageError e = CompareImages(a, a, 3, 3);
  EXPECT_EQ(e.rms, 0.0);
  EXPECT_EQ(e.differing_pixels, 0u);
}

class MeterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!meter_.available()) GTEST_SKIP() << "no OSMesa: " << meter_.unavailable_reason();
  }
  // A rectangle [x0, x1] x [0, kSize] at depth z in one colour, as two
  // triangles appended to `frame` (the same vertices in chip and reference
  // unless chip_x1 differs).
  static void Rectangle(FrameVertices* frame, std::vector<uint32_t>* indices, double x0,
                        double x1, double chip_x1, double z, const double rgb[3]) {
    const uint32_t base = uint32_t(frame->chip.size());
    const double xs[4] = {x0, x1, x1, x0}, ys[4] = {0, 0, kSize, kSize};
    const double chip_xs[4] = {x0, chip_x1, chip_x1, x0};
    for (int i = 0; i < 4; ++i) {
      RasterVertex r{xs[i], ys[i], z, {rgb[0], rgb[1], rgb[2]}};
      RasterVertex c = r;
      c.x = chip_xs[i];
      frame->reference.push_back(r);
      frame->chip.push_back(c);
      frame->drawable.push_back(1);
    }
    indices->insert(indices->end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  ImageErrorMeter meter_{kSize, kSize};
};

TEST_F(MeterTest, SamePicturesGiveZeroAndFlatColoursArriveExactly) {
  FrameVertices frame;
  std::vector<uint32_t> indices;
  const double red[3] = {1, 0, 0};
  Rectangle(&frame, &indices, 0, 32, 32, 0.5, red);
  const ImageError e = meter_.Measure(frame, indices);
  ASSERT_TRUE(e.available);
  EXPECT_EQ(e.rms, 0.0);
  // Pixel centres at half-integers: x in [0, 32) covers exactly 32 columns.
  EXPECT_EQ(e.covered_pixels, 32u * kSize);
  EXPECT_EQ(e.triangles_drawn, 2u);
  const std::vector<uint8_t>& img = meter_.original();
  EXPECT_EQ(img[0], 255);
  EXPECT_EQ(img[1], 0);
  EXPECT_EQ(img[2], 0);
}

TEST_F(MeterTest, OneColumnShiftedIsTheExpectedError) {
  FrameVertices frame;
  std::vector<uint32_t> indices;
  const double white[3] = {1, 1, 1};
  // The chip's rectangle is one pixel column wider: kSize pixels differ by
  // 255 in all three channels, e_rms = sqrt(kSize * 3 / (3 kSize^2)).
  Rectangle(&frame, &indices, 0, 32, 33, 0.5, white);
  const ImageError e = meter_.Measure(frame, indices);
  EXPECT_EQ(e.differing_pixels, uint64_t(kSize));
  EXPECT_DOUBLE_EQ(e.rms, std::sqrt(1.0 / kSize));
  EXPECT_DOUBLE_EQ(e.max_channel_difference, 1.0);
}

TEST_F(MeterTest, DepthTestKeepsTheNearerSurfaceInEitherOrder) {
  const double red[3] = {1, 0, 0}, green[3] = {0, 1, 0};
  for (bool near_first : {true, false}) {
    FrameVertices frame;
    std::vector<uint32_t> indices;
    if (near_first) Rectangle(&frame, &indices, 0, kSize, kSize, 0.25, green);
    Rectangle(&frame, &indices, 0, kSize, kSize, 0.75, red);
    if (!near_first) Rectangle(&frame, &indices, 0, kSize, kSize, 0.25, green);
    meter_.Measure(frame, indices);
    const std::vector<uint8_t>& img = meter_.estimate();
    EXPECT_EQ(img[0], 0) << near_first;
    EXPECT_EQ(img[1], 255) << near_first;
  }
}

TEST_F(MeterTest, TriangleWithAnUndrawableVertexIsInNeitherPicture) {
  FrameVertices frame;
  std::vector<uint32_t> indices;
  const double white[3] = {1, 1, 1};
  Rectangle(&frame, &indices, 0, 32, 40, 0.5, white);  // would differ
  frame.drawable[2] = 0;  // a corner of both triangles
  const ImageError e = meter_.Measure(frame, indices);
  EXPECT_EQ(e.triangles_drawn, 0u);
  EXPECT_EQ(e.triangles_skipped, 2u);
  EXPECT_EQ(e.rms, 0.0);
  EXPECT_EQ(e.covered_pixels, 0u);
}

TEST(ImageErrorTest, UnavailableSaysWhyAndGivesNoNumber) {
  ImageError e;
  EXPECT_FALSE(e.available);
  e.unavailable_reason = "no OSMesa";
  EXPECT_EQ(e.BriefReport(), "image error unavailable: no OSMesa");
}

}  // namespace
}  // namespace vpsim::analysis
