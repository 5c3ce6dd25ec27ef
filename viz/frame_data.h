// One frame of a run, per client vertex, for the .vtp export and the bits
// pictures (issue 7): the bits each vertex was sent with, its screen error
// against the double-precision reference, whether and why it is not on
// screen, and the octree level of the node that planned it (§4.4). One entry
// per vertex of the client's mesh (its vertex array), not per output vertex.
#ifndef VPSIM_VIZ_FRAME_DATA_H_
#define VPSIM_VIZ_FRAME_DATA_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/reference_pipeline.h"
#include "core/status.h"
#include "driver/vertex_plan.h"
#include "vpsim/vp.h"

namespace vpsim::viz {

// Why a vertex is not on screen (the .vtp's cull_reason array).
enum class CullReason : uint8_t {
  kKept = 0,          // sent and inside the view volume
  kFrustum = 1,       // not sent: its octree node was beyond a clip plane
  kBackFace = 2,      // not sent: all its triangles culled faces
  kClipped = 3,       // sent; the chip clipped it (outside the view volume)
  kUnreferenced = 4,  // not sent: a culled draw, no triangle uses it
};

struct FrameVertexData {
  // All of one length, the mesh's vertex count.
  std::vector<float> bits;           // bits per coordinate sent; NaN: not
                                     // sent; 32: float32
  std::vector<float> planned_bits;   // the driver's plan, also for culled
                                     // vertices; 32: float32
  std::vector<float> error_px;       // |chip - reference| window x, y, pixels;
                                     // NaN: not sent or clipped
  std::vector<uint8_t> cull_reason;  // CullReason
  std::vector<int8_t> octree_level;  // -1: not planned per octree node
  size_t size() const { return bits.size(); }
};

// The frame's camera as the API had it: column-major GL matrices and the
// window size in pixels (viewport at 0, 0).
struct FrameCamera {
  double modelview[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double projection[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  int width = 0, height = 0;
};

// From one frame of a single draw of the mesh: the chip's output vertices
// (vpReadOutputVertices; their `vertex` names the client vertex), the
// reference's window positions of every client vertex, and the driver's
// plan of the draw (api/context.h, LastFrameVertexPlans; null: no plan, then
// planned_bits is the sent bits and the levels are -1). An output vertex of
// another draw, or naming a vertex beyond vertex_count, or a plan that does
// not fit the mesh, is an error naming it.
Status BuildFrameVertexData(size_t vertex_count, const VPoutputvertex* output,
                            size_t output_count,
                            const analysis::WindowVertex* reference,
                            const DrawVertexPlan* plan, FrameVertexData* data);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_FRAME_DATA_H_
