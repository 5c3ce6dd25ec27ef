// End to end: `vpsim run --image-error`, the paper's image-space e_rms (§8)
// per frame, on the bundled bunny.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tools/run_command.h"

namespace vpsim {
namespace {

RunOptions LitSmall() {
  RunOptions o;
  o.frames = 2;
  o.width = o.height = 256;
  o.lights = 2;
  o.mode = "view-dependent";
  o.image_error = true;
  o.out_dir = "";
  o.quiet = true;
  return o;
}

RunResult RunOrFail(const RunOptions& options) {
  RunResult result;
  const Status s = Run(options, &result);
  EXPECT_TRUE(s.ok()) << s.message();
  return result;
}

double MeanRms(const RunResult& r) {
  double sum = 0;
  for (const FrameResult& f : r.frames) sum += f.image_error.rms;
  return r.frames.empty() ? 0 : sum / double(r.frames.size());
}

TEST(ImageErrorE2E, LitFramesGetADeterministicImageError) {
  const RunResult a = RunOrFail(LitSmall());
  ASSERT_EQ(a.frames.size(), 2u);
  if (!a.frames[0].image_error.available) {
    GTEST_SKIP() << a.frames[0].image_error.unavailable_reason;
  }
  const RunResult b = RunOrFail(LitSmall());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const analysis::ImageError& e = a.frames[i].image_error;
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(e.pixels, 256u * 256u);
    // The bunny's bounding sphere fills the view (the bunny itself covers
    // 15-25% of it over the orbit) and every triangle has its vertices inside.
    EXPECT_GT(e.covered_pixels, e.pixels / 10);
    EXPECT_EQ(e.triangles_skipped, 0u);
    EXPECT_EQ(e.triangles_drawn, a.triangles);
    // Same inputs, same pictures, bit for bit.
    EXPECT_EQ(e.rms, b.frames[i].image_error.rms);
    EXPECT_EQ(e.differing_pixels, b.frames[i].image_error.differing_pixels);
  }
}

// The chip's picture is really the chip's: positions sent at 5 bits (far
// from the 1 px tolerance) give a larger e_rms than the planned bits.
TEST(ImageErrorE2E, CoarsePositionsGiveALargerImageError) {
  const RunResult planned = RunOrFail(LitSmall());
  if (!planned.frames[0].image_error.available) {
    GTEST_SKIP() << planned.frames[0].image_error.unavailable_reason;
  }
  RunOptions coarse = LitSmall();
  coarse.mode = "uniform";
  coarse.bits = 5;
  const RunResult bad = RunOrFail(coarse);
  EXPECT_GT(bad.max_error_px(), 1.0);
  EXPECT_GT(MeanRms(bad), 2 * MeanRms(planned));
}

TEST(ImageErrorE2E, OptionsThatCannotGiveAPictureAreErrors) {
  const char* timing[] = {"run", "--image-error", "--timing-only"};
  RunOptions o;
  bool help = false;
  const Status s = ParseRunOptions(3, timing, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--image-error"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("--timing-only"), std::string::npos) << s.message();
  const char* fitted[] = {"run", "--image-error", "--fidelity", "fitted", "--model", "f.json"};
  const Status t = ParseRunOptions(6, fitted, &o, &help);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.message().find("--fidelity fitted"), std::string::npos) << t.message();
}

// A scene's pictures hold every draw: the lit scene's 21 draws of 6 meshes
// under 3 lights, each lit by the reference with its own material.
RunOptions LitScene(const std::string& path) {
  RunOptions o;
  o.scene = path;
  o.frames = 2;
  o.image_error = true;
  o.out_dir = "";
  o.quiet = true;
  o.flags_given = {"--frames", "--image-error"};
  return o;
}

TEST(ImageErrorE2E, SceneFramesGetADeterministicImageErrorOfEveryDraw) {
  const std::string path = std::string(VPSIM_SOURCE_DIR) + "/scenes/lit_small.yaml";
  const RunResult a = RunOrFail(LitScene(path));
  ASSERT_EQ(a.frames.size(), 2u);
  if (!a.frames[0].image_error.available) {
    GTEST_SKIP() << a.frames[0].image_error.unavailable_reason;
  }
  const RunResult b = RunOrFail(LitScene(path));
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const analysis::ImageError& e = a.frames[i].image_error;
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(e.pixels, 512u * 512u);
    EXPECT_GT(e.covered_pixels, e.pixels / 10);
    EXPECT_EQ(e.triangles_drawn + e.triangles_skipped, a.triangles);
    EXPECT_GT(e.triangles_drawn, a.triangles / 2);
    EXPECT_EQ(e.rms, b.frames[i].image_error.rms);
  }

  // The same scene at 5 bits a coordinate: a larger e_rms, so the chip's
  // picture is the chip's.
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string coarse = text.str();
  const std::string policy = "precision: {mode: uniform, tolerance_px: 1.0}";
  ASSERT_NE(coarse.find(policy), std::string::npos);
  coarse.replace(coarse.find(policy), policy.size(),
                 "precision: {mode: uniform, tolerance_px: 1.0, bits: 5}");
  const std::string coarse_path = testing::TempDir() + "/vpsim_lit_small_5_bits.yaml";
  std::ofstream(coarse_path) << coarse;
  const RunResult bad = RunOrFail(LitScene(coarse_path));
  EXPECT_GT(bad.max_error_px(), 1.0);
  EXPECT_GT(MeanRms(bad), 2 * MeanRms(a));
}

}  // namespace
}  // namespace vpsim
