#include "driver/precision.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {

int ScreenBits(int width, int height, double tolerance_px) {
  VPSIM_CHECK(width >= 1 && height >= 1 && tolerance_px > 0);
  const int size_bits = int(std::ceil(std::log2(double(std::max(width, height)))));
  const int subpixel_bits =
      tolerance_px < 1 ? int(std::ceil(std::log2(1.0 / tolerance_px))) : 0;
  return size_bits + subpixel_bits;
}

CubeDepth CubeClipDepth(const double m[16]) {
  CubeDepth d{INFINITY, -INFINITY};
  for (int corner = 0; corner < 8; ++corner) {
    const double x = corner & 1 ? 1 : -1, y = corner & 2 ? 1 : -1,
                 z = corner & 4 ? 1 : -1;
    const double w = m[3] * x + m[7] * y + m[11] * z + m[15];
    d.w_min = std::min(d.w_min, w);
    d.w_max = std::max(d.w_max, w);
  }
  return d;
}

DepthPlanes ProjectionPlanes(const double p[16]) {
  DepthPlanes planes;
  const bool perspective = p[3] == 0 && p[7] == 0 && p[11] == -1 && p[15] == 0;
  if (!perspective) return planes;
  // Row 3 of glFrustum: z_c = A z + B, A = -(f+n)/(f-n), B = -2fn/(f-n).
  const double a = p[10], b = p[14];
  planes.near_distance = b / (a - 1);
  planes.far_distance = b / (a + 1);
  planes.perspective = true;
  return planes;
}

int PaperBits(int screen_bits, double far_distance, double nearest_distance) {
  VPSIM_CHECK(nearest_distance > 0);
  return screen_bits + 3 +
         int(std::ceil(std::log2(1.0 + far_distance / nearest_distance)));
}

double BoundErrorPx(const double clip_from_normalized[16],
                    const Viewport& viewport, int bits, double nearest_w) {
  const FixedTransform t = QuantizeTransform(clip_from_normalized, bits);
  const double lsb = kTransformErrorLsb * std::ldexp(1.0, -(bits - 1));
  const double dw = std::ldexp(lsb, t.exponent[3]);
  const double denominator = nearest_w - dw;
  if (denominator <= 0) return INFINITY;
  // Per axis: |x^/w^ - x/w| <= (dx + |x^/w^| dw) / w with |x^/w^| <= 1 for a
  // vertex the chip keeps, and w >= nearest_w - dw; times half the viewport,
  // plus the viewport stage's one rounding.
  const double rounding = std::ldexp(1.0, -(kWindowFractionBits + 1));
  const double ex = 0.5 * viewport.width *
                        (std::ldexp(lsb, t.exponent[0]) + dw) / denominator +
                    rounding;
  const double ey = 0.5 * viewport.height *
                        (std::ldexp(lsb, t.exponent[1]) + dw) / denominator +
                    rounding;
  return std::sqrt(ex * ex + ey * ey);
}

int BoundBits(const double clip_from_normalized[16], const Viewport& viewport,
              double tolerance_px, double nearest_w) {
  for (int bits = 2; bits <= 32; ++bits) {
    if (BoundErrorPx(clip_from_normalized, viewport, bits, nearest_w) <=
        tolerance_px) {
      return bits;
    }
  }
  return 33;
}

NodeBound::NodeBound(const double clip_from_normalized[16],
                     const Viewport& viewport, double tolerance_px)
    : half_width_(0.5 * viewport.width),
      half_height_(0.5 * viewport.height),
      tolerance_px_(tolerance_px),
      depth_tolerance_ndc_(2 * tolerance_px / std::max(viewport.width, viewport.height)) {
  std::copy(clip_from_normalized, clip_from_normalized + 16, m_);
  for (int n = 2; n <= 32; ++n) {
    const FixedTransform t = QuantizeTransform(clip_from_normalized, n);
    const double one = std::ldexp(1.0, n - 1);
    const double s = one / (one - 1.0);
    for (int i = 0; i < 4; ++i) {
      Row& row = rows_[n][i];
      const int e = t.exponent[i];
      row.lsb = std::ldexp(1.0, e - (n - 1));
      double r_abs = 0, m_abs = 0;
      for (int j = 0; j < 3; ++j) {
        // r_ij = M_ij s 2^(n-1-e): the entry as the unit scales it, unrounded.
        const double r = std::ldexp(clip_from_normalized[4 * j + i] * s, n - 1 - e);
        row.delta[j] = (double(t.m[i][j]) - r) * (1.0 - 1.0 / one);
        r_abs += std::fabs(r);
        m_abs += std::fabs(double(t.m[i][j]));
      }
      const double translation = std::ldexp(clip_from_normalized[12 + i], n - 1 - e);
      const double extra = std::ldexp(1.0, -kClipExtraFractionBits);
      row.offset = double(t.m[i][3]) * extra - translation;
      // r and t are doubles within a few ulps of the real values: 2^-48
      // relative covers them and the products below.
      row.vertex_term = 0.5 * m_abs / one + 0.5 * extra +
                        (r_abs + std::fabs(translation) + m_abs) * std::ldexp(1.0, -48);
      row.entry_sum = m_abs / one * (1 + std::ldexp(1.0, -48));
    }
  }
}

NodeBound::Box NodeBound::Measure(const NormalizedBox& box) const {
  Box g;
  for (int j = 0; j < 3; ++j) {
    g.c[j] = 0.5 * (box.lo[j] + box.hi[j]);
    g.h[j] = 0.5 * (box.hi[j] - box.lo[j]);
  }
  for (int i = 0; i < 2; ++i) {
    // |X| over the box: X is affine, so centre plus spread.
    double x = m_[12 + i], spread = 0;
    for (int j = 0; j < 3; ++j) {
      x += m_[4 * j + i] * g.c[j];
      spread += std::fabs(m_[4 * j + i]) * g.h[j];
    }
    g.reach[i] = (std::fabs(x) + spread) * (1 + 1e-12);
  }
  // z / w over the box: a ratio of affine functions with w > 0 takes its
  // extremes at the corners; a corner with w <= 0 leaves it unbounded.
  g.z_lo = INFINITY;
  g.z_hi = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    double z = m_[14], w = m_[15];
    for (int j = 0; j < 3; ++j) {
      const double u = corner & (1 << j) ? box.hi[j] : box.lo[j];
      z += m_[4 * j + 2] * u;
      w += m_[4 * j + 3] * u;
    }
    if (!(w > 0)) {
      g.z_lo = -INFINITY;
      g.z_hi = INFINITY;
      break;
    }
    g.z_lo = std::min(g.z_lo, z / w);
    g.z_hi = std::max(g.z_hi, z / w);
  }
  // Rounding of the double evaluation (relative 1e-12 is far above it).
  g.z_lo -= 1e-12 * (1 + std::fabs(g.z_lo));
  g.z_hi += 1e-12 * (1 + std::fabs(g.z_hi));
  return g;
}

NodeBound::Errors NodeBound::Evaluate(const Box& g, int bits, double nearest_w,
                                      double snap_lsb) const {
  double d[4];
  for (int i = 0; i < 4; ++i) {
    const Row& row = rows_[bits][i];
    double value = row.offset, spread = 0;
    for (int j = 0; j < 3; ++j) {
      value += row.delta[j] * g.c[j];
      spread += std::fabs(row.delta[j]) * g.h[j];
    }
    d[i] = (std::fabs(value) + spread + row.vertex_term +
            row.entry_sum * snap_lsb) *
           row.lsb;
  }
  Errors e;
  const double denominator = nearest_w - d[3];
  if (!(denominator > 0)) return e;
  const double rounding = std::ldexp(1.0, -(kWindowFractionBits + 1));
  double px[2];
  for (int i = 0; i < 2; ++i) {
    // |X^ / W^| <= (|X| + dX) / (w - dw), and never above 1 for a vertex the
    // clip test keeps.
    const double ndc = std::min(1.0, (g.reach[i] + d[i]) / denominator);
    px[i] = (i == 0 ? half_width_ : half_height_) * (d[i] + ndc * d[3]) / denominator +
            rounding;
  }
  e.window_px = std::sqrt(px[0] * px[0] + px[1] * px[1]);
  e.depth_ndc = (d[2] + d[3]) / denominator;
  return e;
}

double NodeBound::ErrorPx(const NormalizedBox& box, int bits,
                          double nearest_w) const {
  VPSIM_CHECK(bits >= 2 && bits <= 32);
  return Evaluate(Measure(box), bits, nearest_w).window_px;
}

double NodeBound::DepthErrorNdc(const NormalizedBox& box, int bits,
                                double nearest_w) const {
  VPSIM_CHECK(bits >= 2 && bits <= 32);
  return Evaluate(Measure(box), bits, nearest_w).depth_ndc;
}

bool NodeBound::MeetsDepthGuard(const Box& g, const Errors& e) const {
  // Near the near or far plane the clip decision rests on z: there the
  // depth error must be within the tolerance too (as NDC of the larger
  // screen side), so a vertex classified differently from the exact one
  // lies within the tolerance of the plane.
  const bool near_depth_plane =
      g.z_hi + e.depth_ndc >= 1 || g.z_lo - e.depth_ndc <= -1;
  return !near_depth_plane || e.depth_ndc <= depth_tolerance_ndc_;
}

int NodeBound::Bits(const NormalizedBox& box, double nearest_w) const {
  const Box g = Measure(box);
  for (int n = 2; n <= 32; ++n) {
    const Errors e = Evaluate(g, n, nearest_w);
    if (!(e.window_px <= tolerance_px_)) continue;
    if (!MeetsDepthGuard(g, e)) continue;
    return n;
  }
  return 33;
}

bool NodeBound::CentreMeets(const NormalizedBox& box, int bits,
                            double nearest_w) const {
  VPSIM_CHECK(bits >= 2 && bits <= 32);
  const Box g = Measure(box);
  const double raws_per_unit = std::ldexp(1.0, bits - 1) - 1.0;
  double snap = 0;
  for (int j = 0; j < 3; ++j)
    snap = std::max(snap, g.h[j] * raws_per_unit + 1.0);
  const Errors e = Evaluate(g, bits, nearest_w, snap);
  return e.window_px <= tolerance_px_ && MeetsDepthGuard(g, e);
}

UniformPlan PlanUniform(const double projection[16],
                        const double clip_from_normalized[16],
                        const Viewport& viewport, double tolerance_px) {
  UniformPlan plan;
  plan.screen_bits = ScreenBits(viewport.width, viewport.height, tolerance_px);
  const DepthPlanes planes = ProjectionPlanes(projection);
  const CubeDepth depth = CubeClipDepth(clip_from_normalized);
  // Vertices inside the view volume have w >= near (perspective) or w = 1.
  plan.nearest_distance = planes.perspective
                              ? std::max(depth.w_min, planes.near_distance)
                              : std::max(depth.w_min, 0.0);
  if (!(plan.nearest_distance > 0)) {
    // Orthographic or general projection with w <= 0 somewhere in the cube:
    // only the bound knows; w > 0 for any inside vertex but has no floor.
    plan.nearest_distance = depth.w_max > 0 ? depth.w_max * 1e-6 : 1e-6;
  }
  // §3.4 measures the divisor w "in normalized view-volume representation
  // (where the distance of the farthest point is 1.0)". This chip's
  // normalisation of w is the w row's power-of-two scale 2^e_w
  // (transform_unit.h), which bounds the farthest point of the object, so
  // that scale is the "far" of §3.5 here. The literal far plane is kept for
  // comparison.
  const FixedTransform full = QuantizeTransform(clip_from_normalized, kMaxFixedBits);
  const double w_scale = std::ldexp(1.0, full.exponent[3]);
  plan.paper_bits = PaperBits(plan.screen_bits, w_scale, plan.nearest_distance);
  plan.paper_bits_far_plane = PaperBits(plan.screen_bits, planes.far_distance,
                                        plan.nearest_distance);
  plan.bound_bits = BoundBits(clip_from_normalized, viewport, tolerance_px,
                              plan.nearest_distance);
  plan.reachable = plan.bound_bits <= 32;
  const int needed = std::max(plan.paper_bits, std::min(plan.bound_bits, 32));
  plan.guard_bits = std::max(0, needed - plan.paper_bits);
  plan.bits = std::min(needed, 32);
  return plan;
}

}  // namespace vpsim
