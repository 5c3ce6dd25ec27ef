// What the driver decided for each vertex of its last draw, for tools that
// show where the bits went (issue 7: .vtp export, bits pictures): the bits
// it was planned at, the octree level of the node that planned it (§4.4) and
// whether culling skipped it (node_culling.h). Read-only: asking changes no
// byte of any stream, and nothing is recorded unless asked for (the API's
// Context records it per draw only when a tool turns it on).
#ifndef VPSIM_DRIVER_VERTEX_PLAN_H_
#define VPSIM_DRIVER_VERTEX_PLAN_H_

#include <cstdint>
#include <vector>

namespace vpsim {

// Why a vertex was or was not sent. Clipping by the chip is not the driver's
// to know: a sent vertex may still come out clipped (VPoutputvertex).
enum class VertexFate : uint8_t {
  kSent = 0,
  kCulledFrustum = 1,   // every triangle using it dropped; the first one's
  kCulledBackFace = 2,  // node was beyond a clip plane / facing away
  kUnreferenced = 3,    // a culled draw: no triangle uses it, not sent
};

struct VertexPlan {
  // Bits per coordinate the vertex was planned at (also when culled: what it
  // would have cost); 0: float32.
  uint8_t planned_bits = 0;
  // Level of the octree node whose §4.4 bits it took (root 0); -1 when the
  // draw was not planned per node (uniform, float32, client-set bits).
  int8_t octree_level = -1;
  VertexFate fate = VertexFate::kSent;
};

// The plan of one draw: plan[i] is the vertex at array index first + i, for
// every vertex the draw referenced (all of them, or the index range).
struct DrawVertexPlan {
  uint32_t first = 0;
  std::vector<VertexPlan> vertices;
};

}  // namespace vpsim

#endif  // VPSIM_DRIVER_VERTEX_PLAN_H_
