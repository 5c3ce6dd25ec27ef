// View-dependent precision (§4.2-§4.4): each frame, the bits of every octree
// node's vertices from how far the node is from the eye.
//
// The paper's §4.4 gives a node V_min / V_max from its depth range W'min /
// W'max and recurses only where they differ. We keep that walk but evaluate
// each end with the chip's own error bound over the node's box
// (precision.h, NodeBound: the actual quantised matrix, the node's extent and
// projected range), so the guarantee holds node by node: V_max, the bits at
// the node's nearest w, bounds the error of every vertex of the node, and a
// node is split only where its farthest w would need fewer (its children's
// boxes and depths then get their own, smaller, counts). A node that reaches
// behind the near plane is charged as if at the near plane: only its
// vertices in front of it can survive clipping.
#ifndef VPSIM_DRIVER_VIEW_PLANNER_H_
#define VPSIM_DRIVER_VIEW_PLANNER_H_

#include <cstdint>
#include <vector>

#include "chip_model/clip_divide_unit.h"
#include "driver/octree.h"

namespace vpsim {

struct PlannedRange {
  uint32_t first = 0;  // into Octree::order
  uint32_t count = 0;
  int bits = 0;
};

// A node whose bits the walk settled (or a leaf), before ranges merge: for
// tools that show which octree level planned a vertex (driver/vertex_plan.h).
struct PlannedNode {
  uint32_t first = 0;  // into Octree::order
  uint32_t count = 0;
  uint8_t level = 0;   // OctreeNode::level
};

struct ViewPlan {
  std::vector<PlannedRange> ranges;  // cover the order in sequence
  std::vector<PlannedNode> nodes;    // cover the order in sequence
  uint32_t nodes_visited = 0;
  bool reachable = true;  // false: some node needs more than 32 bits
};

// How the walk cuts the vertices into ranges.
enum class RangeSplit {
  // It stops where a node's bits are settled and merges neighbours of
  // equal bits (§4.4).
  kMerged,
  // One range per planned node, unmerged (spatial coherence, §5.1: each is
  // sent as deltas from its node's centre), and a node whose bits are
  // settled is still split where its children's blocks are estimated to take
  // fewer bus bits (smaller deltas against one more block header each).
  kSpatial,
  // One range per leaf (temporal coherence, §5.2: ranges that stay the same
  // from frame to frame, so the chip's kept vertices can be reused).
  kLeaves,
};

void PlanViewDependent(const Octree& tree, const double projection[16],
                       const double clip_from_normalized[16],
                       const Viewport& viewport, double tolerance_px,
                       ViewPlan* plan, RangeSplit split = RangeSplit::kMerged);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_VIEW_PLANNER_H_
