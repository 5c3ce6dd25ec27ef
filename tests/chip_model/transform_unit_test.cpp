// Tests of chip_model/transform_unit.h: QuantizeTransform's row scaling
// (exact sum checks, minimal exponents), TransformFixed bit for bit against an
// independent __int128 reference, the documented error bound
// (kTransformErrorLsb) against the exact clip coordinates of the unquantised
// vertex, the bound's tightness on adversarial inputs, the guard bits, and
// TransformFloat against float arithmetic in the documented order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "chip_model/transform_unit.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

__extension__ using int128 = __int128;

std::string BitsName(const ::testing::TestParamInfo<int>& info) {
  return "bits" + std::to_string(info.param);
}

// ------------------------------------------------- exact helpers (test) --

// Sign of v_0 + ... + v_{k-1}, exactly: the terms are summed into a
// nonoverlapping floating-point expansion with Knuth's TwoSum (exact for
// finite doubles that do not overflow, gradual underflow included); the sign
// of an expansion is that of its largest component.
int ExactSign(const std::vector<double>& v) {
  std::vector<double> expansion;
  for (double b : v) {
    double q = b;
    std::vector<double> next;
    for (double h : expansion) {
      const double sum = q + h;
      const double bv = sum - q;
      const double err = (q - (sum - bv)) + (h - bv);
      if (err != 0) next.push_back(err);
      q = sum;
    }
    if (q != 0) next.push_back(q);
    expansion.swap(next);
  }
  if (expansion.empty()) return 0;
  return expansion.back() > 0 ? 1 : -1;
}

// Sign of |a_0| + |a_1| + |a_2| + |a_3| - 2^e (1 + margin), exactly.
// Sign of sum_{j<3} |a_j| - 2^e (1 + margin): the linear entries only, the
// translation is not part of the row's scale (transform_unit.h).
int CompareAbsSum(const double a[4], int e, double margin = 0) {
  return ExactSign({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2]),
                    -std::ldexp(1.0, e), -std::ldexp(margin, e)});
}

// Bits a raw of column col may use: n for the linear entries, the
// translation's own width for column 3.
int ColumnBits(int col, int n) { return col < 3 ? n : kTranslationRawBits; }

// Fraction bits of a column's raw: n - 1 for the linear entries, the output's
// F = n - 1 + kClipExtraFractionBits for the translation.
int ColumnFraction(int col, int n) {
  return col < 3 ? n - 1 : n - 1 + kClipExtraFractionBits;
}

// round(x), ties away from zero, written without llround: x - trunc(x) is
// exact in double.
double RefRoundHalfAway(double x) {
  const double t = std::trunc(x);
  const double frac = x - t;
  if (frac >= 0.5) return t + 1;
  if (frac <= -0.5) return t - 1;
  return t;
}

// sum / 2^shift rounded to nearest, ties away from zero, by quotient and
// remainder (independent of core/fixed_point.h's RoundShift).
int128 RoundDivPow2(int128 sum, int shift) {
  const int128 d = int128(1) << shift;
  int128 q = sum / d;  // truncates toward zero
  const int128 r = sum % d;
  const int128 twice = r < 0 ? -2 * r : 2 * r;
  if (twice >= d) q += sum < 0 ? -1 : 1;
  return q;
}

// The fold of the vertex encoding into the matrix (transform_unit.h):
// A_ij = M_ij * s for the three vertex columns, s = 2^(n-1) / (2^(n-1) - 1).
void ScaledRow(const double m[16], int row, int bits, double a[4]) {
  const double one = std::ldexp(1.0, bits - 1);
  const double s = one / (one - 1.0);
  for (int col = 0; col < 4; ++col) {
    a[col] = m[col * 4 + row] * (col < 3 ? s : 1.0);
  }
}

// ---------------------------------------------------- random matrices --

double RandomEntry(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
  const double kind = unit(rng);
  if (kind < 0.15) return 0.0;
  if (kind < 0.65) return sign * std::pow(10.0, -6 + 12 * unit(rng));
  if (kind < 0.72) return sign * std::pow(10.0, 100 + 200 * unit(rng));   // huge
  if (kind < 0.79) return sign * std::pow(10.0, -300 + 200 * unit(rng));  // tiny
  if (kind < 0.86) {
    return sign * std::ldexp(1.0, int(rng() % 41) - 20);  // exact powers of two
  }
  if (kind < 0.93) return sign * double(rng() % 7);  // small integers
  return sign * unit(rng);
}

// Rows of every kind the unit meets: random magnitudes, zero rows, a single
// +-1 entry (in a vertex column or the translation), one huge and one tiny
// entry in the same row, entries of one magnitude.
void RandomMatrix(std::mt19937_64& rng, double m[16]) {
  for (int row = 0; row < 4; ++row) {
    const uint64_t kind = rng() % 8;
    double r[4];
    for (double& v : r) v = RandomEntry(rng);
    if (kind == 0) {
      for (double& v : r) v = 0;
    } else if (kind == 1) {
      for (double& v : r) v = 0;
      r[rng() % 4] = rng() % 2 ? 1.0 : -1.0;
    } else if (kind == 2) {
      r[0] = 3e299 * (rng() % 2 ? 1 : -1);
      r[1] = 5e-301 * (rng() % 2 ? 1 : -1);
    } else if (kind == 3) {
      const double mag = std::pow(10.0, double(int(rng() % 9)) - 4);
      for (double& v : r) v = mag * (rng() % 2 ? 1 : -1);
    }
    for (int col = 0; col < 4; ++col) m[col * 4 + row] = r[col];
  }
}

// ----------------------------------------------------- QuantizeTransform --

class QuantizeTransformTest : public ::testing::TestWithParam<int> {};

TEST_P(QuantizeTransformTest, RowsFitAreScaledToOneAndExponentIsMinimal) {
  const int n = GetParam();
  std::mt19937_64 rng(1000 + uint64_t(n));
  int rows_above_one = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    double m[16];
    RandomMatrix(rng, m);
    const FixedTransform t = QuantizeTransform(m, n);
    ASSERT_EQ(t.bits, n);
    for (int row = 0; row < 4; ++row) {
      double a[4];
      ScaledRow(m, row, n, a);
      const int e = t.exponent[row];
      SCOPED_TRACE("trial " + std::to_string(trial) + " row " +
                   std::to_string(row) + " e " + std::to_string(e));
      bool linear_zero = true;
      for (int col = 0; col < 4; ++col) {
        // Every raw fits its width and is the rounding of A / 2^e at its
        // resolution (2^-(n-1), the translation 2^-F).
        EXPECT_TRUE(FitsSigned(t.m[row][col], ColumnBits(col, n))) << t.m[row][col];
        const double expected =
            RefRoundHalfAway(std::ldexp(a[col], ColumnFraction(col, n) - e));
        EXPECT_EQ(double(t.m[row][col]), expected) << "col " << col;
        if (col < 3) linear_zero &= a[col] == 0;
      }
      // Minimal: with e - 1 the linear sum exceeds 2^(e-1), or an entry's
      // rounding does not fit its width.
      bool e_minus_1_fails = !linear_zero && CompareAbsSum(a, e - 1) > 0;
      for (int col = 0; col < 4 && !e_minus_1_fails; ++col) {
        const double r =
            RefRoundHalfAway(std::ldexp(a[col], ColumnFraction(col, n) - (e - 1)));
        const int b = ColumnBits(col, n);
        e_minus_1_fails = r > double(MaxRaw(b)) || r < double(MinRaw(b));
      }
      if (linear_zero) {
        EXPECT_EQ(t.row_abs_sum[row], 0.0);
        // Only the translation can set e: 0 if it fits, else minimal.
        EXPECT_TRUE(e == 0 || e_minus_1_fails);
        continue;
      }
      EXPECT_TRUE(e_minus_1_fails);
      // sum_{j<3} |R_ij| <= 1, up to the rounding of the double sum that
      // QuantizeTransform compares with 2^e: exactly, sum <= 1 + gamma_2
      // (taken as gamma_3 to keep the old margin; u = 2^-53). A power-of-two
      // entry plus entries below its half ulp sums to exactly 2^e in double
      // but a little more exactly (rows_with_sum_above_one counts them). What
      // the scaling is for still holds, and is checked: sum |m| <= 2^(n-1) +
      // 3/2, so no partial sum overflows; and the kTransformErrorLsb bound has far more
      // slack than gamma_3 / 2.
      const double gamma3 = 3 * DBL_EPSILON / 2 / (1 - 3 * DBL_EPSILON / 2);
      EXPECT_LE(CompareAbsSum(a, e, gamma3), 0);
      if (CompareAbsSum(a, e) > 0) ++rows_above_one;
      int64_t abs_m = 0;
      for (int col = 0; col < 3; ++col) abs_m += std::abs(t.m[row][col]);
      EXPECT_LE(abs_m, (int64_t{1} << (n - 1)) + 2);
      // row_abs_sum is the double sum of the linear |A| / 2^e: within the
      // rounding of two additions of the exact value.
      double double_sum = 0;
      for (int col = 0; col < 3; ++col) double_sum += std::fabs(std::ldexp(a[col], -e));
      EXPECT_NEAR(t.row_abs_sum[row], double_sum, 4 * DBL_EPSILON * double_sum);
    }
  }
  RecordProperty("rows_with_sum_above_one", rows_above_one);
}

INSTANTIATE_TEST_SUITE_P(Bits, QuantizeTransformTest, ::testing::Range(2, 33),
                         BitsName);

TEST(QuantizeTransform, SinglePlusMinusOneEntries) {
  // +-1 in the translation column: a raw of +-2^F at the output
  // resolution, which the translation's own width holds, so e = 0. In a
  // vertex column the fold s > 1 makes the sum exceed 1: e = 1, raw
  // round(s 2^(n-2)).
  for (int n = 2; n <= 32; ++n) {
    SCOPED_TRACE(n);
    const double one = std::ldexp(1.0, n - 1);
    const double s = one / (one - 1.0);
    double m[16] = {};
    m[12] = 1;   // row 0, translation
    m[13] = -1;  // row 1, translation
    m[2] = -1;   // row 2, x column
    const FixedTransform t = QuantizeTransform(m, n);
    EXPECT_EQ(t.exponent[0], 0);
    EXPECT_EQ(t.m[0][3], int64_t{1} << t.fraction_bits());
    EXPECT_EQ(t.exponent[1], 0);
    EXPECT_EQ(t.m[1][3], -(int64_t{1} << t.fraction_bits()));
    EXPECT_EQ(t.exponent[2], 1);
    EXPECT_EQ(double(t.m[2][0]), RefRoundHalfAway(-s * std::ldexp(1.0, n - 2)));
    EXPECT_EQ(t.exponent[3], 0);  // zero row
  }
}

TEST(QuantizeTransform, EntryThatRoundsUpToOneBumpsTheExponent) {
  // A linear entry A = 1 - 2^-(n+1) has sum <= 1 but rounds to 2^(n-1): one
  // more exponent. (A is formed as M s, so M = A / s; the double rounding of
  // that is far below 2^-(n+1).)
  for (int n = 2; n <= 32; ++n) {
    SCOPED_TRACE(n);
    const double one = std::ldexp(1.0, n - 1);
    const double s = one / (one - 1.0);
    double m[16] = {};
    m[0] = (1.0 - std::ldexp(1.0, -(n + 1))) / s;
    const FixedTransform t = QuantizeTransform(m, n);
    EXPECT_EQ(t.exponent[0], 1);
    EXPECT_EQ(t.m[0][0], int64_t{1} << (n - 2));
    // Just below the rounding threshold it stays at e = 0.
    m[0] = (1.0 - std::ldexp(1.0, -n) - std::ldexp(1.0, -(n + 8))) / s;
    EXPECT_EQ(QuantizeTransform(m, n).exponent[0], 0);
  }
}

TEST(QuantizeTransform, TranslationBeyondItsWidthRaisesTheExponent) {
  // A translation 2^50 times the linear part: at e = 0 its raw would need
  // 50 + n bits, beyond kTranslationRawBits, so e rises until it fits.
  for (int n : {4, 16, 32}) {
    SCOPED_TRACE(n);
    double m[16] = {};
    m[0] = 0.5;
    m[12] = std::ldexp(1.0, 50);
    const FixedTransform t = QuantizeTransform(m, n);
    EXPECT_TRUE(FitsSigned(t.m[0][3], kTranslationRawBits));
    EXPECT_FALSE(FitsSigned(
        int64_t(RefRoundHalfAway(std::ldexp(m[12], t.fraction_bits() - (t.exponent[0] - 1)))),
        kTranslationRawBits));
  }
}

// -------------------------------------------------- TransformFixed exact --

class TransformFixedTest : public ::testing::TestWithParam<int> {};

TEST_P(TransformFixedTest, BitExactAgainstInt128Reference) {
  const int n = GetParam();
  std::mt19937_64 rng(2000 + uint64_t(n));
  constexpr size_t kCount = 64;
  std::vector<int32_t> q[3];
  for (auto& v : q) v.resize(kCount);
  std::vector<int64_t> c[4];
  for (auto& v : c) v.resize(kCount);
  std::uniform_int_distribution<int64_t> raw(MinRaw(n), MaxRaw(n));
  int64_t largest_seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    double m[16];
    RandomMatrix(rng, m);
    if (trial % 10 == 0) {
      // A row at the limit: the translation raw is -2^F, C = -2^F.
      for (int i = 0; i < 16; ++i) m[i] = 0;
      m[12] = -1;
    }
    const FixedTransform t = QuantizeTransform(m, n);
    for (size_t i = 0; i < kCount; ++i) {
      for (int a = 0; a < 3; ++a) {
        const uint64_t pick = rng() % 8;
        q[a][i] = int32_t(pick == 0   ? MinRaw(n)
                          : pick == 1 ? MaxRaw(n)
                          : pick == 2 ? -MaxRaw(n)
                                      : raw(rng));
      }
    }
    const int64_t largest =
        TransformFixed(t, kCount, q[0].data(), q[1].data(), q[2].data(),
                       {c[0].data(), c[1].data(), c[2].data(), c[3].data()});
    int64_t expected_largest = 0;
    for (int row = 0; row < 4; ++row) {
      for (size_t i = 0; i < kCount; ++i) {
        const int128 sum = int128(t.m[row][0]) * q[0][i] +
                           int128(t.m[row][1]) * q[1][i] +
                           int128(t.m[row][2]) * q[2][i];
        // One rounding to F = n - 1 + X fraction bits (a left shift, exact,
        // when n - 1 < X).
        const int shift = n - 1 - kClipExtraFractionBits;
        const int128 expected =
            (shift >= 0 ? RoundDivPow2(sum, shift) : sum * (int128(1) << -shift)) +
            t.m[row][3];
        ASSERT_EQ(int128(c[row][i]), expected)
            << "trial " << trial << " row " << row << " vertex " << i;
        const int64_t mag = int64_t(expected < 0 ? -expected : expected);
        expected_largest = std::max(expected_largest, mag);
      }
    }
    EXPECT_EQ(largest, expected_largest);
    // Every C fits kClipRawBits, what the divide stage is built for.
    EXPECT_TRUE(FitsSigned(largest, kClipRawBits));
    largest_seen = std::max(largest_seen, largest);
  }
  // The limit row does reach past 2^F - 1: the guard bits are used.
  EXPECT_GE(largest_seen, int64_t{1} << (n - 1 + kClipExtraFractionBits));
}

// The largest output QuantizeTransform's rows allow: |m_j| <= 2^(n-1) |R_j|
// + 1/2 and sum |R| <= 1 give sum |m| <= 2^(n-1) + 2, reached when all four
// entries sit on rounding ties, e.g. R = (-(2^(n-1) - 3/2), -1/2, -1/2, 1/2)
// / 2^(n-1) -> m = (-(2^(n-1) - 1), -1, -1, 1). With q = -2^(n-1) (the raw
// the stream format allows beyond the driver's +-(2^(n-1) - 1)):
// C = (2^(n-1) + 2) 2^X - 2^X + 1 (T = 1 at the finer resolution): beyond
// n + X bits and inside n + X + kTransformGuardBits.
TEST(TransformFixed, GuardBitsHoldTheLargestOutput) {
  for (int n = 2; n <= 32; ++n) {
    SCOPED_TRACE(n);
    FixedTransform t;
    t.bits = n;
    t.m[0][0] = -MaxRaw(n);
    t.m[0][1] = -1;
    t.m[0][2] = -1;
    t.m[0][3] = 1;
    const int32_t q = int32_t(MinRaw(n));
    int64_t c[4];
    const int64_t largest =
        TransformFixed(t, 1, &q, &q, &q, {&c[0], &c[1], &c[2], &c[3]});
    const int x = kClipExtraFractionBits;
    EXPECT_EQ(c[0], ((int64_t{1} << (n - 1)) + 1) * (int64_t{1} << x) + 1);
    EXPECT_EQ(largest, c[0]);
    EXPECT_FALSE(FitsSigned(largest, n + x));
    EXPECT_TRUE(FitsSigned(largest, n + x + kTransformGuardBits));
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, TransformFixedTest, ::testing::Range(2, 33),
                         BitsName);

TEST(TransformFixed, ZeroCountWritesNothing) {
  double m[16] = {};
  m[0] = m[5] = m[10] = m[15] = 1;
  const FixedTransform t = QuantizeTransform(m, 8);
  int64_t sentinel = 42;
  EXPECT_EQ(TransformFixed(t, 0, nullptr, nullptr, nullptr,
                           {&sentinel, &sentinel, &sentinel, &sentinel}),
            0);
  EXPECT_EQ(sentinel, 42);
}

// ------------------------------------------------ the documented bound --

// Reference error of the long double evaluation below, in LSBs: four
// products and three sums of terms whose absolute sum is <= 2^e (sum |M| <=
// sum |A| <= 2^e), each with relative error <= 2^-64, scaled by 2^(n-1-e).
double ReferenceErrorLsb(int n) { return 8.0 * std::ldexp(1.0, n - 1 - 64); }

// Matrices like the driver's clip_from_normalized (a perspective or
// orthographic projection times a rotation, a non-uniform scale and a
// translation), and raw random ones.
void RandomClipMatrix(std::mt19937_64& rng, double m[16]) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (rng() % 3 == 0) {
    RandomMatrix(rng, m);
    return;
  }
  double r[9];
  for (double& v : r) v = u(rng);
  const double scale[3] = {std::exp(2 * u(rng)), std::exp(2 * u(rng)),
                           std::exp(2 * u(rng))};
  const double translation[3] = {3 * u(rng), 3 * u(rng), -5 - 20 * (u(rng) + 1)};
  const double near = 0.5, far = 100, focal = 1.0 / std::tan(0.3 + u(rng) * 0.2);
  for (int col = 0; col < 3; ++col) {
    const double ex = r[col] * scale[col], ey = r[3 + col] * scale[col],
                 ez = r[6 + col] * scale[col];
    m[col * 4 + 0] = focal * ex;
    m[col * 4 + 1] = focal * ey;
    m[col * 4 + 2] = -(far + near) / (far - near) * ez;
    m[col * 4 + 3] = -ez;
  }
  m[12] = focal * translation[0];
  m[13] = focal * translation[1];
  m[14] = -(far + near) / (far - near) * translation[2] -
          2 * far * near / (far - near);
  m[15] = -translation[2];
}

class TransformErrorBoundTest : public ::testing::TestWithParam<int> {};

// |C_i 2^(e_i-(n-1)) - clip_i(u)| <= kTransformErrorLsb 2^(e_i-(n-1)) for the
// unquantised u, quantised as the driver does: raw = round(u (2^(n-1) - 1)).
TEST_P(TransformErrorBoundTest, HoldsForRandomAndExtremeVertices) {
  const int n = GetParam();
  std::mt19937_64 rng(3000 + uint64_t(n));
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  constexpr size_t kVertices = 100;
  constexpr int kMatrices = 1000;  // 10^5 cases per n
  const double max_raw = double(MaxRaw(n));
  std::vector<double> u[3];
  std::vector<int32_t> q[3];
  std::vector<int64_t> c[4];
  for (auto& v : u) v.resize(kVertices);
  for (auto& v : q) v.resize(kVertices);
  for (auto& v : c) v.resize(kVertices);
  double worst = 0;
  for (int trial = 0; trial < kMatrices; ++trial) {
    double m[16];
    RandomClipMatrix(rng, m);
    const FixedTransform t = QuantizeTransform(m, n);
    for (size_t i = 0; i < kVertices; ++i) {
      for (int a = 0; a < 3; ++a) {
        const uint64_t pick = rng() % 10;
        double x;
        if (pick == 0) {
          x = 1.0;  // the largest raws
        } else if (pick == 1) {
          x = -1.0;
        } else if (pick == 2) {
          // Half-way between two raws: the largest representation error.
          const double k = std::floor(uniform(rng) * max_raw);
          x = std::min(1.0, std::max(-1.0, (k + 0.5) / max_raw));
        } else {
          x = uniform(rng);
        }
        u[a][i] = x;
        q[a][i] = int32_t(std::llround(x * max_raw));
      }
    }
    TransformFixed(t, kVertices, q[0].data(), q[1].data(), q[2].data(),
                   {c[0].data(), c[1].data(), c[2].data(), c[3].data()});
    for (int row = 0; row < 4; ++row) {
      for (size_t i = 0; i < kVertices; ++i) {
        const long double exact =
            (long double)m[row] * u[0][i] + (long double)m[4 + row] * u[1][i] +
            (long double)m[8 + row] * u[2][i] + (long double)m[12 + row];
        // In LSBs of 2^(e-(n-1)).
        const long double error =
            std::fabs(ldexpl(exact, n - 1 - t.exponent[row]) -
                      ldexpl((long double)c[row][i], -kClipExtraFractionBits));
        worst = std::max(worst, double(error));
        ASSERT_LE(double(error), kTransformErrorLsb + ReferenceErrorLsb(n))
            << "trial " << trial << " row " << row << " vertex " << i;
      }
    }
  }
  std::printf("[ bound    ] n=%d random vertices: worst %.4f LSB of %.4f\n", n,
              worst, kTransformErrorLsb);
}

// The bound is attained up to O(2^-(n-1)): rows whose entries sit just below
// a rounding tie (matrix error -1/2 per entry), vertices just below a tie
// (vertex error +1/2), the translation's raw error -1/2, and sums whose
// fraction sits just below 1/2 (final rounding +1/2).
class TransformErrorBoundTightnessTest : public ::testing::TestWithParam<int> {};

TEST_P(TransformErrorBoundTightnessTest, IsNearlyAttainedByAdversarialInputs) {
  const int n = GetParam();  // >= 8: coarser entries cannot sit near ties
  std::mt19937_64 rng(4000 + uint64_t(n));
  const double one = std::ldexp(1.0, n - 1);
  const double s = one / (one - 1.0);
  const double eta = 1e-4;  // raw units; >> the double rounding of M s
  const int64_t third = int64_t(one / 3) - 1;
  // Spread the entries so that the sum's fraction takes every value (with
  // k near one/3 alone it stays near multiples of 1/3).
  const uint64_t k_spread = n >= 12 ? uint64_t(one / 256) : 4;
  double worst = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double m[16] = {};
    double k[3];
    for (int col = 0; col < 3; ++col) {
      k[col] = double(third - int64_t(rng() % k_spread));
      m[col * 4] = (k[col] + 0.5 - eta) / one / s;
    }
    m[12] = (0.5 - eta) / one;
    const FixedTransform t = QuantizeTransform(m, n);
    ASSERT_EQ(t.exponent[0], 0);
    double u[3];
    int32_t q[3];
    const uint64_t spread = n >= 12 ? 64 : 4;
    for (int a = 0; a < 3; ++a) {
      const double raw = double(MaxRaw(n) - 1 - int64_t(rng() % spread));
      u[a] = (raw + 0.5 - eta) / (one - 1.0);
      q[a] = int32_t(std::llround(u[a] * (one - 1.0)));
      ASSERT_EQ(q[a], int32_t(raw));
    }
    int64_t c[4];
    TransformFixed(t, 1, &q[0], &q[1], &q[2], {&c[0], &c[1], &c[2], &c[3]});
    const long double exact = (long double)m[0] * u[0] +
                              (long double)m[4] * u[1] +
                              (long double)m[8] * u[2] + (long double)m[12];
    const double error = double(std::fabs(
        ldexpl(exact, n - 1) - ldexpl((long double)c[0], -kClipExtraFractionBits)));
    ASSERT_LE(error, kTransformErrorLsb + ReferenceErrorLsb(n));
    worst = std::max(worst, error);
  }
  std::printf("[ bound    ] n=%d adversarial: worst %.6f LSB of %.4f\n", n,
              worst, kTransformErrorLsb);
  // Within 0.1 LSB of the bound: it is not loose (n = 8 reaches ~1.98).
  if (n >= 10) {
    EXPECT_GE(worst, kTransformErrorLsb - 0.1);
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, TransformErrorBoundTest,
                         ::testing::Values(2, 3, 4, 8, 10, 16, 24, 31, 32),
                         BitsName);
INSTANTIATE_TEST_SUITE_P(Bits, TransformErrorBoundTightnessTest,
                         ::testing::Values(8, 10, 16, 24, 31, 32), BitsName);

// ------------------------------------------------------ TransformFloat --

static_assert(FLT_EVAL_METHOD == 0, "float arithmetic must round to float");

TEST(TransformFloat, MatchesFloatArithmeticInTheDocumentedOrder) {
  std::mt19937_64 rng(5000);
  std::uniform_real_distribution<float> coord(-100.0f, 100.0f);
  for (int trial = 0; trial < 200; ++trial) {
    double m[16];
    RandomClipMatrix(rng, m);
    for (double& v : m) v = std::max(-1e30, std::min(1e30, v));  // float range
    const FloatTransform t = ToFloatTransform(m);
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 4; ++col) {
        ASSERT_EQ(t.m[row][col], float(m[col * 4 + row]));  // column-major in
      }
    }
    constexpr size_t kCount = 50;
    float x[kCount], y[kCount], z[kCount], cx[kCount], cy[kCount], cz[kCount],
        cw[kCount];
    for (size_t i = 0; i < kCount; ++i) {
      x[i] = coord(rng);
      y[i] = coord(rng);
      z[i] = coord(rng);
    }
    TransformFloat(t, kCount, x, y, z, cx, cy, cz, cw);
    const float* out[4] = {cx, cy, cz, cw};
    for (int row = 0; row < 4; ++row) {
      for (size_t i = 0; i < kCount; ++i) {
        // One float rounding per statement: ((m0 x + m1 y) + m2 z) + m3.
        const float p0 = t.m[row][0] * x[i];
        const float p1 = t.m[row][1] * y[i];
        const float p2 = t.m[row][2] * z[i];
        float sum = p0 + p1;
        sum = sum + p2;
        sum = sum + t.m[row][3];
        ASSERT_EQ(out[row][i], sum) << "trial " << trial << " row " << row;
        // And against the exact value with the float matrix: the standard
        // bound gamma_4 * sum |terms| for this evaluation order.
        const long double exact = (long double)t.m[row][0] * x[i] +
                                  (long double)t.m[row][1] * y[i] +
                                  (long double)t.m[row][2] * z[i] +
                                  (long double)t.m[row][3];
        const long double magnitude =
            std::fabs((long double)t.m[row][0] * x[i]) +
            std::fabs((long double)t.m[row][1] * y[i]) +
            std::fabs((long double)t.m[row][2] * z[i]) +
            std::fabs((long double)t.m[row][3]);
        const double u = std::ldexp(1.0, -24);
        const double gamma4 = 4 * u / (1 - 4 * u);
        EXPECT_LE(double(std::fabs((long double)out[row][i] - exact)),
                  gamma4 * double(magnitude));
      }
    }
  }
}

}  // namespace
}  // namespace vpsim
