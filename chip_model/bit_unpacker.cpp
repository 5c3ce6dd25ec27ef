#include "chip_model/bit_unpacker.h"

#include <algorithm>
#include <array>
#include <utility>

namespace vpsim {
namespace {

// ------------------------------------------- width-specialised kernels --
//
// The inverse of driver/bit_packer.cpp's kernels: 32 fields of kBits bits
// take exactly kBits words, so within a group that starts on a word boundary
// every field's word and shift are compile-time constants.

template <int kBits, int kField>
inline uint32_t FieldAt(const uint32_t* words) {
  constexpr int kPosition = kField * kBits;
  constexpr int kWord = kPosition / 32;
  constexpr int kShift = kPosition % 32;
  uint32_t v = words[kWord] >> kShift;
  if constexpr (kShift + kBits > 32) {
    v |= words[kWord + 1] << (32 - kShift);  // the part in the next word
  }
  return v;  // bits above kBits are the next field's: callers drop them
}

template <int kBits>
inline int32_t SignExtend(uint32_t v) {
  // C++20: modular conversion, arithmetic right shift.
  return int32_t(v << (32 - kBits)) >> (32 - kBits);
}

template <int kBits>
inline uint32_t LowBits(uint32_t v) {
  if constexpr (kBits == 32) {
    return v;
  } else {
    return v & ((uint32_t{1} << kBits) - 1);
  }
}

// Field k of a group is coordinate k % 3 of vertex k / 3: written straight
// to its SoA array, no staging buffer.
template <int kBits, size_t... kFields>
inline void SignedFieldsInterleaved3(const uint32_t* words, int32_t* a,
                                     int32_t* b, int32_t* c,
                                     std::index_sequence<kFields...>) {
  int32_t* const arrays[3] = {a, b, c};
  ((arrays[kFields % 3][kFields / 3] =
        SignExtend<kBits>(FieldAt<kBits, int(kFields)>(words))),
   ...);
}

template <int kBits, size_t... kFields>
inline void UnsignedFields(const uint32_t* words, uint32_t* fields,
                           std::index_sequence<kFields...>) {
  ((fields[kFields] = LowBits<kBits>(FieldAt<kBits, int(kFields)>(words))),
   ...);
}

constexpr size_t kGroup = 32;  // vertices or indices per group

template <int kWords>
inline void LoadWords(const uint8_t* in, uint32_t* words) {
  for (int i = 0; i < kWords; ++i) words[i] = LoadLittleEndian32(in + 4 * i);
}

template <int kBits>
void UnpackInterleaved3Groups(size_t groups, const uint8_t* in, int32_t* a,
                              int32_t* b, int32_t* c) {
  for (size_t g = 0; g < groups; ++g) {
    uint32_t words[3 * kBits];
    LoadWords<3 * kBits>(in, words);
    SignedFieldsInterleaved3<kBits>(words, a, b, c,
                                    std::make_index_sequence<3 * kGroup>());
    in += 12 * kBits;
    a += kGroup;
    b += kGroup;
    c += kGroup;
  }
}

template <int kBits>
void UnpackUnsignedGroups(size_t groups, const uint8_t* in, uint32_t* out) {
  for (size_t g = 0; g < groups; ++g) {
    uint32_t words[kBits];
    LoadWords<kBits>(in, words);
    UnsignedFields<kBits>(words, out, std::make_index_sequence<kGroup>());
    in += 4 * kBits;
    out += kGroup;
  }
}

using Interleaved3Kernel = void (*)(size_t, const uint8_t*, int32_t*, int32_t*,
                                    int32_t*);
using UnsignedKernel = void (*)(size_t, const uint8_t*, uint32_t*);

// Indexed by bits - 1.
template <size_t... kIndex>
constexpr std::array<Interleaved3Kernel, 32> Interleaved3Kernels(
    std::index_sequence<kIndex...>) {
  return {&UnpackInterleaved3Groups<int(kIndex) + 1>...};
}
template <size_t... kIndex>
constexpr std::array<UnsignedKernel, 32> UnsignedKernels(
    std::index_sequence<kIndex...>) {
  return {&UnpackUnsignedGroups<int(kIndex) + 1>...};
}
constexpr std::array<Interleaved3Kernel, 32> kInterleaved3Kernels =
    Interleaved3Kernels(std::make_index_sequence<32>());
constexpr std::array<UnsignedKernel, 32> kUnsignedKernels =
    UnsignedKernels(std::make_index_sequence<32>());

}  // namespace

void BitUnpacker::GetSignedInterleaved3(int bits, size_t count, int32_t* a,
                                        int32_t* b, int32_t* c) {
  VPSIM_CHECK(bits >= 1 && bits <= 32);
  VPSIM_CHECK(count == 0 || (a != nullptr && b != nullptr && c != nullptr));
  size_t i = 0;
  if (available_bits_ == 0 && !overrun_) {  // on a word boundary
    const size_t group_bytes = 12 * size_t(bits);
    const size_t groups =
        std::min(count / kGroup, size_t(end_ - next_) / group_bytes);
    kInterleaved3Kernels[size_t(bits - 1)](groups, next_, a, b, c);
    next_ += groups * group_bytes;
    i = groups * kGroup;
  }
  for (; i < count; ++i) {
    a[i] = GetSigned(bits);
    b[i] = GetSigned(bits);
    c[i] = GetSigned(bits);
  }
}

void BitUnpacker::GetUnsignedArray(int bits, size_t count, uint32_t* out) {
  VPSIM_CHECK(bits >= 1 && bits <= 32);
  VPSIM_CHECK(count == 0 || out != nullptr);
  size_t i = 0;
  if (available_bits_ == 0 && !overrun_) {
    const size_t group_bytes = 4 * size_t(bits);
    const size_t groups =
        std::min(count / kGroup, size_t(end_ - next_) / group_bytes);
    kUnsignedKernels[size_t(bits - 1)](groups, next_, out);
    next_ += groups * group_bytes;
    i = groups * kGroup;
  }
  for (; i < count; ++i) out[i] = GetUnsigned(bits);
}

}  // namespace vpsim
