#include "chip_model/transform_unit.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

// The output stage every fixed-point transform below ends in: a row's sum,
// which has 2(n-1) fraction bits, rounded to the clip coordinate's
// F = n - 1 + X (for n - 1 < X the shift is to the left, and exact), plus
// the translation raw, which is already at the output resolution.
class ClipOutput {
 public:
  explicit ClipOutput(const FixedTransform& t) {
    const int shift = t.bits - 1 - kClipExtraFractionBits;
    left_ = shift < 0 ? -shift : 0;
    right_ = shift > 0 ? shift : 0;
  }
  int64_t operator()(int64_t sum, int64_t translation) const {
    return RoundShift(sum * (int64_t{1} << left_), right_) + translation;
  }

 private:
  int left_;
  int right_;
};

int64_t Magnitude(int64_t c) { return c < 0 ? -c : c; }

}  // namespace

FixedTransform QuantizeTransform(const double clip_from_normalized[16],
                                 int bits) {
  VPSIM_CHECK(bits >= 2 && bits <= kMaxFixedBits);
  FixedTransform t;
  t.bits = bits;
  // s folds the vertex encoding u = q / (2^(n-1) - 1) into the matrix.
  const double one = std::ldexp(1.0, bits - 1);
  const double s = one / (one - 1.0);
  for (int row = 0; row < 4; ++row) {
    double a[3];
    double abs_sum = 0;
    for (int col = 0; col < 3; ++col) {
      a[col] = clip_from_normalized[col * 4 + row] * s;
      VPSIM_CHECK_MSG(std::isfinite(a[col]), "non-finite transform entry");
      abs_sum += std::fabs(a[col]);
    }
    const double translation = clip_from_normalized[12 + row];
    VPSIM_CHECK_MSG(std::isfinite(translation), "non-finite transform entry");
    // Smallest e with sum |A| <= 2^e, then one more wherever rounding an entry
    // up would reach 2^(n-1), which n bits cannot hold, or the translation
    // would not fit kTranslationRawBits.
    int e = abs_sum > 0 ? int(std::ceil(std::log2(abs_sum))) : 0;
    while (std::ldexp(1.0, e) < abs_sum) ++e;
    for (;;) {
      bool fits = QuantizeRaw(std::ldexp(translation, -e), t.fraction_bits(),
                              kTranslationRawBits, &t.m[row][3]);
      for (int col = 0; col < 3 && fits; ++col) {
        fits = QuantizeRaw(std::ldexp(a[col], -e), bits - 1, bits, &t.m[row][col]);
      }
      if (fits) break;
      ++e;
    }
    t.exponent[row] = e;
    t.row_abs_sum[row] = std::ldexp(abs_sum, -e);
  }
  return t;
}

int64_t TransformFixed(const FixedTransform& t, size_t count, const int32_t* qx,
                       const int32_t* qy, const int32_t* qz,
                       const FixedClipBatch& out) {
  const ClipOutput clip(t);
  int64_t* const dst[4] = {out.x, out.y, out.z, out.w};
  int64_t largest = 0;
  // |sum| <= 2^(n-1) * sum |m_ij| <= 2^(2n-2) + 2^n < 2^63 for n <= 32, so
  // int64 holds every partial sum exactly (and shifted left for n <= 4); the
  // translation raw is added at the output resolution.
  for (int row = 0; row < 4; ++row) {
    const int64_t m0 = t.m[row][0], m1 = t.m[row][1], m2 = t.m[row][2],
                  translation = t.m[row][3];
    int64_t* d = dst[row];
    int64_t row_largest = 0;
    for (size_t i = 0; i < count; ++i) {
      const int64_t sum = m0 * qx[i] + m1 * qy[i] + m2 * qz[i];
      const int64_t c = clip(sum, translation);
      d[i] = c;
      row_largest = std::max(row_largest, Magnitude(c));
    }
    largest = std::max(largest, row_largest);
  }
  return largest;
}

int64_t TransformFixedFromCentre(const FixedTransform& t, const int32_t centre[3],
                                 size_t count, const int32_t* dx, const int32_t* dy,
                                 const int32_t* dz, const FixedClipBatch& out) {
  const ClipOutput clip(t);
  int64_t* const dst[4] = {out.x, out.y, out.z, out.w};
  int64_t largest = 0;
  for (int row = 0; row < 4; ++row) {
    // Unsigned: wrap-around is defined, and the final sum is exact (above).
    const uint64_t m0 = uint64_t(t.m[row][0]), m1 = uint64_t(t.m[row][1]),
                   m2 = uint64_t(t.m[row][2]);
    const int64_t translation = t.m[row][3];
    const uint64_t at_centre = m0 * uint64_t(int64_t(centre[0])) +
                               m1 * uint64_t(int64_t(centre[1])) +
                               m2 * uint64_t(int64_t(centre[2]));
    int64_t* d = dst[row];
    int64_t row_largest = 0;
    for (size_t i = 0; i < count; ++i) {
      const uint64_t wrapped = at_centre + m0 * uint64_t(int64_t(dx[i])) +
                               m1 * uint64_t(int64_t(dy[i])) +
                               m2 * uint64_t(int64_t(dz[i]));
      const int64_t sum = int64_t(wrapped);  // C++20: modular conversion
      const int64_t c = clip(sum, translation);
      d[i] = c;
      row_largest = std::max(row_largest, Magnitude(c));
    }
    largest = std::max(largest, row_largest);
  }
  return largest;
}

void RowSums(const FixedTransform& t, size_t count, const int32_t* qx, const int32_t* qy,
             const int32_t* qz, int64_t* const sums[4]) {
  for (int row = 0; row < 4; ++row) {
    const int64_t m0 = t.m[row][0], m1 = t.m[row][1], m2 = t.m[row][2];
    int64_t* s = sums[row];
    for (size_t i = 0; i < count; ++i) s[i] = m0 * qx[i] + m1 * qy[i] + m2 * qz[i];
  }
}

void UpdateRowSums(const FixedTransform& t, const int64_t previous[4][3], size_t count,
                   const int32_t* qx, const int32_t* qy, const int32_t* qz,
                   int64_t* const sums[4]) {
  for (int row = 0; row < 4; ++row) {
    // Unsigned: wrap-around is defined, and the final sum is exact (header).
    const uint64_t d0 = uint64_t(t.m[row][0] - previous[row][0]),
                   d1 = uint64_t(t.m[row][1] - previous[row][1]),
                   d2 = uint64_t(t.m[row][2] - previous[row][2]);
    int64_t* s = sums[row];
    for (size_t i = 0; i < count; ++i) {
      const uint64_t updated = uint64_t(s[i]) + d0 * uint64_t(int64_t(qx[i])) +
                               d1 * uint64_t(int64_t(qy[i])) + d2 * uint64_t(int64_t(qz[i]));
      s[i] = int64_t(updated);  // C++20: modular conversion
    }
  }
}

int64_t ClipFromRowSums(const FixedTransform& t, size_t count, const int64_t* const sums[4],
                        const FixedClipBatch& out) {
  const ClipOutput clip(t);
  int64_t* const dst[4] = {out.x, out.y, out.z, out.w};
  int64_t largest = 0;
  for (int row = 0; row < 4; ++row) {
    const int64_t translation = t.m[row][3];
    const int64_t* s = sums[row];
    int64_t* d = dst[row];
    for (size_t i = 0; i < count; ++i) {
      const int64_t c = clip(s[i], translation);
      d[i] = c;
      largest = std::max(largest, Magnitude(c));
    }
  }
  return largest;
}

int64_t ClipFromCentreRowSums(const FixedTransform& t,
                              const int64_t centre_sums[4], size_t count,
                              const int64_t* const delta_sums[4],
                              const FixedClipBatch& out) {
  const ClipOutput clip(t);
  int64_t* const dst[4] = {out.x, out.y, out.z, out.w};
  int64_t largest = 0;
  for (int row = 0; row < 4; ++row) {
    const int64_t translation = t.m[row][3];
    const uint64_t centre = uint64_t(centre_sums[row]);
    const int64_t* s = delta_sums[row];
    int64_t* d = dst[row];
    for (size_t i = 0; i < count; ++i) {
      const int64_t sum =
          int64_t(centre + uint64_t(s[i]));  // C++20: modular conversion
      const int64_t c = clip(sum, translation);
      d[i] = c;
      largest = std::max(largest, Magnitude(c));
    }
  }
  return largest;
}

FloatTransform ToFloatTransform(const double clip_from_object[16]) {
  FloatTransform t;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      t.m[row][col] = static_cast<float>(clip_from_object[col * 4 + row]);
    }
  }
  return t;
}

void TransformFloat(const FloatTransform& t, size_t count, const float* x,
                    const float* y, const float* z, float* cx, float* cy,
                    float* cz, float* cw) {
  float* const dst[4] = {cx, cy, cz, cw};
  for (int row = 0; row < 4; ++row) {
    const float m0 = t.m[row][0], m1 = t.m[row][1], m2 = t.m[row][2],
                m3 = t.m[row][3];
    float* d = dst[row];
    for (size_t i = 0; i < count; ++i) {
      d[i] = ((m0 * x[i] + m1 * y[i]) + m2 * z[i]) + m3;
    }
  }
}

}  // namespace vpsim
