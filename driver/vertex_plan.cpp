// Driver::LastDrawVertexPlan (vertex_plan.h): kept apart from driver.cpp,
// which it only reads, so the two change independently.
#include "core/check.h"
#include "driver/driver.h"

namespace vpsim {

void Driver::LastDrawVertexPlan(DrawVertexPlan* out) const {
  const LastDraw& d = last_draw_;
  out->first = d.first;
  out->vertices.assign(d.count, VertexPlan{});
  if (d.count == 0) return;
  if (d.octree == nullptr) {
    // One width for the whole draw (uniform, client-set bits, float32).
    for (VertexPlan& v : out->vertices) v.planned_bits = uint8_t(d.bits);
    return;
  }
  // View-dependent: the draw is the whole octree order (first 0); the plan's
  // ranges and nodes cover it in sequence and culling does not change them.
  const Octree& tree = *d.octree;
  VPSIM_CHECK(d.first == 0 && tree.order.size() == d.count);
  for (const PlannedRange& r : view_plan_.ranges) {
    for (uint32_t p = r.first; p < r.first + r.count; ++p) {
      out->vertices[tree.order[p]].planned_bits = uint8_t(r.bits);
    }
  }
  for (const PlannedNode& n : view_plan_.nodes) {
    for (uint32_t p = n.first; p < n.first + n.count; ++p) {
      out->vertices[tree.order[p]].octree_level = int8_t(n.level);
    }
  }
  if (!d.culled) return;
  const CullingMesh* mesh = culler_.last_mesh();
  VPSIM_CHECK(mesh != nullptr);
  const CullResult& result = culler_.last_result();
  std::vector<uint8_t> sent(d.count, 0);
  for (uint32_t v : culled_.order) sent[v] = 1;
  for (uint32_t v = 0; v < d.count; ++v) {
    if (sent[v]) continue;
    const uint8_t why = result.VertexReason(*mesh, tree.inverse[v]);
    out->vertices[v].fate =
        why == kDroppedByFrustum    ? VertexFate::kCulledFrustum
        : why == kDroppedByBackFace ? VertexFate::kCulledBackFace
                                    : VertexFate::kUnreferenced;
  }
}

}  // namespace vpsim
