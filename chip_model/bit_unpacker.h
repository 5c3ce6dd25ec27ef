// BitUnpacker: reads fields of 1..32 bits, LSB-first, from 32-bit
// little-endian words: the bit string of kVertexBlock and kIndexBlock
// (chip_model/stream_format.h). The inverse of driver/bit_packer.h.
//
// Bounds: it never reads outside [data, data + size). A field that would need
// bits past the end reads as 0 and sets overrun(); from then on every field
// reads as 0 and overrun() stays set. Callers check it once after a loop
// instead of once per field. The stream decoder validates a block's size
// before unpacking it, so there an overrun is a bug and is CHECKed.
//
// Cost: GetUnsigned()/GetSigned() are a shift, a mask and a refill branch
// (taken once per 32 bits) with the state in the object. The bulk calls
// GetSignedInterleaved3() and GetUnsignedArray() are the per-vertex path:
// whole groups of 32 vertices (or 32 indices) from a word boundary, which
// the span holds in full, go through a kernel specialised per width (every
// shift a constant, no loop-carried bit count, bit_unpacker.cpp); the rest
// goes through GetSigned()/GetUnsigned().
#ifndef VPSIM_CHIP_MODEL_BIT_UNPACKER_H_
#define VPSIM_CHIP_MODEL_BIT_UNPACKER_H_

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/check.h"

namespace vpsim {

// Loads the little-endian u32 at p (4 bytes), whatever the host's byte order.
inline uint32_t LoadLittleEndian32(const uint8_t* p) {
  if constexpr (std::endian::native == std::endian::little) {
    uint32_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
  } else {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 |
           uint32_t(p[3]) << 24;
  }
}

inline uint16_t LoadLittleEndian16(const uint8_t* p) {
  return uint16_t(p[0] | p[1] << 8);
}

class BitUnpacker {
 public:
  // data: `size` bytes, not owned; size is a whole number of 32-bit words
  // (the stream keeps every bit string word-aligned and word-sized).
  BitUnpacker(const uint8_t* data, size_t size)
      : next_(data), end_(data + size) {
    VPSIM_CHECK(size % 4 == 0);
    VPSIM_CHECK(data != nullptr || size == 0);
  }

  // The next `bits` (1..32) bits as an unsigned value; 0 and overrun() if the
  // span holds fewer.
  uint32_t GetUnsigned(int bits) {
    if (available_bits_ < bits) {
      if (end_ - next_ < 4) {
        // Drop what is left, so every later read also takes this path and
        // returns 0: no extra branch on the fast path for stickiness.
        overrun_ = true;
        next_ = end_;
        accumulator_ = 0;
        available_bits_ = 0;
        return 0;
      }
      // available_bits_ < bits <= 32, so the new word fits above them.
      accumulator_ |= uint64_t{LoadLittleEndian32(next_)} << available_bits_;
      next_ += 4;
      available_bits_ += 32;
    }
    const uint32_t field = uint32_t(accumulator_ & ((uint64_t{1} << bits) - 1));
    accumulator_ >>= bits;
    available_bits_ -= bits;
    return field;
  }

  // The next `bits` (1..32) bits as two's complement, sign-extended.
  int32_t GetSigned(int bits) {
    const int unused = 32 - bits;
    // C++20: the conversion is modular and >> on a negative value is
    // arithmetic, so this is the sign extension on every compiler.
    return int32_t(GetUnsigned(bits) << unused) >> unused;
  }

  // a[i], b[i], c[i] for i < count from fields a0 b0 c0 a1 ... of `bits`
  // (1..32) bits, sign-extended: the interleaving of kVertexBlock into SoA
  // arrays of `count` entries each.
  void GetSignedInterleaved3(int bits, size_t count, int32_t* a, int32_t* b,
                             int32_t* c);
  // out[i] for i < count, unsigned fields of `bits` (1..32) bits.
  void GetUnsignedArray(int bits, size_t count, uint32_t* out);

  bool overrun() const { return overrun_; }

  // True if every bit not yet read is zero: the format's padding rule.
  // O(remaining words); the decoder checks only the last word instead.
  bool RemainingBitsAreZero() const {
    if (accumulator_ != 0) return false;
    for (const uint8_t* p = next_; p != end_; ++p) {
      if (*p != 0) return false;
    }
    return true;
  }

 private:
  const uint8_t* next_;  // next unread word
  const uint8_t* end_;
  uint64_t accumulator_ = 0;  // unread bits in its low available_bits_ bits
  int available_bits_ = 0;
  bool overrun_ = false;
};

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_BIT_UNPACKER_H_
