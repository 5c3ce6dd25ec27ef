// The transform unit: clip = M x on the SIMD datapath, bit-exact fixed point
// for n-bit vertex streams, IEEE single precision for the float32 baseline.
//
// Fixed point (§3.3, §3.5, §7.2). The driver sends M = clip_from_normalized in
// full precision once per draw. For each vertex width n the unit quantises it
// to n bits: the three linear entries of row i are scaled by a power of two
// 2^e_i so that their absolute sum is at most 1 (then no partial sum of
// products can overflow) and each is rounded to n bits. The translation M_i3
// is not a multiplier: it is the accumulator's initial value, so it is kept at
// the output resolution 2^-(n-1) in up to kTranslationRawBits bits. Keeping it
// out of the row's scale matters: for an object at distance D and of size h
// the w row's translation is about D, and scaling the row by D would cost
// log2(D / h) bits of every product (the view-dependent saving, §4.4, rests
// on this). A vertex coordinate arrives as an n-bit raw q with
// u = q / (2^(n-1) - 1) in [-1, 1] (stream_format.h), i.e. the value
// q / 2^(n-1) scaled by s = 2^(n-1) / (2^(n-1) - 1), which is folded into the
// matrix before it is quantised. Each output coordinate is the exact 2n-bit sum
// of three n x n products (a wide accumulator), shifted back with one rounding
// to F = n - 1 + kClipExtraFractionBits fraction bits, plus the translation
// raw at that resolution: C_i = round(sum_j m_ij q_j / 2^(n-1-X)) + T_i with
// X = kClipExtraFractionBits, and clip_i = 2^e_i C_i / 2^F. C is the
// divider's input, which is wide anyway (kClipRawBits): keeping X bits below
// the vertex's LSB there costs no lane of the n-bit datapath and makes the
// sum's rounding and the translation's error 2^-X of an LSB (issue 3: one
// rounding at the end). Products are exact integers, so the sum over a
// vertex split as centre + delta (§5.1) is the same integer.
//
// Error of C_i in units of 2^-(n-1) (so 2^e_i 2^-(n-1) in clip units),
// against the exact clip coordinate of the unquantised vertex:
//   vertex representation      1/2 * sum_{j<3} |R_ij|        (<= 1/2)
//   matrix representation      1/2 * sum_{j<3} |v_j|         (<= 3/2)
//   translation representation 1/2 * 2^-X
//   the rounding of the sum    1/2 * 2^-X
// so at most 2 + 2^-X LSB (kTransformErrorLsb). The paper's §3.5 charges 3
// bits (8 LSB) for the same tree of four multiplies and three adds, because it
// rounds after every operation. driver/precision.h's NodeBound replaces the
// matrix term's worst case by the known rounding of the actual entries.
#ifndef VPSIM_CHIP_MODEL_TRANSFORM_UNIT_H_
#define VPSIM_CHIP_MODEL_TRANSFORM_UNIT_H_

#include <cstddef>
#include <cstdint>

namespace vpsim {

// X: fraction bits C keeps below the vertex LSB.
inline constexpr int kClipExtraFractionBits = 4;
// Bound on |C_i - exact| in LSBs of 2^-(n-1), see above.
inline constexpr double kTransformErrorLsb =
    2.0 + 1.0 / double(1 << kClipExtraFractionBits);
// The products' part of C_i needs n + 2 + X bits: |C_i - T_i| <= (2^(n-1) +
// 3) 2^X.
inline constexpr int kTransformGuardBits = 2;
// Translation raws fit this many bits (|T| < 2^38); QuantizeTransform raises a
// row's exponent when one would not, so every C_i fits kClipRawBits and the
// divide stage's products stay within 64 bits (clip_divide_unit.cpp).
inline constexpr int kTranslationRawBits = 39;
inline constexpr int kClipRawBits = 40;

struct FixedTransform {
  int bits = 0;          // n
  // m[row][0..2]: n-bit raws of R = A / 2^e_row; m[row][3]: the translation
  // raw T at the output resolution 2^-F (kTranslationRawBits).
  int64_t m[4][4] = {};
  int exponent[4] = {};  // e_row
  // Sum over the row's three linear |R_ij| (from the unquantised R).
  double row_abs_sum[4] = {};
  // F: fraction bits of the output raws C (and of T).
  int fraction_bits() const { return bits - 1 + kClipExtraFractionBits; }
};

// clip_from_normalized: column-major 4x4 (GL layout). bits in [2, 32].
FixedTransform QuantizeTransform(const double clip_from_normalized[16],
                                 int bits);

// Clip coordinates of a batch as the unit outputs them: raws C with the row
// exponents of the transform (clip_i = C_i * 2^(e_i - F)).
struct FixedClipBatch {
  int64_t* x;
  int64_t* y;
  int64_t* z;
  int64_t* w;
};

// Transforms `count` vertices given as SoA n-bit raws. Returns the largest
// |C| seen, which the caller CHECKs against kClipRawBits (an overflow there
// would be a bug in QuantizeTransform's scaling, not the user's).
int64_t TransformFixed(const FixedTransform& t, size_t count, const int32_t* qx,
                       const int32_t* qy, const int32_t* qz,
                       const FixedClipBatch& out);

// §5.1, spatial coherence: the same transform for vertices given as a
// centre (n-bit raws, the node's) plus deltas, q = centre + d. The centre's
// three products per row are formed once; each vertex adds its delta's
// products to them (the top-down sum M x = M c + M d). Products are exact
// integers and the sums are taken modulo 2^64, which gives the exact sum
// because the true sum_j m_ij q_j fits int64 (each q_j an n-bit raw, as for
// TransformFixed, whatever the deltas' own widths): every output is bit for
// bit TransformFixed's for the raws q. Same return value.
int64_t TransformFixedFromCentre(const FixedTransform& t, const int32_t centre[3],
                                 size_t count, const int32_t* dx, const int32_t* dy,
                                 const int32_t* dz, const FixedClipBatch& out);

// §5.2, temporal coherence, in three steps the chip runs on resident
// vertices: the exact row sums S_i = sum_j m_ij q_j (before the rounding),
// their update to a new matrix of the same bits and row exponents,
// S_i += sum_j (m'_ij - m_ij) q_j (M'x = Mx + dM x), and the outputs C from
// the sums. The update is exact (modulo 2^64, which is exact because the
// new sum fits int64 as TransformFixed's does), so after any number of
// frames the outputs are bit for bit a fresh TransformFixed: nothing builds
// up, because dM is the difference of the two quantised matrices and each is
// quantised from the full-precision matrix of its frame (§7.2).
void RowSums(const FixedTransform& t, size_t count, const int32_t* qx, const int32_t* qy,
             const int32_t* qz, int64_t* const sums[4]);
void UpdateRowSums(const FixedTransform& t, const int64_t previous[4][3], size_t count,
                   const int32_t* qx, const int32_t* qy, const int32_t* qz,
                   int64_t* const sums[4]);
// Same return value as TransformFixed.
int64_t ClipFromRowSums(const FixedTransform& t, size_t count, const int64_t* const sums[4],
                        const FixedClipBatch& out);
// The spatio-temporal form (§5.2 with §5.1): the outputs from a centre's
// row sums S_c (one per row) and each vertex's delta sums S_d, from
// S_c + S_d taken modulo 2^64, which is the exact sum_j m_ij q_j for
// q = c + d (it fits int64): bit for bit TransformFixed's for the raws q.
int64_t ClipFromCentreRowSums(const FixedTransform& t,
                              const int64_t centre_sums[4], size_t count,
                              const int64_t* const delta_sums[4],
                              const FixedClipBatch& out);

// Float32 baseline: the matrix rounded to float, products and sums in float
// in the order ((m0 x + m1 y) + m2 z) + m3, as a float T&L unit would.
struct FloatTransform {
  float m[4][4] = {};  // m[row][col]
};
FloatTransform ToFloatTransform(const double clip_from_object[16]);
void TransformFloat(const FloatTransform& t, size_t count, const float* x,
                    const float* y, const float* z, float* cx, float* cy,
                    float* cz, float* cw);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_TRANSFORM_UNIT_H_
