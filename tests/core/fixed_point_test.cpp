// The per-operation error bounds of the paper's §3 for the n-bit fixed-point
// type: exhaustively for n <= 10 (every pair of raw operands, and for the
// bounds with quantised operands every corner of the operands' rounding
// intervals), on 10^6 random cases per operation for n in 11..32.
//
// Units. s = 2^(n-1) is the scale: a raw R stands for the value R/s, one LSB is
// 1/s, and errors are in LSBs. A real operand a is written in raw units (a*s)
// on a grid of 2^-kGridBits LSB: a*s = a_grid / 2^kGridBits, which a double
// holds exactly.
//
// Every verdict is exact: each bound "error <= bound" is multiplied through by
// its denominators into a comparison of 128-bit integers, so no tolerance is
// involved. The errors are also converted to double, only to report the
// worst case (printed when VPSIM_PRINT_WORST is set, and recorded as test
// properties in the XML output).
#include "core/fixed_point.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <utility>

namespace vpsim {
namespace {

__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 Uint128;

constexpr int kGridBits = 12;
constexpr int64_t kGridLsb = int64_t{1} << kGridBits;  // one LSB on the grid
constexpr int64_t kGridHalf = kGridLsb / 2;
constexpr int kRandomCases = 1'000'000;

int64_t Scale(int bits) { return int64_t{1} << (bits - 1); }
Int128 Abs(Int128 v) { return v < 0 ? -v : v; }
// For the report only; inline, where the compiler's 128-bit conversion is a
// library call that would dominate the sweeps.
double AsDouble(Int128 v) {
  const auto high = static_cast<int64_t>(v >> 64);
  const auto low = static_cast<uint64_t>(v);
  return static_cast<double>(high) * 0x1p64 + static_cast<double>(low);
}
double GridToDouble(int64_t grid, int bits) {
  // An exact power-of-two scale; a multiply, not ldexp, in the hot loops.
  const double unit =
      1.0 / static_cast<double>(int64_t{1} << (bits - 1 + kGridBits));
  return static_cast<double>(grid) * unit;
}
Fixed Raw(int64_t raw, int bits) { return Fixed::FromRaw(raw, bits); }

std::string WidthName(const testing::TestParamInfo<int>& info) {
  return "Bits" + std::to_string(info.param);
}

std::string Operands(int64_t a, int64_t b) {
  return "a=" + std::to_string(a) + " b=" + std::to_string(b);
}

// Verdicts of one bound over a sweep. Failures are counted and the first few
// reported in full; the worst error (in LSBs) is kept for the report.
class BoundTally {
 public:
  // `must_hold` false: a bound the implementation is not expected to meet
  // (the paper's, where it is wrong); violations are counted, not failures.
  BoundTally(std::string bound, int bits, bool must_hold = true)
      : bound_(std::move(bound)), bits_(bits), must_hold_(must_hold) {}
  BoundTally(const BoundTally&) = delete;
  BoundTally& operator=(const BoundTally&) = delete;

  ~BoundTally() {
    if (must_hold_) {
      EXPECT_EQ(violations_, 0)
          << violations_ << " of " << cases_ << " cases break: " << bound_;
    }
    if (!measured_) return;
    char line[512];
    std::snprintf(line, sizeof line,
                  "%2d bits: max error %.9g LSB (bound there %.9g), "
                  "max error/bound %.9g, %lld cases, %lld violations%s",
                  bits_, max_error_, bound_at_max_, max_ratio_,
                  static_cast<long long>(cases_),
                  static_cast<long long>(violations_),
                  attained_ ? ", bound attained" : "");
    testing::Test::RecordProperty(bound_, line);
    if (std::getenv("VPSIM_PRINT_WORST") != nullptr) {
      std::printf("[  worst   ] %s\n             %s\n", bound_.c_str(), line);
    }
  }

  // A yes/no requirement (status, exactness, tie direction).
  template <typename Describe>
  void Require(bool holds, Describe&& describe) {
    ++cases_;
    if (!holds) Violation(describe);
  }

  // error <= bound, both multiplied by the positive integer `scale`:
  // lhs = error * scale, rhs = bound * scale.
  template <typename Describe>
  void Check(Int128 lhs, Int128 rhs, Int128 scale, Describe&& describe) {
    const double inverse_scale = 1.0 / AsDouble(scale);
    Measure(lhs <= rhs, lhs == rhs, AsDouble(lhs) * inverse_scale,
            AsDouble(rhs) * inverse_scale, describe);
  }

  template <typename Describe>
  void Measure(bool holds, bool attained, double error, double bound,
               Describe&& describe) {
    ++cases_;
    measured_ = true;
    attained_ = attained_ || attained;
    if (error > max_error_) {
      max_error_ = error;
      bound_at_max_ = bound;
    }
    if (error > max_ratio_ * bound && bound > 0) max_ratio_ = error / bound;
    if (!holds) Violation(describe);
  }

  int64_t violations() const { return violations_; }
  bool attained() const { return attained_; }
  double max_error() const { return max_error_; }

 private:
  template <typename Describe>
  void Violation(Describe&& describe) {
    ++violations_;
    if (must_hold_ && violations_ <= 5) {
      ADD_FAILURE() << bound_ << " (" << bits_ << " bits): " << describe();
    }
  }

  std::string bound_;
  int bits_;
  bool must_hold_;
  int64_t cases_ = 0;
  int64_t violations_ = 0;
  bool measured_ = false;
  bool attained_ = false;
  double max_error_ = 0;
  double bound_at_max_ = 0;
  double max_ratio_ = 0;
};

// ------------------------------------------------------ per-case checks --

// §3.1 for one double x. x*s is exact (a power-of-two scale), and so are the
// comparisons with R +- 1/2; |R - x*s| is exact whenever it is near 1/2
// (Sterbenz), so the verdict is exact. In range exactly when x*s rounds (ties
// away from zero) into [-s, s): -s - 1/2 < x*s < s - 1/2.
struct ConversionTallies {
  explicit ConversionTallies(int bits)
      : status("ToFixed: ok iff x rounds into range, else kOverflow", bits),
        error("ToFixed: |R - x| <= 1/2 LSB, ties away from zero", bits) {}
  BoundTally status;
  BoundTally error;
};

void CheckConversion(double x, int bits, ConversionTallies& t) {
  const auto s = static_cast<double>(Scale(bits));
  const double xs = x * s;
  const FixedResult r = ToFixed(x, bits);
  auto describe = [&] {
    char text[160];
    std::snprintf(text, sizeof text, "x=%.17g -> %s (%s)", x,
                  r.value.DebugString().c_str(), ToString(r.status));
    return std::string(text);
  };
  const bool in_range = xs > -s - 0.5 && xs < s - 0.5;  // false for NaN
  if (!in_range) {
    t.status.Require(r.status == FixedStatus::kOverflow, describe);
    return;
  }
  t.status.Require(r.ok() && r.value.bits() == bits, describe);
  if (!r.ok()) return;
  const double raw = static_cast<double>(r.value.raw());
  const double error = std::fabs(raw - xs);
  const bool tie_away = error < 0.5 || std::fabs(raw) > std::fabs(xs);
  t.error.Measure(raw >= xs - 0.5 && raw <= xs + 0.5 && tie_away, error == 0.5,
                  error, 0.5, describe);
  t.error.Require(r.value.ToDouble() == raw / s, describe);  // exact
}

// §3.2 on raws: the sum is exact, and kOverflow exactly when the true sum
// leaves [-s, s); it never wraps.
void CheckAddRaw(int64_t a, int64_t b, int bits, bool subtract, BoundTally& t) {
  const int64_t s = Scale(bits);
  const int64_t exact = subtract ? a - b : a + b;
  const FixedResult r = subtract ? Sub(Raw(a, bits), Raw(b, bits))
                                 : Add(Raw(a, bits), Raw(b, bits));
  auto describe = [&] {
    return Operands(a, b) + " -> " + r.value.DebugString() + " (" +
           ToString(r.status) + ")";
  };
  if (exact < -s || exact >= s) {
    t.Require(r.status == FixedStatus::kOverflow, describe);
  } else {
    t.Require(r.ok() && r.value.bits() == bits && r.value.raw() == exact,
              describe);
  }
}

// §3.2 with quantised operands: real a, b; A, B their quantised raws
// (|A - a|, |B - b| <= 1/2 LSB). The sum is exact, so its error is the sum of
// the representation errors: |R - (a + b)| <= 1/2 + 1/2 = 1 LSB. On the grid:
// |R*2^G - (a_grid + b_grid)| <= 2^G.
void CheckAddQuantised(int64_t a_grid, int64_t b_grid, int64_t a, int64_t b,
                       int bits, bool subtract, BoundTally& t) {
  const FixedResult r = subtract ? Sub(Raw(a, bits), Raw(b, bits))
                                 : Add(Raw(a, bits), Raw(b, bits));
  if (!r.ok()) return;  // CheckAddRaw judges the status
  const Int128 real =
      subtract ? Int128{a_grid} - b_grid : Int128{a_grid} + b_grid;
  t.Check(
      Abs(Int128{r.value.raw()} * kGridLsb - real), kGridLsb, kGridLsb, [&] {
        return "grid " + Operands(a_grid, b_grid) + " raws " + Operands(a, b);
      });
}

// §3.3 on raws: R = round(A*B / s), so |R - AB/s| <= 1/2 LSB (the generated
// error), i.e. |2Rs - 2AB| <= s; ties away from zero, and Mul(-a, b) ==
// -Mul(a, b). Only (-1)*(-1) = +1 is out of range.
struct MulTallies {
  explicit MulTallies(int bits)
      : status("Mul: kOverflow iff (-1)*(-1), symmetric, ties away", bits),
        error("Mul: |R - ab| <= 1/2 LSB (exact product of the operands)",
              bits) {}
  BoundTally status;
  BoundTally error;
};

void CheckMulRaw(int64_t a, int64_t b, int bits, MulTallies& t) {
  const int64_t s = Scale(bits);
  const FixedResult r = Mul(Raw(a, bits), Raw(b, bits));
  auto describe = [&] {
    return Operands(a, b) + " -> " + r.value.DebugString() + " (" +
           ToString(r.status) + ")";
  };
  if (a == -s && b == -s) {
    t.status.Require(r.status == FixedStatus::kOverflow, describe);
    return;
  }
  t.status.Require(r.ok() && r.value.bits() == bits, describe);
  if (!r.ok()) return;
  const Int128 product = Int128{a} * b;
  const Int128 twice_error = Abs(2 * Int128{r.value.raw()} * s - 2 * product);
  t.error.Check(twice_error, s, 2 * s, describe);
  if (twice_error == s) {  // a tie: must have gone away from zero
    t.status.Require(Abs(Int128{r.value.raw()} * s) > Abs(product), describe);
  }
  if (a != -s) {
    const FixedResult negated = Mul(Raw(-a, bits), Raw(b, bits));
    t.status.Require(negated.ok() && negated.value.raw() == -r.value.raw(),
                     describe);
  }
}

// §3.3 with quantised operands. With A = a + alpha, B = b + beta (raw units,
// |alpha|, |beta| <= 1/2):
//   AB - ab = a*beta + b*alpha + alpha*beta,
// and R is AB/s rounded, so
//   |R - ab/s| <= 1/2 + (|a| + |b|)/(2s) + 1/(4s)  LSB.
// The middle term is the paper's propagated error, (1/2 2^(n-1) + 1/2 2^(n-1))
// / 2^(n-1) = 1 at |a| = |b| = 1, written for the actual operands; the 1/2 is
// the error the rounding shift generates, which the paper's "= 1" leaves out;
// 1/(4s) = 2^-(n+1) is the second-order alpha*beta its first-order analysis
// drops. Near +-1 the bound is 1.5 LSB + 2^-(n+1): "one bit lost" holds in the
// sense error < 2 LSB, not error <= 1 LSB. The bound is attained (a = A - 1/2,
// b = B - 1/2 with AB/s a tie), which the exhaustive sweep checks.
// Multiplied by 4 s 2^(2G):
//   |4 R s 2^(2G) - 4 a_grid b_grid|
//       <= 2 s 2^(2G) + 2 2^G (|a_grid| + |b_grid|) + 2^(2G).
void CheckMulQuantised(int64_t a_grid, int64_t b_grid, int64_t a, int64_t b,
                       int bits, BoundTally& t) {
  const FixedResult r = Mul(Raw(a, bits), Raw(b, bits));
  if (!r.ok()) return;  // CheckMulRaw judges the status
  const Int128 s = Scale(bits);
  const Int128 g2 = Int128{kGridLsb} * kGridLsb;
  const Int128 lhs =
      Abs(4 * Int128{r.value.raw()} * s * g2 - 4 * Int128{a_grid} * b_grid);
  const Int128 rhs =
      2 * s * g2 + 2 * Int128{kGridLsb} * (Abs(a_grid) + Abs(b_grid)) + g2;
  t.Check(lhs, rhs, 4 * s * g2, [&] {
    return "grid " + Operands(a_grid, b_grid) + " raws " + Operands(a, b) +
           " -> " + r.value.DebugString();
  });
}

// §3.4 on raws: R = round(A s / B), so |R - sA/B| <= 1/2 LSB, i.e.
// |2RB - 2As| <= |B|; ties away from zero; symmetric in both signs.
// B == 0 is kDivideByZero. kOverflow exactly when As/B rounds outside
// [-s, s), i.e. unless -s - 1/2 < As/B < s - 1/2. In particular |a/b| > 1 and
// a == b overflow; a == -b gives exactly -1, which is representable.
struct DivTallies {
  explicit DivTallies(int bits)
      : status("Div: status (b=0, overflow iff rounds out), symmetric, ties",
               bits),
        error("Div: |R - a/b| <= 1/2 LSB (exact quotient of the operands)",
              bits) {}
  BoundTally status;
  BoundTally error;
};

void CheckDivRaw(int64_t a, int64_t b, int bits, DivTallies& t) {
  const int64_t s = Scale(bits);
  const FixedResult r = Div(Raw(a, bits), Raw(b, bits));
  auto describe = [&] {
    return Operands(a, b) + " -> " + r.value.DebugString() + " (" +
           ToString(r.status) + ")";
  };
  if (b == 0) {
    t.status.Require(r.status == FixedStatus::kDivideByZero, describe);
    return;
  }
  const Int128 abs_b = Abs(b);
  // 2As/B * |B| = 2As*sign(B), compared with (-2s - 1)|B| and (2s - 1)|B|.
  const Int128 twice_num = 2 * Int128{a} * s * (b < 0 ? -1 : 1);
  const bool in_range = twice_num > -(2 * Int128{s} + 1) * abs_b &&
                        twice_num < (2 * Int128{s} - 1) * abs_b;
  if (Abs(a) > abs_b || a == b) {
    t.status.Require(!in_range, describe);  // the header's contract
  }
  if (!in_range) {
    t.status.Require(r.status == FixedStatus::kOverflow, describe);
    return;
  }
  t.status.Require(r.ok() && r.value.bits() == bits, describe);
  if (!r.ok()) return;
  const Int128 quotient_raw = r.value.raw();
  const Int128 twice_error = Abs(2 * quotient_raw * b - 2 * Int128{a} * s);
  t.error.Check(twice_error, abs_b, 2 * abs_b, describe);
  if (twice_error == abs_b) {  // a tie: must have gone away from zero
    t.status.Require(Abs(quotient_raw * b) > Abs(Int128{a} * s), describe);
  }
  if (a == -b) t.status.Require(r.value.raw() == -s, describe);
  if (r.value.raw() == -s) return;  // +1, the negated quotient, overflows
  if (a != -s) {
    const FixedResult negated = Div(Raw(-a, bits), Raw(b, bits));
    t.status.Require(negated.ok() && negated.value.raw() == -r.value.raw(),
                     describe);
  }
  if (b != -s) {
    const FixedResult negated = Div(Raw(a, bits), Raw(-b, bits));
    t.status.Require(negated.ok() && negated.value.raw() == -r.value.raw(),
                     describe);
  }
}

// §3.4 with quantised operands. With A = a + alpha, B = b + beta (raw units,
// |alpha|, |beta| <= 1/2), exactly, without linearising:
//   A/B - a/b = (alpha b - a beta) / (b B),
// so, with the 1/2 LSB the rounding generates,
//   (i)   |R - s a/b| <= 1/2 + s/(2|B|) + s|a|/(2|b||B|).
// The paper linearises (partial derivatives at b), which puts b^2 where the
// exact form has |b||B|; in values its bound is 1/2 + (1/2)/|b| + |a|(1/2)/b^2
// (with 1/2 generated: we round where the paper truncates), in raw units
//   (ii)  |R - s a/b| <= 1/2 + s/(2|b|) + s|a|/(2 b^2).
// Its propagated part is (i)'s times |B|/|b|, so (ii) follows from (i) when
// quantising b did not shrink it (|B| >= |b|); when it did, (ii) can fail, by
// up to a factor 1 + 1/(2|B|) in the propagated part, i.e. for small |b|.
// For |a| <= |b| (a vertex in the view volume) the paper's final form is
//   (iii) |R - s a/b| <= 1 + s/|b|,  in values 1 + 1/|b|.
// Multiplied through (a = a_grid / 2^G, b = b_grid / 2^G):
//   (i)   2|B||R b_grid - s a_grid| <= |b_grid||B| + s|b_grid| + s|a_grid|
//   (ii)  2|b_grid||R b_grid - s a_grid|
//             <= b_grid^2 + s 2^G |b_grid| + s 2^G |a_grid|
//   (iii) |R b_grid - s a_grid| <= |b_grid| + s 2^G
struct DivQuantisedTallies {
  explicit DivQuantisedTallies(int bits)
      : exact("Div quantised (i): <= 1/2 + s/(2|B|) + s|a|/(2|b||B|)", bits),
        paper_held(
            "Div quantised (ii), paper's first order, where |B| >= |b|: "
            "<= 1/2 + s/(2|b|) + s|a|/(2b^2)",
            bits),
        paper_shrunk(
            "Div quantised (ii), paper's first order, where |B| < |b| "
            "(not expected to hold)",
            bits, /*must_hold=*/false),
        paper_final(
            "Div quantised (iii), paper's final form, |a| <= |b|: "
            "<= 1 + s/|b|",
            bits) {}
  BoundTally exact;
  BoundTally paper_held;
  BoundTally paper_shrunk;
  BoundTally paper_final;
};

void CheckDivQuantised(int64_t a_grid, int64_t b_grid, int64_t a, int64_t b,
                       int bits, DivQuantisedTallies& t) {
  if (b == 0) return;  // CheckDivRaw judges the status
  const FixedResult r = Div(Raw(a, bits), Raw(b, bits));
  if (!r.ok()) return;
  const Int128 s = Scale(bits);
  const Int128 abs_a = Abs(a_grid);
  const Int128 abs_b = Abs(b_grid);
  const Int128 abs_quantised_b = Abs(b);
  const Int128 diff = Abs(Int128{r.value.raw()} * b_grid - s * a_grid);
  auto describe = [&] {
    return "grid " + Operands(a_grid, b_grid) + " raws " + Operands(a, b) +
           " -> " + r.value.DebugString();
  };
  t.exact.Check(2 * abs_quantised_b * diff,
                abs_b * abs_quantised_b + s * abs_b + s * abs_a,
                2 * abs_b * abs_quantised_b, describe);
  BoundTally& paper =
      abs_quantised_b * kGridLsb >= abs_b ? t.paper_held : t.paper_shrunk;
  paper.Check(2 * abs_b * diff,
              abs_b * abs_b + s * kGridLsb * abs_b + s * kGridLsb * abs_a,
              2 * abs_b * abs_b, describe);
  if (abs_a <= abs_b) {
    t.paper_final.Check(diff, abs_b + s * kGridLsb, abs_b, describe);
  }
}

// ------------------------------------------------------ operand sources --

// Fixed-seed random operands for one width.
class RandomOperands {
 public:
  RandomOperands(int bits, uint64_t salt)
      : bits_(bits), rng_(0x9e3779b97f4a7c15ULL * uint64_t(bits) + salt) {}

  std::mt19937_64& rng() { return rng_; }

  // Uniform in [lo, hi] from one draw (multiply-shift; the bias, below
  // 2^-30 here, does not matter for a test's operands).
  int64_t Uniform(int64_t lo, int64_t hi) {
    const auto span = static_cast<uint64_t>(hi - lo) + 1;
    const auto scaled = static_cast<Uint128>(rng_()) * span;
    return lo + static_cast<int64_t>(static_cast<uint64_t>(scaled >> 64));
  }
  int64_t Raw() { return Uniform(MinRaw(bits_), MaxRaw(bits_)); }
  // Magnitudes spread over all bit lengths, so small operands (where the
  // division bound is largest) are common.
  int64_t RawAnyMagnitude() { return Raw() >> Uniform(0, bits_ - 1); }

  // A real operand near raw `raw`, on the grid: a quarter exactly at +-1/2 LSB
  // (the worst case of the bounds), a quarter a grid step inside, the rest
  // uniform over the rounding interval.
  int64_t GridNear(int64_t raw) {
    const int64_t centre = raw * kGridLsb;
    const uint64_t pick = rng_();
    const int64_t sign = (pick & 4) != 0 ? 1 : -1;
    switch (pick & 3) {
      case 0:
        return centre + sign * kGridHalf;
      case 1:
        return centre + sign * (kGridHalf - 1);
      default:
        return centre + Uniform(-kGridHalf, kGridHalf);
    }
  }

  // A real operand drawn with GridNear and quantised with ToFixed; false if
  // it lies outside the representable range.
  bool Quantised(int64_t raw, int64_t* grid, int64_t* quantised) {
    *grid = GridNear(raw);
    const FixedResult r = ToFixed(GridToDouble(*grid, bits_), bits_);
    if (!r.ok()) return false;
    *quantised = r.value.raw();
    // §3.1 on the grid: |R 2^G - grid| <= 2^G / 2.
    EXPECT_LE(std::abs(*quantised * kGridLsb - *grid), kGridHalf)
        << "grid " << *grid << " bits " << bits_;
    return true;
  }

 private:
  int bits_;
  std::mt19937_64 rng_;
};

// Offsets (grid units) of the real operands tried around every raw in the
// exhaustive sweeps: both ends of the rounding interval (its closure; the
// bounds are continuous) and its centre. For Add, Mul and the division bounds
// (i) and (iii), error minus bound is convex along each operand (in 1/b for
// the divisor) on each side of 0, so its maximum over the box is at these
// points and the sweep proves the bound for every real operand; (ii) where
// |B| >= |b| follows from (i).
constexpr int64_t kCorners[] = {-kGridHalf, 0, kGridHalf};

// ---------------------------------------------------------- raw helpers --

static_assert(MaxRaw(1) == 0 && MinRaw(1) == -1);
static_assert(MaxRaw(32) == 2147483647 && MinRaw(32) == -2147483648LL);
static_assert(FitsSigned(MaxRaw(10), 10) && !FitsSigned(MaxRaw(10) + 1, 10));
static_assert(FitsSigned(MinRaw(10), 10) && !FitsSigned(MinRaw(10) - 1, 10));
static_assert(RoundShift(3, 1) == 2 && RoundShift(-3, 1) == -2);
static_assert(RoundDiv(-5, 2) == -3 && RoundDiv(5, -2) == -3);

// Reference: v / 2^shift rounded half away from zero, in 128 bits.
int64_t ReferenceRoundShift(int64_t v, int shift) {
  const Int128 magnitude = Abs(v);
  const Int128 q = (2 * magnitude + (Int128{1} << shift)) >> (shift + 1);
  return static_cast<int64_t>(v < 0 ? -q : q);
}

int64_t ReferenceRoundDiv(int64_t num, int64_t den) {
  const Int128 n = Abs(num), d = Abs(den);
  const Int128 q = (2 * n + d) / (2 * d);
  return static_cast<int64_t>((num < 0) != (den < 0) ? -q : q);
}

TEST(RoundShiftTest, TiesAwayFromZero) {
  EXPECT_EQ(RoundShift(1, 1), 1);    // 0.5
  EXPECT_EQ(RoundShift(-1, 1), -1);  // -0.5
  EXPECT_EQ(RoundShift(3, 1), 2);    // 1.5
  EXPECT_EQ(RoundShift(-3, 1), -2);
  EXPECT_EQ(RoundShift(5, 1), 3);  // 2.5: not to even
  EXPECT_EQ(RoundShift(-5, 1), -3);
  EXPECT_EQ(RoundShift(6, 2), 2);  // 1.5
  EXPECT_EQ(RoundShift(5, 2), 1);  // 1.25
  EXPECT_EQ(RoundShift(7, 2), 2);  // 1.75
  EXPECT_EQ(RoundShift(-6, 2), -2);
  EXPECT_EQ(RoundShift(-5, 2), -1);
  EXPECT_EQ(RoundShift(-7, 2), -2);
  EXPECT_EQ(RoundShift(-2, 2), -1);  // -0.5
  EXPECT_EQ(RoundShift(-1, 2), 0);   // -0.25
}

TEST(RoundShiftTest, ShiftZeroIsIdentity) {
  for (int64_t v : {int64_t{0}, int64_t{1}, int64_t{-1}, int64_t{12345},
                    (int64_t{1} << 62) - 1, -((int64_t{1} << 62) - 1)}) {
    EXPECT_EQ(RoundShift(v, 0), v);
  }
}

TEST(RoundShiftTest, LargeShifts) {
  const int64_t max = (int64_t{1} << 62) - 1;
  EXPECT_EQ(RoundShift(max, 62), 1);  // 0.99...
  EXPECT_EQ(RoundShift(-max, 62), -1);
  EXPECT_EQ(RoundShift(int64_t{1} << 61, 62), 1);  // exactly 0.5
  EXPECT_EQ(RoundShift(-(int64_t{1} << 61), 62), -1);
  EXPECT_EQ(RoundShift((int64_t{1} << 61) - 1, 62), 0);
  EXPECT_EQ(RoundShift(-((int64_t{1} << 61) - 1), 62), 0);
  EXPECT_EQ(RoundShift(max, 61), 2);
  EXPECT_EQ(RoundShift(1, 62), 0);
  // Mul's largest product at 32 bits, (-1)*(-1) = 2^62, shifted back 31.
  EXPECT_EQ(RoundShift(int64_t{1} << 62, 31), int64_t{1} << 31);
  EXPECT_EQ(RoundShift(-(int64_t{1} << 62), 31), -(int64_t{1} << 31));
  EXPECT_EQ(RoundShift(int64_t{1} << 62, 62), 1);
  EXPECT_EQ(RoundShift(-(int64_t{1} << 62), 62), -1);
  EXPECT_EQ(RoundShift(int64_t{1} << 62, 0), int64_t{1} << 62);
}

TEST(RoundShiftTest, MatchesExactRoundingAndIsSymmetric) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200'000; ++i) {
    const int shift = int(rng() % 63);
    const int magnitude_bits = 1 + int(rng() % 62);  // |v| < 2^62
    const int64_t v =
        int64_t(rng() >> (64 - magnitude_bits)) * ((rng() & 1) != 0 ? -1 : 1);
    ASSERT_EQ(RoundShift(v, shift), ReferenceRoundShift(v, shift))
        << v << " >> " << shift;
    ASSERT_EQ(RoundShift(-v, shift), -RoundShift(v, shift))
        << v << " " << shift;
  }
}

TEST(RoundDivTest, TiesAwayFromZeroInEverySignCombination) {
  EXPECT_EQ(RoundDiv(5, 2), 3);
  EXPECT_EQ(RoundDiv(-5, 2), -3);
  EXPECT_EQ(RoundDiv(5, -2), -3);
  EXPECT_EQ(RoundDiv(-5, -2), 3);
  EXPECT_EQ(RoundDiv(1, 2), 1);
  EXPECT_EQ(RoundDiv(-1, 2), -1);
  EXPECT_EQ(RoundDiv(1, 3), 0);
  EXPECT_EQ(RoundDiv(2, 3), 1);
  EXPECT_EQ(RoundDiv(-2, 3), -1);
  EXPECT_EQ(RoundDiv(-2, -3), 1);
  EXPECT_EQ(RoundDiv(7, 7), 1);
  EXPECT_EQ(RoundDiv(0, -7), 0);
  EXPECT_EQ(RoundDiv(3, 4), 1);  // 0.75
  EXPECT_EQ(RoundDiv(1, 4), 0);  // 0.25
}

TEST(RoundDivTest, BoundaryMagnitudes) {
  const int64_t big = int64_t{1} << 62;  // Div's numerator for -1 at 32 bits
  EXPECT_EQ(RoundDiv(-big, 1), -big);
  EXPECT_EQ(RoundDiv(-big, -1), big);
  EXPECT_EQ(RoundDiv(big, int64_t{1} << 31), int64_t{1} << 31);
  EXPECT_EQ(RoundDiv(-big, -(int64_t{1} << 31)), int64_t{1} << 31);
  EXPECT_EQ(RoundDiv(big - 1, big), 1);
  EXPECT_EQ(RoundDiv(big / 2, big), 1);  // exactly 0.5
  EXPECT_EQ(RoundDiv(big / 2 - 1, big), 0);
  EXPECT_EQ(RoundDiv(-(big / 2), big), -1);
}

TEST(RoundDivTest, MatchesExactRoundingAndIsSymmetric) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 200'000; ++i) {
    const int num_bits = 1 + int(rng() % 62);
    const int den_bits = 1 + int(rng() % 62);
    const int64_t num =
        int64_t(rng() >> (64 - num_bits)) * ((rng() & 1) ? -1 : 1);
    int64_t den = int64_t(rng() >> (64 - den_bits)) * ((rng() & 1) ? -1 : 1);
    if (den == 0) den = 1;
    ASSERT_EQ(RoundDiv(num, den), ReferenceRoundDiv(num, den))
        << num << "/" << den;
    ASSERT_EQ(RoundDiv(-num, den), -RoundDiv(num, den)) << num << "/" << den;
    ASSERT_EQ(RoundDiv(num, -den), -RoundDiv(num, den)) << num << "/" << den;
  }
}

// RoundHalfAway replaces std::llround in the hot loops; it must agree with it
// everywhere it is used: ties, the neighbours of ties, and large magnitudes.
TEST(RoundHalfAwayTest, AgreesWithLlround) {
  const double specials[] = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5,
                             0.49999999999999994, -0.49999999999999994,
                             std::nextafter(0.5, 1.0), std::nextafter(-0.5, -1.0),
                             4503599627370495.5, -4503599627370495.5,
                             4503599627370497.0, 9007199254740993.0,
                             std::ldexp(1.0, 61), -std::ldexp(1.0, 61)};
  for (double x : specials) {
    EXPECT_EQ(RoundHalfAway(x), std::llround(x)) << x;
  }
  std::mt19937_64 rng(20261213);
  for (int i = 0; i < 1000000; ++i) {
    const int exponent = int(rng() % 63) - 10;
    const double mantissa = std::ldexp(double(rng() >> 11), -53);  // [0, 1)
    double x = std::ldexp(mantissa, exponent);
    if (rng() & 1) x = -x;
    if (rng() % 4 == 0) x = std::trunc(x) + (x < 0 ? -0.5 : 0.5);  // a tie
    if (!(std::fabs(x) < std::ldexp(1.0, 62))) continue;
    ASSERT_EQ(RoundHalfAway(x), std::llround(x)) << x;
  }
}

TEST(QuantizeRawTest, TiesAwayFromZero) {
  int64_t raw = 0;
  ASSERT_TRUE(QuantizeRaw(0.5, 0, 8, &raw));
  EXPECT_EQ(raw, 1);
  ASSERT_TRUE(QuantizeRaw(-0.5, 0, 8, &raw));
  EXPECT_EQ(raw, -1);
  ASSERT_TRUE(QuantizeRaw(2.5, 0, 8, &raw));
  EXPECT_EQ(raw, 3);
  ASSERT_TRUE(QuantizeRaw(-2.5, 0, 8, &raw));
  EXPECT_EQ(raw, -3);
  ASSERT_TRUE(QuantizeRaw(std::nextafter(0.5, 0.0), 0, 8, &raw));
  EXPECT_EQ(raw, 0);
  ASSERT_TRUE(QuantizeRaw(0.375, 2, 8, &raw));  // 1.5
  EXPECT_EQ(raw, 2);
  ASSERT_TRUE(QuantizeRaw(-0.375, 2, 8, &raw));
  EXPECT_EQ(raw, -2);
}

TEST(QuantizeRawTest, RangeBoundaries) {
  int64_t raw = 0;
  // 8 bits hold [-128, 127]: 127.5 rounds to 128, -128.5 to -129.
  EXPECT_TRUE(QuantizeRaw(std::nextafter(127.5, 0.0), 0, 8, &raw));
  EXPECT_EQ(raw, 127);
  EXPECT_FALSE(QuantizeRaw(127.5, 0, 8, &raw));
  EXPECT_TRUE(QuantizeRaw(std::nextafter(-128.5, 0.0), 0, 8, &raw));
  EXPECT_EQ(raw, -128);
  EXPECT_FALSE(QuantizeRaw(-128.5, 0, 8, &raw));
  // 32 bits at scale 31: the values ToFixed admits.
  EXPECT_TRUE(QuantizeRaw(std::nextafter(1.0 - 0x1p-32, 0.0), 31, 32, &raw));
  EXPECT_EQ(raw, MaxRaw(32));
  EXPECT_FALSE(QuantizeRaw(1.0 - 0x1p-32, 31, 32, &raw));
  EXPECT_TRUE(QuantizeRaw(-1.0, 31, 32, &raw));
  EXPECT_EQ(raw, MinRaw(32));
  EXPECT_FALSE(QuantizeRaw(-1.0 - 0x1p-32, 31, 32, &raw));
  // Wide integers, still exact in double.
  EXPECT_TRUE(QuantizeRaw(0x1p61, 0, 63, &raw));
  EXPECT_EQ(raw, int64_t{1} << 61);
  EXPECT_FALSE(QuantizeRaw(0x1p62, 0, 63, &raw));
  EXPECT_TRUE(QuantizeRaw(-0x1p62, 0, 63, &raw));
  EXPECT_EQ(raw, -(int64_t{1} << 62));
}

TEST(QuantizeRawTest, HugeAndNonFiniteFailWithoutTouchingRaw) {
  // These must be rejected before llround (out-of-range llround is undefined
  // behaviour territory and would show under UBSan or as garbage).
  constexpr int64_t kSentinel = 0x5eed;
  for (double x : {std::numeric_limits<double>::quiet_NaN(),
                   -std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), DBL_MAX, -DBL_MAX,
                   1e300, -1e300, 0x1p63, -0x1p63, 0x1p64, 1e19, -1e19}) {
    for (int bits : {1, 8, 32, 62, 63}) {
      for (int scale : {0, 31, 1000}) {
        int64_t raw = kSentinel;
        EXPECT_FALSE(QuantizeRaw(x, scale, bits, &raw))
            << x << " scale " << scale << " bits " << bits;
        EXPECT_EQ(raw, kSentinel);
      }
    }
  }
  int64_t raw = kSentinel;
  EXPECT_FALSE(QuantizeRaw(1.0, 0, 1, &raw));  // 1 bit holds {-1, 0}
  EXPECT_EQ(raw, kSentinel);
}

TEST(QuantizeRawTest, TinyValuesRoundToZero) {
  int64_t raw = 1;
  ASSERT_TRUE(
      QuantizeRaw(std::numeric_limits<double>::denorm_min(), 31, 32, &raw));
  EXPECT_EQ(raw, 0);
  ASSERT_TRUE(
      QuantizeRaw(-std::numeric_limits<double>::denorm_min(), 31, 32, &raw));
  EXPECT_EQ(raw, 0);
  ASSERT_TRUE(QuantizeRaw(-0.0, 31, 32, &raw));
  EXPECT_EQ(raw, 0);
  ASSERT_TRUE(QuantizeRaw(1e300, -2000, 8, &raw));  // scaled underflows to 0
  EXPECT_EQ(raw, 0);
}

// ------------------------------------------------------- the value type --

TEST(FixedTest, DefaultIsZeroInThirtyTwoBits) {
  const Fixed zero;
  EXPECT_EQ(zero.raw(), 0);
  EXPECT_EQ(zero.bits(), kMaxFixedBits);
  EXPECT_EQ(zero.ToDouble(), 0.0);
}

TEST(FixedTest, BadWidthIsReportedBeforeTheValueIsLookedAt) {
  for (int bits : {0, -1, 33, 64, INT_MIN, INT_MAX}) {
    for (double x : {0.0, 0.5, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
      EXPECT_EQ(ToFixed(x, bits).status, FixedStatus::kBadWidth)
          << x << " " << bits;
    }
  }
}

TEST(FixedTest, StatusNames) {
  EXPECT_STREQ(ToString(FixedStatus::kOk), "ok");
  EXPECT_STREQ(ToString(FixedStatus::kOverflow), "overflow");
  EXPECT_STREQ(ToString(FixedStatus::kDivideByZero), "division by zero");
  EXPECT_STREQ(ToString(FixedStatus::kBadWidth), "bit width outside [1, 32]");
}

TEST(FixedTest, DebugString) {
  EXPECT_EQ(Raw(-3, 4).DebugString(), "-3/2^3 (4 bits, -0.375)");
  EXPECT_EQ(Raw(MinRaw(32), 32).DebugString(),
            "-2147483648/2^31 (32 bits, -1)");
}

TEST(FixedDeathTest, FromRawChecksItsArguments) {
  EXPECT_DEATH(Fixed::FromRaw(MaxRaw(8) + 1, 8), "does not fit");
  EXPECT_DEATH(Fixed::FromRaw(MinRaw(8) - 1, 8), "does not fit");
  EXPECT_DEATH(Fixed::FromRaw(0, 0), "bits");
  EXPECT_DEATH(Fixed::FromRaw(0, 33), "bits");
}

TEST(FixedDeathTest, MixedWidthsAreABug) {
  EXPECT_DEATH(Add(Raw(1, 8), Raw(1, 9)), "bits");
  EXPECT_DEATH(Sub(Raw(1, 8), Raw(1, 9)), "bits");
  EXPECT_DEATH(Mul(Raw(1, 8), Raw(1, 9)), "bits");
  EXPECT_DEATH(Div(Raw(1, 8), Raw(1, 9)), "bits");
}

// Every width, the fixed boundary cases.
class FixedEveryWidthTest : public testing::TestWithParam<int> {};

TEST_P(FixedEveryWidthTest, ConversionRangeBoundaries) {
  const int n = GetParam();
  const double lsb = std::ldexp(1.0, -(n - 1));
  const double half_lsb = lsb / 2;
  EXPECT_EQ(Raw(0, n).lsb(), lsb);
  EXPECT_EQ(Raw(MaxRaw(n), n).ToDouble(), 1.0 - lsb);
  EXPECT_EQ(Raw(MinRaw(n), n).ToDouble(), -1.0);

  // +1 - 1/2 LSB rounds to +1: overflow; just below it is the largest value.
  EXPECT_EQ(ToFixed(1.0 - half_lsb, n).status, FixedStatus::kOverflow);
  FixedResult r = ToFixed(std::nextafter(1.0 - half_lsb, 0.0), n);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value.raw(), MaxRaw(n));
  EXPECT_EQ(r.value.bits(), n);
  EXPECT_EQ(ToFixed(1.0, n).status, FixedStatus::kOverflow);
  EXPECT_EQ(ToFixed(1.5, n).status, FixedStatus::kOverflow);

  // -1 is representable; -1 - 1/2 LSB rounds (away from zero) below it.
  r = ToFixed(-1.0, n);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value.raw(), MinRaw(n));
  r = ToFixed(std::nextafter(-1.0 - half_lsb, 0.0), n);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value.raw(), MinRaw(n));
  EXPECT_EQ(ToFixed(-1.0 - half_lsb, n).status, FixedStatus::kOverflow);
  EXPECT_EQ(ToFixed(-1.0 - lsb, n).status, FixedStatus::kOverflow);

  for (double x : {std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), DBL_MAX, -DBL_MAX,
                   1e300, -1e300}) {
    EXPECT_EQ(ToFixed(x, n).status, FixedStatus::kOverflow) << x;
  }
  for (double x : {0.0, -0.0, std::numeric_limits<double>::denorm_min(),
                   -std::numeric_limits<double>::denorm_min(), DBL_MIN}) {
    r = ToFixed(x, n);
    ASSERT_TRUE(r.ok()) << x;
    EXPECT_EQ(r.value.raw(), 0) << x;
  }
}

TEST_P(FixedEveryWidthTest, OperationBoundaries) {
  const int n = GetParam();
  const Fixed max = Raw(MaxRaw(n), n);
  const Fixed min = Raw(MinRaw(n), n);
  const Fixed zero = Raw(0, n);
  // §3.2: the range ends, one step past them overflows and never wraps.
  EXPECT_EQ(Add(max, zero).value.raw(), MaxRaw(n));
  EXPECT_EQ(Add(min, zero).value.raw(), MinRaw(n));
  EXPECT_EQ(Add(max, min).value.raw(), -1);
  EXPECT_EQ(Sub(min, min).value.raw(), 0);
  EXPECT_EQ(Add(min, min).status, FixedStatus::kOverflow);
  EXPECT_EQ(Sub(zero, min).status, FixedStatus::kOverflow);  // -(-1) = +1
  EXPECT_EQ(Sub(max, min).status, FixedStatus::kOverflow);
  if (n > 1) {
    const Fixed one_lsb = Raw(1, n);
    EXPECT_EQ(Add(max, one_lsb).status, FixedStatus::kOverflow);
    EXPECT_EQ(Sub(min, one_lsb).status, FixedStatus::kOverflow);
    EXPECT_EQ(Sub(max, one_lsb).value.raw(), MaxRaw(n) - 1);
    EXPECT_EQ(Add(min, one_lsb).value.raw(), MinRaw(n) + 1);
  }
  // §3.3: only (-1) * (-1) = +1 overflows.
  EXPECT_EQ(Mul(min, min).status, FixedStatus::kOverflow);
  EXPECT_EQ(Mul(min, zero).value.raw(), 0);
  if (n > 1) {
    const Fixed almost_min = Raw(MinRaw(n) + 1, n);
    FixedResult r = Mul(min, almost_min);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.raw(), MaxRaw(n));  // (-1)(-1 + lsb) = 1 - lsb exactly
    r = Mul(min, max);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.raw(), -MaxRaw(n));
  }
  if (n > 2) {  // (1 - lsb)^2 = 1 - 2 lsb + lsb^2 rounds to 1 - 2 lsb
    const FixedResult r = Mul(max, max);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.raw(), MaxRaw(n) - 1);
  }
  // §3.4.
  EXPECT_EQ(Div(max, zero).status, FixedStatus::kDivideByZero);
  EXPECT_EQ(Div(zero, zero).status, FixedStatus::kDivideByZero);
  EXPECT_EQ(Div(min, min).status, FixedStatus::kOverflow);  // +1
  EXPECT_EQ(Div(min, zero).status, FixedStatus::kDivideByZero);
  if (n > 1) {
    EXPECT_EQ(Div(max, max).status, FixedStatus::kOverflow);
    EXPECT_EQ(Div(min, max).status, FixedStatus::kOverflow);  // < -1
    const FixedResult r = Div(max, min);  // -(1 - lsb), exact
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.raw(), -MaxRaw(n));
    const FixedResult minus_one = Div(Raw(-MaxRaw(n), n), max);  // exactly -1
    ASSERT_TRUE(minus_one.ok());
    EXPECT_EQ(minus_one.value.raw(), MinRaw(n));
  }
}

INSTANTIATE_TEST_SUITE_P(AllWidths, FixedEveryWidthTest,
                         testing::Range(kMinFixedBits, kMaxFixedBits + 1),
                         WidthName);

// ---------------------------------------- exhaustive sweeps, n <= 10 --

class FixedExhaustiveTest : public testing::TestWithParam<int> {};

TEST_P(FixedExhaustiveTest, ConversionWithinHalfLsb) {
  const int n = GetParam();
  ConversionTallies t(n);
  // Every raw (and two past each end) plus every 1/32 LSB, and each side of
  // the ties.
  for (int64_t raw = MinRaw(n) - 2; raw <= MaxRaw(n) + 2; ++raw) {
    for (int k = -16; k <= 16; ++k) {
      CheckConversion(std::ldexp(double(raw) + k / 32.0, -(n - 1)), n, t);
    }
    for (double tie : {-0.5, 0.5}) {
      const double x = std::ldexp(double(raw) + tie, -(n - 1));
      CheckConversion(std::nextafter(x, 0.0), n, t);
      CheckConversion(std::nextafter(x, 2.0 * x), n, t);
    }
  }
  RandomOperands random(n, 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 100'000; ++i) CheckConversion(unit(random.rng()), n, t);
  EXPECT_TRUE(t.error.attained());  // the ties are exactly 1/2 LSB off
}

TEST_P(FixedExhaustiveTest, AddExactOverflowReported) {
  const int n = GetParam();
  BoundTally raw_tally("Add: exact, kOverflow iff the sum leaves the range", n);
  BoundTally quantised("Add quantised: |R - (a + b)| <= 1 LSB", n);
  for (int64_t a = MinRaw(n); a <= MaxRaw(n); ++a) {
    for (int64_t b = MinRaw(n); b <= MaxRaw(n); ++b) {
      CheckAddRaw(a, b, n, /*subtract=*/false, raw_tally);
      for (int64_t da : kCorners) {
        for (int64_t db : kCorners) {
          CheckAddQuantised(a * kGridLsb + da, b * kGridLsb + db, a, b, n,
                            /*subtract=*/false, quantised);
        }
      }
    }
  }
  if (n > 1) {
    EXPECT_TRUE(quantised.attained());
  }
}

TEST_P(FixedExhaustiveTest, SubExactOverflowReported) {
  const int n = GetParam();
  BoundTally raw_tally(
      "Sub: exact, kOverflow iff the difference leaves the range", n);
  BoundTally quantised("Sub quantised: |R - (a - b)| <= 1 LSB", n);
  for (int64_t a = MinRaw(n); a <= MaxRaw(n); ++a) {
    for (int64_t b = MinRaw(n); b <= MaxRaw(n); ++b) {
      CheckAddRaw(a, b, n, /*subtract=*/true, raw_tally);
      for (int64_t da : kCorners) {
        for (int64_t db : kCorners) {
          CheckAddQuantised(a * kGridLsb + da, b * kGridLsb + db, a, b, n,
                            /*subtract=*/true, quantised);
        }
      }
    }
  }
  if (n > 1) {
    EXPECT_TRUE(quantised.attained());
  }
}

TEST_P(FixedExhaustiveTest, MulWithinHalfLsbOfExactProduct) {
  const int n = GetParam();
  MulTallies t(n);
  for (int64_t a = MinRaw(n); a <= MaxRaw(n); ++a) {
    for (int64_t b = MinRaw(n); b <= MaxRaw(n); ++b) CheckMulRaw(a, b, n, t);
  }
  if (n > 2) {
    EXPECT_TRUE(t.error.attained());
  }
}

TEST_P(FixedExhaustiveTest, MulQuantisedOperandsLoseAtMostTheDerivedBound) {
  const int n = GetParam();
  BoundTally t(
      "Mul quantised: <= 1/2 + (|a| + |b|)/2 + 2^-(n+1) LSB (values a, b)", n);
  for (int64_t a = MinRaw(n); a <= MaxRaw(n); ++a) {
    for (int64_t b = MinRaw(n); b <= MaxRaw(n); ++b) {
      for (int64_t da : kCorners) {
        for (int64_t db : kCorners) {
          CheckMulQuantised(a * kGridLsb + da, b * kGridLsb + db, a, b, n, t);
        }
      }
    }
  }
  // Tight: the bound is reached (needs a tie in AB/s, so n >= 2).
  if (n > 1) {
    EXPECT_TRUE(t.attained());
  }
}

TEST_P(FixedExhaustiveTest, DivWithinHalfLsbOfExactQuotient) {
  const int n = GetParam();
  DivTallies t(n);
  for (int64_t a = MinRaw(n); a <= MaxRaw(n); ++a) {
    for (int64_t b = MinRaw(n); b <= MaxRaw(n); ++b) CheckDivRaw(a, b, n, t);
  }
}

TEST_P(FixedExhaustiveTest, DivQuantisedOperandsWithinBound) {
  const int n = GetParam();
  DivQuantisedTallies t(n);
  for (int64_t a = MinRaw(n); a <= MaxRaw(n); ++a) {
    for (int64_t b = MinRaw(n); b <= MaxRaw(n); ++b) {
      if (b == 0 || (a != -b && std::abs(a) >= std::abs(b)))
        continue;  // no quotient
      for (int64_t da : kCorners) {
        for (int64_t db : kCorners) {
          CheckDivQuantised(a * kGridLsb + da, b * kGridLsb + db, a, b, n, t);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Widths1To10, FixedExhaustiveTest,
                         testing::Range(1, 11), WidthName);

// ------------------------------------- random sweeps, n in 11..32 --

class FixedRandomTest : public testing::TestWithParam<int> {};

TEST_P(FixedRandomTest, ConversionWithinHalfLsb) {
  const int n = GetParam();
  ConversionTallies t(n);
  RandomOperands random(n, 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> wide(-1.5, 1.5);
  std::uniform_real_distribution<double> fraction(-0.5, 0.5);
  for (int i = 0; i < kRandomCases; ++i) {
    double x = 0;
    switch (i % 5) {
      case 0:
        x = unit(random.rng());
        break;
      case 1:
        x = wide(random.rng());
        break;  // both overflow sides
      case 2:   // anywhere in a rounding interval
        x = std::ldexp(double(random.Raw()) + fraction(random.rng()), -(n - 1));
        break;
      case 3: {  // on a tie or a double next to it
        const double tie = std::ldexp(
            double(random.Raw()) + (random.Uniform(0, 1) ? 0.5 : -0.5),
            -(n - 1));
        const int64_t side = random.Uniform(-1, 1);
        x = side == 0 ? tie : std::nextafter(tie, double(side) * 2.0);
        break;
      }
      default:  // tiny magnitudes
        x = std::ldexp(unit(random.rng()), -int(random.Uniform(0, 60)));
        break;
    }
    CheckConversion(x, n, t);
  }
  EXPECT_TRUE(t.error.attained());
}

TEST_P(FixedRandomTest, AddExactOverflowReported) {
  const int n = GetParam();
  BoundTally raw_tally("Add: exact, kOverflow iff the sum leaves the range", n);
  BoundTally quantised("Add quantised: |R - (a + b)| <= 1 LSB", n);
  RandomOperands random(n, 2);
  for (int i = 0; i < kRandomCases; ++i) {
    const int64_t a = random.Raw(), b = random.Raw();
    CheckAddRaw(a, b, n, /*subtract=*/false, raw_tally);
    int64_t a_grid, b_grid, qa, qb;
    if (random.Quantised(a, &a_grid, &qa) &&
        random.Quantised(b, &b_grid, &qb)) {
      CheckAddRaw(qa, qb, n, /*subtract=*/false, raw_tally);
      CheckAddQuantised(a_grid, b_grid, qa, qb, n, /*subtract=*/false,
                        quantised);
    }
  }
}

TEST_P(FixedRandomTest, SubExactOverflowReported) {
  const int n = GetParam();
  BoundTally raw_tally(
      "Sub: exact, kOverflow iff the difference leaves the range", n);
  BoundTally quantised("Sub quantised: |R - (a - b)| <= 1 LSB", n);
  RandomOperands random(n, 3);
  for (int i = 0; i < kRandomCases; ++i) {
    const int64_t a = random.Raw(), b = random.Raw();
    CheckAddRaw(a, b, n, /*subtract=*/true, raw_tally);
    int64_t a_grid, b_grid, qa, qb;
    if (random.Quantised(a, &a_grid, &qa) &&
        random.Quantised(b, &b_grid, &qb)) {
      CheckAddRaw(qa, qb, n, /*subtract=*/true, raw_tally);
      CheckAddQuantised(a_grid, b_grid, qa, qb, n, /*subtract=*/true,
                        quantised);
    }
  }
}

TEST_P(FixedRandomTest, MulWithinHalfLsbOfExactProduct) {
  const int n = GetParam();
  MulTallies t(n);
  RandomOperands random(n, 4);
  for (int i = 0; i < kRandomCases; ++i) {
    // Every fourth case near -1, where the operands are largest.
    const bool near_one = i % 4 == 0;
    const int64_t a =
        near_one ? MinRaw(n) + random.Uniform(0, 3) : random.Raw();
    const int64_t b =
        near_one ? MinRaw(n) + random.Uniform(0, 3) : random.Raw();
    CheckMulRaw(a, b, n, t);
  }
}

TEST_P(FixedRandomTest, MulQuantisedOperandsLoseAtMostTheDerivedBound) {
  const int n = GetParam();
  MulTallies raw_tallies(n);
  BoundTally t(
      "Mul quantised: <= 1/2 + (|a| + |b|)/2 + 2^-(n+1) LSB (values a, b)", n);
  RandomOperands random(n, 5);
  for (int i = 0; i < kRandomCases; ++i) {
    int64_t a_grid, b_grid, a, b;
    if (random.Quantised(random.Raw(), &a_grid, &a) &&
        random.Quantised(random.Raw(), &b_grid, &b)) {
      CheckMulRaw(a, b, n, raw_tallies);
      CheckMulQuantised(a_grid, b_grid, a, b, n, t);
    }
  }
}

TEST_P(FixedRandomTest, DivWithinHalfLsbOfExactQuotient) {
  const int n = GetParam();
  DivTallies t(n);
  RandomOperands random(n, 6);
  for (int i = 0; i < kRandomCases; ++i) {
    const int64_t b = random.RawAnyMagnitude();
    int64_t a = 0;
    if (i % 10 == 0) {
      a = random.Raw();
    } else {  // mostly |a| <= |b| + 1, across the overflow boundary
      const int64_t limit = std::min(std::abs(b) + 1, MaxRaw(n));
      a = random.Uniform(-limit, limit);
    }
    CheckDivRaw(a, b, n, t);
  }
}

TEST_P(FixedRandomTest, DivQuantisedOperandsWithinBound) {
  const int n = GetParam();
  DivTallies raw_tallies(n);
  DivQuantisedTallies t(n);
  RandomOperands random(n, 7);
  for (int i = 0; i < kRandomCases; ++i) {
    int64_t a_grid, b_grid, a, b;
    const int64_t b_raw = random.RawAnyMagnitude();
    const int64_t limit = std::min(std::abs(b_raw), MaxRaw(n));
    if (random.Quantised(b_raw, &b_grid, &b) &&
        random.Quantised(random.Uniform(-limit, limit), &a_grid, &a)) {
      CheckDivRaw(a, b, n, raw_tallies);
      CheckDivQuantised(a_grid, b_grid, a, b, n, t);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Widths11To32, FixedRandomTest, testing::Range(11, 33),
                         WidthName);

// §3.4's first-order bound (ii) fails where quantising shrinks a small
// divisor: a = 0.5 LSB rounds up to 1 LSB, b = 2.5 LSB - 2^-12 LSB rounds down
// to 2 LSB, so the chip computes 1/2 where a/b = 0.2 - a 154 LSB error at
// n = 10, against (ii)'s 123.4 LSB. The exact bound (i) and the final form
// (iii) hold.
TEST(FixedDivPaperBoundTest, FirstOrderBoundFailsForSmallShrunkDivisor) {
  const int n = 10;
  const int64_t a_grid = kGridHalf;                     // 0.5 LSB
  const int64_t b_grid = 2 * kGridLsb + kGridHalf - 1;  // just below 2.5 LSB
  const FixedResult a = ToFixed(GridToDouble(a_grid, n), n);
  const FixedResult b = ToFixed(GridToDouble(b_grid, n), n);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.value.raw(), 1);
  ASSERT_EQ(b.value.raw(), 2);
  const FixedResult q = Div(a.value, b.value);
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q.value.raw(), Scale(n) / 2);
  DivQuantisedTallies t(n);
  CheckDivQuantised(a_grid, b_grid, 1, 2, n, t);
  EXPECT_EQ(t.paper_shrunk.violations(), 1);
  EXPECT_GT(t.paper_shrunk.max_error(), 150.0);
}

}  // namespace
}  // namespace vpsim
