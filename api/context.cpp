#include "api/context.h"

#include <cstring>
#include <iterator>

namespace vpsim {
namespace {

double StatOr0(const std::vector<StatValue>& rows, const char* group,
               const char* name) {
  for (const StatValue& row : rows) {
    if (row.group == group && row.name == name) return row.value;
  }
  return 0;
}

}  // namespace

Context::Context(const ChipConfig& config) : driver_(config) {}

void Context::SetError(VPenum code, std::string message) {
  if (error_ != VP_NO_ERROR) return;
  error_ = code;
  error_message_ = std::move(message);
}

VPenum Context::TakeError() {
  const VPenum e = error_;
  error_ = VP_NO_ERROR;
  error_message_.clear();
  return e;
}

void Context::Draw(const DrawCall& call, uint32_t source_offset,
                   const char* what) {
  DrawCall planned = call;
  std::shared_ptr<const Octree> octree;
  if (call.policy.mode == PrecisionMode::kViewDependent && call.static_cube != nullptr) {
    // The octree of a static buffer's vertices, built once (§4.1) over the
    // cube's vertices: find the cached cube this draw uses and build its
    // octree on first use. The driver plans per node only when the draw's
    // vertices start where the octree's do (call.positions for
    // vpDrawArrays, vertex 0 for vpDrawElements), so no other is built.
    for (auto& [id, buffer] : buffers) {
      if (!buffer) continue;
      for (BufferObject::CachedCube& cached : buffer->cubes) {
        if (&cached.cube != call.static_cube) continue;
        if (!cached.octree && cached.first == source_offset) {
          cached.octree = std::make_shared<const Octree>(BuildOctree(
              reinterpret_cast<const float*>(buffer->data.data() + cached.offset) +
                  cached.first * (cached.stride / 4),
              cached.stride / 4, cached.count, cached.cube));
        }
        octree = cached.octree;
      }
    }
    planned.octree = octree.get();
  }
  uint32_t first = 0, count = 0;
  const uint32_t* order = nullptr;
  if (Status s = driver_.Draw(planned, &first, &count, &order); !s.ok()) {
    SetError(VP_INVALID_VALUE, std::string(what) + ": " + s.message());
    return;
  }
  if (record_vertex_plans) {
    plans_.emplace_back();
    driver_.LastDrawVertexPlan(&plans_.back());
    plans_.back().first += source_offset;
  }
  if (count == 0) return;
  FrameDraw draw{frame_outputs_, count, source_offset + first,
                 order != nullptr ? octree : nullptr, {}};
  if (order != nullptr && (octree == nullptr || order != octree->order.data())) {
    // The driver's culled order lives until its next draw.
    draw.culled_order.assign(order, order + count);
    draw.octree = nullptr;
  }
  draws_.push_back(std::move(draw));
  frame_outputs_ += count;
}

NodeCullingPolicy Context::culling_policy() const {
  NodeCullingPolicy p;
  p.frustum = (node_culling & VP_NODE_CULL_FRUSTUM) != 0;
  p.back_face = cull_face_enabled && (node_culling & VP_NODE_CULL_BACK_FACE) != 0;
  p.face = cull_face_mode == VP_FRONT          ? CullFaceMode::kFront
           : cull_face_mode == VP_FRONT_AND_BACK ? CullFaceMode::kFrontAndBack
                                                 : CullFaceMode::kBack;
  p.front_is_ccw = front_face == VP_CCW;
  p.even_if_costlier = (node_culling & VP_NODE_CULL_EVEN_IF_COSTLIER) != 0;
  return p;
}

void Context::EndFrame() {
  if (Status s = driver_.EndFrame(); !s.ok()) {
    SetError(VP_INVALID_OPERATION, "vpSwapBuffers: " + s.message());
  }
  last_draws_ = std::move(draws_);
  draws_.clear();
  last_plans_ = std::move(plans_);
  plans_.clear();
  frame_outputs_ = 0;
}

VPframestats Context::last_frame_stats() const {
  const std::vector<StatValue>& rows = driver_.last_frame_stats();
  auto get = [&](const char* group, const char* name) {
    return StatOr0(rows, group, name);
  };
  auto count = [&](const char* group, const char* name) {
    return VPuint64(get(group, name));
  };
  VPframestats s;
  std::memset(&s, 0, sizeof s);
  s.frame = driver_.chip().frames_completed();
  s.draws = count("timing", "draws");
  s.vertices = count("transform", "vertices");
  s.clipped_vertices = count("clip", "clipped");
  s.bus_bytes = count("bus", "total_bytes");
  s.bus_header_bytes = count("bus", "header_bytes");
  s.bus_command_bytes = count("bus", "command_bytes");
  s.bus_position_bytes = count("bus", "position_bytes");
  s.bus_index_bytes = count("bus", "index_bytes");
  s.bus_padding_bytes = count("bus", "padding_bytes");
  s.bus_normal_bytes = count("bus", "normal_bytes");
  s.bus_colour_bytes = count("bus", "colour_bytes");
  s.bus_light_state_bytes = count("bus", "light_state_bytes");
  s.lit_vertices = count("lighting", "lit_vertices");
  s.lighting_issues = count("lighting", "issues") + count("lighting", "fallback_issues");
  s.float32_lighting_issues = count("lighting", "float32_issues");
  s.float32_bus_bytes = count("float32_baseline", "bus_bytes");
  s.bus_bytes_ratio = get("frame", "bus_bytes_ratio");
  s.lane_occupancy = get("transform", "lane_occupancy");
  s.bit_utilisation = get("transform", "bit_utilisation");
  s.bits_per_coordinate = get("transform", "bits_per_coordinate");
  s.equivalent_32bit_ops_per_coordinate =
      get("transform", "equivalent_32bit_ops_per_coordinate");
  s.frame_cycles = count("timing", "frame_cycles");
  s.float32_frame_cycles = count("float32_baseline", "frame_cycles");
  s.speedup = get("frame", "speedup");
  static_assert(std::size(VPframestats{}.stage_cycles) == size_t(kStageCount),
                "VPframestats::stage_cycles has one entry per chip stage");
  for (int stage = 0; stage < kStageCount; ++stage) {
    const std::string name =
        std::string(ToString(static_cast<Stage>(stage))) + "_cycles";
    s.stage_cycles[stage] = count("timing", name.c_str());
  }
  s.vertex_bits_min = VPuint(get("driver", "vertex_bits_min"));
  s.vertex_bits_max = VPuint(get("driver", "vertex_bits_max"));
  s.paper_bits_max = VPuint(get("driver", "paper_bits_max"));
  s.guard_bits_max = VPuint(get("driver", "guard_bits_max"));
  if (driver_.has_frame_predictor()) {
    // The fitted level (fit/fitted_level.h) ran in the chip's place: the
    // frame's cycles are its prediction, its bus bytes the stream's, and
    // what the chip would have counted of the vertices the driver's.
    s.frame = driver_.frames_ended();
    s.frame_cycles = count("fitted", "frame_cycles");
    s.bus_bytes = count("fitted", "bus_bytes");
    s.bits_per_coordinate = get("driver", "average_bits_per_coordinate");
    s.vertices = count("driver", "vertices_sent");
  }
  return s;
}

}  // namespace vpsim
