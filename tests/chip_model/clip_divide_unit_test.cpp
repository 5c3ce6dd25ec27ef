// Tests of chip_model/clip_divide_unit.h: the exact containment test at each
// of the six planes, the window coordinate bit for bit against an
// independent rational computation in __int128 (large exponent differences,
// negative values and ties away from zero included), the one rounding of
// 2^-(G+1) px against the exact quotient, depth within its rounding and the
// depth range's quantisation, and the float32 path against float arithmetic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "chip_model/clip_divide_unit.h"
#include "chip_model/transform_unit.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

__extension__ using int128 = __int128;

constexpr int kG = kWindowFractionBits;

// A transform whose only fields the stage reads are the bits and the row
// exponents.
FixedTransform Exponents(int bits, int ex, int ey, int ez, int ew) {
  FixedTransform t;
  t.bits = bits;
  t.exponent[0] = ex;
  t.exponent[1] = ey;
  t.exponent[2] = ez;
  t.exponent[3] = ew;
  return t;
}

struct Out {
  double x = 0, y = 0, z = 0, w = 0;
  uint8_t clipped = 0;
};

Out RunFixed(const FixedTransform& t, const Viewport& vp, int64_t cx,
             int64_t cy, int64_t cz, int64_t cw, size_t* clipped_count = nullptr) {
  Out o;
  const size_t n = ClipDivideViewportFixed(t, vp, 1, {&cx, &cy, &cz, &cw},
                                           {&o.x, &o.y, &o.z, &o.w, &o.clipped});
  if (clipped_count != nullptr) *clipped_count = n;
  return o;
}

// num / den rounded to nearest, ties away from zero, den > 0: quotient and
// remainder, nothing shared with the unit's double estimate.
int128 RoundedRatio(int128 num, int128 den) {
  int128 q = num / den;
  const int128 r = num % den;
  const int128 twice = r < 0 ? -2 * r : 2 * r;
  if (twice >= den) q += num < 0 ? -1 : 1;
  return q;
}

// round(scale * c * 2^d / w) exactly, |d| <= 62 here.
int128 ExactQuotient(int64_t scale, int64_t c, int d, int64_t w) {
  int128 num = int128(scale) * c;
  int128 den = w;
  if (d >= 0) {
    num *= int128(1) << d;
  } else {
    den *= int128(1) << -d;
  }
  return RoundedRatio(num, den);
}

// x_window 2^G = x_vp 2^G + w_vp 2^(G-1) + round(w_vp 2^(G-1) X 2^d / W).
double ExactWindow(int origin, int size, int64_t c, int d, int64_t w) {
  const int64_t scale = int64_t(size) << (kG - 1);
  const int128 fixed = int128(origin) * (int128(1) << kG) + scale +
                       ExactQuotient(scale, c, d, w);
  return std::ldexp(double(int64_t(fixed)), -kG);
}

// --------------------------------------------------------- containment --

TEST(ClipFixed, ContainmentIsExactAtEachOfTheSixPlanes) {
  const Viewport vp{0, 0, 640, 480, 0.0, 1.0};
  for (int axis = 0; axis < 3; ++axis) {
    for (int d : {-7, -1, 0, 1, 3, 9}) {
      for (int64_t w : {int64_t{1}, int64_t{3} << 9, int64_t{1000003},
                        int64_t{1} << 33}) {
        int e[3] = {5, 5, 5};
        e[axis] = 5 + d;
        const FixedTransform t = Exponents(32, e[0], e[1], e[2], 5);
        // Largest |C| with |C| 2^d <= W: the plane itself (when W is a
        // multiple of 2^d) or just inside it; one LSB more is outside.
        const int64_t bound = d >= 0 ? (w >> d) : (w << -d);
        // Inputs stay what TransformFixed can produce: n + 2 = 34 bits.
        if (!FitsSigned(bound + 1, 32 + kTransformGuardBits)) continue;
        for (int sign : {1, -1}) {
          SCOPED_TRACE("axis " + std::to_string(axis) + " d " +
                       std::to_string(d) + " w " + std::to_string(w) +
                       " sign " + std::to_string(sign));
          int64_t c[3] = {0, 0, 0};
          c[axis] = sign * bound;
          EXPECT_EQ(RunFixed(t, vp, c[0], c[1], c[2], w).clipped, 0);
          c[axis] = sign * (bound + 1);
          size_t clipped = 0;
          EXPECT_EQ(RunFixed(t, vp, c[0], c[1], c[2], w, &clipped).clipped, 1);
          EXPECT_EQ(clipped, 1u);
        }
      }
    }
  }
}

TEST(ClipFixed, VertexExactlyOnThePlaneMapsToTheViewportEdge) {
  // x = w, y = -w, z = w: on three planes at once, inside, at the edges.
  const Viewport vp{-37, 11, 641, 479, 0.25, 0.75};
  const FixedTransform t = Exponents(16, 2, 2, 2, 2);
  const Out o = RunFixed(t, vp, 12345, -12345, 12345, 12345);
  ASSERT_EQ(o.clipped, 0);
  EXPECT_EQ(o.x, -37.0 + 641.0);
  EXPECT_EQ(o.y, 11.0);
  EXPECT_EQ(o.z, 0.75);
}

TEST(ClipFixed, NonPositiveWIsClipped) {
  const Viewport vp{0, 0, 64, 64, 0.0, 1.0};
  const FixedTransform t = Exponents(12, 0, 0, 0, 0);
  EXPECT_EQ(RunFixed(t, vp, 0, 0, 0, 0).clipped, 1);
  // -w <= x <= w cannot hold for w < 0 except x = 0 = ... none: all clipped,
  // also when x = y = z = w (|x| <= w fails) and x = y = z = 0.
  EXPECT_EQ(RunFixed(t, vp, -5, -5, -5, -5).clipped, 1);
  EXPECT_EQ(RunFixed(t, vp, 0, 0, 0, -1).clipped, 1);
  EXPECT_EQ(RunFixed(t, vp, 0, 0, 0, 1).clipped, 0);
  // Clipped vertices are not divided: zeros, but w is still reported.
  const Out o = RunFixed(Exponents(12, 0, 0, 0, 3), vp, 9, 0, 0, -8);
  EXPECT_EQ(o.x, 0.0);
  EXPECT_EQ(o.w, std::ldexp(-8.0, 3 - t.fraction_bits()));
}

// Exponent differences far beyond 64 bits (a tiny object on the view axis,
// or a very narrow view): the shifts must not overflow.
TEST(ClipFixed, HugeExponentDifferences) {
  const Viewport vp{0, 0, 1024, 768, 0.0, 1.0};
  for (int d : {62, 63, 64, 70, 94, 100, 200, 1000}) {
    SCOPED_TRACE(d);
    const int64_t w = (int64_t{1} << 33) - 1;
    // Row x scaled 2^d above w: only X = 0 is inside.
    const FixedTransform big = Exponents(32, d, 0, 0, 0);
    EXPECT_EQ(RunFixed(big, vp, 1, 0, 0, w).clipped, 1);
    EXPECT_EQ(RunFixed(big, vp, int64_t{1} << 30, 0, 0, w).clipped, 1);
    EXPECT_EQ(RunFixed(big, vp, -(int64_t{1} << 33), 0, 0, w).clipped, 1);
    const Out zero = RunFixed(big, vp, 0, 0, 0, w);
    EXPECT_EQ(zero.clipped, 0);
    EXPECT_EQ(zero.x, 512.0);
    // Row x scaled 2^-d below w: everything is inside, at the centre
    // (|quotient| < 2^-d+55 << 1/2).
    const FixedTransform small = Exponents(32, -d, 0, 0, 0);
    for (int64_t x : {int64_t{1}, -(int64_t{1} << 33), (int64_t{1} << 33)}) {
      const Out o = RunFixed(small, vp, x, 0, 0, w);
      EXPECT_EQ(o.clipped, 0) << x;
      EXPECT_EQ(o.x, 512.0) << x;
    }
  }
}

// ------------------------------------------------------ window, exactly --

TEST(DivideFixed, WindowIsTheExactlyRoundedQuotient) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double lsb = std::ldexp(1.0, -kG);
  long double worst_px = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const int n = 2 + int(rng() % 31);
    const int ew = int(rng() % 61) - 30;
    auto pick_d = [&]() {
      const uint64_t kind = rng() % 4;
      if (kind == 0) return 0;
      if (kind == 1) return (rng() % 2 ? 60 : -60) - int(rng() % 3);
      return int(rng() % 121) - 60;
    };
    const int d[3] = {pick_d(), pick_d(), pick_d()};
    const FixedTransform t = Exponents(n, ew + d[0], ew + d[1], ew + d[2], ew);
    const int64_t c_max = (int64_t{1} << (n + 1)) - 1;  // n + 2 bits
    const int64_t w = std::max<int64_t>(
        1, int64_t(std::exp2(unit(rng) * double(n + 1))) + int64_t(rng() % 3) - 1);
    int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      // Largest |C| inside: W / 2^d, or the n + 2-bit range.
      const int128 limit128 = d[a] >= 0 ? int128(w >> d[a])
                                        : int128(w) << -d[a];
      const int64_t limit = int64_t(std::min<int128>(limit128, c_max));
      const uint64_t kind = rng() % 6;
      if (kind == 0) {
        c[a] = limit;
      } else if (kind == 1) {
        c[a] = -limit;
      } else if (kind == 2) {
        c[a] = 0;
      } else {
        c[a] = limit == 0 ? 0
                          : int64_t(rng() % uint64_t(2 * limit + 1)) - limit;
      }
    }
    Viewport vp;
    const uint64_t size_kind = rng() % 4;
    vp.width = size_kind == 0 ? kMaxViewportDim : 1 + int(rng() % kMaxViewportDim);
    vp.height = size_kind == 1 ? kMaxViewportDim : 1 + int(rng() % kMaxViewportDim);
    vp.x = int(rng() % (2 * kMaxViewportDim + 1)) - kMaxViewportDim;
    vp.y = int(rng() % 2001) - 1000;
    vp.depth_near = unit(rng);
    vp.depth_far = rng() % 4 == 0 ? unit(rng) : 1.0;
    const Out o = RunFixed(t, vp, c[0], c[1], c[2], w);
    ASSERT_EQ(o.clipped, 0) << "trial " << trial;
    ASSERT_EQ(o.x, ExactWindow(vp.x, vp.width, c[0], d[0], w)) << "trial " << trial;
    ASSERT_EQ(o.y, ExactWindow(vp.y, vp.height, c[1], d[1], w)) << "trial " << trial;
    ASSERT_EQ(o.w, std::ldexp(double(w), ew - t.fraction_bits()));

    // The one rounding: within 2^-(G+1) px of the exact affine map.
    const long double ndc_x = ldexpl((long double)c[0], d[0]) / w;
    const long double exact_x =
        vp.x + 0.5L * vp.width * (1 + ndc_x);
    const long double err = std::fabs((long double)o.x - exact_x);
    worst_px = std::max(worst_px, err);
    ASSERT_LE(double(err), 0.5 * lsb + 1e-9) << "trial " << trial;

    // Depth: the range quantised to 2^-24 (z_offset, z_scale: 2^-25 each,
    // the scale's times |ndc| <= 1), then one rounding of 2^-25. Bit for bit
    // with the quantised range, and within 3 * 2^-25 of the exact one.
    const int64_t z_scale = std::llround(
        std::ldexp((vp.depth_far - vp.depth_near) * 0.5, kDepthFractionBits));
    const int64_t z_offset = std::llround(
        std::ldexp((vp.depth_far + vp.depth_near) * 0.5, kDepthFractionBits));
    const int128 z_fixed = z_offset + ExactQuotient(z_scale, c[2], d[2], w);
    ASSERT_EQ(o.z, std::ldexp(double(int64_t(z_fixed)), -kDepthFractionBits))
        << "trial " << trial;
    const long double ndc_z = ldexpl((long double)c[2], d[2]) / w;
    const long double exact_z =
        0.5L * ((long double)vp.depth_far + vp.depth_near) +
        0.5L * ((long double)vp.depth_far - vp.depth_near) * ndc_z;
    ASSERT_LE(double(std::fabs((long double)o.z - exact_z)),
              3 * std::ldexp(1.0, -(kDepthFractionBits + 1)) + 1e-15)
        << "trial " << trial;
  }
  RecordProperty("worst_window_error_px", std::to_string(double(worst_px)));
}

// (w_vp/2) 2^G X / W = k + 1/2 exactly: W = w_vp 2^(G+d) j, X = (2k+1) j.
TEST(DivideFixed, TiesRoundAwayFromZero) {
  for (int width : {1, 2, 3, 640, 1023, kMaxViewportDim}) {
    for (int d : {0, 3}) {
      for (int64_t j : {1, 5}) {
        const int64_t w = int64_t(width) * (int64_t{1} << (kG + d)) * j;
        const FixedTransform t = Exponents(32, d, 0, 0, 0);
        const Viewport vp{100, 0, width, 16, 0.0, 1.0};
        for (int64_t k : {int64_t{0}, int64_t{1}, int64_t{17},
                          int64_t{128} * width - 1}) {
          SCOPED_TRACE("width " + std::to_string(width) + " d " +
                       std::to_string(d) + " j " + std::to_string(j) + " k " +
                       std::to_string(k));
          const int64_t x = (2 * k + 1) * j;
          const double centre = 100.0 + 0.5 * width;
          const Out plus = RunFixed(t, vp, x, 0, 0, w);
          const Out minus = RunFixed(t, vp, -x, 0, 0, w);
          ASSERT_EQ(plus.clipped, 0);
          ASSERT_EQ(minus.clipped, 0);
          EXPECT_EQ(plus.x, centre + std::ldexp(double(k + 1), -kG));
          EXPECT_EQ(minus.x, centre - std::ldexp(double(k + 1), -kG));
        }
      }
    }
  }
}

TEST(DivideFixed, OddAndEvenViewportsAndOffsets) {
  // The viewport offset (x + w/2) 2^G is exact for odd sizes too, and the
  // edges land exactly on x and x + width.
  const FixedTransform t = Exponents(20, 0, 0, 0, 0);
  const int64_t w = 1 << 19;
  for (int size : {1, 2, 63, 64, 1001, 4096, kMaxViewportDim}) {
    for (int origin : {-kMaxViewportDim, -1, 0, 7, kMaxViewportDim}) {
      const Viewport vp{origin, origin, size, size, 0.0, 1.0};
      SCOPED_TRACE(std::to_string(size) + " at " + std::to_string(origin));
      EXPECT_EQ(RunFixed(t, vp, -w, w, 0, w).x, double(origin));
      EXPECT_EQ(RunFixed(t, vp, -w, w, 0, w).y, double(origin + size));
      EXPECT_EQ(RunFixed(t, vp, 0, 0, 0, w).x, origin + 0.5 * size);
      EXPECT_EQ(RunFixed(t, vp, w / 2, 0, 0, w).x, origin + 0.75 * size);
    }
  }
}

TEST(DivideFixed, BatchMatchesSingleVerticesAndCountsClipped) {
  std::mt19937_64 rng(7);
  const FixedTransform t = Exponents(16, 1, -2, 0, 0);
  const Viewport vp{3, -4, 333, 222, 0.1, 0.9};
  constexpr size_t kCount = 257;
  std::vector<int64_t> c[4];
  for (auto& v : c) v.resize(kCount);
  for (size_t i = 0; i < kCount; ++i) {
    c[3][i] = int64_t(rng() % 70000) - 1000;
    for (int a = 0; a < 3; ++a) c[a][i] = int64_t(rng() % 200001) - 100000;
  }
  std::vector<double> x(kCount), y(kCount), z(kCount), w(kCount);
  std::vector<uint8_t> clipped(kCount);
  const size_t n_clipped = ClipDivideViewportFixed(
      t, vp, kCount, {c[0].data(), c[1].data(), c[2].data(), c[3].data()},
      {x.data(), y.data(), z.data(), w.data(), clipped.data()});
  size_t expected_clipped = 0;
  for (size_t i = 0; i < kCount; ++i) {
    const Out o = RunFixed(t, vp, c[0][i], c[1][i], c[2][i], c[3][i]);
    EXPECT_EQ(clipped[i], o.clipped);
    EXPECT_EQ(x[i], o.x);
    EXPECT_EQ(y[i], o.y);
    EXPECT_EQ(z[i], o.z);
    EXPECT_EQ(w[i], o.w);
    expected_clipped += o.clipped;
  }
  EXPECT_EQ(n_clipped, expected_clipped);
  EXPECT_GT(expected_clipped, 0u);
  EXPECT_LT(expected_clipped, kCount);
}

// ---------------------------------------------------------- float path --

static_assert(FLT_EVAL_METHOD == 0, "float arithmetic must round to float");

TEST(ClipDivideFloat, ContainmentAtThePlanes) {
  const Viewport vp{0, 0, 100, 100, 0.0, 1.0};
  auto run = [&](float x, float y, float z, float w) {
    Out o;
    ClipDivideViewportFloat(vp, 1, &x, &y, &z, &w,
                            {&o.x, &o.y, &o.z, &o.w, &o.clipped});
    return o.clipped;
  };
  const float w = 3.7f;
  const float beyond = std::nextafter(w, 10.0f);
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.0f, -1.0f}) {
      float c[3] = {0, 0, 0};
      c[axis] = sign * w;
      EXPECT_EQ(run(c[0], c[1], c[2], w), 0);
      c[axis] = sign * beyond;
      EXPECT_EQ(run(c[0], c[1], c[2], w), 1);
    }
  }
  EXPECT_EQ(run(0, 0, 0, 0), 1);
  EXPECT_EQ(run(0, 0, 0, -1), 1);
  EXPECT_EQ(run(0, 0, 0, std::numeric_limits<float>::denorm_min()), 0);
}

TEST(ClipDivideFloat, MatchesFloatArithmetic) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> coord(-10.0f, 10.0f);
  constexpr size_t kCount = 1000;
  std::vector<float> cx(kCount), cy(kCount), cz(kCount), cw(kCount);
  for (size_t i = 0; i < kCount; ++i) {
    cx[i] = coord(rng);
    cy[i] = coord(rng);
    cz[i] = coord(rng);
    cw[i] = coord(rng) + 4.0f;
  }
  const Viewport vp{-13, 21, 1023, 767, 0.2, 0.8};
  std::vector<double> x(kCount), y(kCount), z(kCount), w(kCount);
  std::vector<uint8_t> clipped(kCount);
  const size_t n_clipped = ClipDivideViewportFloat(
      vp, kCount, cx.data(), cy.data(), cz.data(), cw.data(),
      {x.data(), y.data(), z.data(), w.data(), clipped.data()});
  const float sx = 1023.0f / 2, tx = -13.0f + sx;
  const float sy = 767.0f / 2, ty = 21.0f + sy;
  const float sz = float((0.8 - 0.2) * 0.5), tz = float((0.8 + 0.2) * 0.5);
  const double u = std::ldexp(1.0, -24);
  const double gamma4 = 4 * u / (1 - 4 * u);
  size_t expected_clipped = 0;
  for (size_t i = 0; i < kCount; ++i) {
    const bool in = cw[i] > 0 && std::fabs(cx[i]) <= cw[i] &&
                    std::fabs(cy[i]) <= cw[i] && std::fabs(cz[i]) <= cw[i];
    ASSERT_EQ(clipped[i], in ? 0 : 1) << i;
    EXPECT_EQ(w[i], double(cw[i]));
    if (!in) {
      ++expected_clipped;
      continue;
    }
    // One float rounding per statement, in the documented order.
    const float inv = 1.0f / cw[i];
    const float nx = cx[i] * inv, ny = cy[i] * inv, nz = cz[i] * inv;
    const float px = nx * sx, py = ny * sy, pz = nz * sz;
    EXPECT_EQ(x[i], double(px + tx)) << i;
    EXPECT_EQ(y[i], double(py + ty)) << i;
    EXPECT_EQ(z[i], double(pz + tz)) << i;
    // Against the exact map: four roundings (reciprocal, product, scale,
    // offset) on terms of magnitude <= sx + |tx|.
    const long double exact =
        (long double)tx + (long double)sx * cx[i] / (long double)cw[i];
    EXPECT_LE(double(std::fabs((long double)x[i] - exact)),
              gamma4 * (double(sx) + std::fabs(double(tx))));
  }
  EXPECT_EQ(n_clipped, expected_clipped);
}

}  // namespace
}  // namespace vpsim
