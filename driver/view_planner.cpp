#include "driver/view_planner.h"

#include <algorithm>
#include <cmath>

#include "chip_model/transform_unit.h"
#include "driver/precision.h"

namespace vpsim {

BitsForDepth::BitsForDepth(const double clip_from_normalized[16],
                           const Viewport& viewport, double tolerance_px)
    : tolerance_px_(tolerance_px) {
  // The terms of BoundErrorPx that do not depend on w, per n.
  for (int n = 2; n <= 32; ++n) {
    const FixedTransform t = QuantizeTransform(clip_from_normalized, n);
    const double lsb = kTransformErrorLsb * std::ldexp(1.0, -(n - 1));
    dw_[n] = std::ldexp(lsb, t.exponent[3]);
    cx_[n] = 0.5 * viewport.width * (std::ldexp(lsb, t.exponent[0]) + dw_[n]);
    cy_[n] = 0.5 * viewport.height * (std::ldexp(lsb, t.exponent[1]) + dw_[n]);
  }
}

int BitsForDepth::Bits(double nearest_w) const {
  const double rounding = std::ldexp(1.0, -(kWindowFractionBits + 1));
  for (int n = 2; n <= 32; ++n) {
    const double denominator = nearest_w - dw_[n];
    if (denominator <= 0) continue;
    const double ex = cx_[n] / denominator + rounding;
    const double ey = cy_[n] / denominator + rounding;
    if (std::sqrt(ex * ex + ey * ey) <= tolerance_px_) return n;
  }
  return 33;
}

namespace {

struct Walk {
  const Octree& tree;
  const double* m;  // clip_from_normalized
  const BitsForDepth& bits_for;
  double near_w;
  ViewPlan* plan;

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
    if (!plan->ranges.empty() && plan->ranges.back().bits == bits &&
        plan->ranges.back().first + plan->ranges.back().count == first) {
      plan->ranges.back().count += count;
      return;
    }
    plan->ranges.push_back({first, count, bits});
  }

  void Visit(int32_t index) {
    const OctreeNode& node = tree.nodes[size_t(index)];
    ++plan->nodes_visited;
    double w_min, w_max;
    DepthRange(node, &w_min, &w_max);
    // V_max from the nearest point, V_min from the farthest (§4.4).
    const int v_max = bits_for.Bits(std::max(w_min, near_w));
    const int v_min = bits_for.Bits(std::max(w_max, near_w));
    if (v_max == v_min || node.leaf()) {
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
                       ViewPlan* plan) {
  plan->ranges.clear();
  plan->nodes_visited = 0;
  plan->reachable = true;
  if (tree.nodes.empty()) return;
  const BitsForDepth bits_for(clip_from_normalized, viewport, tolerance_px);
  const DepthPlanes planes = ProjectionPlanes(projection);
  // Inside the view volume w >= near for a frustum; otherwise only w > 0 is
  // known, and the smallest positive w of the cube is the floor we can use.
  double near_w = planes.perspective ? planes.near_distance : 0.0;
  if (!planes.perspective) {
    const CubeDepth cube = CubeClipDepth(clip_from_normalized);
    near_w = cube.w_min > 0 ? cube.w_min : std::max(cube.w_max, 1.0) * 1e-6;
  }
  Walk walk{tree, clip_from_normalized, bits_for, near_w, plan};
  walk.Visit(0);
}

}  // namespace vpsim
