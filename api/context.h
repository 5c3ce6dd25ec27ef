// The state machine behind vp.h: one Context per vpCreateContext. The C entry
// points (vp.cpp) validate every argument first and only then change state,
// so a failing call changes nothing (GL's rule).
#ifndef VPSIM_API_CONTEXT_H_
#define VPSIM_API_CONTEXT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "api/matrix_stack.h"
#include "core/lighting_state.h"
#include "driver/bounding_cube.h"
#include "driver/driver.h"
#include "driver/octree.h"
#include "vpsim/vp.h"

namespace vpsim {

struct BufferObject {
  std::vector<uint8_t> data;
  VPenum usage = VP_STATIC_DRAW;
  // The bounding cube of the float xyz vertices at (offset, stride), computed
  // on the first draw that reads them and kept until the data changes:
  // static geometry is normalised once.
  struct CachedCube {
    size_t offset;
    size_t stride;
    BoundingCube cube;
    // Built on the first view-dependent draw of these vertices (§4.1).
    std::shared_ptr<const Octree> octree;
  };
  std::vector<CachedCube> cubes;
  // Set from Context::data_versions at every change of data: the driver
  // re-uploads resident indices of a static element buffer when it changes.
  uint64_t version = 0;
  // A static element buffer's contents as 32-bit indices, per index type,
  // built on the first draw, with the smallest and largest index of each
  // (first, count) range drawn so far: static draws do no per-index work.
  struct WidenedIndices {
    VPenum type = 0;
    uint64_t version = 0;
    ResidentIndexData resident;
    std::vector<uint32_t> values;
    struct Range {
      size_t first, count;
      uint32_t min, max;
    };
    std::vector<Range> ranges;
  };
  std::vector<WidenedIndices> widened;
};

struct VertexArrayState {
  bool enabled = false;
  VPint size = 3;
  VPenum type = VP_FLOAT;
  VPsizei stride = 0;          // bytes; 0 = tightly packed
  const void* pointer = nullptr;
  VPuint buffer = 0;           // ARRAY_BUFFER bound when the pointer was set
};

struct FrameDraw {
  uint32_t first_output = 0;
  uint32_t output_count = 0;
  uint32_t first_vertex = 0;  // source index of the draw's first output vertex
  // View-dependent draws send vertices in octree order: output i of the draw
  // is source vertex first_vertex + octree->order[i]. Null: in order.
  std::shared_ptr<const Octree> octree;
};

class Context {
 public:
  explicit Context(const ChipConfig& config);

  // GL's sticky error: the first one stays until read.
  void SetError(VPenum code, std::string message);
  VPenum TakeError();
  const std::string& error_message() const { return error_message_; }

  MatrixStack& current_stack() {
    return matrix_mode == VP_MODELVIEW ? modelview : projection;
  }

  // Everything below is the GL state the entry points read and write.
  VPenum matrix_mode = VP_MODELVIEW;
  MatrixStack modelview{VP_MAX_MODELVIEW_DEPTH};
  MatrixStack projection{VP_MAX_PROJECTION_DEPTH};
  Viewport viewport{0, 0, 1024, 1024, 0.0, 1.0};
  VertexArrayState vertex_array;
  VertexArrayState normal_array;  // size 3
  VertexArrayState color_array;   // size 3 or 4
  LightingState lighting;
  float current_normal[3] = {0, 0, 1};
  float current_color[4] = {1, 1, 1, 1};
  int colour_bits = 8;
  std::map<VPuint, std::unique_ptr<BufferObject>> buffers;
  VPuint next_buffer = 1;
  VPuint array_buffer = 0;
  VPuint element_buffer = 0;
  // Source of BufferObject::version: unique over the context's lifetime, so a
  // deleted and re-created buffer of the same name never looks unchanged.
  uint64_t data_versions = 0;
  PrecisionPolicy precision;

  // Draw a validated call; an error from the driver becomes VP_INVALID_VALUE.
  // source_offset: the array index of call.positions[0] (vpDrawArrays' first).
  void Draw(const DrawCall& call, uint32_t source_offset, const char* what);
  void EndFrame();

  const Driver& driver() const { return driver_; }
  const std::vector<FrameDraw>& last_frame_draws() const { return last_draws_; }
  VPframestats last_frame_stats() const;

 private:
  Driver driver_;
  VPenum error_ = VP_NO_ERROR;
  std::string error_message_;
  std::vector<FrameDraw> draws_;
  std::vector<FrameDraw> last_draws_;
  uint32_t frame_outputs_ = 0;
};

}  // namespace vpsim

#endif  // VPSIM_API_CONTEXT_H_
