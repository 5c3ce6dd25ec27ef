#include "core/fixed_point.h"

#include <cstdio>

#include "core/check.h"

namespace vpsim {

const char* ToString(FixedStatus status) {
  switch (status) {
    case FixedStatus::kOk: return "ok";
    case FixedStatus::kOverflow: return "overflow";
    case FixedStatus::kDivideByZero: return "division by zero";
    case FixedStatus::kBadWidth: return "bit width outside [1, 32]";
  }
  return "unknown";
}

Fixed Fixed::FromRaw(int64_t raw, int bits) {
  VPSIM_CHECK(bits >= kMinFixedBits && bits <= kMaxFixedBits);
  VPSIM_CHECK_MSG(FitsSigned(raw, bits), "raw value does not fit its width");
  return Fixed(raw, bits);
}

std::string Fixed::DebugString() const {
  char text[96];
  std::snprintf(text, sizeof text, "%lld/2^%d (%d bits, %.17g)",
                static_cast<long long>(raw_), bits_ - 1, bits_, ToDouble());
  return text;
}

namespace {

FixedResult Checked(int64_t raw, int bits) {
  if (!FitsSigned(raw, bits)) return {Fixed(), FixedStatus::kOverflow};
  return {Fixed::FromRaw(raw, bits), FixedStatus::kOk};
}

}  // namespace

FixedResult ToFixed(double x, int bits) {
  if (bits < kMinFixedBits || bits > kMaxFixedBits) {
    return {Fixed(), FixedStatus::kBadWidth};
  }
  int64_t raw = 0;
  if (!QuantizeRaw(x, bits - 1, bits, &raw)) {
    return {Fixed(), FixedStatus::kOverflow};
  }
  return {Fixed::FromRaw(raw, bits), FixedStatus::kOk};
}

FixedResult Add(Fixed a, Fixed b) {
  VPSIM_CHECK(a.bits() == b.bits());
  return Checked(a.raw() + b.raw(), a.bits());
}

FixedResult Sub(Fixed a, Fixed b) {
  VPSIM_CHECK(a.bits() == b.bits());
  return Checked(a.raw() - b.raw(), a.bits());
}

FixedResult Mul(Fixed a, Fixed b) {
  VPSIM_CHECK(a.bits() == b.bits());
  // |raw| <= 2^31, so the 2n-bit product fits in 63 bits.
  const int64_t product = a.raw() * b.raw();
  return Checked(RoundShift(product, a.bits() - 1), a.bits());
}

FixedResult Div(Fixed a, Fixed b) {
  VPSIM_CHECK(a.bits() == b.bits());
  if (b.raw() == 0) return {Fixed(), FixedStatus::kDivideByZero};
  // a/b * 2^(n-1) = a_raw * 2^(n-1) / b_raw; the numerator fits in 63 bits.
  const int64_t numerator = a.raw() * (int64_t{1} << (a.bits() - 1));
  return Checked(RoundDiv(numerator, b.raw()), a.bits());
}

}  // namespace vpsim
