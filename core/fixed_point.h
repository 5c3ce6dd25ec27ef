// n-bit fixed-point arithmetic as the paper's §3 defines it.
//
// A value x in [-1, 1) is held in n bits (1 <= n <= 32) of two's complement as
// raw = round(x * 2^(n-1)). The LSB is 2^-(n-1). +1.0 itself is not
// representable (it would need raw = 2^(n-1)); converting it is an overflow,
// reported like every other overflow, never wrapped or clamped.
//
// Rounding is to nearest with ties away from zero, everywhere (conversion and
// the shift back after a product or quotient). It is symmetric about zero, so
// repeated operations carry no bias (temporal coherence, §5.2, relies on this).
//
// Two layers:
//  - raw helpers on int64 (RoundShift, FitsSigned, ...) used by the chip's
//    SoA kernels in their hot loops;
//  - the value type Fixed with checked operations that return a FixedResult,
//    used by tests, the planner and anything not in a hot loop.
// Both are the same arithmetic: Fixed is written in terms of the raw helpers.
#ifndef VPSIM_CORE_FIXED_POINT_H_
#define VPSIM_CORE_FIXED_POINT_H_

#include <cmath>
#include <cstdint>
#include <string>

namespace vpsim {

inline constexpr int kMinFixedBits = 1;
inline constexpr int kMaxFixedBits = 32;

// ---------------------------------------------------------------- raw layer --

// Largest and smallest raw value of an n-bit two's complement integer.
constexpr int64_t MaxRaw(int bits) { return (int64_t{1} << (bits - 1)) - 1; }
constexpr int64_t MinRaw(int bits) { return -(int64_t{1} << (bits - 1)); }
constexpr bool FitsSigned(int64_t v, int bits) {
  return v >= MinRaw(bits) && v <= MaxRaw(bits);
}

// v / 2^shift rounded to nearest, ties away from zero. shift in [0, 62].
// |v| <= 2^62 (Mul's largest product, (-1)*(-1) at 32 bits, is exactly 2^62),
// so neither the negation nor the rounding add can overflow.
constexpr int64_t RoundShift(int64_t v, int shift) {
  if (shift == 0) return v;
  const int64_t half = int64_t{1} << (shift - 1);
  return v >= 0 ? (v + half) >> shift : -((-v + half) >> shift);
}

// num / den rounded to nearest, ties away from zero. den != 0, and neither
// is INT64_MIN (the negation would overflow); Div's largest numerator,
// -1 * 2^31 at 32 bits, is -2^62.
constexpr int64_t RoundDiv(int64_t num, int64_t den) {
  const bool negative = (num < 0) != (den < 0);
  const uint64_t n = num < 0 ? uint64_t(-num) : uint64_t(num);
  const uint64_t d = den < 0 ? uint64_t(-den) : uint64_t(den);
  const uint64_t q = (n + d / 2) / d;  // n, d < 2^63: n + d/2 cannot wrap
  return negative ? -int64_t(q) : int64_t(q);
}

// round(x) to nearest, ties away from zero (as std::llround), for finite
// |x| < 2^62, without llround's library call: the hot loops quantise every
// vertex with it. x - trunc(x) is exact in double, so the tie test is too.
inline int64_t RoundHalfAway(double x) {
  const int64_t t = static_cast<int64_t>(x);  // truncates toward zero
  const double fraction = x - static_cast<double>(t);
  return t + (fraction >= 0.5) - (fraction <= -0.5);
}

// round(x * 2^scale_bits) into *raw if it fits `bits` (in [1, 63]); false
// (and *raw untouched) if x is not finite or the result would not fit.
inline bool QuantizeRaw(double x, int scale_bits, int bits, int64_t* raw) {
  const double scaled = std::ldexp(x, scale_bits);
  // Compare in double before converting: a huge value must not reach llround.
  if (!std::isfinite(scaled) ||
      std::fabs(scaled) >= std::ldexp(1.0, bits)) {
    return false;
  }
  const int64_t r = RoundHalfAway(scaled);
  if (!FitsSigned(r, bits)) return false;
  *raw = r;
  return true;
}

// ------------------------------------------------------------- value layer --

enum class FixedStatus { kOk, kOverflow, kDivideByZero, kBadWidth };
const char* ToString(FixedStatus status);

class Fixed {
 public:
  Fixed() = default;  // 0 in 32 bits

  // raw must fit `bits`; CHECKs otherwise (a bug, not user input).
  static Fixed FromRaw(int64_t raw, int bits);

  int bits() const { return bits_; }
  int64_t raw() const { return raw_; }
  double ToDouble() const { return std::ldexp(double(raw_), -(bits_ - 1)); }
  // Weight of one LSB: 2^-(n-1).
  double lsb() const { return std::ldexp(1.0, -(bits_ - 1)); }

  std::string DebugString() const;

 private:
  Fixed(int64_t raw, int bits) : raw_(raw), bits_(bits) {}
  int64_t raw_ = 0;
  int bits_ = kMaxFixedBits;
};

struct FixedResult {
  Fixed value;
  FixedStatus status = FixedStatus::kOk;
  bool ok() const { return status == FixedStatus::kOk; }
};

// §3.1: x in [-1, 1) to n bits, error <= 1/2 LSB. x >= 1 or x < -1 (after
// rounding), NaN or infinity is kOverflow; n outside [1, 32] is kBadWidth.
FixedResult ToFixed(double x, int bits);

// §3.2: a + b, both n bits (CHECKed equal). Exact; kOverflow if the sum leaves
// [-1, 1). The error of the result is the sum of the operands' errors (<= 1 LSB
// when both are representation errors).
FixedResult Add(Fixed a, Fixed b);
FixedResult Sub(Fixed a, Fixed b);

// §3.3: the 2n-bit product shifted back n-1 bits with rounding. Adds 1/2 LSB of
// generated error to the propagated |a e_b + b e_a + e_a e_b| (exact; the
// paper keeps the first-order |a| e_b + |b| e_a). With representation errors
// (<= 1/2 LSB) the total is <= 1/2 + (|a| + |b|)/2 + 2^-(n+1) LSB, which is
// reached: up to 1.5 LSB near +-1, not the paper's 1. Only (-1) * (-1) can
// overflow.
FixedResult Mul(Fixed a, Fixed b);

// §3.4: a / b for the homogeneous divide, rounded to nearest. kOverflow when
// the rounded quotient leaves [-1, 1): |a/b| > 1, a == b, and quotients
// within 1/2 LSB below +1; a == -b gives exactly -1. So a vertex inside the
// view volume (|x| <= w) overflows when x == w, and may when x is within an
// LSB of w. b == 0 is kDivideByZero. Generated error 1/2 LSB; propagated,
// exactly, |e_a b - a e_b| / (|b| |b_q|), b_q the quantised divisor (values,
// not raws). The paper's first-order e_a / |b| + |a| e_b / b^2 has b^2 for
// |b| |b_q|, so it is low by up to a factor 1 + (1/2 LSB) / |b_q| when
// quantising shrank b: it fails for divisors of a few LSBs. With |a| <= |b|
// the paper's final form, 1 + 1/|b| LSB, holds.
FixedResult Div(Fixed a, Fixed b);

}  // namespace vpsim

#endif  // VPSIM_CORE_FIXED_POINT_H_
