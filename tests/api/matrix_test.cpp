// The driver API's matrix calls against the independent double-precision GL
// reference (analysis::ReferencePipeline, built on GLM): the same calls with the
// same arguments give the same matrices (vpGetDoublev).
//
// Tolerance. Both sides are double but compute differently (GLM's rotate and
// radians(), the API's own 4x4 product and pi / 180), so they agree to a few
// ulps of the magnitudes involved, not of each entry: an entry that cancels to
// ~0 carries the rounding of the terms that cancelled. The bound used is the
// first-order error of a product of k factors (Higham, "Accuracy and
// Stability", §3.5): each side is within
//   sum_k (4 + c_k) eps * (G_1 G_2 ... G_k)_ij
// of the exact product, where 4 covers the 4-term dot products of one matrix
// product (gamma_4), c_k is the error of building factor k from its arguments
// in units of eps times G_k, and G_k bounds the factor's entries: |F_k| for
// frustum and ortho (each entry is one to three roundings from the arguments,
// c = 4) and for translate, scale and loaded matrices (the arguments
// themselves, c = 0); for a rotation, 1 in every entry of the 3x3 block, because sin and cos of
// the rounded angle err in absolute terms, up to |angle| * 3 eps <= 2 pi * 3 eps
// for |angle| <= 360 degrees, plus the axis normalisation (c = 32). The two
// sides may lie on opposite sides of the exact value, so the tolerance is twice
// the bound.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <glm/mat4x4.hpp>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "analysis/reference_pipeline.h"
#include "tests/api/api_test_util.h"
#include "vpsim/vp.h"

namespace vpsim::api_test {
namespace {

using analysis::ReferencePipeline;
using RefStack = analysis::MatrixStack;

constexpr double kEps = std::numeric_limits<double>::epsilon();

enum class OpKind { kMult, kLoad, kPush, kPop, kMode };

struct MatrixOp {
  std::string name;
  OpKind kind = OpKind::kMult;
  std::function<void()> api;
  std::function<void(ReferencePipeline&)> ref;
  double construction_ulps = 4;  // c_k above
  bool rotation = false;         // G_k is 1 in the 3x3 block
};

glm::dmat4 Abs(const glm::dmat4& m) {
  glm::dmat4 a;
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) a[col][row] = std::fabs(m[col][row]);
  }
  return a;
}

// The error bound of one stack level: G_1 ... G_k and sum (4 + c_k).
struct LevelBound {
  glm::dmat4 magnitude{1.0};
  double ulps = 0;
};

// Issues every op to the API (current context) and to a ReferencePipeline and
// keeps the error bound of each stack level.
class MatrixTwin {
 public:
  void Apply(const MatrixOp& op) {
    op.api();
    op.ref(ref_);
    std::vector<LevelBound>& stack =
        ref_.matrix_mode() == RefStack::kModelview ? modelview_ : projection_;
    switch (op.kind) {
      case OpKind::kMult: {
        ReferencePipeline alone;  // the factor by itself, on an identity
        op.ref(alone);
        glm::dmat4 g = Abs(alone.modelview());
        if (op.rotation) {
          for (int col = 0; col < 3; ++col) {
            for (int row = 0; row < 3; ++row) g[col][row] = 1.0;
          }
        }
        stack.back().magnitude = stack.back().magnitude * g;
        stack.back().ulps += 4 + op.construction_ulps;
        break;
      }
      case OpKind::kLoad: {
        ReferencePipeline alone;
        op.ref(alone);
        stack.back() = {Abs(alone.modelview()), op.construction_ulps};
        break;
      }
      case OpKind::kPush: {
        const LevelBound top = stack.back();
        stack.push_back(top);
        break;
      }
      case OpKind::kPop:
        stack.pop_back();
        break;
      case OpKind::kMode:
        break;
    }
  }

  // Both stacks' tops and depths, and the mode.
  void ExpectMatches(const std::string& context) const {
    EXPECT_EQ(GetInteger(VP_MATRIX_MODE),
              VPint(ref_.matrix_mode() == RefStack::kModelview ? VP_MODELVIEW
                                                               : VP_PROJECTION))
        << context;
    EXPECT_EQ(GetInteger(VP_MODELVIEW_STACK_DEPTH), VPint(modelview_.size())) << context;
    EXPECT_EQ(GetInteger(VP_PROJECTION_STACK_DEPTH), VPint(projection_.size()))
        << context;
    ExpectNear(GetMatrix(VP_MODELVIEW_MATRIX), ref_.modelview(), modelview_.back(),
               context + " (modelview)");
    ExpectNear(GetMatrix(VP_PROJECTION_MATRIX), ref_.projection(),
               projection_.back(), context + " (projection)");
  }

  const ReferencePipeline& ref() const { return ref_; }
  size_t depth() const {
    return ref_.matrix_mode() == RefStack::kModelview ? modelview_.size()
                                                      : projection_.size();
  }

 private:
  static void ExpectNear(const std::array<double, 16>& api, const glm::dmat4& ref,
                         const LevelBound& bound, const std::string& context) {
    for (int col = 0; col < 4; ++col) {
      for (int row = 0; row < 4; ++row) {
        const double tolerance = 2 * bound.ulps * kEps * bound.magnitude[col][row];
        EXPECT_NEAR(api[size_t(col * 4 + row)], ref[col][row], tolerance)
            << context << ": row " << row << " col " << col;
      }
    }
  }

  ReferencePipeline ref_;
  std::vector<LevelBound> modelview_{1};
  std::vector<LevelBound> projection_{1};
};

// ------------------------------------------------------------ the ops --

MatrixOp Translated(double x, double y, double z) {
  return {"Translated", OpKind::kMult, [=] { vpTranslated(x, y, z); },
          [=](ReferencePipeline& r) { r.Translate(x, y, z); }, 0};
}
MatrixOp Translatef(float x, float y, float z) {
  return {"Translatef", OpKind::kMult, [=] { vpTranslatef(x, y, z); },
          [=](ReferencePipeline& r) { r.Translate(x, y, z); }, 0};
}
MatrixOp Rotated(double a, double x, double y, double z) {
  return {"Rotated", OpKind::kMult, [=] { vpRotated(a, x, y, z); },
          [=](ReferencePipeline& r) { r.Rotate(a, x, y, z); }, 32, true};
}
MatrixOp Rotatef(float a, float x, float y, float z) {
  return {"Rotatef", OpKind::kMult, [=] { vpRotatef(a, x, y, z); },
          [=](ReferencePipeline& r) { r.Rotate(a, x, y, z); }, 32, true};
}
MatrixOp Scaled(double x, double y, double z) {
  return {"Scaled", OpKind::kMult, [=] { vpScaled(x, y, z); },
          [=](ReferencePipeline& r) { r.Scale(x, y, z); }, 0};
}
MatrixOp Scalef(float x, float y, float z) {
  return {"Scalef", OpKind::kMult, [=] { vpScalef(x, y, z); },
          [=](ReferencePipeline& r) { r.Scale(x, y, z); }, 0};
}
MatrixOp Frustum(double l, double r, double b, double t, double n, double f) {
  return {"Frustum", OpKind::kMult, [=] { vpFrustum(l, r, b, t, n, f); },
          [=](ReferencePipeline& p) { p.Frustum(l, r, b, t, n, f); }, 4};
}
MatrixOp Ortho(double l, double r, double b, double t, double n, double f) {
  return {"Ortho", OpKind::kMult, [=] { vpOrtho(l, r, b, t, n, f); },
          [=](ReferencePipeline& p) { p.Ortho(l, r, b, t, n, f); }, 4};
}
MatrixOp MultMatrixd(const std::array<double, 16>& m) {
  return {"MultMatrixd", OpKind::kMult, [=] { vpMultMatrixd(m.data()); },
          [=](ReferencePipeline& r) { r.MultMatrix(m.data()); }, 0};
}
MatrixOp MultMatrixf(const std::array<float, 16>& m) {
  return {"MultMatrixf", OpKind::kMult, [=] { vpMultMatrixf(m.data()); },
          [=](ReferencePipeline& r) { r.MultMatrix(m.data()); }, 0};
}
MatrixOp LoadMatrixd(const std::array<double, 16>& m) {
  return {"LoadMatrixd", OpKind::kLoad, [=] { vpLoadMatrixd(m.data()); },
          [=](ReferencePipeline& r) { r.LoadMatrix(m.data()); }, 0};
}
MatrixOp LoadMatrixf(const std::array<float, 16>& m) {
  return {"LoadMatrixf", OpKind::kLoad, [=] { vpLoadMatrixf(m.data()); },
          [=](ReferencePipeline& r) { r.LoadMatrix(m.data()); }, 0};
}
MatrixOp LoadIdentity() {
  return {"LoadIdentity", OpKind::kLoad, [] { vpLoadIdentity(); },
          [](ReferencePipeline& r) { r.LoadIdentity(); }, 0};
}
MatrixOp Push() {
  return {"Push", OpKind::kPush, [] { vpPushMatrix(); },
          [](ReferencePipeline& r) { r.PushMatrix(); }, 0};
}
MatrixOp Pop() {
  return {"Pop", OpKind::kPop, [] { vpPopMatrix(); },
          [](ReferencePipeline& r) { r.PopMatrix(); }, 0};
}
MatrixOp Mode(bool projection) {
  return {projection ? "ModeProjection" : "ModeModelview", OpKind::kMode,
          [=] { vpMatrixMode(projection ? VP_PROJECTION : VP_MODELVIEW); },
          [=](ReferencePipeline& r) {
            r.MatrixMode(projection ? RefStack::kProjection : RefStack::kModelview);
          },
          0};
}

constexpr std::array<double, 16> kSomeMatrix = {
    0.8, -0.3, 0.1, 0.02, 0.25, 1.7, -0.4, 0.0, -0.6, 0.33, 0.9, -0.05, 3.0, -2.5, 7.25, 1.0};
constexpr std::array<float, 16> kSomeMatrixF = {
    0.8f, -0.3f, 0.1f, 0.02f, 0.25f, 1.7f, -0.4f, 0.0f, -0.6f, 0.33f, 0.9f, -0.05f, 3.0f, -2.5f, 7.25f, 1.0f};

// ------------------------------------------------- single operations --

struct SingleOpCase {
  const char* name;
  MatrixOp op;
  // On an identity the API's product is exact (x * 1 + 0s), and so is GLM's
  // for these: the result is the factor itself, bit for bit.
  bool exact_on_identity;
};

std::string SingleOpName(const testing::TestParamInfo<SingleOpCase>& info) {
  return info.param.name;
}
void PrintTo(const SingleOpCase& c, std::ostream* os) { *os << c.name; }

class SingleOpTest : public testing::TestWithParam<SingleOpCase> {};

TEST_P(SingleOpTest, MatchesReferenceOnBothStacks) {
  const SingleOpCase& c = GetParam();
  for (bool projection : {false, true}) {
    ContextPtr context = MakeCurrentContext();
    MatrixTwin twin;
    twin.Apply(Mode(projection));
    twin.Apply(c.op);
    ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
    twin.ExpectMatches(std::string(c.name) + (projection ? " projection" : " modelview"));
    if (c.exact_on_identity) {
      const glm::dmat4& ref =
          projection ? twin.ref().projection() : twin.ref().modelview();
      const auto api = GetMatrix(projection ? VP_PROJECTION_MATRIX : VP_MODELVIEW_MATRIX);
      // == rather than bits: GLM's scale writes -0 where x * 1 + 0s gives +0.
      for (int i = 0; i < 16; ++i) EXPECT_EQ(api[size_t(i)], ref[i / 4][i % 4]) << i;
    }
    // And on a non-trivial current matrix.
    twin.Apply(LoadMatrixd(kSomeMatrix));
    twin.Apply(c.op);
    twin.ExpectMatches(std::string(c.name) + " after a load");
  }
}

const SingleOpCase kSingleOps[] = {
    {"Translated", Translated(1.5, -2.25, 1e3), true},
    {"Translatef", Translatef(0.1f, -3.7f, 42.0f), true},
    {"Rotated_Z90", Rotated(90, 0, 0, 1), false},
    {"Rotated_NonUnitAxis", Rotated(37.5, 1, 2, -3), false},
    {"Rotated_Negative", Rotated(-300, 0.2, -0.9, 0.1), false},
    {"Rotated_ZeroAxis", Rotated(45, 0, 0, 0), true},
    {"Rotatef_NonUnitAxis", Rotatef(123.4f, -0.5f, 0.25f, 2.0f), false},
    {"Scaled", Scaled(2, -0.5, 1e-3), true},
    {"Scalef", Scalef(0.3f, 7.0f, -1.0f), true},
    {"Frustum_Symmetric", Frustum(-1, 1, -0.75, 0.75, 1, 100), false},
    {"Frustum_Asymmetric", Frustum(-0.3, 1.1, -0.2, 0.9, 0.05, 5000), false},
    {"Frustum_FarBeforeNear", Frustum(-1, 1, -1, 1, 10, 2), false},
    {"Ortho_Symmetric", Ortho(-320, 320, -240, 240, -1, 1), false},
    {"Ortho_Asymmetric", Ortho(0, 640, 480, 0, 0.5, -20), false},
    {"LoadMatrixd", LoadMatrixd(kSomeMatrix), true},
    {"LoadMatrixf", LoadMatrixf(kSomeMatrixF), true},
    {"MultMatrixd", MultMatrixd(kSomeMatrix), true},
    {"MultMatrixf", MultMatrixf(kSomeMatrixF), true},
    {"LoadIdentity", LoadIdentity(), true},
};
INSTANTIATE_TEST_SUITE_P(Ops, SingleOpTest, testing::ValuesIn(kSingleOps),
                         SingleOpName);

// ------------------------------------------------- random sequences --

// A seeded random mix of every call, both stacks, within the stack limits,
// compared after every call.
TEST(MatrixSequenceTest, RandomCallsMatchReference) {
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    ContextPtr context = MakeCurrentContext();
    MatrixTwin twin;
    std::mt19937 rng(seed);
    auto uniform = [&rng](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    auto random_matrix = [&] {
      std::array<double, 16> m;
      for (double& v : m) v = uniform(-2, 2);
      return m;
    };
    for (int step = 0; step < 300; ++step) {
      const bool projection = twin.ref().matrix_mode() == RefStack::kProjection;
      const size_t max_depth =
          projection ? VP_MAX_PROJECTION_DEPTH : VP_MAX_MODELVIEW_DEPTH;
      MatrixOp op;
      switch (std::uniform_int_distribution<int>(0, 15)(rng)) {
        case 0: op = Translated(uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)); break;
        case 1: op = Translatef(float(uniform(-10, 10)), float(uniform(-10, 10)), float(uniform(-10, 10))); break;
        case 2: op = Rotated(uniform(-360, 360), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)); break;
        case 3: op = Rotatef(float(uniform(-360, 360)), float(uniform(-1, 1)), float(uniform(-1, 1)), float(uniform(-1, 1))); break;
        case 4: op = Scaled(uniform(0.5, 2), uniform(-2, -0.5), uniform(0.5, 2)); break;
        case 5: op = Scalef(float(uniform(-2, -0.5)), float(uniform(0.5, 2)), float(uniform(0.5, 2))); break;
        case 6: {
          const double l = uniform(-2, 0), b = uniform(-2, 0), n = uniform(0.1, 2);
          op = Frustum(l, l + uniform(0.5, 3), b, b + uniform(0.5, 3), n, n + uniform(1, 100));
          break;
        }
        case 7: {
          const double l = uniform(-2, 0), b = uniform(-2, 0), n = uniform(-5, 5);
          op = Ortho(l, l + uniform(0.5, 3), b, b + uniform(0.5, 3), n, n + uniform(0.5, 10));
          break;
        }
        case 8: op = MultMatrixd(random_matrix()); break;
        case 9: {
          std::array<float, 16> m;
          for (float& v : m) v = float(uniform(-2, 2));
          op = MultMatrixf(m);
          break;
        }
        case 10: op = LoadMatrixd(random_matrix()); break;
        case 11: op = LoadIdentity(); break;
        case 12: op = twin.depth() < max_depth ? Push() : Pop(); break;
        case 13: op = twin.depth() > 1 ? Pop() : Push(); break;
        default: op = Mode(!projection); break;
      }
      twin.Apply(op);
      ASSERT_EQ(vpGetError(), VP_NO_ERROR) << op.name << ": " << vpGetErrorMessage();
      twin.ExpectMatches("seed " + std::to_string(seed) + " step " +
                         std::to_string(step) + " " + op.name);
      if (testing::Test::HasFailure()) return;
    }
  }
}

// ------------------------------------------------------- GL semantics --

TEST(MatrixSemanticsTest, InitialState) {
  ContextPtr context = MakeCurrentContext();
  const std::array<double, 16> identity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_EQ(GetMatrix(VP_MODELVIEW_MATRIX), identity);
  EXPECT_EQ(GetMatrix(VP_PROJECTION_MATRIX), identity);
  EXPECT_EQ(GetInteger(VP_MATRIX_MODE), VPint(VP_MODELVIEW));
  EXPECT_EQ(GetInteger(VP_MODELVIEW_STACK_DEPTH), 1);
  EXPECT_EQ(GetInteger(VP_PROJECTION_STACK_DEPTH), 1);
  EXPECT_EQ(GetInteger(VP_MAX_MODELVIEW_STACK_DEPTH), VP_MAX_MODELVIEW_DEPTH);
  EXPECT_EQ(GetInteger(VP_MAX_PROJECTION_STACK_DEPTH), VP_MAX_PROJECTION_DEPTH);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
}

// GL 2.1 §2.11.2: C = C M, so the call issued last acts on the vertex first.
TEST(MatrixSemanticsTest, LaterCallsActFirst) {
  ContextPtr context = MakeCurrentContext();
  vpTranslated(1, 0, 0);
  vpScaled(2, 3, 4);
  const auto m = GetMatrix(VP_MODELVIEW_MATRIX);
  // (1, 1, 1) -> scale (2, 3, 4) -> translate (3, 3, 4).
  EXPECT_EQ(m[0] + m[4] + m[8] + m[12], 3.0);
  EXPECT_EQ(m[1] + m[5] + m[9] + m[13], 3.0);
  EXPECT_EQ(m[2] + m[6] + m[10] + m[14], 4.0);
  EXPECT_EQ(m[15], 1.0);
}

TEST(MatrixSemanticsTest, RotationIsCounterClockwise) {
  ContextPtr context = MakeCurrentContext();
  vpRotated(90, 0, 0, 1);  // x axis -> y axis
  const auto m = GetMatrix(VP_MODELVIEW_MATRIX);
  EXPECT_NEAR(m[0], 0.0, kEps);
  EXPECT_NEAR(m[1], 1.0, kEps);
  EXPECT_NEAR(m[4], -1.0, kEps);
  EXPECT_NEAR(m[5], 0.0, kEps);
}

TEST(MatrixSemanticsTest, PushCopiesAndPopRestoresBitExact) {
  ContextPtr context = MakeCurrentContext();
  vpRotated(33, 1, 2, 3);
  vpTranslated(0.1, 0.2, 0.3);
  const auto saved = GetMatrix(VP_MODELVIEW_MATRIX);
  vpPushMatrix();
  EXPECT_EQ(GetMatrix(VP_MODELVIEW_MATRIX), saved);
  EXPECT_EQ(GetInteger(VP_MODELVIEW_STACK_DEPTH), 2);
  vpScaled(5, 5, 5);
  vpRotated(-71, 0, 1, 0);
  EXPECT_NE(GetMatrix(VP_MODELVIEW_MATRIX), saved);
  vpPopMatrix();
  EXPECT_EQ(GetMatrix(VP_MODELVIEW_MATRIX), saved);
  EXPECT_EQ(GetInteger(VP_MODELVIEW_STACK_DEPTH), 1);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
}

TEST(MatrixSemanticsTest, StacksAreIndependent) {
  ContextPtr context = MakeCurrentContext();
  vpTranslated(1, 2, 3);
  const auto modelview = GetMatrix(VP_MODELVIEW_MATRIX);
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-1, 1, -1, 1, 1, 10);
  vpPushMatrix();
  vpPushMatrix();
  vpLoadIdentity();
  EXPECT_EQ(GetMatrix(VP_MODELVIEW_MATRIX), modelview);
  EXPECT_EQ(GetInteger(VP_MODELVIEW_STACK_DEPTH), 1);
  EXPECT_EQ(GetInteger(VP_PROJECTION_STACK_DEPTH), 3);
  vpMatrixMode(VP_MODELVIEW);
  vpPopMatrix();  // the modelview stack has one entry
  EXPECT_EQ(vpGetError(), VP_STACK_UNDERFLOW);
  EXPECT_EQ(GetInteger(VP_PROJECTION_STACK_DEPTH), 3);
}

// The limits at the boundary: depth max is reachable, max + 1 is not.
TEST(MatrixSemanticsTest, StackDepthLimitsAtTheBoundary) {
  ContextPtr context = MakeCurrentContext();
  for (VPenum mode : {VP_MODELVIEW, VP_PROJECTION}) {
    vpMatrixMode(mode);
    const VPint max = mode == VP_MODELVIEW ? VP_MAX_MODELVIEW_DEPTH : VP_MAX_PROJECTION_DEPTH;
    const VPenum depth = mode == VP_MODELVIEW ? VP_MODELVIEW_STACK_DEPTH
                                              : VP_PROJECTION_STACK_DEPTH;
    for (VPint d = 1; d < max; ++d) vpPushMatrix();
    EXPECT_EQ(vpGetError(), VP_NO_ERROR);
    EXPECT_EQ(GetInteger(depth), max);
    vpPushMatrix();
    EXPECT_EQ(vpGetError(), VP_STACK_OVERFLOW);
    EXPECT_EQ(GetInteger(depth), max);
    for (VPint d = 1; d < max; ++d) vpPopMatrix();
    EXPECT_EQ(vpGetError(), VP_NO_ERROR);
    EXPECT_EQ(GetInteger(depth), 1);
  }
}

// float arguments are converted exactly, so the float calls equal the double
// calls given the same (float-representable) values.
TEST(MatrixSemanticsTest, FloatVariantsEqualDoubleVariants) {
  const float a = 27.3f, x = 0.3f, y = -1.7f, z = 2.1f;
  ContextPtr f = MakeCurrentContext();
  vpTranslatef(x, y, z);
  vpRotatef(a, x, y, z);
  vpScalef(z, x, y);
  vpMultMatrixf(kSomeMatrixF.data());
  const auto from_floats = GetMatrix(VP_MODELVIEW_MATRIX);
  ContextPtr d = MakeCurrentContext();
  std::array<double, 16> widened;
  for (size_t i = 0; i < 16; ++i) widened[i] = kSomeMatrixF[i];
  vpTranslated(x, y, z);
  vpRotated(a, x, y, z);
  vpScaled(z, x, y);
  vpMultMatrixd(widened.data());
  EXPECT_EQ(GetMatrix(VP_MODELVIEW_MATRIX), from_floats);
  vpLoadMatrixf(kSomeMatrixF.data());
  EXPECT_EQ(GetMatrix(VP_MODELVIEW_MATRIX), widened);
}

}  // namespace
}  // namespace vpsim::api_test
