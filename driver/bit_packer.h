// BitPacker: appends fields of 1..32 bits to a byte buffer, LSB-first, in
// 32-bit little-endian words: the bit string of kVertexBlock and kIndexBlock
// (chip_model/stream_format.h). Its inverse is chip_model/bit_unpacker.h.
//
// Field k starts at the bit that follows field k-1; bit i of the string is bit
// (i mod 32) of word i / 32, and words are stored little-endian, so the string
// is also LSB-first over bytes. Flush() zero-fills the last word.
//
// Cost: PutSigned()/PutUnsigned() are for headers and tests: a call each,
// the accumulator lives in the object, and a word is appended with a resize.
// The bulk calls (PutSignedInterleaved3(), PutUnsignedDeltas()) are the
// per-vertex path: one range pass (a vectorisable min/max), one resize of the
// buffer, then a branch-free loop with the accumulator in registers and a
// store per field. Nothing is allocated per field.
//
// Values that do not fit their width are programmer errors (the encoder's
// callers quantise with core/fixed_point.h first), so they CHECK-fail rather
// than being wrapped into the field.
#ifndef VPSIM_DRIVER_BIT_PACKER_H_
#define VPSIM_DRIVER_BIT_PACKER_H_

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {

// Stores v little-endian at p (4 bytes), whatever the host's byte order.
inline void StoreLittleEndian32(uint8_t* p, uint32_t v) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(p, &v, sizeof v);
  } else {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
    p[2] = uint8_t(v >> 16);
    p[3] = uint8_t(v >> 24);
  }
}

class BitPacker {
 public:
  // Appends to *out (not owned; must outlive the packer). Existing bytes are
  // kept; the bit string starts at out->size(), which the stream format keeps
  // 32-bit aligned.
  explicit BitPacker(std::vector<uint8_t>* out) : out_(out) {
    VPSIM_CHECK(out != nullptr);
  }
  BitPacker(const BitPacker&) = delete;
  BitPacker& operator=(const BitPacker&) = delete;
  // Bits put but not flushed would be lost silently: that is a bug.
  ~BitPacker() { VPSIM_CHECK_MSG(pending_bits_ == 0, "BitPacker not flushed"); }

  // value must fit `bits` (1..32) as two's complement: MinRaw..MaxRaw.
  void PutSigned(int32_t value, int bits) {
    VPSIM_CHECK(bits >= 1 && bits <= 32);
    VPSIM_CHECK_MSG(FitsSigned(value, bits), "signed field does not fit");
    Put(uint32_t(value) & LowMask(bits), bits);
  }

  // value must fit `bits` (1..32): value < 2^bits.
  void PutUnsigned(uint32_t value, int bits) {
    VPSIM_CHECK(bits >= 1 && bits <= 32);
    VPSIM_CHECK_MSG((value & ~LowMask(bits)) == 0,
                    "unsigned field does not fit");
    Put(value, bits);
  }

  // Fields a[0] b[0] c[0] a[1] b[1] c[1] ... (3 * count fields of `bits`
  // bits, 1..32): the x y z interleaving of kVertexBlock from SoA arrays.
  // Every value must fit `bits` as two's complement.
  void PutSignedInterleaved3(int bits, size_t count, const int32_t* a,
                             const int32_t* b, const int32_t* c) {
    VPSIM_CHECK(bits >= 1 && bits <= 32);
    VPSIM_CHECK(count == 0 || (a != nullptr && b != nullptr && c != nullptr));
    CheckSignedFit(bits, count, a, 0);
    CheckSignedFit(bits, count, b, 1);
    CheckSignedFit(bits, count, c, 2);
    const uint32_t mask = LowMask(bits);
    uint8_t* p = BeginBulk(3 * uint64_t(count) * uint64_t(bits));
    uint64_t accumulator = accumulator_;
    int pending = pending_bits_;
    for (size_t i = 0; i < count; ++i) {
      p = PutBranchFree(uint32_t(a[i]) & mask, bits, p, &accumulator, &pending);
      p = PutBranchFree(uint32_t(b[i]) & mask, bits, p, &accumulator, &pending);
      p = PutBranchFree(uint32_t(c[i]) & mask, bits, p, &accumulator, &pending);
    }
    EndBulk(p, accumulator, pending, 3 * uint64_t(count) * uint64_t(bits));
  }

  // Fields values[i] - base for i < count, each unsigned in `bits` (1..32):
  // kIndexBlock. Every value must be >= base with values[i] - base < 2^bits.
  void PutUnsignedDeltas(int bits, size_t count, const uint32_t* values,
                         uint32_t base) {
    VPSIM_CHECK(bits >= 1 && bits <= 32);
    VPSIM_CHECK(count == 0 || values != nullptr);
    uint32_t lo = std::numeric_limits<uint32_t>::max();
    uint32_t hi = 0;
    for (size_t i = 0; i < count; ++i) {
      lo = std::min(lo, values[i]);
      hi = std::max(hi, values[i]);
    }
    VPSIM_CHECK_MSG(count == 0 || (lo >= base && hi - base <= LowMask(bits)),
                    "unsigned field (value - base) does not fit");
    uint8_t* p = BeginBulk(uint64_t(count) * uint64_t(bits));
    uint64_t accumulator = accumulator_;
    int pending = pending_bits_;
    for (size_t i = 0; i < count; ++i) {
      p = PutBranchFree(values[i] - base, bits, p, &accumulator, &pending);
    }
    EndBulk(p, accumulator, pending, uint64_t(count) * uint64_t(bits));
  }

  // Zero-fills to the next 32-bit boundary and appends the last word; a no-op
  // on a boundary. The format counts these zero bits as padding.
  void Flush() {
    if (pending_bits_ == 0) return;
    padding_bits_ += size_t(32 - pending_bits_);
    AppendWord(uint32_t(accumulator_));
    accumulator_ = 0;
    pending_bits_ = 0;
  }

  // Zero-fill bits added by Flush() since construction.
  size_t padding_bits() const { return padding_bits_; }
  // Field bits put since construction (padding excluded).
  uint64_t field_bits() const { return field_bits_; }

 private:
  static uint32_t LowMask(int bits) {
    return uint32_t((uint64_t{1} << bits) - 1);
  }

  // field < 2^bits. pending_bits_ < 32 on entry, so the accumulator never
  // holds more than 63 bits.
  void Put(uint32_t field, int bits) {
    accumulator_ |= uint64_t{field} << pending_bits_;
    pending_bits_ += bits;
    field_bits_ += uint64_t(bits);
    if (pending_bits_ >= 32) {
      AppendWord(uint32_t(accumulator_));
      accumulator_ >>= 32;
      pending_bits_ -= 32;
    }
  }

  // The failure path names the array (0, 1, 2 = a, b, c) and the element.
  static void CheckSignedFit(int bits, size_t count, const int32_t* v,
                             int array) {
    int32_t lo = 0;
    int32_t hi = 0;
    for (size_t i = 0; i < count; ++i) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    if (lo >= MinRaw(bits) && hi <= MaxRaw(bits)) return;
    size_t i = 0;
    while (FitsSigned(v[i], bits)) ++i;
    const std::string message = "array " + std::to_string(array) +
                                " element " + std::to_string(i) + " = " +
                                std::to_string(v[i]) + " does not fit " +
                                std::to_string(bits) + " bits";
    internal::CheckFailed(__FILE__, __LINE__, "FitsSigned(value, bits)",
                          message.c_str());
  }

  // Sizes the buffer once for the words a bulk call will write, counting the
  // partial word it ends in, and returns where the current word goes.
  uint8_t* BeginBulk(uint64_t new_bits) {
    const uint64_t words = (uint64_t(pending_bits_) + new_bits + 31) / 32;
    const size_t start = out_->size();
    out_->resize(start + size_t(4 * words));
    return out_->data() + start;
  }

  // Stores the current word at p after every field (so no branch decides
  // when a word is complete) and moves p on when it is. Every store lands in
  // the word that holds the field's first bit, which BeginBulk() sized for.
  static uint8_t* PutBranchFree(uint32_t field, int bits, uint8_t* p,
                                uint64_t* accumulator, int* pending) {
    *accumulator |= uint64_t{field} << *pending;
    *pending += bits;
    StoreLittleEndian32(p, uint32_t(*accumulator));
    const int full = *pending >> 5;  // 0 or 1: pending < 64
    *accumulator >>= 32 * full;
    *pending -= 32 * full;
    return p + 4 * full;
  }

  // The partial word (if any) stays in the accumulator, as after Put(), so
  // the buffer ends at the last complete word.
  void EndBulk(uint8_t* p, uint64_t accumulator, int pending,
               uint64_t new_bits) {
    out_->resize(size_t(p - out_->data()));
    accumulator_ = accumulator;
    pending_bits_ = pending;
    field_bits_ += new_bits;
  }

  void AppendWord(uint32_t word) {
    const size_t n = out_->size();
    out_->resize(n + 4);
    StoreLittleEndian32(out_->data() + n, word);
  }

  std::vector<uint8_t>* out_;
  uint64_t accumulator_ = 0;  // pending bits in its low pending_bits_ bits
  int pending_bits_ = 0;
  size_t padding_bits_ = 0;
  uint64_t field_bits_ = 0;
};

}  // namespace vpsim

#endif  // VPSIM_DRIVER_BIT_PACKER_H_
