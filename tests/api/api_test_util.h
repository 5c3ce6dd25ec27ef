// Helpers shared by the driver API tests: owned contexts, a snapshot of every
// piece of state vp.h lets a client query, and reading a frame's output.
#ifndef VPSIM_TESTS_API_API_TEST_UTIL_H_
#define VPSIM_TESTS_API_API_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>
#include <ostream>
#include <vector>

#include "vpsim/vp.h"

namespace vpsim::api_test {

struct ContextDeleter {
  void operator()(VPcontext* c) const { vpDestroyContext(c); }
};
using ContextPtr = std::unique_ptr<VPcontext, ContextDeleter>;

// A new context, made current.
inline ContextPtr MakeCurrentContext() {
  ContextPtr c(vpCreateContext());
  vpMakeCurrent(c.get());
  return c;
}

// Names vpIsBuffer is asked about: more than any test generates.
inline constexpr VPuint kProbedBufferNames = 8;

// Everything vpGetDoublev / vpGetIntegerv / vpIsBuffer report. Doubles are
// compared bit for bit: a failed call must not even round a value.
struct StateSnapshot {
  std::array<double, 16> modelview{};
  std::array<double, 16> projection{};
  std::array<double, 2> depth_range{};
  double screen_tolerance = 0;
  std::array<double, 4> viewport_d{};
  std::array<VPint, 4> viewport{};
  VPint matrix_mode = 0;
  VPint modelview_depth = 0, projection_depth = 0;
  VPint max_modelview_depth = 0, max_projection_depth = 0;
  std::array<VPint, 2> max_viewport_dims{};
  VPint array_buffer = 0, element_buffer = 0;
  VPint precision_mode = 0;
  VPint vertex_bits = 0;
  VPint fidelity = 0, output = 0;  // VP_FIDELITY_HINT, VP_OUTPUT_HINT
  VPint node_culling = 0, cull_face_mode = 0, front_face = 0;
  std::array<VPboolean, kProbedBufferNames + 1> is_buffer{};  // [0] is name 0

  bool operator==(const StateSnapshot& o) const {
    return std::memcmp(modelview.data(), o.modelview.data(), sizeof modelview) == 0 &&
           std::memcmp(projection.data(), o.projection.data(), sizeof projection) == 0 &&
           std::memcmp(depth_range.data(), o.depth_range.data(), sizeof depth_range) == 0 &&
           std::memcmp(&screen_tolerance, &o.screen_tolerance, sizeof(double)) == 0 &&
           std::memcmp(viewport_d.data(), o.viewport_d.data(), sizeof viewport_d) == 0 &&
           viewport == o.viewport && matrix_mode == o.matrix_mode &&
           modelview_depth == o.modelview_depth &&
           projection_depth == o.projection_depth &&
           max_modelview_depth == o.max_modelview_depth &&
           max_projection_depth == o.max_projection_depth &&
           max_viewport_dims == o.max_viewport_dims &&
           array_buffer == o.array_buffer && element_buffer == o.element_buffer &&
           precision_mode == o.precision_mode && vertex_bits == o.vertex_bits &&
           fidelity == o.fidelity && output == o.output &&
           node_culling == o.node_culling && cull_face_mode == o.cull_face_mode &&
           front_face == o.front_face && is_buffer == o.is_buffer;
  }
};

inline std::ostream& operator<<(std::ostream& os, const StateSnapshot& s) {
  auto list = [&os](const char* name, const auto& values) {
    os << name << " {";
    for (const auto& v : values) os << ' ' << +v;
    os << " } ";
  };
  list("modelview", s.modelview);
  list("projection", s.projection);
  list("depth_range", s.depth_range);
  os << "tolerance " << s.screen_tolerance << ' ';
  list("viewport", s.viewport);
  list("viewport_d", s.viewport_d);
  os << "mode 0x" << std::hex << s.matrix_mode << std::dec << " depths "
     << s.modelview_depth << '/' << s.projection_depth << " max "
     << s.max_modelview_depth << '/' << s.max_projection_depth << ' ';
  list("max_viewport", s.max_viewport_dims);
  os << "bindings " << s.array_buffer << '/' << s.element_buffer
     << " precision 0x" << std::hex << s.precision_mode << std::dec
     << " vertex_bits " << s.vertex_bits << " fidelity 0x" << std::hex << s.fidelity
     << " output 0x" << s.output << std::dec << " node_culling " << s.node_culling
     << " cull_face 0x" << std::hex << s.cull_face_mode << " front 0x" << s.front_face
     << std::dec << ' ';
  list("is_buffer", s.is_buffer);
  return os;
}

// Reads the state of the current context. The queries are valid calls, so a
// pending error is neither replaced nor cleared.
inline StateSnapshot Snapshot() {
  StateSnapshot s;
  vpGetDoublev(VP_MODELVIEW_MATRIX, s.modelview.data());
  vpGetDoublev(VP_PROJECTION_MATRIX, s.projection.data());
  vpGetDoublev(VP_DEPTH_RANGE, s.depth_range.data());
  vpGetDoublev(VP_SCREEN_TOLERANCE, &s.screen_tolerance);
  vpGetDoublev(VP_VIEWPORT, s.viewport_d.data());
  vpGetIntegerv(VP_VIEWPORT, s.viewport.data());
  vpGetIntegerv(VP_MATRIX_MODE, &s.matrix_mode);
  vpGetIntegerv(VP_MODELVIEW_STACK_DEPTH, &s.modelview_depth);
  vpGetIntegerv(VP_PROJECTION_STACK_DEPTH, &s.projection_depth);
  vpGetIntegerv(VP_MAX_MODELVIEW_STACK_DEPTH, &s.max_modelview_depth);
  vpGetIntegerv(VP_MAX_PROJECTION_STACK_DEPTH, &s.max_projection_depth);
  vpGetIntegerv(VP_MAX_VIEWPORT_DIMS, s.max_viewport_dims.data());
  vpGetIntegerv(VP_ARRAY_BUFFER_BINDING, &s.array_buffer);
  vpGetIntegerv(VP_ELEMENT_ARRAY_BUFFER_BINDING, &s.element_buffer);
  vpGetIntegerv(VP_PRECISION_MODE, &s.precision_mode);
  vpGetIntegerv(VP_NODE_CULLING, &s.node_culling);
  vpGetIntegerv(VP_CULL_FACE_MODE, &s.cull_face_mode);
  vpGetIntegerv(VP_FRONT_FACE, &s.front_face);
  vpGetIntegerv(VP_VERTEX_BITS, &s.vertex_bits);
  vpGetIntegerv(VP_FIDELITY_HINT, &s.fidelity);
  vpGetIntegerv(VP_OUTPUT_HINT, &s.output);
  for (VPuint name = 0; name <= kProbedBufferNames; ++name) {
    s.is_buffer[name] = vpIsBuffer(name);
  }
  return s;
}

inline std::vector<VPoutputvertex> ReadAllOutput() {
  std::vector<VPoutputvertex> out(vpGetOutputVertexCount());
  vpReadOutputVertices(0, VPuint(out.size()), out.data());
  return out;
}

inline std::array<double, 16> GetMatrix(VPenum pname) {
  std::array<double, 16> m{};
  vpGetDoublev(pname, m.data());
  return m;
}

inline VPint GetInteger(VPenum pname) {
  VPint v = -1;
  vpGetIntegerv(pname, &v);
  return v;
}

// Field by field, doubles bit for bit (NaN-safe, and -0 differs from +0).
inline bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

inline void ExpectSameOutput(const std::vector<VPoutputvertex>& a,
                             const std::vector<VPoutputvertex>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(SameBits(a[i].x, b[i].x) && SameBits(a[i].y, b[i].y) &&
                SameBits(a[i].z, b[i].z) && SameBits(a[i].w, b[i].w) &&
                a[i].clipped == b[i].clipped && a[i].bits == b[i].bits &&
                a[i].draw == b[i].draw && a[i].vertex == b[i].vertex)
        << "output vertex " << i;
  }
}

inline void ExpectSameStats(const VPframestats& a, const VPframestats& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.draws, b.draws);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.clipped_vertices, b.clipped_vertices);
  EXPECT_EQ(a.bus_bytes, b.bus_bytes);
  EXPECT_EQ(a.bus_header_bytes, b.bus_header_bytes);
  EXPECT_EQ(a.bus_command_bytes, b.bus_command_bytes);
  EXPECT_EQ(a.bus_position_bytes, b.bus_position_bytes);
  EXPECT_EQ(a.bus_index_bytes, b.bus_index_bytes);
  EXPECT_EQ(a.bus_padding_bytes, b.bus_padding_bytes);
  EXPECT_EQ(a.float32_bus_bytes, b.float32_bus_bytes);
  EXPECT_TRUE(SameBits(a.bus_bytes_ratio, b.bus_bytes_ratio));
  EXPECT_TRUE(SameBits(a.lane_occupancy, b.lane_occupancy));
  EXPECT_TRUE(SameBits(a.bit_utilisation, b.bit_utilisation));
  EXPECT_TRUE(SameBits(a.bits_per_coordinate, b.bits_per_coordinate));
  EXPECT_TRUE(SameBits(a.equivalent_32bit_ops_per_coordinate,
                       b.equivalent_32bit_ops_per_coordinate));
  EXPECT_EQ(a.frame_cycles, b.frame_cycles);
  EXPECT_EQ(a.float32_frame_cycles, b.float32_frame_cycles);
  EXPECT_TRUE(SameBits(a.speedup, b.speedup));
  for (int i = 0; i < 7; ++i) EXPECT_EQ(a.stage_cycles[i], b.stage_cycles[i]) << i;
  EXPECT_EQ(a.vertex_bits_min, b.vertex_bits_min);
  EXPECT_EQ(a.vertex_bits_max, b.vertex_bits_max);
  EXPECT_EQ(a.paper_bits_max, b.paper_bits_max);
  EXPECT_EQ(a.guard_bits_max, b.guard_bits_max);
}

}  // namespace vpsim::api_test

#endif  // VPSIM_TESTS_API_API_TEST_UTIL_H_
