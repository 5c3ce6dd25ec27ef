// Per-vertex frame data (viz/frame_data.h) from a real run: every field is
// checked against what the driver and chip counted independently (the
// frame's statistics) and against the accuracy contract.
#include "viz/frame_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "tests/viz/viz_test_util.h"
#include "tools/run_command.h"

namespace vpsim {
namespace {

using testing_viz::SmallRun;
using viz::CullReason;

double Stat(const FrameResult& f, const std::string& name) {
  for (const auto& [n, v] : f.all_stats) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no statistic " << name;
  return -1;
}

// The close view of the planner bench (fov 20, distance 0.3), culled even
// where it costs bus bytes, so that frustum, back-face and unreferenced
// vertices all occur in frame 1.
TEST(FrameData, CulledViewMatchesTheDriversCounts) {
  RunOptions o = SmallRun();
  o.fov_degrees = 20;
  o.distance_scale = 0.3;
  o.cull = "all";
  o.cull_even_if_costlier = true;
  RunResult r;
  const Status s = vpsim::Run(o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(r.vertex_frame, 1);
  const viz::FrameVertexData& d = r.vertex_data;
  ASSERT_EQ(d.size(), r.vertices);
  const FrameResult& f = r.frames[1];
  std::map<CullReason, uint64_t> by_reason;
  std::map<int, uint64_t> by_bits;
  for (size_t v = 0; v < d.size(); ++v) {
    SCOPED_TRACE("vertex " + std::to_string(v));
    const auto reason = static_cast<CullReason>(d.cull_reason[v]);
    ++by_reason[reason];
    const bool sent =
        reason == CullReason::kKept || reason == CullReason::kClipped;
    EXPECT_EQ(std::isnan(d.bits[v]), !sent);
    EXPECT_EQ(std::isnan(d.error_px[v]), reason != CullReason::kKept);
    // The plan covers every vertex, culled or not, and was what was sent.
    EXPECT_FALSE(std::isnan(d.planned_bits[v]));
    if (sent) {
      EXPECT_EQ(d.bits[v], d.planned_bits[v]);
      ++by_bits[int(d.bits[v])];
    }
    // View-dependent: every vertex has the level of its planning node.
    EXPECT_GE(d.octree_level[v], 0);
    // The accuracy contract: within the tolerance.
    if (reason == CullReason::kKept) {
      EXPECT_LE(d.error_px[v], o.tolerance_px);
    }
  }
  EXPECT_EQ(by_reason[CullReason::kFrustum],
            uint64_t(Stat(f, "driver.cull_vertices_frustum")));
  EXPECT_EQ(by_reason[CullReason::kBackFace],
            uint64_t(Stat(f, "driver.cull_vertices_back_face")));
  EXPECT_EQ(by_reason[CullReason::kUnreferenced],
            uint64_t(Stat(f, "driver.cull_vertices_unreferenced")));
  EXPECT_EQ(by_reason[CullReason::kClipped], f.stats.clipped_vertices);
  EXPECT_GT(by_reason[CullReason::kFrustum], 0u);
  EXPECT_GT(by_reason[CullReason::kBackFace], 0u);
  // Figure 9's histogram counts the same vertices at the same bits.
  for (int bits = 2; bits <= 32; ++bits) {
    const std::string name =
        "driver.vertices_at_" + std::to_string(bits) + "_bits";
    EXPECT_EQ(by_bits[bits], uint64_t(Stat(f, name))) << name;
  }
  // The errors are the run's: the largest is the frame's max_px.
  double worst = 0;
  for (float e : d.error_px) {
    if (!std::isnan(e)) worst = std::max(worst, double(e));
  }
  EXPECT_NEAR(worst, f.error.max_px, 1e-6 * std::max(1.0, f.error.max_px))
      << "float storage of the error: 2^-24 relative";
}

// Levels: the nodes that planned vertices lie at more than one depth for a
// view-dependent plan, and no deeper than the octree (at most 16, the build
// limit); uniform precision has none.
TEST(FrameData, OctreeLevelsOnlyForViewDependentPlans) {
  RunOptions o = SmallRun();
  RunResult r;
  ASSERT_TRUE(vpsim::Run(o, &r).ok());
  int lo = 100, hi = -100;
  for (int8_t l : r.vertex_data.octree_level) {
    lo = std::min(lo, int(l));
    hi = std::max(hi, int(l));
  }
  EXPECT_GE(lo, 0);
  EXPECT_LE(hi, 16);
  EXPECT_LT(lo, hi) << "a single level: the plan did not vary over the octree";

  o.mode = "uniform";
  ASSERT_TRUE(vpsim::Run(o, &r).ok());
  const double bits = double(r.frames[1].stats.vertex_bits_max);
  for (size_t v = 0; v < r.vertex_data.size(); ++v) {
    EXPECT_EQ(r.vertex_data.octree_level[v], -1);
    EXPECT_EQ(r.vertex_data.cull_reason[v], uint8_t(CullReason::kKept));
    EXPECT_EQ(r.vertex_data.bits[v], bits);
  }
  o.mode = "float32";
  ASSERT_TRUE(vpsim::Run(o, &r).ok());
  EXPECT_EQ(r.vertex_data.bits[0], 32.0f);
  EXPECT_EQ(r.vertex_data.planned_bits[0], 32.0f);
}

TEST(FrameData, BadOutputVerticesAreErrorsNamingThem) {
  std::vector<analysis::WindowVertex> ref(4);
  VPoutputvertex out{};
  out.vertex = 4;
  viz::FrameVertexData d;
  Status s = viz::BuildFrameVertexData(4, &out, 1, ref.data(), nullptr, &d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("output vertex 0 names vertex 4"),
            std::string::npos)
      << s.message();
  out.vertex = 1;
  out.draw = 2;
  s = viz::BuildFrameVertexData(4, &out, 1, ref.data(), nullptr, &d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("of draw 2"), std::string::npos) << s.message();
  DrawVertexPlan plan;
  plan.first = 2;
  plan.vertices.resize(3);
  s = viz::BuildFrameVertexData(4, nullptr, 0, ref.data(), &plan, &d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("[2, 5)"), std::string::npos) << s.message();
}

TEST(FrameData, RunOptionsAreChecked) {
  const char* too_late[] = {"run", "--frames", "3", "--vtp-frame", "3"};
  RunOptions o;
  bool help = false;
  Status s = ParseRunOptions(5, too_late, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--vtp-frame 3: the run has frames 0..2"),
            std::string::npos)
      << s.message();
  const char* timing[] = {"run", "--picture-frame", "0", "--timing-only"};
  s = ParseRunOptions(4, timing, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--picture-frame needs the output vertices"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace vpsim
