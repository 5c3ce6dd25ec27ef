#include "analysis/image_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "analysis/bmp_image.h"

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

uint32_t Le32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 |
         uint32_t(b[at + 3]) << 24;
}

TEST(BmpImageTest, HeaderRowPaddingAndChannelOrder) {
  // 3 x 2 pixels: rows of 9 bytes padded to 12.
  std::vector<uint8_t> rgba = Black(3, 2);
  rgba[0] = 10;   // bottom-left R
  rgba[1] = 20;   // G
  rgba[2] = 30;   // B
  rgba[4 * 5 + 0] = 200;  // top-right R
  const std::string path = testing::TempDir() + "/vpsim_bmp_test.bmp";
  ASSERT_TRUE(WriteBmp(path, rgba, 3, 2).ok());
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(b.size(), 54u + 2 * 12);
  EXPECT_EQ(b[0], 'B');
  EXPECT_EQ(b[1], 'M');
  EXPECT_EQ(Le32(b, 2), b.size());
  EXPECT_EQ(Le32(b, 10), 54u);
  EXPECT_EQ(Le32(b, 18), 3u);
  EXPECT_EQ(Le32(b, 22), 2u);  // positive: bottom-up rows, as GL's
  EXPECT_EQ(b[28], 24);
  EXPECT_EQ(b[54 + 0], 30);  // B, G, R
  EXPECT_EQ(b[54 + 1], 20);
  EXPECT_EQ(b[54 + 2], 10);
  EXPECT_EQ(b[54 + 12 + 6 + 2], 200);  // second row, third pixel, R
}

TEST(BmpImageTest, UnwritablePathIsAnErrorNamingIt) {
  const Status s = WriteBmp("/nonexistent-dir/x.bmp", Black(1, 1), 1, 1);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent-dir/x.bmp"), std::string::npos);
}

TEST(BmpImageTest, DifferencePictureIsScaledAndClamped) {
  std::vector<uint8_t> a = Black(2, 1), b = Black(2, 1);
  a[0] = 3;
  b[4 + 1] = 100;
  const std::vector<uint8_t> d = DifferencePicture(a, b, 8);
  EXPECT_EQ(d[0], 24);
  EXPECT_EQ(d[4 + 1], 255);
  EXPECT_EQ(d[3], 255);
}

}  // namespace
}  // namespace vpsim::analysis
