#include "viz/frame_data.h"

#include <cmath>
#include <limits>
#include <string>

namespace vpsim::viz {

Status BuildFrameVertexData(size_t vertex_count, const VPoutputvertex* output,
                            size_t output_count,
                            const analysis::WindowVertex* reference,
                            const DrawVertexPlan* plan, FrameVertexData* data) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (plan != nullptr &&
      size_t(plan->first) + plan->vertices.size() > vertex_count) {
    return Status::Error("frame data: the draw's plan covers vertices [" +
                         std::to_string(plan->first) + ", " +
                         std::to_string(plan->first + plan->vertices.size()) +
                         ") of a mesh of " + std::to_string(vertex_count));
  }
  FrameVertexData d;
  d.bits.assign(vertex_count, nan);
  d.planned_bits.assign(vertex_count, nan);
  d.error_px.assign(vertex_count, nan);
  // Not output and no plan says why: the draw did not reference it.
  d.cull_reason.assign(vertex_count, uint8_t(CullReason::kUnreferenced));
  d.octree_level.assign(vertex_count, -1);
  if (plan != nullptr) {
    for (size_t i = 0; i < plan->vertices.size(); ++i) {
      const VertexPlan& p = plan->vertices[i];
      const size_t v = plan->first + i;
      d.planned_bits[v] = p.planned_bits == 0 ? 32.0f : float(p.planned_bits);
      d.octree_level[v] = p.octree_level;
      d.cull_reason[v] = uint8_t(
          p.fate == VertexFate::kCulledFrustum    ? CullReason::kFrustum
          : p.fate == VertexFate::kCulledBackFace ? CullReason::kBackFace
          : p.fate == VertexFate::kUnreferenced   ? CullReason::kUnreferenced
                                                  : CullReason::kKept);
    }
  }
  for (size_t i = 0; i < output_count; ++i) {
    const VPoutputvertex& o = output[i];
    if (o.draw != 0) {
      return Status::Error("frame data: output vertex " + std::to_string(i) +
                           " is of draw " + std::to_string(o.draw) +
                           " (one draw of the mesh expected)");
    }
    if (o.vertex >= vertex_count) {
      return Status::Error("frame data: output vertex " + std::to_string(i) +
                           " names vertex " + std::to_string(o.vertex) +
                           " of a mesh of " + std::to_string(vertex_count));
    }
    const size_t v = o.vertex;
    const float bits = o.bits == 0 ? 32.0f : float(o.bits);
    d.bits[v] = bits;
    if (plan == nullptr) d.planned_bits[v] = bits;
    if (o.clipped != 0) {
      d.cull_reason[v] = uint8_t(CullReason::kClipped);
      continue;
    }
    d.cull_reason[v] = uint8_t(CullReason::kKept);
    d.error_px[v] =
        float(std::hypot(o.x - reference[v].x, o.y - reference[v].y));
  }
  *data = std::move(d);
  return Status::Ok();
}

}  // namespace vpsim::viz
