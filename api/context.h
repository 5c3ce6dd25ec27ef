// The state machine behind vp.h: one Context per vpCreateContext. The C entry
// points (vp.cpp) validate every argument first and only then change state,
// so a failing call changes nothing (GL's rule).
#ifndef VPSIM_API_CONTEXT_H_
#define VPSIM_API_CONTEXT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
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
  // A culled draw (node_culling.h) sends a subset: output i is source vertex
  // first_vertex + culled_order[i]. Empty: not culled.
  std::vector<uint32_t> culled_order;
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
  // Vertices behind a client-memory vertex pointer: unknown (SIZE_MAX) for a
  // client; trace replay sets it to its recorded copy (SetClientVertexLimit).
  size_t client_vertex_limit = SIZE_MAX;
  // Face culling (GL): VP_CULL_FACE, vpCullFace, vpFrontFace; and the vpsim
  // switch VP_NODE_CULLING (VP_NODE_CULL_* bits) that lets the driver skip
  // octree nodes. Back-face nodes are skipped only with VP_CULL_FACE enabled.
  bool cull_face_enabled = false;
  VPenum cull_face_mode = VP_BACK;
  VPenum front_face = VP_CCW;
  VPint node_culling = 0;
  // What the driver is asked to skip for a draw.
  NodeCullingPolicy culling_policy() const;
  // Keep the driver's per-vertex plan of every draw (SetVertexPlanRecording).
  bool record_vertex_plans = false;

  // Draw a validated call; an error from the driver becomes VP_INVALID_VALUE.
  // source_offset: the array index of call.positions[0] (vpDrawArrays' first).
  void Draw(const DrawCall& call, uint32_t source_offset, const char* what);
  void EndFrame();

  const Driver& driver() const { return driver_; }
  // vpHint(VP_FIDELITY_HINT / VP_OUTPUT_HINT): the chip's options, from the
  // frame the next EndFrame ends.
  void SetFidelity(Fidelity fidelity) { driver_.mutable_chip().set_fidelity(fidelity); }
  void SetTimingOnly(bool timing_only) { driver_.mutable_chip().set_timing_only(timing_only); }
  // The fitted fidelity level in the chip's place (Driver::set_frame_predictor):
  // before the first frame. Not in vp.h: it needs a fitted model (fit/).
  void SetFramePredictor(Driver::FramePredictor predictor) {
    driver_.set_frame_predictor(std::move(predictor));
  }
  const std::vector<FrameDraw>& last_frame_draws() const { return last_draws_; }
  // One per successful draw of the last frame (also those that sent
  // nothing), in call order; empty unless record_vertex_plans was on.
  const std::vector<DrawVertexPlan>& last_frame_vertex_plans() const {
    return last_plans_;
  }
  VPframestats last_frame_stats() const;

 private:
  Driver driver_;
  VPenum error_ = VP_NO_ERROR;
  std::string error_message_;
  std::vector<FrameDraw> draws_;
  std::vector<FrameDraw> last_draws_;
  std::vector<DrawVertexPlan> plans_, last_plans_;
  uint32_t frame_outputs_ = 0;
};

// For trace replay only (workloads/trace_replay.cpp): the current context's
// client-memory vertex pointer holds at most `vertices` vertices, so a draw
// whose indices reach further (from an element buffer replay cannot see) is
// VP_INVALID_OPERATION instead of a read past replay's copy. SIZE_MAX, the
// default, means unknown, as for any client. No current context: no effect.
void SetClientVertexLimit(size_t vertices);

// vpsim's C++ extension for tools (viz/, `vpsim run --vtp-frame`), not part
// of vp.h: the driver's per-vertex decisions (driver/vertex_plan.h) of the
// last completed frame. A C entry point would need its own trace call and
// replay and would freeze the record into the public ABI; these read only
// analysis data, record nothing in traces and cost nothing while off.
// SetVertexPlanRecording(true) makes the current context keep, from its next
// draw on, one DrawVertexPlan per successful draw (plan.first is the array
// index of its first vertex, vpDrawArrays' first included); the frame's
// plans become readable at vpSwapBuffers / vpFinish, as output vertices do.
// LastFrameVertexPlans: null when no context is current; valid until the
// next frame ends or the context is destroyed. Note: VPoutputvertex.draw
// counts only draws that sent vertices; these count every successful draw.
void SetVertexPlanRecording(bool on);
const std::vector<DrawVertexPlan>* LastFrameVertexPlans();

}  // namespace vpsim

#endif  // VPSIM_API_CONTEXT_H_
