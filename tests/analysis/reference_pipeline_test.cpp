// The reference pipeline against GL results worked out by hand and against
// the OpenGL 2.1 §2.11 formulas, written out here independently of GLM (which
// the implementation uses).
#include "analysis/reference_pipeline.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <limits>
#include <numbers>
#include <vector>

namespace vpsim::analysis {
namespace {

constexpr double kDoubleEps = std::numeric_limits<double>::epsilon();
// Composing three 4x4 matrices and applying them rounds each entry a dozen
// times or so, each time by at most half an ulp of values of magnitude <= 10
// here; 64 ulps of 10 bounds that with room, and is still 1e10 times finer
// than the smallest chip error the metrics will see.
constexpr double kMatrixSlack = 64 * kDoubleEps * 10;

// GL 2.1 writes matrices in rows; GL memory (and GLM) is column-major.
glm::dmat4 FromRows(const std::array<double, 16>& r) {
  glm::dmat4 m;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) m[col][row] = r[4 * row + col];
  }
  return m;
}

void ExpectMatrixNear(const glm::dmat4& expected, const glm::dmat4& actual,
                      double tolerance) {
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      EXPECT_NEAR(expected[col][row], actual[col][row], tolerance)
          << "row " << row << " col " << col;
    }
  }
}

// §2.11.2, glFrustum.
glm::dmat4 SpecFrustum(double l, double r, double b, double t, double n,
                       double f) {
  return FromRows({2 * n / (r - l), 0, (r + l) / (r - l), 0,        //
                   0, 2 * n / (t - b), (t + b) / (t - b), 0,        //
                   0, 0, -(f + n) / (f - n), -2 * f * n / (f - n),  //
                   0, 0, -1, 0});
}

// §2.11.2, glOrtho.
glm::dmat4 SpecOrtho(double l, double r, double b, double t, double n,
                     double f) {
  return FromRows({2 / (r - l), 0, 0, -(r + l) / (r - l),   //
                   0, 2 / (t - b), 0, -(t + b) / (t - b),   //
                   0, 0, -2 / (f - n), -(f + n) / (f - n),  //
                   0, 0, 0, 1});
}

// §2.11.2, glRotate: R = u u^T + cos(theta) (I - u u^T) + sin(theta) S with
// u = v / |v| and S = [0 -z y; z 0 -x; -y x 0].
glm::dmat4 SpecRotate(double degrees, double x, double y, double z) {
  const double len = std::sqrt(x * x + y * y + z * z);
  const double u[3] = {x / len, y / len, z / len};
  const double s_rows[3][3] = {
      {0, -u[2], u[1]}, {u[2], 0, -u[0]}, {-u[1], u[0], 0}};
  const double theta = degrees * std::numbers::pi / 180;
  const double c = std::cos(theta), s = std::sin(theta);
  glm::dmat4 m(1.0);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      const double uut = u[row] * u[col];
      const double identity = row == col ? 1.0 : 0.0;
      m[col][row] = uut + c * (identity - uut) + s * s_rows[row][col];
    }
  }
  return m;
}

WindowVertex TransformOne(const ReferencePipeline& pipeline, float x, float y,
                          float z) {
  const float p[3] = {x, y, z};
  std::vector<WindowVertex> out;
  pipeline.Transform(p, 1, &out);
  return out.at(0);
}

TEST(ReferencePipelineTest, InitialStateIsGls) {
  ReferencePipeline p;
  EXPECT_EQ(p.matrix_mode(), MatrixStack::kModelview);
  EXPECT_EQ(p.modelview(), glm::dmat4(1.0));
  EXPECT_EQ(p.projection(), glm::dmat4(1.0));
  EXPECT_EQ(p.viewport().depth_near, 0.0);
  EXPECT_EQ(p.viewport().depth_far, 1.0);
}

// Identity matrices: clip = object, so the window values are the viewport
// formula alone. All values are exact in binary, so equality is exact.
TEST(ReferencePipelineTest, IdentityAndViewport) {
  ReferencePipeline p;
  p.Viewport(10, 20, 640, 480);
  WindowVertex v = TransformOne(p, 0, 0, 0);
  EXPECT_TRUE(v.inside);
  EXPECT_EQ(v.x, 330.0);  // 10 + 640 / 2
  EXPECT_EQ(v.y, 260.0);  // 20 + 480 / 2
  EXPECT_EQ(v.z, 0.5);
  EXPECT_EQ(v.w, 1.0);

  v = TransformOne(p, 0.5f, -0.25f, -1.0f);
  EXPECT_TRUE(v.inside);
  EXPECT_EQ(v.x, 10 + 1.5 * 320);
  EXPECT_EQ(v.y, 20 + 0.75 * 240);
  EXPECT_EQ(v.z, 0.0);
  EXPECT_EQ(v.ndc_x, 0.5);
  EXPECT_EQ(v.ndc_y, -0.25);
  EXPECT_EQ(v.ndc_z, -1.0);

  p.DepthRange(0.25, 0.75);
  v = TransformOne(p, 0, 0, 0.5f);
  EXPECT_EQ(v.z, 0.25 + 0.5 * 0.75);  // n + (f - n)(z + 1) / 2
}

TEST(ReferencePipelineTest, DepthRangeIsClampedAndMayBeReversed) {
  ReferencePipeline p;
  p.Viewport(0, 0, 2, 2);
  p.DepthRange(-1.0, 2.0);  // §2.11.1: clamped to [0, 1]
  EXPECT_EQ(p.viewport().depth_near, 0.0);
  EXPECT_EQ(p.viewport().depth_far, 1.0);
  p.DepthRange(1.0, 0.0);
  EXPECT_EQ(TransformOne(p, 0, 0, -1).z, 1.0);
  EXPECT_EQ(TransformOne(p, 0, 0, 1).z, 0.0);
}

// GL post-multiplies: the call issued last acts on the vertex first, so
// Translate; Rotate; Scale applied to p is T (R (S p)).
TEST(ReferencePipelineTest, TranslateRotateScaleCompositionOrder) {
  ReferencePipeline p;
  p.Translate(1, 2, 3);
  p.Rotate(90, 0, 0, 1);
  p.Scale(2, 3, 4);
  // (1, 1, 1) -S-> (2, 3, 4) -R(90 about z): (x, y) -> (-y, x)-> (-3, 2, 4)
  // -T-> (-2, 4, 7).
  const glm::dvec4 q = p.modelview() * glm::dvec4(1, 1, 1, 1);
  EXPECT_NEAR(q.x, -2, kMatrixSlack);
  EXPECT_NEAR(q.y, 4, kMatrixSlack);
  EXPECT_NEAR(q.z, 7, kMatrixSlack);
  EXPECT_EQ(q.w, 1);

  const glm::dmat4 t =
      FromRows({1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1});
  const glm::dmat4 s =
      FromRows({2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 0, 0, 0, 1});
  ExpectMatrixNear(t * SpecRotate(90, 0, 0, 1) * s, p.modelview(),
                   kMatrixSlack);
}

TEST(ReferencePipelineTest, RotateMatchesSpecAndNormalisesAxis) {
  ReferencePipeline p;
  p.Rotate(37, 1, 2, 3);
  ExpectMatrixNear(SpecRotate(37, 1, 2, 3), p.modelview(), kMatrixSlack);

  // A scaled axis is the same rotation: GL normalises it.
  ReferencePipeline scaled;
  scaled.Rotate(37, 10, 20, 30);
  ExpectMatrixNear(p.modelview(), scaled.modelview(), kMatrixSlack);

  // 120 degrees about (1, 1, 1) cycles the axes: x -> y -> z -> x.
  ReferencePipeline cycle;
  cycle.Rotate(120, 1, 1, 1);
  const glm::dvec4 q = cycle.modelview() * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(q.x, 0, kMatrixSlack);
  EXPECT_NEAR(q.y, 1, kMatrixSlack);
  EXPECT_NEAR(q.z, 0, kMatrixSlack);
}

TEST(ReferencePipelineTest, RotateAboutZeroAxisIsNoOp) {
  ReferencePipeline p;
  p.Translate(1, 2, 3);
  const glm::dmat4 before = p.modelview();
  p.Rotate(45, 0, 0, 0);
  EXPECT_EQ(p.modelview(), before);
}

TEST(ReferencePipelineTest, FrustumMatchesSpecAndPostMultiplies) {
  const double l = -0.7, r = 1.3, b = -0.4, t = 0.9, n = 0.5, f = 40;
  ReferencePipeline p;
  p.MatrixMode(MatrixStack::kProjection);
  p.Frustum(l, r, b, t, n, f);
  // Entries up to 2fn/(f-n) ~ 1; a few roundings each.
  ExpectMatrixNear(SpecFrustum(l, r, b, t, n, f), p.projection(),
                   16 * kDoubleEps);
  EXPECT_EQ(p.modelview(), glm::dmat4(1.0));  // other stack untouched

  p.LoadIdentity();
  p.Translate(0.5, 0, 0);
  p.Frustum(l, r, b, t, n, f);
  const glm::dmat4 expected =
      FromRows({1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}) *
      SpecFrustum(l, r, b, t, n, f);
  ExpectMatrixNear(expected, p.projection(), 16 * kDoubleEps);
}

TEST(ReferencePipelineTest, FrustumMapsNearAndFarCorners) {
  const double l = -2, r = 1, b = -1, t = 3, n = 1, f = 8;
  ReferencePipeline p;
  p.MatrixMode(MatrixStack::kProjection);
  p.Frustum(l, r, b, t, n, f);
  p.Viewport(0, 0, 100, 100);
  // (l, b, -n) is the near bottom-left corner: NDC (-1, -1, -1).
  WindowVertex v = TransformOne(p, -2, -1, -1);
  EXPECT_NEAR(v.ndc_x, -1, 4 * kDoubleEps);
  EXPECT_NEAR(v.ndc_y, -1, 4 * kDoubleEps);
  EXPECT_NEAR(v.ndc_z, -1, 4 * kDoubleEps);
  EXPECT_EQ(v.w, n);
  // (r f/n, t f/n, -f) is the far top-right corner: NDC (1, 1, 1).
  v = TransformOne(p, 8, 24, -8);
  EXPECT_NEAR(v.ndc_x, 1, 4 * kDoubleEps);
  EXPECT_NEAR(v.ndc_y, 1, 4 * kDoubleEps);
  EXPECT_NEAR(v.ndc_z, 1, 4 * kDoubleEps);
  EXPECT_EQ(v.w, f);
}

TEST(ReferencePipelineTest, OrthoMatchesSpec) {
  // Chosen so every entry is a power of two times an integer: the near
  // corner then lands on the planes exactly, and `inside` (inclusive) is
  // decidable. With t = 2.5, 2/(t-b) = 4/3 rounds and the corner falls
  // 2e-16 outside, which is why the error metrics allow a boundary margin.
  const double l = -3, r = 5, b = 1, t = 3, n = -1, f = 7;
  ReferencePipeline p;
  p.MatrixMode(MatrixStack::kProjection);
  p.Ortho(l, r, b, t, n, f);
  ExpectMatrixNear(SpecOrtho(l, r, b, t, n, f), p.projection(),
                   16 * kDoubleEps);
  // glOrtho looks down -z: eye z = -n is the near plane, NDC z = -1.
  p.Viewport(0, 0, 8, 6);
  const WindowVertex v = TransformOne(p, -3, 1, 1);  // (l, b, -n)
  EXPECT_NEAR(v.ndc_x, -1, 4 * kDoubleEps);
  EXPECT_NEAR(v.ndc_y, -1, 4 * kDoubleEps);
  EXPECT_NEAR(v.ndc_z, -1, 4 * kDoubleEps);
  EXPECT_TRUE(v.inside);
}

TEST(ReferencePipelineTest, ClipFromObjectIsProjectionTimesModelview) {
  ReferencePipeline p;
  p.MatrixMode(MatrixStack::kProjection);
  p.Ortho(-2, 2, -2, 2, -2, 2);
  p.MatrixMode(MatrixStack::kModelview);
  p.Translate(1, 0, 0);
  // Modelview first: (0, 0, 0) -> (1, 0, 0) -> NDC x = 0.5. The other order
  // would give 1.
  const glm::dvec4 c = p.ClipFromObject() * glm::dvec4(0, 0, 0, 1);
  EXPECT_EQ(c.x, 0.5);
  ExpectMatrixNear(p.projection() * p.modelview(), p.ClipFromObject(), 0);
}

TEST(ReferencePipelineTest, LoadAndMultMatrixAreColumnMajor) {
  // Column-major translation by (4, 5, 6) in m[12..14], as glLoadMatrix.
  const double translate[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 4, 5, 6, 1};
  const float scale[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
  ReferencePipeline p;
  p.LoadMatrix(translate);
  p.MultMatrix(scale);  // C = T * S: scale acts first
  glm::dvec4 q = p.modelview() * glm::dvec4(1, 1, 1, 1);
  EXPECT_EQ(q, glm::dvec4(6, 7, 8, 1));

  p.LoadMatrix(scale);
  p.MultMatrix(translate);  // C = S * T
  q = p.modelview() * glm::dvec4(1, 1, 1, 1);
  EXPECT_EQ(q, glm::dvec4(10, 12, 14, 1));
}

TEST(ReferencePipelineTest, PushPopRestoresAndStacksAreSeparate) {
  ReferencePipeline p;
  p.Translate(1, 0, 0);
  const glm::dmat4 saved = p.modelview();
  p.PushMatrix();
  EXPECT_EQ(p.modelview(), saved);  // push copies the top
  p.Scale(3, 3, 3);
  p.MatrixMode(MatrixStack::kProjection);
  p.PushMatrix();
  p.Ortho(-1, 1, -1, 1, -1, 1);
  p.PopMatrix();
  EXPECT_EQ(p.projection(), glm::dmat4(1.0));
  p.MatrixMode(MatrixStack::kModelview);
  EXPECT_NE(p.modelview(), saved);
  p.PopMatrix();
  EXPECT_EQ(p.modelview(), saved);
}

// §2.12's bounds are inclusive: exactly on the plane x_c = w_c is inside, one
// float step beyond it is not.
TEST(ReferencePipelineTest, VertexExactlyOnClipPlaneIsInside) {
  ReferencePipeline p;
  p.Viewport(0, 0, 100, 100);
  WindowVertex v = TransformOne(p, 1, 0, 0);
  EXPECT_TRUE(v.inside);
  EXPECT_EQ(v.x, 100.0);
  EXPECT_TRUE(TransformOne(p, -1, -1, -1).inside);  // a corner: three planes
  EXPECT_TRUE(TransformOne(p, 1, 1, 1).inside);

  const float beyond = std::nextafter(1.0f, 2.0f);
  v = TransformOne(p, beyond, 0, 0);
  EXPECT_FALSE(v.inside);
  EXPECT_EQ(v.x, 50 + 50 * double{beyond});  // still computed
  EXPECT_FALSE(TransformOne(p, 0, 0, -beyond).inside);
}

// For a perspective projection w_c = -z_eye: behind the eye w_c < 0 and the
// vertex is outside even where x_c / w_c would fall in [-1, 1].
TEST(ReferencePipelineTest, VertexBehindEyeIsOutside) {
  const double n = 1, f = 10;
  ReferencePipeline p;
  p.MatrixMode(MatrixStack::kProjection);
  p.Frustum(-1, 1, -1, 1, n, f);
  p.Viewport(0, 0, 200, 100);

  WindowVertex v = TransformOne(p, 0.5f, 0.5f, 2);  // two units behind
  EXPECT_FALSE(v.inside);
  EXPECT_EQ(v.w, -2);
  // Window values are still the GL formulas: x_c = 0.5, w_c = -2.
  EXPECT_EQ(v.ndc_x, -0.25);
  EXPECT_EQ(v.x, 100 * -0.25 + 100);
  EXPECT_TRUE(std::isfinite(v.z));

  // In the eye plane w_c = 0: no projection, all zeros, never NaN.
  v = TransformOne(p, 0.5f, 0.5f, 0);
  EXPECT_FALSE(v.inside);
  EXPECT_EQ(v.w, 0);
  EXPECT_EQ(v.x, 0);
  EXPECT_EQ(v.y, 0);
  EXPECT_EQ(v.z, 0);
  EXPECT_EQ(v.ndc_x, 0);

  // In front, on the axis, between the planes: inside.
  EXPECT_TRUE(TransformOne(p, 0, 0, -5).inside);
}

TEST(ReferencePipelineTest, TransformOverwritesOutput) {
  ReferencePipeline p;
  p.Viewport(0, 0, 10, 10);
  std::vector<WindowVertex> out(5);
  const float xyz[6] = {0, 0, 0, 2, 0, 0};
  p.Transform(xyz, 2, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].inside);
  EXPECT_FALSE(out[1].inside);
  p.Transform(nullptr, 0, &out);
  EXPECT_TRUE(out.empty());
}

using ReferencePipelineDeathTest = ::testing::Test;

TEST(ReferencePipelineDeathTest, InvalidCallsAreBugs) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(ReferencePipeline().PopMatrix(), "PopMatrix");
  EXPECT_DEATH(ReferencePipeline().Frustum(-1, 1, -1, 1, 0, 10), "Frustum");
  EXPECT_DEATH(ReferencePipeline().Frustum(-1, 1, -1, 1, 1, 1), "Frustum");
  EXPECT_DEATH(ReferencePipeline().Frustum(1, 1, -1, 1, 1, 2), "Frustum");
  EXPECT_DEATH(ReferencePipeline().Ortho(-1, 1, 2, 2, 0, 1), "Ortho");
  EXPECT_DEATH(ReferencePipeline().Viewport(0, 0, -1, 10), "viewport");
}

}  // namespace
}  // namespace vpsim::analysis
