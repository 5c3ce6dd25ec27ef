// End to end through the driver API: meshes made here, drawn with client
// arrays and buffer objects, checked after vpSwapBuffers against the frame
// statistics' own invariants and, vertex by vertex, against the independent
// double-precision GL reference (analysis::ReferencePipeline).
//
// Accuracy contract (driver/precision.h): in VP_UNIFORM_FIXED mode with the
// bits planned by the driver, every vertex inside the view volume lands within
// VP_SCREEN_TOLERANCE pixels (Euclidean, window x and y) of its exact window
// position. The reference is exact to double rounding (~1e-16 relative, far
// below 1e-9 px at these magnitudes), which is the only slack added. vp.h
// promises nothing for depth and clip w; they get a sanity check only.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "analysis/reference_pipeline.h"
#include "tests/api/api_test_util.h"
#include "vpsim/vp.h"

namespace vpsim::api_test {
namespace {

using analysis::ReferencePipeline;
using analysis::WindowVertex;

constexpr double kReferenceSlackPx = 1e-9;
// Sanity bounds for what vp.h does not specify: a wrong depth-range or w
// mapping is off by far more than this.
constexpr double kDepthSanity = 0.01;  // of the depth range's units
constexpr double kWSanity = 0.01;      // relative

// ------------------------------------------------------------- meshes --

struct Mesh {
  std::vector<float> xyz;         // tightly packed
  std::vector<uint32_t> indices;  // triangles
  size_t vertex_count() const { return xyz.size() / 3; }
};

Mesh Cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.xyz.push_back(i & 1 ? 1.0f : -1.0f);
    m.xyz.push_back(i & 2 ? 1.0f : -1.0f);
    m.xyz.push_back(i & 4 ? 1.0f : -1.0f);
  }
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

// Random vertices in [-h, h]^3 and random triangles over the index range
// [lo, hi] (both ends used), seeded: the same mesh every run.
Mesh Cloud(uint32_t seed, size_t vertices, float h, uint32_t lo, uint32_t hi,
           size_t triangles) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coordinate(-h, h);
  Mesh m;
  for (size_t i = 0; i < 3 * vertices; ++i) m.xyz.push_back(coordinate(rng));
  std::uniform_int_distribution<uint32_t> index(lo, hi);
  for (size_t i = 0; i < 3 * triangles; ++i) m.indices.push_back(index(rng));
  m.indices[0] = lo;
  m.indices.back() = hi;
  return m;
}

Mesh DefaultCloud() { return Cloud(7, 300, 1.0f, 0, 299, 100); }

// ---------------------------------------------------------- the scene --

// The same calls to the API (current context) and to a reference.
void SetUpScene(ReferencePipeline* ref) {
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-0.8, 0.8, -0.6, 0.6, 1, 50);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadIdentity();
  vpTranslated(0.3, -0.2, -6);
  vpRotated(25, 1, 1, 0);
  vpScaled(1.2, 1.2, 1.2);
  vpViewport(16, 8, 640, 480);
  vpDepthRange(0.1, 0.9);
  ref->MatrixMode(analysis::MatrixStack::kProjection);
  ref->LoadIdentity();
  ref->Frustum(-0.8, 0.8, -0.6, 0.6, 1, 50);
  ref->MatrixMode(analysis::MatrixStack::kModelview);
  ref->LoadIdentity();
  ref->Translate(0.3, -0.2, -6);
  ref->Rotate(25, 1, 1, 0);
  ref->Scale(1.2, 1.2, 1.2);
  ref->Viewport(16, 8, 640, 480);
  ref->DepthRange(0.1, 0.9);
}

// --------------------------------------------------- output checking --

// One draw of the frame as the test issued it: its vertex array (packed) and
// which of its vertices the chip outputs ([first, first + count), in order).
struct SourceDraw {
  const std::vector<float>* xyz;
  uint32_t first;
  uint32_t count;
};

struct Tolerance {
  enum Kind { kEuclideanPx, kFloat32Bound, kNone } kind;
  double px = 0;
};

struct CheckSummary {
  size_t compared = 0;  // inside by both, checked against the tolerance
  size_t clipped = 0;   // flagged by the chip
  double max_error_px = 0;
};

// Float32 path (transform_unit.h, clip_divide_unit.cpp): the matrix rounded to
// float, c_i = ((m0 x + m1 y) + m2 z) + m3 in float, then inv_w = 1 / w,
// x_w = (c_x inv_w) s_x + t_x, each rounded to float (u = 2^-24). First order:
//   |dc_i| <= (gamma_4 + u) A_i ~ 5u A_i,  A_i = sum_j |M_ij| |p_j| (p_3 = 1)
//   (matrix rounding u A_i; four-term dot product gamma_4 A_i);
//   d(c_x / w) <= (|dc_x| + |x_d| |dc_w|) / w;
//   the divide, the product and the scale: 3u s_x |x_d|; the add: u |x_w|.
// The factor 1.001 covers the second-order terms (relative size ~10u).
double Float32BoundPx(const glm::dmat4& clip_from_object, const float* p,
                      const WindowVertex& v, int axis, double half_size) {
  constexpr double u = 0x1p-24;
  auto a = [&](int row) {
    return std::fabs(clip_from_object[0][row] * p[0]) +
           std::fabs(clip_from_object[1][row] * p[1]) +
           std::fabs(clip_from_object[2][row] * p[2]) +
           std::fabs(clip_from_object[3][row]);
  };
  const double ndc = axis == 0 ? v.ndc_x : v.ndc_y;
  const double window = axis == 0 ? v.x : v.y;
  const double clip_error =
      half_size * (5 * u * a(axis) + std::fabs(ndc) * 5 * u * a(3)) / std::fabs(v.w);
  return 1.001 * (clip_error + 3 * u * half_size * std::fabs(ndc) +
                  u * std::fabs(window)) +
         kReferenceSlackPx;
}

// Checks the frame's output vertex by vertex: the draw and vertex fields, the
// clip flag (away from the planes, where either answer is within the
// tolerance), and the window position of every vertex inside the volume.
CheckSummary CheckOutput(const std::vector<VPoutputvertex>& out,
                         const std::vector<SourceDraw>& draws,
                         const ReferencePipeline& ref, Tolerance tolerance) {
  CheckSummary summary;
  size_t expected_total = 0;
  for (const SourceDraw& d : draws) expected_total += d.count;
  EXPECT_EQ(out.size(), expected_total);
  if (out.size() != expected_total) return summary;
  const glm::dmat4 clip_from_object = ref.ClipFromObject();
  const double half_width = 0.5 * ref.viewport().width;
  const double half_height = 0.5 * ref.viewport().height;
  const double depth_lo = std::min(ref.viewport().depth_near, ref.viewport().depth_far);
  const double depth_hi = std::max(ref.viewport().depth_near, ref.viewport().depth_far);
  size_t i = 0;
  for (size_t d = 0; d < draws.size(); ++d) {
    std::vector<WindowVertex> expected;
    ref.Transform(draws[d].xyz->data(), draws[d].xyz->size() / 3, &expected);
    for (uint32_t k = 0; k < draws[d].count; ++k, ++i) {
      const VPoutputvertex& o = out[i];
      const uint32_t source = draws[d].first + k;
      EXPECT_EQ(o.draw, VPuint(d)) << "output " << i;
      EXPECT_EQ(o.vertex, source) << "output " << i;
      if (o.draw != d || o.vertex != source) continue;
      const WindowVertex& e = expected[source];
      const float* p = draws[d].xyz->data() + 3 * size_t(source);
      summary.clipped += o.clipped;
      // Without a tolerance (bits below the planned ones) only the mapping
      // and the zeroing of clipped vertices are checked.
      const bool checked = tolerance.kind != Tolerance::kNone;
      const double margin = 1 - std::max({std::fabs(e.ndc_x), std::fabs(e.ndc_y),
                                          std::fabs(e.ndc_z)});
      if (checked && e.w > 0 && margin > 0.01) {
        EXPECT_EQ(o.clipped, 0u) << "output " << i << " is well inside";
      } else if (checked && (e.w <= 0 || margin < -0.01)) {
        EXPECT_EQ(o.clipped, 1u) << "output " << i << " is well outside";
      }
      if (o.clipped) {
        EXPECT_EQ(o.x, 0.0);
        EXPECT_EQ(o.y, 0.0);
        EXPECT_EQ(o.z, 0.0);
        continue;
      }
      if (!e.inside) continue;
      ++summary.compared;
      const double dx = o.x - e.x, dy = o.y - e.y;
      const double error = std::hypot(dx, dy);
      summary.max_error_px = std::max(summary.max_error_px, error);
      switch (tolerance.kind) {
        case Tolerance::kEuclideanPx:
          EXPECT_LE(error, tolerance.px + kReferenceSlackPx)
              << "output " << i << " (draw " << d << ", vertex " << source << ")";
          break;
        case Tolerance::kFloat32Bound:
          EXPECT_LE(std::fabs(dx), Float32BoundPx(clip_from_object, p, e, 0, half_width))
              << "output " << i;
          EXPECT_LE(std::fabs(dy), Float32BoundPx(clip_from_object, p, e, 1, half_height))
              << "output " << i;
          break;
        case Tolerance::kNone:
          continue;
      }
      EXPECT_NEAR(o.z, e.z, kDepthSanity) << "output " << i;
      EXPECT_GE(o.z, depth_lo - kDepthSanity);
      EXPECT_LE(o.z, depth_hi + kDepthSanity);
      EXPECT_NEAR(o.w, e.w, kWSanity * std::fabs(e.w)) << "output " << i;
    }
  }
  return summary;
}

VPframestats FrameStats() {
  VPframestats s;
  vpGetFrameStats(&s);
  return s;
}

// The invariants every frame's statistics keep.
void ExpectConsistentStats(const VPframestats& s) {
  EXPECT_EQ(s.bus_header_bytes + s.bus_command_bytes + s.bus_position_bytes +
                s.bus_index_bytes + s.bus_padding_bytes,
            s.bus_bytes);
  EXPECT_LE(s.clipped_vertices, s.vertices);
  EXPECT_LE(s.vertex_bits_min, s.vertex_bits_max);
  EXPECT_LE(s.vertex_bits_max, 32u);
  if (s.float32_bus_bytes > 0) {
    EXPECT_DOUBLE_EQ(s.bus_bytes_ratio, double(s.bus_bytes) / double(s.float32_bus_bytes));
  }
}

class DrawTest : public testing::Test {
 protected:
  void SetUp() override {
    context_ = MakeCurrentContext();
    ASSERT_NE(context_, nullptr);
    SetUpScene(&ref_);
    ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  }
  void TearDown() override {
    EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  }

  ContextPtr context_;
  ReferencePipeline ref_;
};

void ClientArray(const std::vector<float>& xyz, VPsizei stride = 0) {
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, stride, xyz.data());
}

VPuint NewBuffer(VPenum target, const void* data, size_t bytes, VPenum usage) {
  VPuint id = 0;
  vpGenBuffers(1, &id);
  vpBindBuffer(target, id);
  vpBufferData(target, VPsizeiptr(bytes), data, usage);
  return id;
}

// ------------------------------------------------------- vpDrawArrays --

TEST_F(DrawTest, DrawArraysClientArrayMatchesReference) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.frame, 1u);
  EXPECT_EQ(s.draws, 1u);
  EXPECT_EQ(s.vertices, mesh.vertex_count());
  EXPECT_GT(s.bus_bytes, 0u);
  EXPECT_GT(s.bus_position_bytes, 0u);
  EXPECT_LT(s.bus_bytes, s.float32_bus_bytes);
  EXPECT_GE(s.vertex_bits_min, 2u);
  ExpectConsistentStats(s);
  const std::vector<VPoutputvertex> out = ReadAllOutput();
  const CheckSummary summary =
      CheckOutput(out, {{&mesh.xyz, 0, uint32_t(mesh.vertex_count())}}, ref_,
                  {Tolerance::kEuclideanPx, 1.0});
  EXPECT_EQ(summary.compared, mesh.vertex_count()) << "the cloud is in view";
  EXPECT_EQ(s.clipped_vertices, summary.clipped);
  for (const VPoutputvertex& o : out) {
    EXPECT_GE(o.bits, s.vertex_bits_min);
    EXPECT_LE(o.bits, s.vertex_bits_max);
  }
}

TEST_F(DrawTest, DrawArraysWithFirstOutputsFromFirst) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 40, 99);
  vpSwapBuffers();
  EXPECT_EQ(FrameStats().vertices, 99u);
  CheckOutput(ReadAllOutput(), {{&mesh.xyz, 40, 99}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
}

TEST_F(DrawTest, IncompleteTriangleVerticesAreStillTransformed) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 3, 5);
  vpSwapBuffers();
  EXPECT_EQ(FrameStats().vertices, 5u);
  CheckOutput(ReadAllOutput(), {{&mesh.xyz, 3, 5}}, ref_, {Tolerance::kEuclideanPx, 1.0});
}

TEST_F(DrawTest, EmptyDrawsAreValidAndDrawNothing) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 10, 0);
  const uint16_t index = 0;
  vpDrawElements(VP_TRIANGLES, 0, VP_UNSIGNED_SHORT, &index);
  vpSwapBuffers();
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.draws, 0u);
  EXPECT_EQ(s.vertices, 0u);
  EXPECT_EQ(vpGetOutputVertexCount(), 0u);
}

// ----------------------------------------------------- vpDrawElements --

struct IndexCase {
  const char* name;
  VPenum type;
  bool element_buffer;
};

std::string IndexCaseName(const testing::TestParamInfo<IndexCase>& info) {
  return info.param.name;
}
void PrintTo(const IndexCase& c, std::ostream* os) { *os << c.name; }

class DrawElementsTest : public DrawTest,
                         public testing::WithParamInterface<IndexCase> {};

// Indices over [17, 180] of a 200-vertex array (fits in a byte): the chip
// outputs vertices 17..180, in order, for every index type.
TEST_P(DrawElementsTest, IndexTypesMatchReference) {
  const IndexCase& c = GetParam();
  const Mesh mesh = Cloud(11, 200, 1.0f, 17, 180, 90);
  std::vector<uint8_t> bytes;
  // Three unused leading indices exercise the element buffer offset.
  const size_t lead = c.element_buffer ? 3 : 0;
  const size_t size = c.type == VP_UNSIGNED_BYTE ? 1 : c.type == VP_UNSIGNED_SHORT ? 2 : 4;
  std::vector<uint32_t> all(lead, 199);
  all.insert(all.end(), mesh.indices.begin(), mesh.indices.end());
  for (uint32_t v : all) {
    for (size_t b = 0; b < size; ++b) bytes.push_back(uint8_t(v >> (8 * b)));  // little endian
  }
  ClientArray(mesh.xyz);
  const void* indices = bytes.data();
  if (c.element_buffer) {
    NewBuffer(VP_ELEMENT_ARRAY_BUFFER, bytes.data(), bytes.size(), VP_STATIC_DRAW);
    indices = reinterpret_cast<const void*>(uintptr_t{lead * size});
  }
  vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), c.type, indices);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.draws, 1u);
  EXPECT_EQ(s.vertices, 180u - 17u + 1u);
  EXPECT_GT(s.bus_index_bytes, 0u);
  EXPECT_LT(s.bus_bytes, s.float32_bus_bytes);
  ExpectConsistentStats(s);
  const CheckSummary summary = CheckOutput(ReadAllOutput(), {{&mesh.xyz, 17, 164}},
                                           ref_, {Tolerance::kEuclideanPx, 1.0});
  EXPECT_EQ(summary.compared, 164u);
}

const IndexCase kIndexCases[] = {
    {"UnsignedByteClient", VP_UNSIGNED_BYTE, false},
    {"UnsignedShortClient", VP_UNSIGNED_SHORT, false},
    {"UnsignedIntClient", VP_UNSIGNED_INT, false},
    {"UnsignedByteBuffer", VP_UNSIGNED_BYTE, true},
    {"UnsignedShortBuffer", VP_UNSIGNED_SHORT, true},
    {"UnsignedIntBuffer", VP_UNSIGNED_INT, true},
};
INSTANTIATE_TEST_SUITE_P(Types, DrawElementsTest, testing::ValuesIn(kIndexCases),
                         IndexCaseName);

TEST_F(DrawTest, CubeWithElementsMatchesReference) {
  const Mesh cube = Cube();
  ClientArray(cube.xyz);
  vpDrawElements(VP_TRIANGLES, VPsizei(cube.indices.size()), VP_UNSIGNED_INT,
                 cube.indices.data());
  vpSwapBuffers();
  EXPECT_EQ(FrameStats().vertices, 8u);
  const CheckSummary summary = CheckOutput(ReadAllOutput(), {{&cube.xyz, 0, 8}}, ref_,
                                           {Tolerance::kEuclideanPx, 1.0});
  EXPECT_EQ(summary.compared, 8u);
}

// ---------------------------------------------------- buffer objects --

struct BufferCase {
  const char* name;
  VPenum usage;
  bool elements;
};

std::string BufferCaseName(const testing::TestParamInfo<BufferCase>& info) {
  return info.param.name;
}
void PrintTo(const BufferCase& c, std::ostream* os) { *os << c.name; }

class BufferDrawTest : public DrawTest,
                       public testing::WithParamInterface<BufferCase> {};

// Drawing all of a buffer's vertices gives what the same client array gives,
// bit for bit: the bounding cube (once for static data, per draw otherwise)
// covers the same vertices.
TEST_P(BufferDrawTest, SameAsClientArraysAndReference) {
  const BufferCase& c = GetParam();
  const Mesh mesh = DefaultCloud();
  auto draw = [&](bool from_buffer) {
    if (c.elements) {
      const void* indices = mesh.indices.data();
      if (from_buffer) {
        NewBuffer(VP_ELEMENT_ARRAY_BUFFER, mesh.indices.data(),
                  mesh.indices.size() * sizeof(uint32_t), c.usage);
        indices = nullptr;
      }
      vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT,
                     indices);
    } else {
      vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
    }
    vpSwapBuffers();
  };
  ClientArray(mesh.xyz);
  draw(false);
  const VPframestats client_stats = FrameStats();
  const std::vector<VPoutputvertex> client_out = ReadAllOutput();

  // A fresh context: the driver does not re-send unchanged transform and
  // viewport state in a later frame, which would change the bus bytes.
  ContextPtr other = MakeCurrentContext();
  ReferencePipeline same;
  SetUpScene(&same);
  vpEnableClientState(VP_VERTEX_ARRAY);
  NewBuffer(VP_ARRAY_BUFFER, mesh.xyz.data(), mesh.xyz.size() * sizeof(float), c.usage);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  vpBindBuffer(VP_ARRAY_BUFFER, 0);  // the pointer keeps its buffer (GL)
  draw(true);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  const VPframestats buffer_stats = FrameStats();
  const std::vector<VPoutputvertex> buffer_out = ReadAllOutput();
  ExpectSameOutput(client_out, buffer_out);
  CheckOutput(buffer_out, {{&mesh.xyz, 0, uint32_t(mesh.vertex_count())}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
  if (!(c.elements && c.usage == VP_STATIC_DRAW)) {
    ExpectSameStats(client_stats, buffer_stats);
    return;
  }
  // A static element buffer is resident on the chip: its first frame uploads
  // the same packed indices plus a 4-byte buffer id (kIndexBuffer) and draws
  // with a 20-byte kDrawResident instead of an 8-byte kDraw; later frames
  // send no index bytes at all.
  EXPECT_EQ(buffer_stats.bus_index_bytes, client_stats.bus_index_bytes + 4);
  EXPECT_EQ(buffer_stats.bus_command_bytes, client_stats.bus_command_bytes + 12);
  EXPECT_EQ(buffer_stats.bus_position_bytes, client_stats.bus_position_bytes);
  vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT, nullptr);
  vpSwapBuffers();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  const VPframestats second = FrameStats();
  EXPECT_EQ(second.bus_index_bytes, 0u);
  EXPECT_EQ(second.bus_position_bytes, client_stats.bus_position_bytes);
  ExpectSameOutput(client_out, ReadAllOutput());
}

const BufferCase kBufferCases[] = {
    {"StaticArrays", VP_STATIC_DRAW, false},
    {"StaticElements", VP_STATIC_DRAW, true},
    {"DynamicArrays", VP_DYNAMIC_DRAW, false},
    {"DynamicElements", VP_DYNAMIC_DRAW, true},
    {"StreamArrays", VP_STREAM_DRAW, false},
    {"StreamElements", VP_STREAM_DRAW, true},
};
INSTANTIATE_TEST_SUITE_P(Usages, BufferDrawTest, testing::ValuesIn(kBufferCases),
                         BufferCaseName);

// A sub-range of a static buffer: the cube is the whole buffer's, still within
// the tolerance.
TEST_F(DrawTest, StaticBufferSubRangeWithFirst) {
  const Mesh mesh = DefaultCloud();
  NewBuffer(VP_ARRAY_BUFFER, mesh.xyz.data(), mesh.xyz.size() * sizeof(float),
            VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  vpDrawArrays(VP_TRIANGLES, 150, 150);
  vpSwapBuffers();
  CheckOutput(ReadAllOutput(), {{&mesh.xyz, 150, 150}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
}

// Respecifying a static buffer's data (vpBufferSubData, vpBufferData) must not
// reuse the bounding cube of the old data: the new vertices lie outside it.
TEST_F(DrawTest, StaticBufferRespecifiedIsDrawnAsNewData) {
  const Mesh mesh = DefaultCloud();
  NewBuffer(VP_ARRAY_BUFFER, mesh.xyz.data(), mesh.xyz.size() * sizeof(float),
            VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  const VPsizei n = VPsizei(mesh.vertex_count());
  vpDrawArrays(VP_TRIANGLES, 0, n);
  vpSwapBuffers();

  std::vector<float> grown = mesh.xyz;
  for (float& v : grown) v *= 1.5f;
  vpBufferSubData(VP_ARRAY_BUFFER, 0, VPsizeiptr(grown.size() * sizeof(float)),
                  grown.data());
  vpDrawArrays(VP_TRIANGLES, 0, n);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  vpSwapBuffers();
  CheckOutput(ReadAllOutput(), {{&grown, 0, uint32_t(n)}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});

  std::vector<float> shifted = mesh.xyz;
  for (size_t i = 0; i < shifted.size(); i += 3) shifted[i] -= 0.75f;
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(shifted.size() * sizeof(float)),
               shifted.data(), VP_STATIC_DRAW);
  vpDrawArrays(VP_TRIANGLES, 0, n);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  vpSwapBuffers();
  CheckOutput(ReadAllOutput(), {{&shifted, 0, uint32_t(n)}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
}

TEST_F(DrawTest, DeletingABufferUnbindsIt) {
  const Mesh mesh = Cube();
  const VPuint vertices = NewBuffer(VP_ARRAY_BUFFER, mesh.xyz.data(),
                                    mesh.xyz.size() * sizeof(float), VP_STATIC_DRAW);
  const VPuint elements = NewBuffer(VP_ELEMENT_ARRAY_BUFFER, mesh.indices.data(),
                                    mesh.indices.size() * 4, VP_STATIC_DRAW);
  EXPECT_EQ(vpIsBuffer(vertices), VP_TRUE);
  EXPECT_EQ(GetInteger(VP_ARRAY_BUFFER_BINDING), VPint(vertices));
  EXPECT_EQ(GetInteger(VP_ELEMENT_ARRAY_BUFFER_BINDING), VPint(elements));
  const VPuint both[2] = {vertices, elements};
  vpDeleteBuffers(2, both);
  EXPECT_EQ(vpIsBuffer(vertices), VP_FALSE);
  EXPECT_EQ(vpIsBuffer(elements), VP_FALSE);
  EXPECT_EQ(GetInteger(VP_ARRAY_BUFFER_BINDING), 0);
  EXPECT_EQ(GetInteger(VP_ELEMENT_ARRAY_BUFFER_BINDING), 0);
  // A generated name is not a buffer until it is bound (GL 2.1 §2.9).
  VPuint fresh = 0;
  vpGenBuffers(1, &fresh);
  EXPECT_NE(fresh, 0u);
  EXPECT_NE(fresh, vertices);
  EXPECT_EQ(vpIsBuffer(fresh), VP_FALSE);
  vpBindBuffer(VP_ARRAY_BUFFER, fresh);
  EXPECT_EQ(vpIsBuffer(fresh), VP_TRUE);
}

// GL 2.1 §2.9: deleting a buffer resets the vertex array's binding to it, so a
// new buffer made under the same name is not drawn from.
TEST_F(DrawTest, DeletedVertexBufferIsNotAliasedByItsName) {
  const Mesh cube = Cube();
  const VPuint id = NewBuffer(VP_ARRAY_BUFFER, cube.xyz.data(), cube.xyz.size() * 4,
                              VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  vpDeleteBuffers(1, &id);
  const std::vector<float> other(cube.xyz.size(), 0.25f);
  vpBindBuffer(VP_ARRAY_BUFFER, id);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(other.size() * 4), other.data(), VP_STATIC_DRAW);
  vpDrawArrays(VP_TRIANGLES, 0, 8);
  EXPECT_EQ(vpGetError(), VP_INVALID_OPERATION) << "the array lost its buffer";
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);  // re-pointed at the new buffer: fine
  vpDrawArrays(VP_TRIANGLES, 0, 8);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  vpSwapBuffers();
  CheckOutput(ReadAllOutput(), {{&other, 0, 8}}, ref_, {Tolerance::kEuclideanPx, 1.0});
}

// ------------------------------------------------------------ strides --

// Interleaved: {float pad[2]; float xyz[3]; float tail;}, 24 bytes.
std::vector<float> Interleave(const std::vector<float>& xyz) {
  std::vector<float> out;
  for (size_t i = 0; i < xyz.size(); i += 3) {
    out.insert(out.end(), {-99.0f, 1e30f, xyz[i], xyz[i + 1], xyz[i + 2], 12345.0f});
  }
  return out;
}

class StrideTest : public DrawTest, public testing::WithParamInterface<bool> {};

TEST_P(StrideTest, InterleavedEqualsPacked) {
  const bool from_buffer = GetParam();
  const Mesh mesh = DefaultCloud();
  const std::vector<float> interleaved = Interleave(mesh.xyz);
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT,
                 mesh.indices.data());
  vpSwapBuffers();
  const std::vector<VPoutputvertex> packed = ReadAllOutput();

  if (from_buffer) {
    NewBuffer(VP_ARRAY_BUFFER, interleaved.data(), interleaved.size() * sizeof(float),
              VP_DYNAMIC_DRAW);
    vpVertexPointer(3, VP_FLOAT, 24, reinterpret_cast<const void*>(uintptr_t{8}));
  } else {
    vpVertexPointer(3, VP_FLOAT, 24, interleaved.data() + 2);
  }
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT,
                 mesh.indices.data());
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  vpSwapBuffers();
  const std::vector<VPoutputvertex> strided = ReadAllOutput();
  ExpectSameOutput(packed, strided);
  const uint32_t n = uint32_t(mesh.vertex_count());
  CheckOutput(strided, {{&mesh.xyz, 0, n}, {&mesh.xyz, 0, n}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
}

std::string SourceName(const testing::TestParamInfo<bool>& param_info) {
  return param_info.param ? "Buffer" : "Client";
}
INSTANTIATE_TEST_SUITE_P(Sources, StrideTest, testing::Bool(), SourceName);

// ----------------------------------------------------- frames, stats --

TEST_F(DrawTest, FrameCounterAndPerFrameStats) {
  const Mesh mesh = DefaultCloud();
  const Mesh cube = Cube();
  EXPECT_EQ(FrameStats().frame, 0u) << "before the first frame";
  EXPECT_EQ(vpGetOutputVertexCount(), 0u);

  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, 30);
  vpDrawArrays(VP_TRIANGLES, 30, 60);
  vpSwapBuffers();
  VPframestats s = FrameStats();
  EXPECT_EQ(s.frame, 1u);
  EXPECT_EQ(s.draws, 2u);
  EXPECT_EQ(s.vertices, 90u);
  ExpectConsistentStats(s);
  CheckOutput(ReadAllOutput(), {{&mesh.xyz, 0, 30}, {&mesh.xyz, 30, 60}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});

  vpSwapBuffers();  // an empty frame
  s = FrameStats();
  EXPECT_EQ(s.frame, 2u);
  EXPECT_EQ(s.draws, 0u);
  EXPECT_EQ(s.vertices, 0u);
  EXPECT_EQ(vpGetOutputVertexCount(), 0u);

  ClientArray(cube.xyz);
  vpDrawElements(VP_TRIANGLES, 36, VP_UNSIGNED_INT, cube.indices.data());
  vpFinish();  // a frame boundary too
  s = FrameStats();
  EXPECT_EQ(s.frame, 3u);
  EXPECT_EQ(s.draws, 1u);
  EXPECT_EQ(s.vertices, 8u);
  CheckOutput(ReadAllOutput(), {{&cube.xyz, 0, 8}}, ref_, {Tolerance::kEuclideanPx, 1.0});
}

TEST_F(DrawTest, StatRowsAreComplete) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  const VPuint count = vpGetStatCount();
  ASSERT_GT(count, 0u);
  std::set<std::pair<std::string, std::string>> names;
  bool saw_total = false;
  for (VPuint i = 0; i < count; ++i) {
    VPstatinfo info{};
    vpGetStat(i, &info);
    ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
    ASSERT_NE(info.group, nullptr);
    ASSERT_NE(info.name, nullptr);
    ASSERT_NE(info.unit, nullptr);
    ASSERT_NE(info.description, nullptr);
    EXPECT_STRNE(info.group, "") << "row " << i;
    EXPECT_STRNE(info.name, "") << "row " << i;
    EXPECT_STRNE(info.unit, "") << info.group << "/" << info.name;
    EXPECT_STRNE(info.description, "") << info.group << "/" << info.name;
    EXPECT_TRUE(std::isfinite(info.value)) << info.group << "/" << info.name;
    EXPECT_EQ(std::string(info.name).find('.'), std::string::npos)
        << "no hierarchy in names (STYLE.md): " << info.name;
    EXPECT_TRUE(names.insert({info.group, info.name}).second)
        << "duplicate " << info.group << "/" << info.name;
    if (std::string(info.group) == "bus" && std::string(info.name) == "total_bytes") {
      saw_total = true;
      EXPECT_EQ(info.value, double(s.bus_bytes));
    }
  }
  EXPECT_TRUE(saw_total);
  VPstatinfo untouched{};
  vpGetStat(count, &untouched);
  EXPECT_EQ(vpGetError(), VP_INVALID_VALUE);
  EXPECT_EQ(untouched.name, nullptr);
}

TEST_F(DrawTest, ReadOutputVerticesSlicesAndRange) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, 100);
  vpDrawArrays(VP_TRIANGLES, 200, 50);
  vpSwapBuffers();
  const VPuint n = vpGetOutputVertexCount();
  ASSERT_EQ(n, 150u);
  const std::vector<VPoutputvertex> all = ReadAllOutput();
  // Slices across the draw boundary give the same fields as the full read.
  for (VPuint first : {0u, 1u, 99u, 100u, 149u}) {
    const VPuint count = std::min<VPuint>(7, n - first);
    std::vector<VPoutputvertex> slice(count);
    vpReadOutputVertices(first, count, slice.data());
    ExpectSameOutput(std::vector<VPoutputvertex>(all.begin() + first,
                                                 all.begin() + first + count),
                     slice);
  }
  vpReadOutputVertices(n, 0, nullptr);  // empty, at the end: valid
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  VPoutputvertex sentinel[2];
  std::memset(sentinel, 0x5A, sizeof sentinel);
  VPoutputvertex copy[2];
  std::memcpy(copy, sentinel, sizeof copy);
  vpReadOutputVertices(n - 1, 2, sentinel);
  EXPECT_EQ(vpGetError(), VP_INVALID_VALUE);
  EXPECT_EQ(std::memcmp(copy, sentinel, sizeof copy), 0) << "a failed read writes nothing";
  vpReadOutputVertices(n, 1, sentinel);
  EXPECT_EQ(vpGetError(), VP_INVALID_VALUE);
  CheckOutput(all, {{&mesh.xyz, 0, 100}, {&mesh.xyz, 200, 50}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
}

// A failed draw between two good ones is not in the frame: not in the stats,
// not in the output, and the draw indices of the output count only the draws
// that were made.
TEST_F(DrawTest, FailedDrawIsNotInTheFrame) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, 12);
  vpDrawArrays(VP_TRIANGLES, 0, -3);
  EXPECT_EQ(vpGetError(), VP_INVALID_VALUE);
  std::vector<float> bad(9, 0.5f);
  bad[4] = std::numeric_limits<float>::infinity();
  vpVertexPointer(3, VP_FLOAT, 0, bad.data());
  vpDrawArrays(VP_TRIANGLES, 0, 3);
  EXPECT_EQ(vpGetError(), VP_INVALID_VALUE);
  vpVertexPointer(3, VP_FLOAT, 0, mesh.xyz.data());
  vpDrawArrays(VP_TRIANGLES, 20, 9);
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.draws, 2u);
  EXPECT_EQ(s.vertices, 21u);
  CheckOutput(ReadAllOutput(), {{&mesh.xyz, 0, 12}, {&mesh.xyz, 20, 9}}, ref_,
              {Tolerance::kEuclideanPx, 1.0});
}

// Vertices behind the eye and beside the frustum are flagged, zeroed and
// counted.
TEST_F(DrawTest, ClippedVerticesAreFlaggedAndCounted) {
  std::vector<float> xyz = DefaultCloud().xyz;
  xyz.resize(3 * 60);
  const float outside[][3] = {{0, 0, 6}, {0, 0, 5.5f}, {-9, 0, 0}, {0, 8, 0},
                              {0, 0, -60}, {4, 4, 4}};
  for (const auto& p : outside) xyz.insert(xyz.end(), p, p + 3);
  ClientArray(xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(xyz.size() / 3));
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  std::vector<WindowVertex> expected;
  ref_.Transform(xyz.data(), xyz.size() / 3, &expected);
  size_t outside_count = 0;
  for (const WindowVertex& v : expected) outside_count += v.inside ? 0 : 1;
  EXPECT_GE(outside_count, 6u);
  const CheckSummary summary =
      CheckOutput(ReadAllOutput(), {{&xyz, 0, uint32_t(xyz.size() / 3)}}, ref_,
                  {Tolerance::kEuclideanPx, 1.0});
  EXPECT_EQ(summary.clipped, outside_count);
  EXPECT_EQ(s.clipped_vertices, outside_count);
}

// ---------------------------------------------------------- precision --

TEST_F(DrawTest, SubPixelToleranceIsMet) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  const VPframestats one_px = FrameStats();

  vpPrecisionf(VP_SCREEN_TOLERANCE, 0.25f);
  double tolerance = 0;
  vpGetDoublev(VP_SCREEN_TOLERANCE, &tolerance);
  EXPECT_EQ(tolerance, 0.25);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  const VPframestats quarter_px = FrameStats();
  EXPECT_GT(quarter_px.vertex_bits_max, one_px.vertex_bits_max);
  EXPECT_GT(quarter_px.bus_position_bytes, one_px.bus_position_bytes);
  const CheckSummary summary =
      CheckOutput(ReadAllOutput(), {{&mesh.xyz, 0, uint32_t(mesh.vertex_count())}},
                  ref_, {Tolerance::kEuclideanPx, 0.25});
  EXPECT_EQ(summary.compared, mesh.vertex_count());
}

TEST_F(DrawTest, Float32ModeMatchesReferenceWithinFloatRounding) {
  const Mesh mesh = DefaultCloud();
  vpHint(VP_PRECISION_MODE, VP_FLOAT32);
  EXPECT_EQ(GetInteger(VP_PRECISION_MODE), VPint(VP_FLOAT32));
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT,
                 mesh.indices.data());
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.bus_bytes, s.float32_bus_bytes);
  EXPECT_EQ(s.bus_bytes_ratio, 1.0);
  EXPECT_EQ(s.vertex_bits_min, 32u);
  EXPECT_EQ(s.vertex_bits_max, 32u);
  ExpectConsistentStats(s);
  const std::vector<VPoutputvertex> out = ReadAllOutput();
  for (const VPoutputvertex& o : out) EXPECT_EQ(o.bits, 0u);
  const uint32_t n = uint32_t(mesh.vertex_count());
  const CheckSummary summary = CheckOutput(out, {{&mesh.xyz, 0, n}, {&mesh.xyz, 0, n}},
                                           ref_, {Tolerance::kFloat32Bound, 0});
  EXPECT_EQ(summary.compared, 2 * mesh.vertex_count());
  EXPECT_LT(summary.max_error_px, 1e-2) << "float32 is far inside a pixel here";

  vpHint(VP_PRECISION_MODE, VP_UNIFORM_FIXED);  // and back
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  EXPECT_LT(FrameStats().bus_bytes, FrameStats().float32_bus_bytes);
}

class VertexBitsTest : public DrawTest, public testing::WithParamInterface<int> {};

TEST_P(VertexBitsTest, ClientBitsAreSentAndReported) {
  const int bits = GetParam();
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  const VPframestats planned = FrameStats();
  const CheckSummary planned_summary =
      CheckOutput(ReadAllOutput(), {{&mesh.xyz, 0, uint32_t(mesh.vertex_count())}},
                  ref_, {Tolerance::kEuclideanPx, 1.0});

  vpPrecisioni(VP_VERTEX_BITS, bits);
  EXPECT_EQ(GetInteger(VP_VERTEX_BITS), bits);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.vertex_bits_min, VPuint(bits));
  EXPECT_EQ(s.vertex_bits_max, VPuint(bits));
  const std::vector<VPoutputvertex> out = ReadAllOutput();
  for (const VPoutputvertex& o : out) EXPECT_EQ(o.bits, VPuint(bits));
  // The contract holds for the planned bits; more bits only do better.
  const bool at_least_planned = VPuint(bits) >= planned.vertex_bits_max;
  const CheckSummary summary = CheckOutput(
      out, {{&mesh.xyz, 0, uint32_t(mesh.vertex_count())}}, ref_,
      at_least_planned ? Tolerance{Tolerance::kEuclideanPx, 1.0} : Tolerance{Tolerance::kNone});
  if (bits < 8) {
    EXPECT_GT(summary.max_error_px, planned_summary.max_error_px)
        << "too few bits must show";
  }
  if (VPuint(bits) < planned.vertex_bits_max) {
    EXPECT_LT(s.bus_position_bytes, planned.bus_position_bytes);
  } else if (VPuint(bits) > planned.vertex_bits_max) {
    EXPECT_GT(s.bus_position_bytes, planned.bus_position_bytes);
  }

  vpPrecisioni(VP_VERTEX_BITS, 0);  // back to planned
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.vertex_count()));
  vpSwapBuffers();
  EXPECT_EQ(FrameStats().vertex_bits_max, planned.vertex_bits_max);
}

std::string BitsName(const testing::TestParamInfo<int>& param_info) {
  return std::to_string(param_info.param) + "Bits";
}
INSTANTIATE_TEST_SUITE_P(Bits, VertexBitsTest, testing::Values(4, 8, 12, 20, 32),
                         BitsName);

TEST_F(DrawTest, BitsPerDrawWithinAFrame) {
  const Mesh mesh = DefaultCloud();
  ClientArray(mesh.xyz);
  vpPrecisioni(VP_VERTEX_BITS, 20);
  vpDrawArrays(VP_TRIANGLES, 0, 30);
  vpPrecisioni(VP_VERTEX_BITS, 8);
  vpDrawArrays(VP_TRIANGLES, 30, 30);
  vpHint(VP_PRECISION_MODE, VP_FLOAT32);
  vpDrawArrays(VP_TRIANGLES, 60, 30);
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.vertex_bits_min, 8u);
  EXPECT_EQ(s.vertex_bits_max, 32u);
  const std::vector<VPoutputvertex> out = ReadAllOutput();
  ASSERT_EQ(out.size(), 90u);
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].bits, i < 30 ? 20u : i < 60 ? 8u : 0u) << i;
    EXPECT_EQ(out[i].draw, VPuint(i / 30));
  }
}

// ----------------------------------------------- contexts, determinism --

struct FrameResult {
  VPframestats stats;
  std::vector<VPstatinfo> rows;
  std::vector<VPoutputvertex> output;
};

// A frame that uses every path: client arrays, static and dynamic buffers,
// all index types, float32 and planned bits, a sub-pixel tolerance.
FrameResult RunMixedFrame(const Mesh& mesh, const Mesh& cube) {
  ReferencePipeline unused;
  SetUpScene(&unused);
  vpPrecisionf(VP_SCREEN_TOLERANCE, 1.0f);
  vpHint(VP_PRECISION_MODE, VP_UNIFORM_FIXED);
  vpBindBuffer(VP_ARRAY_BUFFER, 0);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, 0);
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 5, 120);
  std::vector<uint16_t> shorts(mesh.indices.begin(), mesh.indices.end());
  vpDrawElements(VP_TRIANGLES, VPsizei(shorts.size()), VP_UNSIGNED_SHORT, shorts.data());
  NewBuffer(VP_ARRAY_BUFFER, cube.xyz.data(), cube.xyz.size() * 4, VP_STATIC_DRAW);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  NewBuffer(VP_ELEMENT_ARRAY_BUFFER, cube.indices.data(), cube.indices.size() * 4,
            VP_DYNAMIC_DRAW);
  vpPushMatrix();
  vpRotated(40, 0, 1, 0);
  vpDrawElements(VP_TRIANGLES, 36, VP_UNSIGNED_INT, nullptr);
  vpPopMatrix();
  vpPrecisionf(VP_SCREEN_TOLERANCE, 0.5f);
  vpHint(VP_PRECISION_MODE, VP_FLOAT32);
  vpDrawArrays(VP_TRIANGLES, 0, 8);
  vpHint(VP_PRECISION_MODE, VP_UNIFORM_FIXED);
  vpDrawArrays(VP_TRIANGLES, 2, 6);
  vpSwapBuffers();
  FrameResult r;
  vpGetFrameStats(&r.stats);
  r.rows.resize(vpGetStatCount());
  for (VPuint i = 0; i < r.rows.size(); ++i) vpGetStat(i, &r.rows[i]);
  r.output = ReadAllOutput();
  EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  return r;
}

TEST(DeterminismTest, SameCallsInTwoContextsGiveIdenticalFrames) {
  const Mesh mesh = DefaultCloud();
  const Mesh cube = Cube();
  ContextPtr a = MakeCurrentContext();
  const FrameResult first = RunMixedFrame(mesh, cube);
  ContextPtr b = MakeCurrentContext();
  const FrameResult second = RunMixedFrame(mesh, cube);
  EXPECT_EQ(first.stats.draws, 5u);
  ExpectSameStats(first.stats, second.stats);
  ExpectSameOutput(first.output, second.output);
  ASSERT_EQ(first.rows.size(), second.rows.size());
  for (size_t i = 0; i < first.rows.size(); ++i) {
    EXPECT_STREQ(first.rows[i].group, second.rows[i].group);
    EXPECT_STREQ(first.rows[i].name, second.rows[i].name);
    EXPECT_TRUE(SameBits(first.rows[i].value, second.rows[i].value))
        << first.rows[i].group << "/" << first.rows[i].name;
  }
  // And context a again: the same output and the same vertex data. (The
  // command bytes may shrink: state the chip still holds is not re-sent.)
  vpMakeCurrent(a.get());
  const FrameResult again = RunMixedFrame(mesh, cube);
  EXPECT_EQ(again.stats.frame, 2u);
  EXPECT_EQ(again.stats.draws, first.stats.draws);
  EXPECT_EQ(again.stats.vertices, first.stats.vertices);
  EXPECT_EQ(again.stats.bus_position_bytes, first.stats.bus_position_bytes);
  EXPECT_EQ(again.stats.bus_index_bytes, first.stats.bus_index_bytes);
  ExpectSameOutput(first.output, again.output);
}

TEST(TwoContextsTest, KeepSeparateState) {
  const Mesh mesh = DefaultCloud();
  const Mesh cube = Cube();
  ContextPtr a = MakeCurrentContext();
  ReferencePipeline ref_a;
  SetUpScene(&ref_a);
  vpPrecisionf(VP_SCREEN_TOLERANCE, 0.5f);
  const VPuint buffer_a =
      NewBuffer(VP_ARRAY_BUFFER, cube.xyz.data(), cube.xyz.size() * 4, VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  const StateSnapshot state_a = Snapshot();

  ContextPtr b = MakeCurrentContext();
  EXPECT_EQ(vpIsBuffer(buffer_a), VP_FALSE) << "buffer names are per context";
  EXPECT_EQ(GetInteger(VP_ARRAY_BUFFER_BINDING), 0);
  vpMatrixMode(VP_PROJECTION);
  vpOrtho(-4, 4, -3, 3, 1, 20);
  vpMatrixMode(VP_MODELVIEW);
  vpTranslated(0, 0, -5);
  vpViewport(0, 0, 200, 150);
  vpHint(VP_PRECISION_MODE, VP_FLOAT32);
  vpPrecisioni(VP_VERTEX_BITS, 10);
  ReferencePipeline ref_b;
  ref_b.MatrixMode(analysis::MatrixStack::kProjection);
  ref_b.Ortho(-4, 4, -3, 3, 1, 20);
  ref_b.MatrixMode(analysis::MatrixStack::kModelview);
  ref_b.Translate(0, 0, -5);
  ref_b.Viewport(0, 0, 200, 150);
  const StateSnapshot state_b = Snapshot();
  EXPECT_FALSE(state_a == state_b);

  vpMakeCurrent(a.get());
  EXPECT_EQ(Snapshot(), state_a);
  vpDrawArrays(VP_TRIANGLES, 0, 8);  // from a's buffer
  vpMakeCurrent(b.get());
  EXPECT_EQ(Snapshot(), state_b);
  vpDrawArrays(VP_TRIANGLES, 0, 3);
  EXPECT_EQ(vpGetError(), VP_INVALID_OPERATION) << "b's vertex array is disabled";
  ClientArray(mesh.xyz);
  vpDrawArrays(VP_TRIANGLES, 0, 30);
  vpDrawArrays(VP_TRIANGLES, 30, 30);
  vpSwapBuffers();
  EXPECT_EQ(FrameStats().draws, 2u);
  CheckOutput(ReadAllOutput(), {{&mesh.xyz, 0, 30}, {&mesh.xyz, 30, 30}}, ref_b,
              {Tolerance::kFloat32Bound, 0});

  vpMakeCurrent(a.get());
  EXPECT_EQ(FrameStats().frame, 0u) << "a's frame is still open";
  vpSwapBuffers();
  const VPframestats s = FrameStats();
  EXPECT_EQ(s.frame, 1u);
  EXPECT_EQ(s.draws, 1u);
  CheckOutput(ReadAllOutput(), {{&cube.xyz, 0, 8}}, ref_a, {Tolerance::kEuclideanPx, 0.5});
  EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
}

}  // namespace
}  // namespace vpsim::api_test
