// BitPacker: appends fields of 1..32 bits to a byte buffer, LSB-first, in
// 32-bit little-endian words: the bit string of kVertexBlock and kIndexBlock
// (chip_model/stream_format.h). Its inverse is chip_model/bit_unpacker.h.
//
// Field k starts at the bit that follows field k-1; bit i of the string is bit
// (i mod 32) of word i / 32, and words are stored little-endian, so the string
// is also LSB-first over bytes. Flush() zero-fills the last word.
//
// Two ways in, same bits out:
//  - PutSigned()/PutUnsigned(): one field per call, for headers and tests.
//    The accumulator lives in the object and a word is appended with a
//    resize, a few ns per field.
//  - the bulk calls PutSignedInterleaved3() and PutUnsignedDeltas(): the
//    per-vertex path. One resize of the buffer, then whole groups of 32
//    vertices (or 32 indices), which end on a word boundary, packed by a
//    kernel specialised per width: every shift is a constant, and there is
//    no loop-carried bit count. The remainder goes through a branch-free
//    loop with the accumulator in registers. The range CHECK rides along in
//    the same pass (an OR per field).
// Nothing is allocated per field.
//
// Values that do not fit their width are programmer errors (the encoder's
// callers quantise with core/fixed_point.h first), so they CHECK-fail rather
// than being wrapped into the field.
#ifndef VPSIM_DRIVER_BIT_PACKER_H_
#define VPSIM_DRIVER_BIT_PACKER_H_

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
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
  // Appends to *out (not owned; must outlive the packer, and nothing else may
  // append to it while the packer is in use). Existing bytes are kept; the
  // bit string starts at out->size(), which the stream format keeps 32-bit
  // aligned. Until Flush(), the last partial word is held in the packer.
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
  // bits, 1..32): the x y z interleaving of kVertexBlock, from SoA arrays.
  // Every value must fit `bits` as two's complement; the CHECK names the
  // array (0, 1, 2 for a, b, c) and the element.
  void PutSignedInterleaved3(int bits, size_t count, const int32_t* a,
                             const int32_t* b, const int32_t* c);

  // Fields values[i] - base for i < count, unsigned in `bits` (1..32): the
  // fields of kIndexBlock. Every value must lie in [base, base + 2^bits).
  void PutUnsignedDeltas(int bits, size_t count, const uint32_t* values,
                         uint32_t base);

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

  void AppendWord(uint32_t word) {
    const size_t n = out_->size();
    out_->resize(n + 4);
    StoreLittleEndian32(out_->data() + n, word);
  }

  // Bulk-call plumbing (bit_packer.cpp).
  uint8_t* BeginBulk(uint64_t new_bits);
  void EndBulk(uint8_t* p, uint64_t accumulator, int pending,
               uint64_t new_bits);

  std::vector<uint8_t>* out_;
  uint64_t accumulator_ = 0;  // pending bits in its low pending_bits_ bits
  int pending_bits_ = 0;
  size_t padding_bits_ = 0;
  uint64_t field_bits_ = 0;
};

}  // namespace vpsim

#endif  // VPSIM_DRIVER_BIT_PACKER_H_
