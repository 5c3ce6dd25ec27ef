#include "chip_model/clip_divide_unit.h"

#include <cmath>

#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

__extension__ using int128 = __int128;

// |v| * 2^shift compared exactly with w * 2^w_shift (both shifts >= 0), in
// int64 when |v|, w < 2^35 and the shifts are small, else in int128.
inline bool WithinW(int64_t v, int v_shift, int64_t w, int w_shift) {
  const int64_t magnitude = v < 0 ? -v : v;
  // Clip raws and w are below 2^39 (kClipRawBits) and w >= 1, so a shift of
  // 40 or more decides the comparison (row exponents can differ by hundreds
  // when the matrix entries span a huge range).
  if (v_shift >= 40) return magnitude == 0;
  if (w_shift >= 40) return true;
  if (v_shift <= 27 && w_shift <= 27 && magnitude < (int64_t{1} << 35) &&
      w < (int64_t{1} << 35)) {
    return (magnitude << v_shift) <= (w << w_shift);
  }
  // Row exponents can differ by far more than 64 (a tiny object on the view
  // axis, a very narrow view). With |v|, w < 2^63 and w > 0, a shift of 64 or
  // more decides alone; smaller ones cannot overflow int128.
  if (v_shift >= 64) return magnitude == 0;
  if (w_shift >= 64) return true;
  const int128 a = int128(magnitude) << v_shift;
  const int128 b = int128(w) << w_shift;
  return a <= b;
}

// The clip test on the integer clip coordinates, shared by the full stage
// and the timing-only one so that both decide every vertex alike: inside iff
// W > 0 and |C_i| 2^e_i <= C_w 2^e_w for x, y, z, shifts made non-negative.
struct FixedClipTest {
  explicit FixedClipTest(const FixedTransform& t)
      : dx(t.exponent[0] - t.exponent[3]),
        dy(t.exponent[1] - t.exponent[3]),
        dz(t.exponent[2] - t.exponent[3]) {}
  static bool Within(int64_t c, int d, int64_t w) {
    return d >= 0 ? WithinW(c, d, w, 0) : WithinW(c, 0, w, -d);
  }
  bool Inside(int64_t x, int64_t y, int64_t z, int64_t w) const {
    return w > 0 && Within(x, dx, w) && Within(y, dy, w) && Within(z, dz, w);
  }
  int dx, dy, dz;
};

inline bool InsideFloat(float x, float y, float z, float w) {
  return w > 0 && -w <= x && x <= w && -w <= y && y <= w && -w <= z && z <= w;
}

// round(n * 2^d / w), ties away from zero, for w > 0, |n| < 2^62 and
// |n 2^d / w| < 2^52.
// The divider is modelled as exact. A double quotient gives an estimate that
// is off by at most one; the exact integer check corrects it, so the result
// never depends on double rounding. `pow2_d` is 2^d, precomputed per batch,
// and `inv_w` is 1/w in double, shared by a vertex's three quotients.
// Fast path in int64 when the operands are small enough (w < 2^39, so
// den = w 2^22 < 2^61 keeps every product below 2^63).
inline int64_t RoundedQuotient(int64_t n, int d, double pow2_d, int64_t w,
                               double inv_w) {
  if (n == 0) return 0;
  if (d < -64) return 0;  // |n 2^d| < 2^62 2^-65 < 1/2 <= w/2
  const uint64_t a_small = uint64_t(n < 0 ? -n : n);
  const double estimate = std::fabs(double(n) * pow2_d * inv_w);
  if (d >= 0 ? (d <= 8 && a_small < (uint64_t{1} << 54)) : (d >= -22)) {
    const int64_t a = int64_t(a_small << (d >= 0 ? d : 0));
    const int64_t den = d >= 0 ? w : w << -d;
    const int64_t threshold = a + den / 2;  // r = floor(threshold / den)
    int64_t r = int64_t(estimate + 0.5);
    const int64_t rem = threshold - r * den;
    if (rem < 0) {
      --r;
    } else if (rem >= den) {
      ++r;
    }
    return n < 0 ? -r : r;
  }
  const int128 t = d >= 0 ? int128(a_small) << d : int128(a_small);
  const int128 den = d >= 0 ? int128(w) : int128(w) << -d;
  const int128 threshold = t + den / 2;
  int128 r = int128(estimate + 0.5);
  while (r * den > threshold) --r;
  while ((r + 1) * den <= threshold) ++r;
  const int64_t q = int64_t(r);
  return n < 0 ? -q : q;
}

}  // namespace

size_t ClipDivideViewportFixed(const FixedTransform& t, const Viewport& vp,
                               size_t count, const FixedClipBatch& clip,
                               const WindowBatch& out) {
  VPSIM_CHECK(vp.width >= 1 && vp.width <= kMaxViewportDim);
  VPSIM_CHECK(vp.height >= 1 && vp.height <= kMaxViewportDim);
  constexpr int g = kWindowFractionBits;
  // (x + w/2) 2^G and (w/2) 2^G: exact integers.
  const int64_t x_offset = (int64_t(vp.x) << g) + (int64_t(vp.width) << (g - 1));
  const int64_t x_scale = int64_t(vp.width) << (g - 1);
  const int64_t y_offset =
      (int64_t(vp.y) << g) + (int64_t(vp.height) << (g - 1));
  const int64_t y_scale = int64_t(vp.height) << (g - 1);
  const double depth_one = std::ldexp(1.0, kDepthFractionBits);
  const int64_t z_scale =
      std::llround((vp.depth_far - vp.depth_near) * 0.5 * depth_one);
  const int64_t z_offset =
      std::llround((vp.depth_far + vp.depth_near) * 0.5 * depth_one);

  const int ew = t.exponent[3];
  const FixedClipTest test(t);
  const int dx = test.dx, dy = test.dy, dz = test.dz;
  const double window_lsb = std::ldexp(1.0, -g);
  const double pow2_dx = std::ldexp(1.0, dx), pow2_dy = std::ldexp(1.0, dy),
               pow2_dz = std::ldexp(1.0, dz);
  const double w_scale = std::ldexp(1.0, ew - t.fraction_bits());
  const double depth_lsb = 1.0 / depth_one;
  size_t clipped = 0;
  for (size_t i = 0; i < count; ++i) {
    const int64_t w = clip.w[i];
    out.w[i] = double(w) * w_scale;
    const bool in = test.Inside(clip.x[i], clip.y[i], clip.z[i], w);
    if (!in) {
      out.x[i] = out.y[i] = out.z[i] = 0.0;
      out.clipped[i] = 1;
      ++clipped;
      continue;
    }
    out.clipped[i] = 0;
    const double inv_w = 1.0 / double(w);
    out.x[i] =
        double(x_offset + RoundedQuotient(x_scale * clip.x[i], dx, pow2_dx, w, inv_w)) *
        window_lsb;
    out.y[i] =
        double(y_offset + RoundedQuotient(y_scale * clip.y[i], dy, pow2_dy, w, inv_w)) *
        window_lsb;
    out.z[i] =
        double(z_offset + RoundedQuotient(z_scale * clip.z[i], dz, pow2_dz, w, inv_w)) *
        depth_lsb;
  }
  return clipped;
}

size_t ClipDivideViewportFloat(const Viewport& vp, size_t count, const float* cx,
                               const float* cy, const float* cz, const float* cw,
                               const WindowBatch& out) {
  const float sx = float(vp.width) * 0.5f, tx = float(vp.x) + sx;
  const float sy = float(vp.height) * 0.5f, ty = float(vp.y) + sy;
  const float sz = float((vp.depth_far - vp.depth_near) * 0.5);
  const float tz = float((vp.depth_far + vp.depth_near) * 0.5);
  size_t clipped = 0;
  for (size_t i = 0; i < count; ++i) {
    const float w = cw[i];
    out.w[i] = w;
    const bool in = InsideFloat(cx[i], cy[i], cz[i], w);
    if (!in) {
      out.x[i] = out.y[i] = out.z[i] = 0.0;
      out.clipped[i] = 1;
      ++clipped;
      continue;
    }
    out.clipped[i] = 0;
    const float inv_w = 1.0f / w;
    out.x[i] = (cx[i] * inv_w) * sx + tx;
    out.y[i] = (cy[i] * inv_w) * sy + ty;
    out.z[i] = (cz[i] * inv_w) * sz + tz;
  }
  return clipped;
}

size_t ClipTestFixed(const FixedTransform& t, size_t count, const FixedClipBatch& clip,
                     uint8_t* clipped) {
  const FixedClipTest test(t);
  size_t n = 0;
  for (size_t i = 0; i < count; ++i) {
    clipped[i] = test.Inside(clip.x[i], clip.y[i], clip.z[i], clip.w[i]) ? 0 : 1;
    n += clipped[i];
  }
  return n;
}

size_t ClipTestFloat(size_t count, const float* cx, const float* cy, const float* cz,
                     const float* cw, uint8_t* clipped) {
  size_t n = 0;
  for (size_t i = 0; i < count; ++i) {
    clipped[i] = InsideFloat(cx[i], cy[i], cz[i], cw[i]) ? 0 : 1;
    n += clipped[i];
  }
  return n;
}

}  // namespace vpsim
