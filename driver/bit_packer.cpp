#include "driver/bit_packer.h"

#include <array>
#include <string>
#include <utility>

namespace vpsim {
namespace {

// ------------------------------------------- width-specialised kernels --
//
// 32 fields of kBits bits take exactly kBits words, so a group of 32
// vertices (96 fields, 3 * kBits words) or 32 indices (kBits words) that
// starts on a word boundary ends on one, and every field's word and shift
// within the group are compile-time constants. The kernels therefore carry
// no bit count from field to field (the serial dependency that bounds the
// generic loop), and each output word is a handful of constant shifts and
// ORs.
//
// The range CHECK is folded into the same pass: a value fits iff its
// fits-test term below is 0, and the kernels OR those terms together; only a
// nonzero total takes the slow path that finds the culprit and fails.

// Nonzero iff the two's complement value u does not fit `bits`:
// v in [-2^(bits-1), 2^(bits-1)) iff v + 2^(bits-1) (mod 2^32) < 2^bits.
inline uint32_t SignedMisfit(uint32_t u, int bits) {
  return bits == 32 ? 0 : (u + (uint32_t{1} << (bits - 1))) >> bits;
}

// Nonzero iff v - base is not in [0, 2^bits).
inline uint32_t DeltaMisfit(uint32_t v, uint32_t base, int bits) {
  return uint32_t(v < base) | (bits == 32 ? 0 : (v - base) >> bits);
}

template <int kBits, int kField>
inline void OrField(uint32_t field, uint32_t* words) {
  constexpr int kPosition = kField * kBits;
  constexpr int kWord = kPosition / 32;
  constexpr int kShift = kPosition % 32;
  words[kWord] |= field << kShift;
  if constexpr (kShift + kBits > 32) {
    words[kWord + 1] |= field >> (32 - kShift);  // the part in the next word
  }
}

template <int kBits, size_t... kFields>
inline void OrFields(const uint32_t* fields, uint32_t* words,
                     std::index_sequence<kFields...>) {
  (OrField<kBits, int(kFields)>(fields[kFields], words), ...);
}

// Packs kFieldCount fields (a multiple of 32) and returns the end.
template <int kBits, int kFieldCount>
inline uint8_t* PackGroup(const uint32_t* fields, uint8_t* out) {
  constexpr int kWords = kFieldCount * kBits / 32;
  uint32_t words[kWords] = {};
  OrFields<kBits>(fields, words, std::make_index_sequence<kFieldCount>());
  for (int i = 0; i < kWords; ++i) StoreLittleEndian32(out + 4 * i, words[i]);
  return out + 4 * kWords;
}

constexpr int kGroup = 32;  // vertices or indices per group

template <int kBits>
uint8_t* PackInterleaved3Groups(size_t groups, const int32_t* a,
                                const int32_t* b, const int32_t* c,
                                uint8_t* out, uint32_t* misfit) {
  constexpr uint32_t kMask = uint32_t((uint64_t{1} << kBits) - 1);
  uint32_t bad = 0;
  for (size_t g = 0; g < groups; ++g) {
    uint32_t fields[3 * kGroup];
    for (int j = 0; j < kGroup; ++j) {
      const uint32_t ua = uint32_t(a[j]);
      const uint32_t ub = uint32_t(b[j]);
      const uint32_t uc = uint32_t(c[j]);
      bad |= SignedMisfit(ua, kBits) | SignedMisfit(ub, kBits) |
             SignedMisfit(uc, kBits);
      fields[3 * j] = ua & kMask;
      fields[3 * j + 1] = ub & kMask;
      fields[3 * j + 2] = uc & kMask;
    }
    out = PackGroup<kBits, 3 * kGroup>(fields, out);
    a += kGroup;
    b += kGroup;
    c += kGroup;
  }
  *misfit |= bad;
  return out;
}

template <int kBits>
uint8_t* PackDeltaGroups(size_t groups, const uint32_t* values, uint32_t base,
                         uint8_t* out, uint32_t* misfit) {
  uint32_t bad = 0;
  for (size_t g = 0; g < groups; ++g) {
    uint32_t fields[kGroup];
    for (int j = 0; j < kGroup; ++j) {
      bad |= DeltaMisfit(values[j], base, kBits);
      fields[j] = (values[j] - base) & uint32_t((uint64_t{1} << kBits) - 1);
    }
    out = PackGroup<kBits, kGroup>(fields, out);
    values += kGroup;
  }
  *misfit |= bad;
  return out;
}

using Interleaved3Kernel = uint8_t* (*)(size_t, const int32_t*, const int32_t*,
                                        const int32_t*, uint8_t*, uint32_t*);
using DeltaKernel = uint8_t* (*)(size_t, const uint32_t*, uint32_t, uint8_t*,
                                 uint32_t*);

// Indexed by bits - 1.
template <size_t... kIndex>
constexpr std::array<Interleaved3Kernel, 32> Interleaved3Kernels(
    std::index_sequence<kIndex...>) {
  return {&PackInterleaved3Groups<int(kIndex) + 1>...};
}
template <size_t... kIndex>
constexpr std::array<DeltaKernel, 32> DeltaKernels(
    std::index_sequence<kIndex...>) {
  return {&PackDeltaGroups<int(kIndex) + 1>...};
}
constexpr std::array<Interleaved3Kernel, 32> kInterleaved3Kernels =
    Interleaved3Kernels(std::make_index_sequence<32>());
constexpr std::array<DeltaKernel, 32> kDeltaKernels =
    DeltaKernels(std::make_index_sequence<32>());

// ------------------------------------------------------- generic path --

// Stores the current word at p after every field (so no branch decides when
// a word is complete) and moves p on when it is. Every store lands in the
// word that holds the field's first bit, which BeginBulk() sized for.
inline uint8_t* PutBranchFree(uint32_t field, int bits, uint8_t* p,
                              uint64_t& accumulator, int& pending) {
  accumulator |= uint64_t{field} << pending;
  pending += bits;
  StoreLittleEndian32(p, uint32_t(accumulator));
  const int full = pending >> 5;  // 0 or 1: pending < 64
  accumulator >>= 32 * full;
  pending -= 32 * full;
  return p + 4 * full;
}

// The CHECK's slow path, once a misfit has been seen: names the array
// (0, 1, 2 = a, b, c) and the element.
[[noreturn]] void FailSignedFit(int bits, size_t count, const int32_t* a,
                                const int32_t* b, const int32_t* c) {
  const int32_t* arrays[3] = {a, b, c};
  std::string message = "a value does not fit";
  for (size_t i = 0; i < count && message[0] == 'a'; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (FitsSigned(arrays[k][i], bits)) continue;
      message = "array " + std::to_string(k) + " element " + std::to_string(i) +
                " = " + std::to_string(arrays[k][i]) + " does not fit " +
                std::to_string(bits) + " bits";
      break;
    }
  }
  internal::CheckFailed(__FILE__, __LINE__, "FitsSigned(value, bits)",
                        message.c_str());
}

}  // namespace

// Sizes the buffer once for every word the bulk call touches, including the
// partial word it ends in, and returns where the current word goes.
uint8_t* BitPacker::BeginBulk(uint64_t new_bits) {
  const uint64_t words = (uint64_t(pending_bits_) + new_bits + 31) / 32;
  const size_t start = out_->size();
  out_->resize(start + size_t(4 * words));
  return out_->data() + start;
}

// The partial word (if any) stays in the accumulator, as after Put(), so
// the buffer ends at the last complete word.
void BitPacker::EndBulk(uint8_t* p, uint64_t accumulator, int pending,
                        uint64_t new_bits) {
  out_->resize(size_t(p - out_->data()));
  accumulator_ = accumulator;
  pending_bits_ = pending;
  field_bits_ += new_bits;
}

void BitPacker::PutSignedInterleaved3(int bits, size_t count, const int32_t* a,
                                      const int32_t* b, const int32_t* c) {
  VPSIM_CHECK(bits >= 1 && bits <= 32);
  VPSIM_CHECK(count == 0 || (a != nullptr && b != nullptr && c != nullptr));
  const uint64_t new_bits = 3 * uint64_t(count) * uint64_t(bits);
  uint8_t* p = BeginBulk(new_bits);
  uint32_t misfit = 0;
  size_t i = 0;
  if (pending_bits_ == 0) {  // the kernels start on a word boundary
    const size_t groups = count / kGroup;
    p = kInterleaved3Kernels[size_t(bits - 1)](groups, a, b, c, p, &misfit);
    i = groups * kGroup;
  }
  const uint32_t mask = LowMask(bits);
  uint64_t accumulator = accumulator_;
  int pending = pending_bits_;
  for (; i < count; ++i) {
    const uint32_t ua = uint32_t(a[i]);
    const uint32_t ub = uint32_t(b[i]);
    const uint32_t uc = uint32_t(c[i]);
    misfit |= SignedMisfit(ua, bits) | SignedMisfit(ub, bits) |
              SignedMisfit(uc, bits);
    p = PutBranchFree(ua & mask, bits, p, accumulator, pending);
    p = PutBranchFree(ub & mask, bits, p, accumulator, pending);
    p = PutBranchFree(uc & mask, bits, p, accumulator, pending);
  }
  if (misfit != 0) FailSignedFit(bits, count, a, b, c);
  EndBulk(p, accumulator, pending, new_bits);
}

void BitPacker::PutUnsignedDeltas(int bits, size_t count,
                                  const uint32_t* values, uint32_t base) {
  VPSIM_CHECK(bits >= 1 && bits <= 32);
  VPSIM_CHECK(count == 0 || values != nullptr);
  const uint64_t new_bits = uint64_t(count) * uint64_t(bits);
  uint8_t* p = BeginBulk(new_bits);
  uint32_t misfit = 0;
  size_t i = 0;
  if (pending_bits_ == 0) {
    const size_t groups = count / kGroup;
    p = kDeltaKernels[size_t(bits - 1)](groups, values, base, p, &misfit);
    i = groups * kGroup;
  }
  const uint32_t mask = LowMask(bits);
  uint64_t accumulator = accumulator_;
  int pending = pending_bits_;
  for (; i < count; ++i) {
    misfit |= DeltaMisfit(values[i], base, bits);
    p = PutBranchFree((values[i] - base) & mask, bits, p, accumulator, pending);
  }
  VPSIM_CHECK_MSG(misfit == 0, "unsigned field (value - base) does not fit");
  EndBulk(p, accumulator, pending, new_bits);
}

}  // namespace vpsim
