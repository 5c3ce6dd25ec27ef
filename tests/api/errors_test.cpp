// GL error semantics of the driver API (vp.h): every error code, for every call
// family that can raise it. For each bad call:
//  - vpGetError returns the code exactly once, then VP_NO_ERROR;
//  - vpGetErrorMessage names the call and the offending argument;
//  - the first error sticks: a second bad call before vpGetError does not
//    replace the code or the message;
//  - the call changes no state: every queryable value is bit-identical before
//    and after, and a probe (draws, a frame, popping both stacks to the bottom)
//    gives bit-identical results to a second context that was set up the same
//    way but never saw the bad call. The probe reaches state no query shows:
//    buffer contents, the vertex array, the matrices below the stack tops, and
//    for bad draws, the frame the draw would have been part of.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "tests/api/api_test_util.h"
#include "vpsim/vp.h"

namespace vpsim::api_test {
namespace {

constexpr float kTriangle[9] = {-0.5f, -0.5f, 0.0f, 0.5f, -0.5f, 0.0f,
                                0.0f,  0.5f,  0.0f};
constexpr float kOtherTriangle[9] = {-0.25f, -0.25f, 0.5f, 0.25f, -0.25f, 0.5f,
                                     0.0f,   0.25f,  0.5f};
constexpr uint16_t kIndices[3] = {0, 1, 2};
constexpr uint16_t kIndexBeyond[3] = {0, 1, 3};  // the buffer has 3 vertices
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr VPenum kTextureMode = 0x1702;        // GL_TEXTURE
constexpr VPenum kIndexArray = 0x8077;         // GL_INDEX_ARRAY
constexpr VPenum kTexCoordArray = 0x8078;      // GL_TEXTURE_COORD_ARRAY
constexpr VPenum kPixelPackBuffer = 0x88EB;    // GL_PIXEL_PACK_BUFFER
constexpr VPenum kStreamRead = 0x88E1;         // GL_STREAM_READ
constexpr VPenum kPerspectiveHint = 0x0C50;    // GL_PERSPECTIVE_CORRECTION_HINT
constexpr VPenum kNicest = 0x1102;             // GL_NICEST
constexpr VPenum kDepthTest = 0x0B71;          // GL_DEPTH_TEST
constexpr VPenum kPoints = 0x0000;             // GL_POINTS
constexpr VPenum kLines = 0x0001;              // GL_LINES

// Outputs a failing query must leave alone.
constexpr VPint kSentinel = -777;
std::array<VPint, 4> g_ints;
std::array<VPdouble, 16> g_doubles;
VPoutputvertex g_vertex;
VPstatinfo g_stat;

void ResetSentinels() {
  g_ints.fill(kSentinel);
  g_doubles.fill(double(kSentinel));
  std::memset(&g_vertex, 0xAB, sizeof g_vertex);
  std::memset(&g_stat, 0xAB, sizeof g_stat);
}

void ExpectSentinelsUntouched() {
  for (VPint v : g_ints) EXPECT_EQ(v, kSentinel);
  for (VPdouble v : g_doubles) EXPECT_EQ(v, double(kSentinel));
  VPoutputvertex vertex;
  std::memset(&vertex, 0xAB, sizeof vertex);
  EXPECT_EQ(std::memcmp(&vertex, &g_vertex, sizeof vertex), 0);
  VPstatinfo stat;
  std::memset(&stat, 0xAB, sizeof stat);
  EXPECT_EQ(std::memcmp(&stat, &g_stat, sizeof stat), 0);
}

// ------------------------------------------------------------- setups --

// Non-default state everywhere, so that a bad call that resets something to
// its default is seen.
void NonDefaultState() {
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-1, 1, -0.75, 0.75, 1, 20);
  vpMatrixMode(VP_MODELVIEW);
  vpTranslated(0.25, -0.5, -4);
  vpRotated(20, 0, 1, 0);
  vpViewport(8, 4, 640, 480);
  vpDepthRange(0.125, 0.875);
  vpPrecisionf(VP_SCREEN_TOLERANCE, 0.5f);
}

// Face and node culling away from their defaults.
void NonDefaultCulling() {
  NonDefaultState();
  vpCullFace(VP_FRONT);
  vpFrontFace(VP_CW);
  vpPrecisioni(VP_NODE_CULLING, VP_NODE_CULL_FRUSTUM);
}

void ClientTriangle() {
  NonDefaultState();
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, kTriangle);
}

// One draw that succeeds before the bad one, in the same frame.
void GoodDraw() {
  ClientTriangle();
  vpDrawArrays(VP_TRIANGLES, 0, 3);
}

void GoodDrawThenDisable() {
  GoodDraw();
  vpDisableClientState(VP_VERTEX_ARRAY);
}

void EnabledWithoutPointer() {
  NonDefaultState();
  vpEnableClientState(VP_VERTEX_ARRAY);
}

// Buffer 1 holds kTriangle (3 vertices) and feeds the vertex array.
void BufferTriangle() {
  NonDefaultState();
  VPuint id = 0;
  vpGenBuffers(1, &id);
  vpBindBuffer(VP_ARRAY_BUFFER, id);
  vpBufferData(VP_ARRAY_BUFFER, sizeof kTriangle, kTriangle, VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  vpDrawArrays(VP_TRIANGLES, 0, 3);
}

// And buffer 2 holds kIndices as the element array.
void ElementBufferTriangle() {
  BufferTriangle();
  VPuint id = 0;
  vpGenBuffers(1, &id);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, id);
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER, sizeof kIndices, kIndices, VP_DYNAMIC_DRAW);
  vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT, nullptr);
}

void DeletedVertexBuffer() {
  BufferTriangle();
  const VPuint id = 1;
  vpDeleteBuffers(1, &id);
}

// Distinct matrices on every level, so a pop or a push that went through
// would show in the probe.
void FullModelviewStack() {
  NonDefaultState();
  for (int depth = 1; depth < VP_MAX_MODELVIEW_DEPTH; ++depth) {
    vpTranslated(depth, 0, 0);
    vpPushMatrix();
  }
  vpScaled(2, 3, 4);
}

void FullProjectionStack() {
  NonDefaultState();
  vpMatrixMode(VP_PROJECTION);
  for (int depth = 1; depth < VP_MAX_PROJECTION_DEPTH; ++depth) {
    vpScaled(2, 2, 2);
    vpPushMatrix();
  }
  vpTranslated(0, 0, -1);
}

// The vertex array stays disabled: the probe's draws fail the same way in
// both contexts instead of sending a 1e200 scale to the chip.
void ScaledBy1e200() {
  NonDefaultState();
  vpScaled(1e200, 1e200, 1e200);
}

void ProjectionMode() {
  NonDefaultState();
  vpMatrixMode(VP_PROJECTION);
}

// -------------------------------------------------------------- cases --

struct ErrorCase {
  const char* name;
  void (*setup)();
  void (*bad)();
  VPenum code;
  const char* call;      // the message must name the call
  const char* argument;  // and contain this (the argument, or its value)
};

std::string CaseName(const testing::TestParamInfo<ErrorCase>& info) {
  return info.param.name;
}
void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

// A bad call that the message must survive: it raises a different error.
void SecondBadCall(VPenum first_code) {
  if (first_code == VP_INVALID_ENUM) {
    vpViewport(0, 0, -1, -1);  // VP_INVALID_VALUE
  } else {
    vpMatrixMode(kTextureMode);  // VP_INVALID_ENUM
  }
}

// What the probe saw; compared between the context that had the bad call and
// a twin that did not.
struct ProbeResult {
  std::array<VPenum, 3> errors{};
  VPframestats stats{};
  std::vector<VPoutputvertex> output;
  StateSnapshot state;
  std::vector<std::array<double, 16>> stacks;
};

ProbeResult Probe() {
  ProbeResult r;
  const VPint element_buffer = GetInteger(VP_ELEMENT_ARRAY_BUFFER_BINDING);
  vpDrawArrays(VP_TRIANGLES, 0, 3);
  r.errors[0] = vpGetError();
  vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT,
                 element_buffer != 0 ? nullptr : kIndices);
  r.errors[1] = vpGetError();
  vpSwapBuffers();
  vpGetFrameStats(&r.stats);
  r.output = ReadAllOutput();
  r.state = Snapshot();
  for (VPenum mode : {VP_MODELVIEW, VP_PROJECTION}) {
    vpMatrixMode(mode);
    const VPenum depth_name =
        mode == VP_MODELVIEW ? VP_MODELVIEW_STACK_DEPTH : VP_PROJECTION_STACK_DEPTH;
    const VPenum matrix_name =
        mode == VP_MODELVIEW ? VP_MODELVIEW_MATRIX : VP_PROJECTION_MATRIX;
    while (true) {
      r.stacks.push_back(GetMatrix(matrix_name));
      if (GetInteger(depth_name) <= 1) break;
      vpPopMatrix();
    }
  }
  r.errors[2] = vpGetError();
  return r;
}

class ErrorTest : public testing::TestWithParam<ErrorCase> {};

TEST_P(ErrorTest, ReportedOnceNamedStickyAndChangesNothing) {
  const ErrorCase& c = GetParam();
  ContextPtr with_error = MakeCurrentContext();
  ASSERT_NE(with_error, nullptr);
  c.setup();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << "setup: " << vpGetErrorMessage();
  ResetSentinels();

  const StateSnapshot before = Snapshot();
  c.bad();
  EXPECT_EQ(Snapshot(), before) << "the bad call changed queryable state";
  ExpectSentinelsUntouched();
  const std::string message = vpGetErrorMessage();
  EXPECT_NE(message.find(c.call), std::string::npos) << message;
  EXPECT_NE(message.find(c.argument), std::string::npos)
      << "message '" << message << "' should contain '" << c.argument << "'";

  SecondBadCall(c.code);
  EXPECT_EQ(Snapshot(), before) << "the second bad call changed state";
  EXPECT_EQ(vpGetErrorMessage(), message) << "the first error must stick";
  EXPECT_EQ(vpGetError(), c.code);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  EXPECT_STREQ(vpGetErrorMessage(), "");
  const ProbeResult probed = Probe();

  ContextPtr twin = MakeCurrentContext();
  c.setup();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR);
  const ProbeResult expected = Probe();

  EXPECT_EQ(probed.errors, expected.errors);
  EXPECT_EQ(probed.state, expected.state);
  ExpectSameStats(probed.stats, expected.stats);
  ExpectSameOutput(probed.output, expected.output);
  EXPECT_EQ(probed.stacks, expected.stacks);
}

// --------------------------------------------------- VP_INVALID_ENUM --

const ErrorCase kInvalidEnum[] = {
    {"MatrixMode_Texture", NonDefaultState, [] { vpMatrixMode(kTextureMode); },
     VP_INVALID_ENUM, "vpMatrixMode", "mode 0x1702"},
    {"EnableClientState_IndexArray", NonDefaultState,
     [] { vpEnableClientState(kIndexArray); }, VP_INVALID_ENUM,
     "vpEnableClientState", "array 0x8077"},
    {"DisableClientState_TexCoordArray", ClientTriangle,
     [] { vpDisableClientState(kTexCoordArray); }, VP_INVALID_ENUM,
     "vpDisableClientState", "array 0x8078"},
    {"DrawArrays_Points", GoodDraw, [] { vpDrawArrays(kPoints, 0, 3); },
     VP_INVALID_ENUM, "vpDrawArrays", "mode 0x0000"},
    {"DrawElements_Lines", GoodDraw,
     [] { vpDrawElements(kLines, 3, VP_UNSIGNED_SHORT, kIndices); },
     VP_INVALID_ENUM, "vpDrawElements", "mode 0x0001"},
    {"DrawElements_FloatType", GoodDraw,
     [] { vpDrawElements(VP_TRIANGLES, 3, VP_FLOAT, kIndices); }, VP_INVALID_ENUM,
     "vpDrawElements", "type 0x1406"},
    {"BindBuffer_PixelPackTarget", NonDefaultState,
     [] { vpBindBuffer(kPixelPackBuffer, 1); }, VP_INVALID_ENUM, "vpBindBuffer",
     "target 0x88EB"},
    {"BufferData_PixelPackTarget", BufferTriangle,
     [] { vpBufferData(kPixelPackBuffer, 12, kOtherTriangle, VP_STATIC_DRAW); },
     VP_INVALID_ENUM, "vpBufferData", "target 0x88EB"},
    {"BufferData_StreamReadUsage", BufferTriangle,
     [] {
       vpBufferData(VP_ARRAY_BUFFER, sizeof kOtherTriangle, kOtherTriangle,
                    kStreamRead);
     },
     VP_INVALID_ENUM, "vpBufferData", "usage 0x88E1"},
    {"BufferSubData_PixelPackTarget", BufferTriangle,
     [] { vpBufferSubData(kPixelPackBuffer, 0, 12, kOtherTriangle); },
     VP_INVALID_ENUM, "vpBufferSubData", "target 0x88EB"},
    {"VertexPointer_UnsignedShortType", ClientTriangle,
     [] { vpVertexPointer(3, VP_UNSIGNED_SHORT, 0, kOtherTriangle); },
     VP_INVALID_ENUM, "vpVertexPointer", "type 0x1403"},
    {"Hint_PerspectiveTarget", NonDefaultState,
     [] { vpHint(kPerspectiveHint, VP_FLOAT32); }, VP_INVALID_ENUM, "vpHint",
     "target 0x0C50"},
    {"Hint_NicestMode", NonDefaultState, [] { vpHint(VP_PRECISION_MODE, kNicest); },
     VP_INVALID_ENUM, "vpHint", "mode 0x1102"},
    {"Hint_FidelityPrecisionMode", NonDefaultState,
     [] { vpHint(VP_FIDELITY_HINT, VP_FLOAT32); }, VP_INVALID_ENUM, "vpHint",
     "VP_FIDELITY_HINT mode 0x10002"},
    {"Hint_FidelityTimingOnly", NonDefaultState,
     [] { vpHint(VP_FIDELITY_HINT, VP_TIMING_ONLY); }, VP_INVALID_ENUM, "vpHint",
     "VP_FIDELITY_HINT mode 0x10205"},
    {"Hint_OutputCycleFidelity", NonDefaultState,
     [] { vpHint(VP_OUTPUT_HINT, VP_CYCLE_FIDELITY); }, VP_INVALID_ENUM, "vpHint",
     "VP_OUTPUT_HINT mode 0x10202"},
    {"Hint_PrecisionModeCycleFidelity", NonDefaultState,
     [] { vpHint(VP_PRECISION_MODE, VP_CYCLE_FIDELITY); }, VP_INVALID_ENUM, "vpHint",
     "mode 0x10202"},
    {"Precisionf_BadPname", NonDefaultState,
     [] { vpPrecisionf(VP_PRECISION_MODE, 1.0f); }, VP_INVALID_ENUM,
     "vpPrecisionf", "pname 0x10001"},
    {"Precisioni_BadPname", NonDefaultState,
     [] { vpPrecisioni(VP_FLOAT32, 8); }, VP_INVALID_ENUM, "vpPrecisioni",
     "pname 0x10002"},
    {"CullFace_Ccw", NonDefaultCulling, [] { vpCullFace(VP_CCW); }, VP_INVALID_ENUM,
     "vpCullFace", "mode 0x0901"},
    {"CullFace_Zero", NonDefaultCulling, [] { vpCullFace(0); }, VP_INVALID_ENUM,
     "vpCullFace", "mode 0x0000"},
    {"FrontFace_Back", NonDefaultCulling, [] { vpFrontFace(VP_BACK); }, VP_INVALID_ENUM,
     "vpFrontFace", "mode 0x0405"},
    {"Precisioni_NodeCullingNeighbour", NonDefaultCulling,
     [] { vpPrecisioni(VP_NODE_CULLING + 1, 1); }, VP_INVALID_ENUM, "vpPrecisioni",
     "pname 0x10401"},
    {"GetIntegerv_DepthTest", NonDefaultState,
     [] { vpGetIntegerv(kDepthTest, g_ints.data()); }, VP_INVALID_ENUM,
     "vpGetIntegerv", "pname 0x0B71"},
    {"GetDoublev_DepthTest", NonDefaultState,
     [] { vpGetDoublev(kDepthTest, g_doubles.data()); }, VP_INVALID_ENUM,
     "vpGetDoublev", "pname 0x0B71"},
};
INSTANTIATE_TEST_SUITE_P(InvalidEnum, ErrorTest, testing::ValuesIn(kInvalidEnum),
                         CaseName);

// -------------------------------------------------- VP_INVALID_VALUE --

const ErrorCase kInvalidValue[] = {
    // Negative counts and sizes.
    {"DrawArrays_NegativeCount", GoodDraw, [] { vpDrawArrays(VP_TRIANGLES, 0, -3); },
     VP_INVALID_VALUE, "vpDrawArrays", "count"},
    {"DrawArrays_NegativeFirst", GoodDraw, [] { vpDrawArrays(VP_TRIANGLES, -1, 3); },
     VP_INVALID_VALUE, "vpDrawArrays", "first"},
    {"DrawElements_NegativeCount", GoodDraw,
     [] { vpDrawElements(VP_TRIANGLES, -3, VP_UNSIGNED_SHORT, kIndices); },
     VP_INVALID_VALUE, "vpDrawElements", "count"},
    {"GenBuffers_NegativeN", NonDefaultState,
     [] {
       VPuint ids[2] = {77, 77};
       vpGenBuffers(-1, ids);
       EXPECT_EQ(ids[0], 77u);
     },
     VP_INVALID_VALUE, "vpGenBuffers", "n < 0"},
    {"DeleteBuffers_NegativeN", BufferTriangle,
     [] {
       const VPuint ids[1] = {1};
       vpDeleteBuffers(-1, ids);
     },
     VP_INVALID_VALUE, "vpDeleteBuffers", "n < 0"},
    {"BufferData_NegativeSize", BufferTriangle,
     [] { vpBufferData(VP_ARRAY_BUFFER, -12, kOtherTriangle, VP_STATIC_DRAW); },
     VP_INVALID_VALUE, "vpBufferData", "size"},
    {"BufferSubData_NegativeOffset", BufferTriangle,
     [] { vpBufferSubData(VP_ARRAY_BUFFER, -4, 12, kOtherTriangle); },
     VP_INVALID_VALUE, "vpBufferSubData", "offset"},
    {"BufferSubData_NegativeSize", BufferTriangle,
     [] { vpBufferSubData(VP_ARRAY_BUFFER, 0, -12, kOtherTriangle); },
     VP_INVALID_VALUE, "vpBufferSubData", "size"},
    // Out of range by one byte, and entirely beyond the 36-byte buffer.
    {"BufferSubData_OneByteBeyond", BufferTriangle,
     [] { vpBufferSubData(VP_ARRAY_BUFFER, 24, 13, kOtherTriangle); },
     VP_INVALID_VALUE, "vpBufferSubData", "[24, 37)"},
    {"BufferSubData_OffsetBeyond", BufferTriangle,
     [] { vpBufferSubData(VP_ARRAY_BUFFER, 37, 0, kOtherTriangle); },
     VP_INVALID_VALUE, "vpBufferSubData", "36 bytes"},
    {"BufferSubData_HugeRange", BufferTriangle,
     [] {
       vpBufferSubData(VP_ARRAY_BUFFER, std::numeric_limits<VPintptr>::max(),
                       std::numeric_limits<VPsizeiptr>::max(), kOtherTriangle);
     },
     VP_INVALID_VALUE, "vpBufferSubData", "36 bytes"},
    // Viewport: sizes 0 (vpsim, see vp.h), negative, above VP_MAX_VIEWPORT_DIM.
    {"Viewport_ZeroWidth", NonDefaultState, [] { vpViewport(0, 0, 0, 100); },
     VP_INVALID_VALUE, "vpViewport", "width 0"},
    {"Viewport_ZeroHeight", NonDefaultState, [] { vpViewport(0, 0, 100, 0); },
     VP_INVALID_VALUE, "vpViewport", "height 0"},
    {"Viewport_NegativeWidth", NonDefaultState, [] { vpViewport(0, 0, -5, 100); },
     VP_INVALID_VALUE, "vpViewport", "width -5"},
    {"Viewport_WidthAboveMax", NonDefaultState,
     [] { vpViewport(0, 0, VP_MAX_VIEWPORT_DIM + 1, 100); }, VP_INVALID_VALUE,
     "vpViewport", "width 16385"},
    {"Viewport_HeightAboveMax", NonDefaultState,
     [] { vpViewport(0, 0, 100, VP_MAX_VIEWPORT_DIM + 1); }, VP_INVALID_VALUE,
     "vpViewport", "height 16385"},
    {"Viewport_XBeyondMax", NonDefaultState,
     [] { vpViewport(VP_MAX_VIEWPORT_DIM + 1, 0, 100, 100); }, VP_INVALID_VALUE,
     "vpViewport", "x or y"},
    {"Viewport_YIntMin", NonDefaultState,
     [] { vpViewport(0, std::numeric_limits<VPint>::min(), 100, 100); },
     VP_INVALID_VALUE, "vpViewport", "x or y"},
    // Depth range outside [0, 1] (vpsim: GL clamps).
    {"DepthRange_NearNegative", NonDefaultState, [] { vpDepthRange(-0.25, 1); },
     VP_INVALID_VALUE, "vpDepthRange", "near_val -0.25"},
    {"DepthRange_FarAboveOne", NonDefaultState, [] { vpDepthRange(0, 1.5); },
     VP_INVALID_VALUE, "vpDepthRange", "far_val 1.5"},
    {"DepthRange_NaN", NonDefaultState, [] { vpDepthRange(kNaN, 1); },
     VP_INVALID_VALUE, "vpDepthRange", "near_val nan"},
    // Frustum and ortho: the GL conditions.
    {"Frustum_NearZero", ProjectionMode, [] { vpFrustum(-1, 1, -1, 1, 0, 10); },
     VP_INVALID_VALUE, "vpFrustum", "near"},
    {"Frustum_NearNegative", ProjectionMode, [] { vpFrustum(-1, 1, -1, 1, -1, 10); },
     VP_INVALID_VALUE, "vpFrustum", "near"},
    {"Frustum_FarNegative", ProjectionMode, [] { vpFrustum(-1, 1, -1, 1, 1, -10); },
     VP_INVALID_VALUE, "vpFrustum", "far"},
    {"Frustum_LeftEqualsRight", ProjectionMode, [] { vpFrustum(1, 1, -1, 1, 1, 10); },
     VP_INVALID_VALUE, "vpFrustum", "left"},
    {"Frustum_BottomEqualsTop", ProjectionMode,
     [] { vpFrustum(-1, 1, 2, 2, 1, 10); }, VP_INVALID_VALUE, "vpFrustum", "bottom"},
    {"Frustum_NearEqualsFar", ProjectionMode, [] { vpFrustum(-1, 1, -1, 1, 3, 3); },
     VP_INVALID_VALUE, "vpFrustum", "near"},
    {"Ortho_NearEqualsFar", ProjectionMode, [] { vpOrtho(-1, 1, -1, 1, 2, 2); },
     VP_INVALID_VALUE, "vpOrtho", "near"},
    {"Ortho_LeftEqualsRight", ProjectionMode, [] { vpOrtho(3, 3, -1, 1, -1, 1); },
     VP_INVALID_VALUE, "vpOrtho", "left"},
    {"Ortho_BottomEqualsTop", ProjectionMode, [] { vpOrtho(-1, 1, 0, 0, -1, 1); },
     VP_INVALID_VALUE, "vpOrtho", "bottom"},
    // Matrices with a non-finite entry (vpsim: GL would accept them).
    {"LoadMatrixd_NaN", NonDefaultState,
     [] {
       double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, kNaN, 0, 0, 1};
       vpLoadMatrixd(m);
     },
     VP_INVALID_VALUE, "vpLoadMatrixd", "non-finite"},
    {"MultMatrixf_Inf", NonDefaultState,
     [] {
       float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
       m[5] = std::numeric_limits<float>::infinity();
       vpMultMatrixf(m);
     },
     VP_INVALID_VALUE, "vpMultMatrixf", "non-finite"},
    {"LoadMatrixf_Null", NonDefaultState, [] { vpLoadMatrixf(nullptr); },
     VP_INVALID_VALUE, "vpLoadMatrixf", "m is null"},
    {"MultMatrixd_Null", NonDefaultState, [] { vpMultMatrixd(nullptr); },
     VP_INVALID_VALUE, "vpMultMatrixd", "m is null"},
    {"Translated_Inf", NonDefaultState, [] { vpTranslated(kInf, 0, 0); },
     VP_INVALID_VALUE, "vpTranslated", "non-finite"},
    // Finite arguments whose product with the current matrix overflows.
    {"Scaled_ProductOverflows", ScaledBy1e200,
     [] { vpScaled(1e200, 1e200, 1e200); }, VP_INVALID_VALUE, "vpScaled",
     "overflows"},
    {"MultMatrixd_ProductOverflows", ScaledBy1e200,
     [] {
       const double m[16] = {1e200, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
       vpMultMatrixd(m);
     },
     VP_INVALID_VALUE, "vpMultMatrixd", "overflows"},
    // Vertex pointer: size 3 and stride 0 or a multiple of 4 >= 12 only.
    {"VertexPointer_Size4", ClientTriangle,
     [] { vpVertexPointer(4, VP_FLOAT, 0, kOtherTriangle); }, VP_INVALID_VALUE,
     "vpVertexPointer", "size 4"},
    {"VertexPointer_Size2", ClientTriangle,
     [] { vpVertexPointer(2, VP_FLOAT, 0, kOtherTriangle); }, VP_INVALID_VALUE,
     "vpVertexPointer", "size 2"},
    {"VertexPointer_StrideNotMultipleOf4", ClientTriangle,
     [] { vpVertexPointer(3, VP_FLOAT, 14, kOtherTriangle); }, VP_INVALID_VALUE,
     "vpVertexPointer", "stride 14"},
    {"VertexPointer_StrideNegative", ClientTriangle,
     [] { vpVertexPointer(3, VP_FLOAT, -12, kOtherTriangle); }, VP_INVALID_VALUE,
     "vpVertexPointer", "stride -12"},
    {"VertexPointer_StrideBelowVertex", ClientTriangle,
     [] { vpVertexPointer(3, VP_FLOAT, 8, kOtherTriangle); }, VP_INVALID_VALUE,
     "vpVertexPointer", "stride 8"},
    // Precision: bits 2..32 (or 0), tolerance finite and > 0.
    {"Precisioni_VertexBits1", NonDefaultState,
     [] { vpPrecisioni(VP_VERTEX_BITS, 1); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_VERTEX_BITS 1"},
    {"Precisioni_VertexBits33", NonDefaultState,
     [] { vpPrecisioni(VP_VERTEX_BITS, 33); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_VERTEX_BITS 33"},
    {"Precisioni_VertexBitsNegative", NonDefaultState,
     [] { vpPrecisioni(VP_VERTEX_BITS, -8); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_VERTEX_BITS -8"},
    {"Precisioni_SpatialCoherence2", NonDefaultState,
     [] { vpPrecisioni(VP_SPATIAL_COHERENCE, 2); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_SPATIAL_COHERENCE 2"},
    {"Precisionf_SpatialCoherenceHalf", NonDefaultState,
     [] { vpPrecisionf(VP_SPATIAL_COHERENCE, 0.5f); }, VP_INVALID_VALUE, "vpPrecisionf",
     "VP_SPATIAL_COHERENCE 0.5"},
    // Node culling: a mask of the two bits, nothing else.
    {"Precisioni_NodeCulling8", NonDefaultCulling,
     [] { vpPrecisioni(VP_NODE_CULLING, 8); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_NODE_CULLING 8"},
    {"Precisioni_NodeCullingNegative", NonDefaultCulling,
     [] { vpPrecisioni(VP_NODE_CULLING, -1); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_NODE_CULLING -1"},
    {"Precisionf_NodeCullingFraction", NonDefaultCulling,
     [] { vpPrecisionf(VP_NODE_CULLING, 1.5f); }, VP_INVALID_VALUE, "vpPrecisionf",
     "VP_NODE_CULLING 1.5"},
    {"Precisionf_NodeCullingNaN", NonDefaultCulling,
     [] { vpPrecisionf(VP_NODE_CULLING, std::numeric_limits<float>::quiet_NaN()); },
     VP_INVALID_VALUE, "vpPrecisionf", "VP_NODE_CULLING nan"},
    {"Precisionf_VertexBits33", NonDefaultState,
     [] { vpPrecisionf(VP_VERTEX_BITS, 33.0f); }, VP_INVALID_VALUE, "vpPrecisionf",
     "VP_VERTEX_BITS"},
    {"Precisionf_VertexBitsNaN", NonDefaultState,
     [] { vpPrecisionf(VP_VERTEX_BITS, std::numeric_limits<float>::quiet_NaN()); },
     VP_INVALID_VALUE, "vpPrecisionf", "VP_VERTEX_BITS"},
    {"Precisionf_VertexBitsHuge", NonDefaultState,
     [] { vpPrecisionf(VP_VERTEX_BITS, 1e20f); }, VP_INVALID_VALUE, "vpPrecisionf",
     "VP_VERTEX_BITS"},
    {"Precisionf_VertexBitsFraction", NonDefaultState,
     [] { vpPrecisionf(VP_VERTEX_BITS, 8.5f); }, VP_INVALID_VALUE, "vpPrecisionf",
     "VP_VERTEX_BITS"},
    {"Precisionf_ToleranceZero", NonDefaultState,
     [] { vpPrecisionf(VP_SCREEN_TOLERANCE, 0.0f); }, VP_INVALID_VALUE,
     "vpPrecisionf", "VP_SCREEN_TOLERANCE"},
    {"Precisionf_ToleranceNegative", NonDefaultState,
     [] { vpPrecisionf(VP_SCREEN_TOLERANCE, -1.0f); }, VP_INVALID_VALUE,
     "vpPrecisionf", "VP_SCREEN_TOLERANCE"},
    {"Precisionf_ToleranceNaN", NonDefaultState,
     [] { vpPrecisionf(VP_SCREEN_TOLERANCE, std::numeric_limits<float>::quiet_NaN()); },
     VP_INVALID_VALUE, "vpPrecisionf", "VP_SCREEN_TOLERANCE"},
    {"Precisionf_ToleranceInf", NonDefaultState,
     [] { vpPrecisionf(VP_SCREEN_TOLERANCE, std::numeric_limits<float>::infinity()); },
     VP_INVALID_VALUE, "vpPrecisionf", "VP_SCREEN_TOLERANCE"},
    {"Precisioni_ToleranceZero", NonDefaultState,
     [] { vpPrecisioni(VP_SCREEN_TOLERANCE, 0); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_SCREEN_TOLERANCE"},
    // Null outputs and bad indices of the queries.
    {"GetIntegerv_NullParams", NonDefaultState,
     [] { vpGetIntegerv(VP_VIEWPORT, nullptr); }, VP_INVALID_VALUE, "vpGetIntegerv",
     "params"},
    {"GetDoublev_NullParams", NonDefaultState,
     [] { vpGetDoublev(VP_MODELVIEW_MATRIX, nullptr); }, VP_INVALID_VALUE,
     "vpGetDoublev", "params"},
    {"GetFrameStats_Null", NonDefaultState, [] { vpGetFrameStats(nullptr); },
     VP_INVALID_VALUE, "vpGetFrameStats", "stats"},
    {"GetStat_IndexBeyond", NonDefaultState,
     [] { vpGetStat(vpGetStatCount(), &g_stat); }, VP_INVALID_VALUE, "vpGetStat",
     "index"},
    {"ReadOutputVertices_Beyond", NonDefaultState,
     [] { vpReadOutputVertices(vpGetOutputVertexCount(), 1, &g_vertex); },
     VP_INVALID_VALUE, "vpReadOutputVertices", "output vertices"},
    {"ReadOutputVertices_Overflowing", NonDefaultState,
     [] { vpReadOutputVertices(UINT32_MAX, 2, &g_vertex); }, VP_INVALID_VALUE,
     "vpReadOutputVertices", "output vertices"},
    // A non-finite vertex: the driver's error, reported through the API.
    {"DrawArrays_NonFiniteVertex", GoodDraw,
     [] {
       static float bad[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
       bad[4] = std::numeric_limits<float>::quiet_NaN();
       vpVertexPointer(3, VP_FLOAT, 0, bad);
       vpDrawArrays(VP_TRIANGLES, 0, 3);
       vpVertexPointer(3, VP_FLOAT, 0, kTriangle);
     },
     VP_INVALID_VALUE, "vpDrawArrays", "not finite"},
};
INSTANTIATE_TEST_SUITE_P(InvalidValue, ErrorTest, testing::ValuesIn(kInvalidValue),
                         CaseName);

// ---------------------------------------------- VP_INVALID_OPERATION --

const ErrorCase kInvalidOperation[] = {
    {"DrawArrays_VertexArrayDisabled", GoodDrawThenDisable,
     [] { vpDrawArrays(VP_TRIANGLES, 0, 3); }, VP_INVALID_OPERATION, "vpDrawArrays",
     "VP_VERTEX_ARRAY"},
    {"DrawElements_VertexArrayDisabled", GoodDrawThenDisable,
     [] { vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT, kIndices); },
     VP_INVALID_OPERATION, "vpDrawElements", "VP_VERTEX_ARRAY"},
    {"DrawArrays_NullVertexPointer", EnabledWithoutPointer,
     [] { vpDrawArrays(VP_TRIANGLES, 0, 3); }, VP_INVALID_OPERATION, "vpDrawArrays",
     "vertex pointer"},
    {"DrawElements_NullIndices", GoodDraw,
     [] { vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT, nullptr); },
     VP_INVALID_OPERATION, "vpDrawElements", "indices"},
    {"BufferData_NoBufferBound", NonDefaultState,
     [] { vpBufferData(VP_ARRAY_BUFFER, 12, kTriangle, VP_STATIC_DRAW); },
     VP_INVALID_OPERATION, "vpBufferData", "no buffer bound"},
    {"BufferData_NoElementBufferBound", BufferTriangle,
     [] { vpBufferData(VP_ELEMENT_ARRAY_BUFFER, 6, kIndices, VP_STATIC_DRAW); },
     VP_INVALID_OPERATION, "vpBufferData", "no buffer bound"},
    {"BufferSubData_NoBufferBound", NonDefaultState,
     [] { vpBufferSubData(VP_ARRAY_BUFFER, 0, 12, kTriangle); },
     VP_INVALID_OPERATION, "vpBufferSubData", "no buffer bound"},
    // The buffer holds vertices 0..2.
    {"DrawArrays_BeyondVertexBuffer", BufferTriangle,
     [] { vpDrawArrays(VP_TRIANGLES, 1, 3); }, VP_INVALID_OPERATION, "vpDrawArrays",
     "[1, 4)"},
    {"DrawElements_IndexBeyondVertexBuffer", BufferTriangle,
     [] { vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT, kIndexBeyond); },
     VP_INVALID_OPERATION, "vpDrawElements", "index 3"},
    // The element buffer holds 3 ushorts (6 bytes).
    {"DrawElements_OffsetBeyondElementBuffer", ElementBufferTriangle,
     [] {
       vpDrawElements(VP_TRIANGLES, 1, VP_UNSIGNED_SHORT,
                      reinterpret_cast<const void*>(uintptr_t{8}));
     },
     VP_INVALID_OPERATION, "vpDrawElements", "element buffer"},
    {"DrawElements_RangeBeyondElementBuffer", ElementBufferTriangle,
     [] {
       vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT,
                      reinterpret_cast<const void*>(uintptr_t{2}));
     },
     VP_INVALID_OPERATION, "vpDrawElements", "element buffer"},
    {"DrawElements_CountBeyondElementBuffer", ElementBufferTriangle,
     [] { vpDrawElements(VP_TRIANGLES, 4, VP_UNSIGNED_SHORT, nullptr); },
     VP_INVALID_OPERATION, "vpDrawElements", "element buffer"},
    // GL resets the vertex array's binding when its buffer is deleted.
    {"DrawArrays_DeletedVertexBuffer", DeletedVertexBuffer,
     [] { vpDrawArrays(VP_TRIANGLES, 0, 3); }, VP_INVALID_OPERATION, "vpDrawArrays",
     "vertex pointer is null"},
};
INSTANTIATE_TEST_SUITE_P(InvalidOperation, ErrorTest,
                         testing::ValuesIn(kInvalidOperation), CaseName);

// ------------------------------------- stack overflow and underflow --

const ErrorCase kStack[] = {
    {"PushMatrix_ModelviewAtMaxDepth", FullModelviewStack, [] { vpPushMatrix(); },
     VP_STACK_OVERFLOW, "vpPushMatrix", "depth 32"},
    {"PushMatrix_ProjectionAtMaxDepth", FullProjectionStack, [] { vpPushMatrix(); },
     VP_STACK_OVERFLOW, "vpPushMatrix", "depth 4"},
    {"PopMatrix_ModelviewAtDepth1", NonDefaultState, [] { vpPopMatrix(); },
     VP_STACK_UNDERFLOW, "vpPopMatrix", "one matrix"},
    {"PopMatrix_ProjectionAtDepth1", ProjectionMode, [] { vpPopMatrix(); },
     VP_STACK_UNDERFLOW, "vpPopMatrix", "one matrix"},
};
INSTANTIATE_TEST_SUITE_P(Stack, ErrorTest, testing::ValuesIn(kStack), CaseName);

// ------------------------------------------------- VP_OUT_OF_MEMORY --

static_assert(sizeof(VPsizeiptr) >= 8, "the 2^32-byte limit needs 64-bit sizes");
const ErrorCase kOutOfMemory[] = {
    {"BufferData_OneByteAbove4GiB", BufferTriangle,
     [] {
       vpBufferData(VP_ARRAY_BUFFER, (VPsizeiptr{1} << 32) + 1, nullptr,
                    VP_STATIC_DRAW);
     },
     VP_OUT_OF_MEMORY, "vpBufferData", "4294967297"},
    {"BufferData_MaxSize", ElementBufferTriangle,
     [] {
       vpBufferData(VP_ELEMENT_ARRAY_BUFFER, std::numeric_limits<VPsizeiptr>::max(),
                    nullptr, VP_DYNAMIC_DRAW);
     },
     VP_OUT_OF_MEMORY, "vpBufferData", "size"},
};
INSTANTIATE_TEST_SUITE_P(OutOfMemory, ErrorTest, testing::ValuesIn(kOutOfMemory),
                         CaseName);

// ------------------------------------------------ the sticky rule --

TEST(ErrorStateTest, NoErrorMeansEmptyMessage) {
  ContextPtr c = MakeCurrentContext();
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  EXPECT_STREQ(vpGetErrorMessage(), "");
}

TEST(ErrorStateTest, SuccessfulCallsDoNotClearAPendingError) {
  ContextPtr c = MakeCurrentContext();
  vpMatrixMode(kTextureMode);
  const std::string message = vpGetErrorMessage();
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpViewport(0, 0, 10, 10);
  vpSwapBuffers();
  EXPECT_EQ(GetInteger(VP_MATRIX_MODE), VPint(VP_PROJECTION));
  EXPECT_EQ(vpGetErrorMessage(), message);
  EXPECT_EQ(vpGetError(), VP_INVALID_ENUM);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
}

TEST(ErrorStateTest, ErrorsArePerContext) {
  ContextPtr a = MakeCurrentContext();
  ContextPtr b(vpCreateContext());
  vpPopMatrix();  // underflow in a
  vpMakeCurrent(b.get());
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  vpViewport(0, 0, -1, 1);  // invalid value in b
  vpMakeCurrent(a.get());
  EXPECT_EQ(vpGetError(), VP_STACK_UNDERFLOW);
  vpMakeCurrent(b.get());
  EXPECT_EQ(vpGetError(), VP_INVALID_VALUE);
  vpMakeCurrent(a.get());
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
}

// ------------------------------------------- no current context --

struct NoContextCall {
  const char* name;
  void (*call)();
};

std::string NoContextName(const testing::TestParamInfo<NoContextCall>& info) {
  return info.param.name;
}
void PrintTo(const NoContextCall& c, std::ostream* os) { *os << c.name; }

class NoContextTest : public testing::TestWithParam<NoContextCall> {
 protected:
  void SetUp() override {
    vpMakeCurrent(nullptr);
    while (vpGetError() != VP_NO_ERROR) {
    }
  }
};

TEST_P(NoContextTest, RecordsInvalidOperationOnce) {
  const NoContextCall& c = GetParam();
  ResetSentinels();
  c.call();
  ExpectSentinelsUntouched();
  const std::string message = vpGetErrorMessage();
  EXPECT_NE(message.find(c.name), std::string::npos) << message;
  EXPECT_NE(message.find("no current context"), std::string::npos) << message;
  vpLoadIdentity();  // a second call without a context: the first one sticks
  EXPECT_EQ(vpGetErrorMessage(), message);
  EXPECT_EQ(vpGetError(), VP_INVALID_OPERATION);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  EXPECT_STREQ(vpGetErrorMessage(), "");
}

const NoContextCall kNoContextCalls[] = {
    {"vpMatrixMode", [] { vpMatrixMode(VP_PROJECTION); }},
    {"vpLoadIdentity", [] { vpLoadIdentity(); }},
    {"vpLoadMatrixf", [] { const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; vpLoadMatrixf(m); }},
    {"vpLoadMatrixd", [] { vpLoadMatrixd(nullptr); }},
    {"vpMultMatrixf", [] { vpMultMatrixf(nullptr); }},
    {"vpMultMatrixd", [] { const double m[16] = {}; vpMultMatrixd(m); }},
    {"vpPushMatrix", [] { vpPushMatrix(); }},
    {"vpPopMatrix", [] { vpPopMatrix(); }},
    {"vpTranslatef", [] { vpTranslatef(1, 2, 3); }},
    {"vpTranslated", [] { vpTranslated(1, 2, 3); }},
    {"vpRotatef", [] { vpRotatef(30, 0, 0, 1); }},
    {"vpRotated", [] { vpRotated(30, 0, 0, 1); }},
    {"vpScalef", [] { vpScalef(1, 2, 3); }},
    {"vpScaled", [] { vpScaled(1, 2, 3); }},
    {"vpFrustum", [] { vpFrustum(-1, 1, -1, 1, 1, 10); }},
    {"vpOrtho", [] { vpOrtho(-1, 1, -1, 1, -1, 1); }},
    {"vpViewport", [] { vpViewport(0, 0, 10, 10); }},
    {"vpDepthRange", [] { vpDepthRange(0, 1); }},
    {"vpEnableClientState", [] { vpEnableClientState(VP_VERTEX_ARRAY); }},
    {"vpDisableClientState", [] { vpDisableClientState(VP_VERTEX_ARRAY); }},
    {"vpVertexPointer", [] { vpVertexPointer(3, VP_FLOAT, 0, kTriangle); }},
    {"vpGenBuffers", [] { VPuint id = 0; vpGenBuffers(1, &id); EXPECT_EQ(id, 0u); }},
    {"vpDeleteBuffers", [] { const VPuint id = 1; vpDeleteBuffers(1, &id); }},
    {"vpBindBuffer", [] { vpBindBuffer(VP_ARRAY_BUFFER, 1); }},
    {"vpBufferData", [] { vpBufferData(VP_ARRAY_BUFFER, 12, kTriangle, VP_STATIC_DRAW); }},
    {"vpBufferSubData", [] { vpBufferSubData(VP_ARRAY_BUFFER, 0, 12, kTriangle); }},
    {"vpIsBuffer", [] { EXPECT_EQ(vpIsBuffer(1), VP_FALSE); }},
    {"vpDrawArrays", [] { vpDrawArrays(VP_TRIANGLES, 0, 3); }},
    {"vpDrawElements", [] { vpDrawElements(VP_TRIANGLES, 3, VP_UNSIGNED_SHORT, kIndices); }},
    {"vpHint", [] { vpHint(VP_PRECISION_MODE, VP_FLOAT32); }},
    {"vpPrecisionf", [] { vpPrecisionf(VP_SCREEN_TOLERANCE, 1); }},
    {"vpPrecisioni", [] { vpPrecisioni(VP_VERTEX_BITS, 8); }},
    {"vpGetIntegerv", [] { vpGetIntegerv(VP_VIEWPORT, g_ints.data()); }},
    {"vpGetDoublev", [] { vpGetDoublev(VP_MODELVIEW_MATRIX, g_doubles.data()); }},
    {"vpFinish", [] { vpFinish(); }},
    {"vpSwapBuffers", [] { vpSwapBuffers(); }},
    {"vpGetFrameStats", [] { VPframestats s; vpGetFrameStats(&s); }},
    {"vpGetStatCount", [] { EXPECT_EQ(vpGetStatCount(), 0u); }},
    {"vpGetStat", [] { vpGetStat(0, &g_stat); }},
    {"vpGetOutputVertexCount", [] { EXPECT_EQ(vpGetOutputVertexCount(), 0u); }},
    {"vpReadOutputVertices", [] { vpReadOutputVertices(0, 1, &g_vertex); }},
};
INSTANTIATE_TEST_SUITE_P(EveryCall, NoContextTest, testing::ValuesIn(kNoContextCalls),
                         NoContextName);

TEST(NoContextStateTest, OrphanErrorIsSeparateFromTheContexts) {
  ContextPtr c = MakeCurrentContext();
  vpMakeCurrent(nullptr);
  while (vpGetError() != VP_NO_ERROR) {
  }
  vpMatrixMode(VP_PROJECTION);  // reaches no context
  vpMakeCurrent(c.get());
  EXPECT_EQ(vpGetError(), VP_NO_ERROR) << "the context's own error slot";
  EXPECT_EQ(GetInteger(VP_MATRIX_MODE), VPint(VP_MODELVIEW));
  vpMatrixMode(kTextureMode);  // the context's error
  vpMakeCurrent(nullptr);
  EXPECT_EQ(vpGetError(), VP_INVALID_OPERATION);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  vpMakeCurrent(c.get());
  EXPECT_EQ(vpGetError(), VP_INVALID_ENUM);
}

TEST(NoContextStateTest, DestroyingTheCurrentContextLeavesNoneCurrent) {
  VPcontext* c = vpCreateContext();
  vpMakeCurrent(c);
  vpDestroyContext(c);
  while (vpGetError() != VP_NO_ERROR) {
  }
  vpPushMatrix();
  EXPECT_EQ(vpGetError(), VP_INVALID_OPERATION);
}

// --------------------------------------------- context from a file --

TEST(ContextFromConfigTest, MissingFileNamesIt) {
  char error[256] = "untouched";
  EXPECT_EQ(vpCreateContextFromConfig("/nonexistent/chip.cfg", error, sizeof error),
            nullptr);
  EXPECT_NE(std::string(error).find("/nonexistent/chip.cfg"), std::string::npos)
      << error;
}

TEST(ContextFromConfigTest, NullPathAndShortErrorBuffer) {
  char error[8];
  std::memset(error, 'x', sizeof error);
  EXPECT_EQ(vpCreateContextFromConfig(nullptr, error, sizeof error), nullptr);
  EXPECT_EQ(error[sizeof error - 1], '\0') << "truncated, still terminated";
  EXPECT_EQ(vpCreateContextFromConfig(nullptr, nullptr, 0), nullptr);
}

TEST(ContextFromConfigTest, ShippedConfigLoads) {
  char error[256] = "";
  ContextPtr c(vpCreateContextFromConfig(VPSIM_SOURCE_DIR "/configs/geforce2.cfg",
                                         error, sizeof error));
  ASSERT_NE(c, nullptr) << error;
  vpMakeCurrent(c.get());
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
}

}  // namespace
}  // namespace vpsim::api_test
