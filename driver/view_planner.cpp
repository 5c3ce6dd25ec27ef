#include "driver/view_planner.h"

#include <algorithm>
#include <cmath>

#include "chip_model/transform_unit.h"
#include "driver/precision.h"

namespace vpsim {

namespace {

struct Walk {
  const Octree& tree;
  const double* m;  // clip_from_normalized
  const NodeBound& bound;
  double near_w;
  ViewPlan* plan;
  RangeSplit split;

  // w is affine, so the box's corners bound it; widened by a float ulp per
  // coordinate because the box was stored in float.
  void DepthRange(const OctreeNode& node, double* w_min, double* w_max) const {
    double lo = m[15], hi = m[15];
    for (int a = 0; a < 3; ++a) {
      const double l = std::nextafter(double(node.lo[a]), -2.0);
      const double h = std::nextafter(double(node.hi[a]), 2.0);
      const double c = m[4 * a + 3];
      lo += std::min(c * l, c * h);
      hi += std::max(c * l, c * h);
    }
    *w_min = lo;
    *w_max = hi;
  }

  void Emit(uint32_t first, uint32_t count, int bits) {
    if (bits > 32) {
      plan->reachable = false;
      bits = 32;
    }
    if (split == RangeSplit::kMerged && !plan->ranges.empty() &&
        plan->ranges.back().bits == bits &&
        plan->ranges.back().first + plan->ranges.back().count == first) {
      plan->ranges.back().count += count;
      return;
    }
    plan->ranges.push_back({first, count, bits});
  }

  // Spatial coherence (§5.1): the bus bits of a node sent as one block of
  // deltas from its centre at n bits, estimated from its extent (the deltas
  // span half of it, in raws of 2^(n-1) - 1 per unit), plus the block's
  // fixed cost (header, count, width word, centre: 28 bytes).
  static double SpatialBlockBits(const OctreeNode& node, int n) {
    double extent = 0;
    for (int a = 0; a < 3; ++a) extent = std::max(extent, double(node.hi[a] - node.lo[a]));
    const double half_raws = 0.5 * extent * (std::ldexp(1.0, n - 1) - 1.0);
    const double delta_bits = 1.0 + std::ceil(std::log2(half_raws + 2.0));
    return 28.0 * 8.0 + 3.0 * double(node.count) * delta_bits;
  }
  // Whether sending the children as their own blocks is estimated to take
  // fewer bus bits than this node as one block.
  bool SplitPays(const OctreeNode& node, int n) const {
    double children = 0;
    for (int32_t child : node.children) {
      if (child >= 0) children += SpatialBlockBits(tree.nodes[size_t(child)], n);
    }
    return children < SpatialBlockBits(node, n);
  }

  void Visit(int32_t index) {
    const OctreeNode& node = tree.nodes[size_t(index)];
    ++plan->nodes_visited;
    double w_min, w_max;
    DepthRange(node, &w_min, &w_max);
    NormalizedBox box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::nextafter(double(node.lo[a]), -2.0);
      box.hi[a] = std::nextafter(double(node.hi[a]), 2.0);
    }
    // V_max from the nearest point, V_min from the farthest (§4.4).
    const int v_max = bound.Bits(box, std::max(w_min, near_w));
    const int v_min = bound.Bits(box, std::max(w_max, near_w));
    const bool settled =
        v_max == v_min && (split == RangeSplit::kMerged ||
                           (split == RangeSplit::kSpatial && !SplitPays(node, v_max)));
    if (settled || node.leaf()) {
      plan->nodes.push_back({node.first, node.count, node.level});
      Emit(node.first, node.count, v_max);
      return;
    }
    for (int32_t child : node.children) {
      if (child >= 0) Visit(child);
    }
  }
};

}  // namespace

void PlanViewDependent(const Octree& tree, const double projection[16],
                       const double clip_from_normalized[16],
                       const Viewport& viewport, double tolerance_px,
                       ViewPlan* plan, RangeSplit split) {
  plan->ranges.clear();
  plan->nodes.clear();
  plan->nodes_visited = 0;
  plan->reachable = true;
  if (tree.nodes.empty()) return;
  const NodeBound bound(clip_from_normalized, viewport, tolerance_px);
  const DepthPlanes planes = ProjectionPlanes(projection);
  // Inside the view volume w >= near for a frustum; otherwise only w > 0 is
  // known, and the smallest positive w of the cube is the floor we can use.
  double near_w = planes.perspective ? planes.near_distance : 0.0;
  if (!planes.perspective) {
    const CubeDepth cube = CubeClipDepth(clip_from_normalized);
    near_w = cube.w_min > 0 ? cube.w_min : std::max(cube.w_max, 1.0) * 1e-6;
  }
  Walk walk{tree, clip_from_normalized, bound, near_w, plan, split};
  walk.Visit(0);
}

}  // namespace vpsim
