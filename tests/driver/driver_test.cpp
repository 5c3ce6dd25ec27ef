// Tests of driver/driver.h: Draw + EndFrame with client-array draws through
// the chip. Output within the tolerance (and the planner's bound) of the exact
// window position; non-finite positions are an error that leaves the frame as
// it was; unchanged state is not re-sent; client-set bits are honoured; the
// float32 mode equals the chip's float units.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "chip_model/chip.h"
#include "chip_model/chip_config.h"
#include "chip_model/clip_divide_unit.h"
#include "chip_model/transform_unit.h"
#include "core/stats.h"
#include "driver/driver.h"
#include "driver/precision.h"
#include "tests/driver/test_matrices.h"

namespace vpsim {
namespace {

using testing_matrices::Frustum;
using testing_matrices::Mat;
using testing_matrices::Translate;
using testing_matrices::operator*;

// ------------------------------------------------------------- helpers --

Mat ScaleRotateZ(double sx, double sy, double sz, double angle) {
  Mat r;
  const double c = std::cos(angle), s = std::sin(angle);
  r.m[0] = c * sx;
  r.m[1] = s * sx;
  r.m[4] = -s * sy;
  r.m[5] = c * sy;
  r.m[10] = sz;
  return r;
}

std::vector<float> RandomPositions(size_t count, uint64_t seed, float lo,
                                   float hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<float> p(3 * count);
  for (float& v : p) v = u(rng);
  return p;
}

DrawCall MakeCall(const Mat& projection, const Mat& modelview,
                  const Viewport& vp, const std::vector<float>& positions,
                  double tolerance = 1.0) {
  DrawCall call;
  std::copy(projection.m, projection.m + 16, call.projection);
  std::copy(modelview.m, modelview.m + 16, call.modelview);
  call.viewport = vp;
  call.positions = positions.data();
  call.vertex_count = positions.size() / 3;
  call.policy.tolerance_px = tolerance;
  return call;
}

double Stat(const std::vector<StatValue>& stats, const std::string& group,
            const std::string& name) {
  for (const StatValue& s : stats) {
    if (s.group == group && s.name == name) return s.value;
  }
  ADD_FAILURE() << "no statistic " << group << "." << name;
  return -1;
}

// The exact window position (long double) of positions[i] under P * MV.
struct Exact {
  long double x, y, w;
};
Exact ExactWindow(const DrawCall& call, size_t i) {
  long double pmv[16];
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      long double sum = 0;
      for (int k = 0; k < 4; ++k) {
        sum += (long double)call.projection[k * 4 + row] * call.modelview[col * 4 + k];
      }
      pmv[col * 4 + row] = sum;
    }
  }
  const float* p = call.positions + i * call.stride_floats;
  long double c[4];
  for (int row = 0; row < 4; ++row) {
    c[row] = pmv[row] * p[0] + pmv[4 + row] * p[1] + pmv[8 + row] * p[2] +
             pmv[12 + row];
  }
  const Viewport& vp = call.viewport;
  return {vp.x + 0.5L * vp.width * (1 + c[0] / c[3]),
          vp.y + 0.5L * vp.height * (1 + c[1] / c[3]), c[3]};
}

// Every kept output vertex of the draw [first, first + count) of the last
// frame is within the tolerance and the planner's bound; returns how many
// were kept.
size_t ExpectWithinTolerance(const Driver& driver, const DrawCall& call,
                             uint32_t first, uint32_t count,
                             size_t output_first) {
  const FrameOutput& out = driver.chip().last_frame_output();
  const UniformPlan& plan = driver.last_plan();
  BoundingCube cube;
  EXPECT_TRUE(ComputeBoundingCube(call.positions + size_t(first) * call.stride_floats,
                                  call.stride_floats, count, &cube).ok());
  double on[16];
  cube.ObjectFromNormalized(on);
  Mat normalize;
  std::copy(on, on + 16, normalize.m);
  Mat p, mv;
  std::copy(call.projection, call.projection + 16, p.m);
  std::copy(call.modelview, call.modelview + 16, mv.m);
  const Mat transform = (p * mv) * normalize;
  const double bound =
      BoundErrorPx(transform.m, call.viewport, plan.bits, plan.nearest_distance);
  size_t kept = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const size_t o = output_first + i;
    if (out.clipped[o]) continue;
    ++kept;
    const Exact e = ExactWindow(call, first + i);
    const double error =
        double(std::hypot((long double)out.x[o] - e.x, (long double)out.y[o] - e.y));
    EXPECT_GT(double(e.w), 0.0) << i;
    EXPECT_LE(error, call.policy.tolerance_px) << "vertex " << first + i;
    EXPECT_LE(error, bound) << "vertex " << first + i;
  }
  return kept;
}

const Viewport kViewport{0, 0, 1024, 768, 0.0, 1.0};

Mat Perspective() {
  return Frustum(-0.6, 0.6, -0.45, 0.45, 1.0, 100.0);
}
Mat ModelView() {
  return Translate(0.3, -0.2, -6) * ScaleRotateZ(1.5, 0.7, 1.2, 0.4);
}

// ----------------------------------------------------------- accuracy --

TEST(DriverDraw, IdentityMatricesWithinTolerance) {
  const std::vector<float> positions = RandomPositions(700, 1, -0.95f, 0.95f);
  Driver driver{ChipConfig()};
  const DrawCall call = MakeCall(Mat(), Mat(), kViewport, positions, 0.5);
  uint32_t first = 99, count = 99;
  ASSERT_TRUE(driver.Draw(call, &first, &count).ok());
  EXPECT_EQ(first, 0u);
  EXPECT_EQ(count, 700u);
  ASSERT_TRUE(driver.EndFrame().ok());
  const FrameOutput& out = driver.chip().last_frame_output();
  ASSERT_EQ(out.vertex_count(), 700u);
  const int bits = driver.last_plan().bits;
  for (size_t i = 0; i < 700; ++i) EXPECT_EQ(out.bits[i], bits);
  EXPECT_EQ(ExpectWithinTolerance(driver, call, 0, 700, 0), 700u);
  const std::vector<StatValue>& s = driver.last_frame_stats();
  EXPECT_EQ(Stat(s, "driver", "draws"), 1.0);
  EXPECT_EQ(Stat(s, "driver", "vertices_sent"), 700.0);
  EXPECT_EQ(Stat(s, "driver", "vertex_bits_min"), double(bits));
  EXPECT_EQ(Stat(s, "driver", "vertex_bits_max"), double(bits));
  EXPECT_EQ(Stat(s, "timing", "batches"), 3.0);  // 256 + 256 + 188
}

TEST(DriverDraw, PerspectiveIndexedDrawWithinTolerance) {
  const std::vector<float> positions = RandomPositions(500, 2, -1.3f, 1.1f);
  std::vector<uint32_t> indices;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 300; ++i) indices.push_back(40 + uint32_t(rng() % 200));
  indices.push_back(40);
  indices.push_back(239);
  for (double tolerance : {0.0625, 0.3, 1.0, 3.0}) {
    SCOPED_TRACE(tolerance);
    Driver driver{ChipConfig()};
    DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions,
                             tolerance);
    call.indices = indices.data();
    call.index_count = indices.size();
    uint32_t first = 0, count = 0;
    ASSERT_TRUE(driver.Draw(call, &first, &count).ok());
    EXPECT_EQ(first, 40u);
    EXPECT_EQ(count, 200u);
    ASSERT_TRUE(driver.EndFrame().ok());
    const FrameOutput& out = driver.chip().last_frame_output();
    ASSERT_EQ(out.vertex_count(), 200u);
    ASSERT_EQ(out.draws.size(), 1u);
    ASSERT_EQ(out.indices.size(), indices.size());
    for (size_t i = 0; i < indices.size(); ++i) {
      EXPECT_EQ(out.indices[i], indices[i] - 40);
    }
    EXPECT_GT(ExpectWithinTolerance(driver, call, 40, 200, 0), 100u);
  }
}

TEST(DriverDraw, SeveralDrawsInOneFrame) {
  const std::vector<float> a = RandomPositions(300, 4, -1, 1);
  const std::vector<float> b = RandomPositions(90, 5, 10, 12);
  Driver driver{ChipConfig()};
  const DrawCall first = MakeCall(Perspective(), ModelView(), kViewport, a, 1.0);
  const DrawCall second = MakeCall(
      Perspective(), Translate(-11, -11, -25), {10, 20, 500, 400, 0.1, 0.9}, b,
      0.25);
  ASSERT_TRUE(driver.Draw(first).ok());
  const UniformPlan plan_first = driver.last_plan();
  ASSERT_TRUE(driver.Draw(second).ok());
  ASSERT_TRUE(driver.EndFrame().ok());
  const FrameOutput& out = driver.chip().last_frame_output();
  ASSERT_EQ(out.vertex_count(), 390u);
  ASSERT_EQ(out.draws.size(), 2u);
  EXPECT_EQ(out.draws[1].first_vertex, 300u);
  EXPECT_EQ(out.bits[0], plan_first.bits);
  EXPECT_EQ(out.bits[300], driver.last_plan().bits);
  EXPECT_GT(ExpectWithinTolerance(driver, second, 0, 90, 300), 0u);
  const std::vector<StatValue>& s = driver.last_frame_stats();
  EXPECT_EQ(Stat(s, "driver", "draws"), 2.0);
  EXPECT_EQ(Stat(s, "driver", "vertices_sent"), 390.0);
}

// ------------------------------------------------------------- errors --

std::vector<uint64_t> StatBits(const std::vector<StatValue>& stats) {
  std::vector<uint64_t> bits;
  for (const StatValue& s : stats) bits.push_back(std::bit_cast<uint64_t>(s.value));
  return bits;
}

TEST(DriverErrors, NonFinitePositionsLeaveTheStreamUnchanged) {
  const std::vector<float> good = RandomPositions(120, 6, -1, 1);
  const DrawCall good_call = MakeCall(Perspective(), ModelView(), kViewport, good);
  // The reference: good draw, good draw, end.
  Driver reference{ChipConfig()};
  ASSERT_TRUE(reference.Draw(good_call).ok());
  ASSERT_TRUE(reference.Draw(good_call).ok());
  ASSERT_TRUE(reference.EndFrame().ok());
  const float kBad[] = {std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity(),
                        -std::numeric_limits<float>::infinity()};
  for (float bad_value : kBad) {
    for (int mode = 0; mode < 2; ++mode) {  // uniform fixed, float32
      SCOPED_TRACE(std::to_string(bad_value) + " mode " + std::to_string(mode));
      std::vector<float> bad = good;
      bad[3 * 57 + 1] = bad_value;
      DrawCall bad_call = MakeCall(Perspective(), ModelView(), kViewport, bad);
      if (mode == 1) bad_call.policy.mode = PrecisionMode::kFloat32;
      Driver driver{ChipConfig()};
      // Bad before anything, and between two good draws.
      Status s = driver.Draw(bad_call);
      ASSERT_FALSE(s.ok());
      EXPECT_NE(s.message().find("vertex 57 "), std::string::npos) << s.message();
      ASSERT_TRUE(driver.Draw(good_call).ok());
      EXPECT_FALSE(driver.Draw(bad_call).ok());
      ASSERT_TRUE(driver.Draw(good_call).ok());
      ASSERT_TRUE(driver.EndFrame().ok());
      EXPECT_EQ(StatBits(driver.last_frame_stats()),
                StatBits(reference.last_frame_stats()));
      const FrameOutput& out = driver.chip().last_frame_output();
      const FrameOutput& ref = reference.chip().last_frame_output();
      ASSERT_EQ(out.vertex_count(), ref.vertex_count());
      for (size_t i = 0; i < out.vertex_count(); ++i) {
        ASSERT_EQ(out.x[i], ref.x[i]);
        ASSERT_EQ(out.y[i], ref.y[i]);
      }
    }
  }
}

TEST(DriverErrors, NonFiniteIndexedVertexNamesItsArrayIndex) {
  std::vector<float> positions = RandomPositions(50, 7, -1, 1);
  positions[3 * 30 + 2] = std::numeric_limits<float>::quiet_NaN();
  const uint32_t indices[] = {20, 30, 40};
  DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions);
  call.indices = indices;
  call.index_count = 3;
  Driver driver{ChipConfig()};
  const Status s = driver.Draw(call);
  ASSERT_FALSE(s.ok());
  // Named by its index in the client's array, not in the range the draw sends
  // (which starts at 20).
  EXPECT_NE(s.message().find("vertex 30 "), std::string::npos) << s.message();
  ASSERT_TRUE(driver.EndFrame().ok());
  EXPECT_EQ(driver.chip().last_frame_output().vertex_count(), 0u);
  EXPECT_EQ(Stat(driver.last_frame_stats(), "driver", "draws"), 0.0);
}

// -------------------------------------------------- state not re-sent --

TEST(DriverState, UnchangedTransformAndViewportAreNotResent) {
  const std::vector<float> positions = RandomPositions(100, 8, -1, 1);
  const DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions);
  auto command_bytes = [&](int draws, const Viewport* second_viewport) {
    Driver driver{ChipConfig()};
    for (int i = 0; i < draws; ++i) {
      DrawCall c = call;
      if (i == 1 && second_viewport != nullptr) c.viewport = *second_viewport;
      EXPECT_TRUE(driver.Draw(c).ok());
    }
    EXPECT_TRUE(driver.EndFrame().ok());
    return Stat(driver.last_frame_stats(), "bus", "command_bytes");
  };
  const double one = command_bytes(1, nullptr);
  const double two = command_bytes(2, nullptr);
  // Stream begin 8 + transform 128 + viewport 48 + draw 8 for the first draw;
  // the second identical draw sends only its draw command.
  EXPECT_EQ(one, 8.0 + 128 + 48 + 8);
  EXPECT_EQ(two - one, 8.0);
  EXPECT_LT(two - one, one);
  // A changed viewport is sent again (the transform is not).
  const Viewport moved{5, 0, 1024, 768, 0.0, 1.0};
  EXPECT_EQ(command_bytes(2, &moved) - one, 48.0 + 8);
}

TEST(DriverState, NextFrameReusesTheChipsState) {
  const std::vector<float> positions = RandomPositions(100, 9, -1, 1);
  const DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions);
  Driver driver{ChipConfig()};
  ASSERT_TRUE(driver.Draw(call).ok());
  ASSERT_TRUE(driver.EndFrame().ok());
  const std::vector<double> first_x(
      driver.chip().last_frame_output().x.begin(),
      driver.chip().last_frame_output().x.begin() + 100);
  ASSERT_TRUE(driver.Draw(call).ok());
  ASSERT_TRUE(driver.EndFrame().ok());
  // The chip kept the transform and viewport; the frame is the same.
  const FrameOutput& out = driver.chip().last_frame_output();
  ASSERT_EQ(out.vertex_count(), 100u);
  for (size_t i = 0; i < 100; ++i) EXPECT_EQ(out.x[i], first_x[i]);
  EXPECT_EQ(Stat(driver.last_frame_stats(), "bus", "command_bytes"), 8.0 + 8);
}

// ------------------------------------------------- client bits, float32 --

TEST(DriverPolicy, ClientSetFixedBitsAreHonoured) {
  const std::vector<float> positions = RandomPositions(300, 10, -1, 1);
  for (int bits : {2, 7, 16, 23, 32}) {
    SCOPED_TRACE(bits);
    DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions);
    call.policy.fixed_bits = bits;
    Driver driver{ChipConfig()};
    ASSERT_TRUE(driver.Draw(call).ok());
    ASSERT_TRUE(driver.EndFrame().ok());
    const FrameOutput& out = driver.chip().last_frame_output();
    ASSERT_EQ(out.vertex_count(), 300u);
    for (size_t i = 0; i < 300; ++i) ASSERT_EQ(out.bits[i], bits);
    const std::vector<StatValue>& s = driver.last_frame_stats();
    EXPECT_EQ(Stat(s, "driver", "vertex_bits_min"), double(bits));
    EXPECT_EQ(Stat(s, "driver", "vertex_bits_max"), double(bits));
    EXPECT_EQ(Stat(s, "transform", "coordinate_bits"), 3.0 * bits * 300);
    // With enough bits the planner's bound covers the output too.
    if (bits >= driver.last_plan().bound_bits) {
      ExpectWithinTolerance(driver, call, 0, 300, 0);
    }
  }
}

TEST(DriverPolicy, Float32ModeEqualsTheFloatUnits) {
  const std::vector<float> positions = RandomPositions(300, 11, -1.5f, 1.5f);
  DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions);
  call.policy.mode = PrecisionMode::kFloat32;
  Driver driver{ChipConfig()};
  ASSERT_TRUE(driver.Draw(call).ok());
  ASSERT_TRUE(driver.EndFrame().ok());
  const FrameOutput& out = driver.chip().last_frame_output();
  ASSERT_EQ(out.vertex_count(), 300u);

  Mat p, mv;
  std::copy(call.projection, call.projection + 16, p.m);
  std::copy(call.modelview, call.modelview + 16, mv.m);
  const FloatTransform t = ToFloatTransform((p * mv).m);
  std::vector<float> x(300), y(300), z(300), cx(300), cy(300), cz(300), cw(300);
  for (size_t i = 0; i < 300; ++i) {
    x[i] = positions[3 * i];
    y[i] = positions[3 * i + 1];
    z[i] = positions[3 * i + 2];
  }
  TransformFloat(t, 300, x.data(), y.data(), z.data(), cx.data(), cy.data(),
                 cz.data(), cw.data());
  std::vector<double> wx(300), wy(300), wz(300), ww(300);
  std::vector<uint8_t> clipped(300);
  ClipDivideViewportFloat(kViewport, 300, cx.data(), cy.data(), cz.data(),
                          cw.data(),
                          {wx.data(), wy.data(), wz.data(), ww.data(), clipped.data()});
  size_t kept = 0;
  for (size_t i = 0; i < 300; ++i) {
    ASSERT_EQ(out.bits[i], 0);
    ASSERT_EQ(out.clipped[i], clipped[i]) << i;
    ASSERT_EQ(out.x[i], wx[i]) << i;
    ASSERT_EQ(out.y[i], wy[i]) << i;
    ASSERT_EQ(out.z[i], wz[i]) << i;
    if (clipped[i]) continue;
    ++kept;
    // Float32 is far inside a pixel here: 2^-12 px is 64 float ulps of 512.
    const Exact e = ExactWindow(call, i);
    EXPECT_LE(double(std::fabs((long double)out.x[i] - e.x)), 1.0 / 4096) << i;
  }
  EXPECT_GT(kept, 100u);
  const std::vector<StatValue>& s = driver.last_frame_stats();
  EXPECT_EQ(Stat(s, "driver", "vertex_bits_min"), 32.0);
  EXPECT_EQ(Stat(s, "driver", "vertex_bits_max"), 32.0);
  EXPECT_EQ(Stat(s, "driver", "paper_bits_max"), 0.0);  // no plan in float32
  EXPECT_EQ(Stat(s, "float32_baseline", "bus_bytes"),
            Stat(s, "bus", "total_bytes"));
  EXPECT_EQ(Stat(s, "frame", "speedup"), 1.0);
}

TEST(DriverPolicy, UniformFixedSavesBusBytes) {
  const std::vector<float> positions = RandomPositions(2000, 12, -1, 1);
  const DrawCall call = MakeCall(Perspective(), ModelView(), kViewport, positions);
  Driver driver{ChipConfig()};
  ASSERT_TRUE(driver.Draw(call).ok());
  ASSERT_TRUE(driver.EndFrame().ok());
  const std::vector<StatValue>& s = driver.last_frame_stats();
  const int bits = driver.last_plan().bits;
  ASSERT_LT(bits, 32);
  EXPECT_LT(Stat(s, "frame", "bus_bytes_ratio"), 1.0);
  EXPECT_EQ(Stat(s, "driver", "paper_bits_max"), double(driver.last_plan().paper_bits));
  EXPECT_EQ(Stat(s, "driver", "bound_bits_max"), double(driver.last_plan().bound_bits));
  EXPECT_EQ(Stat(s, "driver", "guarded_draws"),
            driver.last_plan().guard_bits > 0 ? 1.0 : 0.0);
}

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

// A non-indexed view-dependent draw sends its vertices in octree order, so
// the chip must be told the client's triangles by index: triangle t of the
// output is the client's vertices 3t, 3t + 1, 3t + 2 whatever the order.
TEST(DriverPolicy, ViewDependentDrawArraysKeepsTheClientsTriangles) {
  const std::vector<float> positions = RandomPositions(900, 7, -0.9f, 0.9f);
  BoundingCube cube;
  ASSERT_TRUE(ComputeBoundingCube(positions.data(), 3, 900, &cube).ok());
  const Octree tree = BuildOctree(positions.data(), 3, 900, cube, 16);
  bool reordered = false;
  for (uint32_t i = 0; i < 900; ++i) reordered |= tree.order[i] != i;
  ASSERT_TRUE(reordered) << "the octree must move vertices for this test to mean anything";

  Driver driver{ChipConfig()};
  DrawCall call = MakeCall(Frustum(-0.5, 0.5, -0.5, 0.5, 1, 10), Translate(0, 0, -3),
                           kViewport, positions);
  call.static_cube = &cube;
  call.octree = &tree;
  call.policy.mode = PrecisionMode::kViewDependent;
  const uint32_t* order = nullptr;
  ASSERT_TRUE(driver.Draw(call, nullptr, nullptr, &order).ok());
  ASSERT_EQ(order, tree.order.data());
  ASSERT_TRUE(driver.EndFrame().ok());
  const FrameOutput& out = driver.chip().last_frame_output();
  ASSERT_EQ(out.draws.size(), 1u);
  const DrawRecord& draw = out.draws[0];
  ASSERT_EQ(draw.index_count, 900u);
  for (uint32_t k = 0; k < 900; ++k) {
    // Output vertex indices[k] is the client's vertex k.
    EXPECT_EQ(order[out.indices[draw.first_index + k]], k) << "index " << k;
  }
}

}  // namespace
}  // namespace vpsim
