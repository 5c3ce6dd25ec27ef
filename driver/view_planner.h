// View-dependent precision (§4.2-§4.4): each frame, the bits of every octree
// node's vertices from how far the node is from the eye.
//
// The paper's §4.4 gives a node V_min / V_max from its depth range W'min /
// W'max and recurses only where they differ. We keep that walk but evaluate
// each end with the chip's own error bound (precision.h, BoundErrorPx) at the
// node's nearest clip w, so the guarantee holds node by node: the bound is
// monotone in w, so a node whose two ends agree needs exactly those bits for
// all its vertices. A node that reaches behind the near plane is charged as if
// at the near plane: only its vertices in front of it can survive clipping.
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

struct ViewPlan {
  std::vector<PlannedRange> ranges;  // cover the order in sequence
  uint32_t nodes_visited = 0;
  bool reachable = true;  // false: some node needs more than 32 bits
};

// The bits the chip's bound needs for vertices whose clip w is at least
// `nearest_w`, for each n precomputed once per frame.
class BitsForDepth {
 public:
  BitsForDepth(const double clip_from_normalized[16], const Viewport& viewport,
               double tolerance_px);
  // Smallest n in [2, 32] meeting the tolerance at nearest_w, or 33.
  int Bits(double nearest_w) const;

 private:
  double cx_[33] = {}, cy_[33] = {}, dw_[33] = {};
  double tolerance_px_;
};

void PlanViewDependent(const Octree& tree, const double projection[16],
                       const double clip_from_normalized[16],
                       const Viewport& viewport, double tolerance_px,
                       ViewPlan* plan);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_VIEW_PLANNER_H_
