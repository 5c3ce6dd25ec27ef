#include "chip_model/stream_decoder.h"

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "chip_model/bit_unpacker.h"
#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

using stream::Opcode;

constexpr uint64_t kMaxU32 = std::numeric_limits<uint32_t>::max();
constexpr size_t kHeaderBytes = stream::kHeaderBytes;
// Payload bytes before the bit string (stream_format.h).
constexpr uint32_t kVertexPrefixBytes = 4;  // u32 count
constexpr uint32_t kIndexPrefixBytes = 8;   // u32 count, u32 base
constexpr uint32_t kBeginPayloadBytes = 8;
constexpr uint32_t kTransformPayloadBytes = 16 * 8;
constexpr uint32_t kViewportPayloadBytes = 6 * 8;
constexpr uint32_t kDrawPayloadBytes = 8;
constexpr uint32_t kIndexBufferIdBytes = 4;  // kIndexBuffer's u32 buffer_id
constexpr uint32_t kDrawResidentPayloadBytes = 20;
// kSpatialBlock: u32 count, u16 delta_bits, u16 reserved, 3 x i32 centre.
constexpr uint32_t kSpatialPrefixBytes = 20;
constexpr uint32_t kLightingPrefixBytes = 16;  // flags, count, bits, reserved
constexpr uint32_t kNormalPrefixBytes = 8;     // u32 count, i32 exponent
constexpr uint32_t kColorPrefixBytes = 4;      // u32 count

Status Fail(uint64_t offset, const std::string& reason) {
  return Status::Error("stream offset " + std::to_string(offset) + ": " +
                       reason);
}

std::string Hex32(uint32_t v) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%08" PRIX32, v);
  return buffer;
}

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

double LoadF64(const uint8_t* p) {
  const uint64_t lo = LoadLittleEndian32(p);
  const uint64_t hi = LoadLittleEndian32(p + 4);
  return std::bit_cast<double>(lo | hi << 32);
}

bool IsKnownOpcode(uint16_t value) {
  return (value >= static_cast<uint16_t>(Opcode::kStreamBegin) &&
          value <= static_cast<uint16_t>(Opcode::kColorBlock)) ||
         (value >= static_cast<uint16_t>(Opcode::kSpatialBlock) &&
          value <= static_cast<uint16_t>(Opcode::kTemporalDrawList));
}

std::string Name(const Packet& packet) {
  return IsKnownOpcode(static_cast<uint16_t>(packet.opcode))
             ? ToString(packet.opcode)
             : "opcode " + std::to_string(static_cast<uint16_t>(packet.opcode));
}

Status RequireAuxZero(const Packet& packet) {
  if (packet.aux != 0) {
    return Fail(packet.offset, Name(packet) + " aux is " +
                                   std::to_string(packet.aux) + ", must be 0");
  }
  return Status::Ok();
}

Status RequirePayloadBytes(const Packet& packet, uint64_t needed) {
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset, Name(packet) + " payload_bytes is " +
                                   std::to_string(packet.payload_bytes) +
                                   ", must be " + std::to_string(needed));
  }
  return Status::Ok();
}

// stream_format.h: the last word of a bit string is zero-filled. The payload
// size has been checked, so only the last word can hold padding.
Status RequireZeroPadding(const Packet& packet, uint64_t field_bits) {
  const int used = int(field_bits % 32);
  if (used == 0) return Status::Ok();
  const uint32_t last_word_offset = packet.payload_bytes - 4;
  const uint32_t last_word =
      LoadLittleEndian32(packet.payload + last_word_offset);
  if ((last_word >> used) != 0) {
    return Fail(packet.offset + kHeaderBytes + last_word_offset,
                Name(packet) + " padding bits are not zero (last word " +
                    Hex32(last_word) + ", " + std::to_string(used) +
                    " field bits)");
  }
  return Status::Ok();
}

Status ValidateBegin(const Packet& packet) {
  if (Status s = RequireAuxZero(packet); !s.ok()) return s;
  if (Status s = RequirePayloadBytes(packet, kBeginPayloadBytes); !s.ok()) {
    return s;
  }
  const uint8_t* p = packet.payload;
  const uint64_t at = packet.offset + kHeaderBytes;
  const uint32_t magic = LoadLittleEndian32(p);
  if (magic != stream::kMagic) {
    return Fail(at, "bad magic " + Hex32(magic) + ", expected " +
                        Hex32(stream::kMagic) + " ('VPS1')");
  }
  const uint16_t version = LoadLittleEndian16(p + 4);
  if (version != stream::kVersion) {
    return Fail(at + 4, "unsupported stream version " +
                            std::to_string(version) + " (this decoder reads " +
                            std::to_string(stream::kVersion) + ")");
  }
  const uint16_t reserved = LoadLittleEndian16(p + 6);
  if (reserved != 0) {
    return Fail(at + 6, "kStreamBegin reserved u16 is " +
                            std::to_string(reserved) + ", must be 0");
  }
  return Status::Ok();
}

Status ValidateVertexBlock(const Packet& packet) {
  const int bits = packet.aux;
  const bool is_float = bits == stream::kFloat32Vertices;
  if (!is_float &&
      (bits < stream::kMinVertexBits || bits > stream::kMaxVertexBits)) {
    return Fail(packet.offset, "kVertexBlock bits " + std::to_string(bits) +
                                   " outside 2..32 (0 = float32)");
  }
  if (packet.payload_bytes < kVertexPrefixBytes) {
    return Fail(packet.offset, "kVertexBlock payload_bytes " +
                                   std::to_string(packet.payload_bytes) +
                                   " has no room for its u32 count");
  }
  const uint64_t count = LoadLittleEndian32(packet.payload);
  // 64-bit: 3 * (2^32 - 1) * 32 bits does not fit 32.
  const uint64_t field_bits = is_float ? 0 : 3 * count * uint64_t(bits);
  const uint64_t needed = kVertexPrefixBytes +
                          (is_float ? 12 * count : 4 * CeilDiv(field_bits, 32));
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset,
                "kVertexBlock of " + std::to_string(count) + " vertices at " +
                    (is_float ? std::string("float32")
                              : std::to_string(bits) + " bits") +
                    " needs payload_bytes " + std::to_string(needed) +
                    ", header says " + std::to_string(packet.payload_bytes));
  }
  return RequireZeroPadding(packet, field_bits);
}

// kIndexBlock, and kIndexBuffer after its buffer_id (`skip` bytes).
Status ValidateIndexBlock(const Packet& packet, uint32_t skip = 0) {
  const char* name = skip == 0 ? "kIndexBlock" : "kIndexBuffer";
  const int bits = packet.aux;
  if (bits < 1 || bits > 32) {
    return Fail(packet.offset, std::string(name) + " bits " +
                                   std::to_string(bits) + " outside 1..32");
  }
  if (packet.payload_bytes < skip + kIndexPrefixBytes) {
    return Fail(packet.offset, std::string(name) + " payload_bytes " +
                                   std::to_string(packet.payload_bytes) +
                                   " has no room for its u32 count and base");
  }
  const uint64_t count = LoadLittleEndian32(packet.payload + skip);
  const uint64_t field_bits = count * uint64_t(bits);
  const uint64_t needed = skip + kIndexPrefixBytes + 4 * CeilDiv(field_bits, 32);
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset, std::string(name) + " of " +
                                   std::to_string(count) + " indices at " +
                                   std::to_string(bits) +
                                   " bits needs payload_bytes " +
                                   std::to_string(needed) + ", header says " +
                                   std::to_string(packet.payload_bytes));
  }
  if (skip != 0 && LoadLittleEndian32(packet.payload) == 0) {
    return Fail(packet.offset + kHeaderBytes, "kIndexBuffer buffer_id 0");
  }
  return RequireZeroPadding(packet, field_bits);
}

// kSpatialBlock, or kSpatioTemporalUpload after its u32 slot (skip = 4):
// the spatial layout from payload + skip.
Status ValidateSpatialBlock(const Packet& packet, uint32_t skip = 0) {
  const std::string name = Name(packet);
  const int bits = packet.aux;
  if (bits < stream::kMinVertexBits || bits > stream::kMaxVertexBits) {
    return Fail(packet.offset,
                name + " bits " + std::to_string(bits) + " outside 2..32");
  }
  if (packet.payload_bytes < skip + kSpatialPrefixBytes) {
    return Fail(
        packet.offset,
        name + " payload_bytes " + std::to_string(packet.payload_bytes) +
            (skip != 0 ? " has no room for its slot, count, widths and centre"
                       : " has no room for its count, widths and centre"));
  }
  const uint8_t* p = packet.payload + skip;
  const uint64_t at = packet.offset + kHeaderBytes + skip;
  if (skip != 0 && LoadLittleEndian32(packet.payload) == 0) {
    return Fail(packet.offset + kHeaderBytes, name + " slot 0");
  }
  const uint64_t count = LoadLittleEndian32(p);
  const int delta_bits = LoadLittleEndian16(p + 4);
  const int max_delta_bits = std::min(bits + 1, 32);
  if (delta_bits > max_delta_bits) {
    return Fail(at + 4, name + " delta_bits " + std::to_string(delta_bits) +
                            " outside 0.." + std::to_string(max_delta_bits));
  }
  const uint16_t reserved = LoadLittleEndian16(p + 6);
  if (reserved != 0) {
    return Fail(at + 6, name + " reserved u16 is " + std::to_string(reserved) +
                            ", must be 0");
  }
  for (int a = 0; a < 3; ++a) {
    const int64_t centre = int32_t(LoadLittleEndian32(p + 8 + 4 * a));
    if (!FitsSigned(centre, bits)) {
      return Fail(at + 8 + 4 * uint64_t(a),
                  name + " centre " + std::to_string(a) + " = " +
                      std::to_string(centre) + " does not fit " +
                      std::to_string(bits) + " bits");
    }
  }
  const uint64_t field_bits = 3 * count * uint64_t(delta_bits);
  const uint64_t needed =
      skip + kSpatialPrefixBytes + 4 * CeilDiv(field_bits, 32);
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset, name + " of " + std::to_string(count) +
                                   " vertices at " +
                                   std::to_string(delta_bits) +
                                   "-bit deltas needs payload_bytes " +
                                   std::to_string(needed) + ", header says " +
                                   std::to_string(packet.payload_bytes));
  }
  return RequireZeroPadding(packet, field_bits);
}

// kTemporalUpload: u32 slot, then a kVertexBlock payload; kTemporalDraw: u32
// slot, u32 count.
// kTemporalDrawList: u32 count (> 0), then count u32 slots (> 0).
Status ValidateTemporalDrawList(const Packet& packet) {
  if (Status s = RequireAuxZero(packet); !s.ok()) return s;
  if (packet.payload_bytes < 4) {
    return Fail(packet.offset, "kTemporalDrawList payload_bytes " +
                                   std::to_string(packet.payload_bytes) +
                                   " has no room for its u32 count");
  }
  const uint64_t count = LoadLittleEndian32(packet.payload);
  if (count == 0)
    return Fail(packet.offset + kHeaderBytes, "kTemporalDrawList of 0 slots");
  const uint64_t needed = 4 + 4 * count;
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset, "kTemporalDrawList of " + std::to_string(count) +
                                   " slots needs payload_bytes " +
                                   std::to_string(needed) + ", header says " +
                                   std::to_string(packet.payload_bytes));
  }
  for (uint64_t i = 0; i < count; ++i) {
    if (LoadLittleEndian32(packet.payload + 4 + 4 * i) == 0) {
      return Fail(packet.offset + kHeaderBytes + 4 + 4 * i,
                  "kTemporalDrawList entry " + std::to_string(i) + ": slot 0");
    }
  }
  return Status::Ok();
}

Status ValidateTemporal(const Packet& packet) {
  const char* name = ToString(packet.opcode);
  const int bits = packet.aux;
  if (bits < stream::kMinVertexBits || bits > stream::kMaxVertexBits) {
    return Fail(packet.offset, std::string(name) + " bits " + std::to_string(bits) +
                                   " outside 2..32");
  }
  if (packet.payload_bytes < 8) {
    return Fail(packet.offset, std::string(name) + " payload_bytes " +
                                   std::to_string(packet.payload_bytes) +
                                   " has no room for its u32 slot and count");
  }
  if (LoadLittleEndian32(packet.payload) == 0) {
    return Fail(packet.offset + kHeaderBytes, std::string(name) + " slot 0");
  }
  const uint64_t count = LoadLittleEndian32(packet.payload + 4);
  const bool upload = packet.opcode == Opcode::kTemporalUpload;
  const uint64_t field_bits = upload ? 3 * count * uint64_t(bits) : 0;
  const uint64_t needed = 8 + 4 * CeilDiv(field_bits, 32);
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset, std::string(name) + " of " + std::to_string(count) +
                                   " vertices needs payload_bytes " +
                                   std::to_string(needed) + ", header says " +
                                   std::to_string(packet.payload_bytes));
  }
  return RequireZeroPadding(packet, field_bits);
}

Status ValidateLighting(const Packet& packet) {
  if (Status s = RequireAuxZero(packet); !s.ok()) return s;
  if (packet.payload_bytes < kLightingPrefixBytes) {
    return Fail(packet.offset, "kSetLighting payload_bytes " +
                                   std::to_string(packet.payload_bytes) +
                                   " has no room for its 4 u32 fields");
  }
  const uint64_t at = packet.offset + kHeaderBytes;
  const uint32_t flags = LoadLittleEndian32(packet.payload);
  const uint32_t lights = LoadLittleEndian32(packet.payload + 4);
  const uint32_t colour_bits = LoadLittleEndian32(packet.payload + 8);
  const uint32_t reserved = LoadLittleEndian32(packet.payload + 12);
  if ((flags & ~stream::kLightingFlagsMask) != 0) {
    return Fail(at, "kSetLighting flags " + Hex32(flags) + " set reserved bits");
  }
  if (lights > uint32_t(stream::kMaxLightsInStream) || ((flags & 1) == 0 && lights != 0)) {
    return Fail(at + 4, "kSetLighting light_count " + std::to_string(lights) +
                            ((flags & 1) == 0 ? " with lighting off (must be 0)"
                                              : " above 8"));
  }
  if (colour_bits < 1 || colour_bits > uint32_t(stream::kMaxColorBits)) {
    return Fail(at + 8, "kSetLighting colour_bits " + std::to_string(colour_bits) +
                            " outside 1..16");
  }
  if (reserved != 0) {
    return Fail(at + 12, "kSetLighting reserved u32 is " + std::to_string(reserved) +
                             ", must be 0");
  }
  return RequirePayloadBytes(
      packet, kLightingPrefixBytes +
                  8 * uint64_t(stream::kLightingFixedF64s + stream::kLightF64s * lights));
}

// kNormalBlock (3 signed components, an exponent) and kColorBlock (4
// unsigned channels).
Status ValidateAttributeBlock(const Packet& packet) {
  const bool normals = packet.opcode == Opcode::kNormalBlock;
  const char* name = normals ? "kNormalBlock" : "kColorBlock";
  const int bits = packet.aux;
  const bool is_float = bits == 0;
  const int max_bits = normals ? stream::kMaxVertexBits : stream::kMaxColorBits;
  const int min_bits = normals ? stream::kMinVertexBits : 1;
  if (!is_float && (bits < min_bits || bits > max_bits)) {
    return Fail(packet.offset, std::string(name) + " bits " + std::to_string(bits) +
                                   " outside " + std::to_string(min_bits) + ".." +
                                   std::to_string(max_bits) + " (0 = float32)");
  }
  const uint32_t prefix = normals ? kNormalPrefixBytes : kColorPrefixBytes;
  if (packet.payload_bytes < prefix) {
    return Fail(packet.offset, std::string(name) + " payload_bytes " +
                                   std::to_string(packet.payload_bytes) +
                                   " has no room for its prefix");
  }
  const uint64_t count = LoadLittleEndian32(packet.payload);
  const uint64_t components = normals ? 3 : 4;
  const uint64_t field_bits = is_float ? 0 : components * count * uint64_t(bits);
  const uint64_t needed =
      prefix + (is_float ? 4 * components * count : 4 * CeilDiv(field_bits, 32));
  if (normals) {
    const int32_t exponent = int32_t(LoadLittleEndian32(packet.payload + 4));
    if (is_float ? exponent != 0
                 : (exponent < -stream::kMaxNormalExponent ||
                    exponent > stream::kMaxNormalExponent)) {
      return Fail(packet.offset + kHeaderBytes + 4,
                  "kNormalBlock exponent " + std::to_string(exponent) +
                      (is_float ? " (must be 0 for float32)" : " outside -64..64"));
    }
  }
  if (packet.payload_bytes != needed) {
    return Fail(packet.offset, std::string(name) + " of " + std::to_string(count) +
                                   " at " +
                                   (is_float ? std::string("float32")
                                             : std::to_string(bits) + " bits") +
                                   " needs payload_bytes " + std::to_string(needed) +
                                   ", header says " + std::to_string(packet.payload_bytes));
  }
  return RequireZeroPadding(packet, field_bits);
}

// Everything O(1) about a packet whose header and payload are in the span.
Status ValidatePacket(const Packet& packet) {
  switch (packet.opcode) {
    case Opcode::kStreamBegin:
      return ValidateBegin(packet);
    case Opcode::kSetTransform:
      if (Status s = RequireAuxZero(packet); !s.ok()) return s;
      return RequirePayloadBytes(packet, kTransformPayloadBytes);
    case Opcode::kSetViewport:
      if (Status s = RequireAuxZero(packet); !s.ok()) return s;
      return RequirePayloadBytes(packet, kViewportPayloadBytes);
    case Opcode::kVertexBlock:
      return ValidateVertexBlock(packet);
    case Opcode::kIndexBlock:
      return ValidateIndexBlock(packet);
    case Opcode::kDraw:
      if (packet.aux != stream::kPrimitiveTriangles) {
        return Fail(packet.offset, "kDraw primitive " +
                                       std::to_string(packet.aux) +
                                       " unknown (1 = triangles)");
      }
      return RequirePayloadBytes(packet, kDrawPayloadBytes);
    case Opcode::kEndFrame:
      if (Status s = RequireAuxZero(packet); !s.ok()) return s;
      return RequirePayloadBytes(packet, 0);
    case Opcode::kIndexBuffer:
      return ValidateIndexBlock(packet, kIndexBufferIdBytes);
    case Opcode::kDrawResident:
      if (packet.aux != stream::kPrimitiveTriangles) {
        return Fail(packet.offset, "kDrawResident primitive " +
                                       std::to_string(packet.aux) +
                                       " unknown (1 = triangles)");
      }
      return RequirePayloadBytes(packet, kDrawResidentPayloadBytes);
    case Opcode::kSpatialBlock:
      return ValidateSpatialBlock(packet);
    case Opcode::kSpatioTemporalUpload:
      return ValidateSpatialBlock(packet, 4);
    case Opcode::kTemporalDrawList:
      return ValidateTemporalDrawList(packet);
    case Opcode::kTemporalUpload:
    case Opcode::kTemporalDraw:
      return ValidateTemporal(packet);
    case Opcode::kSetLighting:
      return ValidateLighting(packet);
    case Opcode::kNormalBlock:
    case Opcode::kColorBlock:
      return ValidateAttributeBlock(packet);
  }
  return Fail(
      packet.offset,
      "unknown opcode " + std::to_string(static_cast<uint16_t>(packet.opcode)));
}

// The payload decoders take any Packet, so they re-validate it: a packet that
// did not come from Next() (or was altered) still cannot make them read out
// of bounds, provided payload really holds payload_bytes bytes.
Status RequirePacket(const Packet& packet, Opcode opcode) {
  if (packet.opcode != opcode) {
    return Fail(packet.offset, std::string("expected ") + ToString(opcode) +
                                   ", got " + Name(packet));
  }
  return ValidatePacket(packet);
}

Status DecodeDoubles(const Packet& packet, Opcode opcode, const char* what,
                     int n, double* out) {
  if (Status s = RequirePacket(packet, opcode); !s.ok()) return s;
  double values[16];
  VPSIM_CHECK(n <= 16);
  for (int i = 0; i < n; ++i) {
    values[i] = LoadF64(packet.payload + 8 * i);
    // A NaN or infinite matrix or viewport has no meaningful fixed-point
    // image; pass it on and every vertex of the frame is silently garbage.
    if (!std::isfinite(values[i])) {
      return Fail(packet.offset + kHeaderBytes + 8 * uint64_t(i),
                  std::string(ToString(opcode)) + " " + what + " " +
                      std::to_string(i) + " is not finite");
    }
  }
  std::copy(values, values + n, out);
  return Status::Ok();
}

}  // namespace

const char* ToString(stream::Opcode opcode) {
  switch (opcode) {
    case Opcode::kStreamBegin:
      return "kStreamBegin";
    case Opcode::kSetTransform:
      return "kSetTransform";
    case Opcode::kSetViewport:
      return "kSetViewport";
    case Opcode::kVertexBlock:
      return "kVertexBlock";
    case Opcode::kIndexBlock:
      return "kIndexBlock";
    case Opcode::kDraw:
      return "kDraw";
    case Opcode::kEndFrame:
      return "kEndFrame";
    case Opcode::kIndexBuffer:
      return "kIndexBuffer";
    case Opcode::kDrawResident:
      return "kDrawResident";
    case Opcode::kSpatialBlock:
      return "kSpatialBlock";
    case Opcode::kTemporalUpload:
      return "kTemporalUpload";
    case Opcode::kTemporalDraw:
      return "kTemporalDraw";
    case Opcode::kSpatioTemporalUpload:
      return "kSpatioTemporalUpload";
    case Opcode::kTemporalDrawList:
      return "kTemporalDrawList";
    case Opcode::kSetLighting:
      return "kSetLighting";
    case Opcode::kNormalBlock:
      return "kNormalBlock";
    case Opcode::kColorBlock:
      return "kColorBlock";
  }
  return "unknown opcode";
}

StreamDecoder::StreamDecoder(const uint8_t* data, size_t size)
    : data_(data), size_(size) {
  VPSIM_CHECK(data != nullptr || size == 0);
}

Status StreamDecoder::Next(Packet* packet) {
  VPSIM_CHECK(packet != nullptr);
  if (!error_.ok()) return error_;
  VPSIM_CHECK_MSG(offset_ < size_, "StreamDecoder::Next() at the end");
  const size_t remaining = size_ - offset_;
  if (remaining < kHeaderBytes) {
    error_ =
        Fail(offset_, "truncated packet header: " + std::to_string(remaining) +
                          " of " + std::to_string(kHeaderBytes) + " bytes");
    return error_;
  }
  const uint8_t* header = data_ + offset_;
  const uint16_t opcode = LoadLittleEndian16(header);
  Packet p;
  p.opcode = static_cast<Opcode>(opcode);
  p.aux = LoadLittleEndian16(header + 2);
  p.offset = offset_;
  p.payload = header + kHeaderBytes;
  p.payload_bytes = LoadLittleEndian32(header + 4);
  if (!IsKnownOpcode(opcode)) {
    error_ = Fail(offset_, "unknown opcode " + std::to_string(opcode));
  } else if (packets_ == 0 && p.opcode != Opcode::kStreamBegin) {
    error_ =
        Fail(offset_, std::string("first packet is ") + ToString(p.opcode) +
                          ", a stream starts with kStreamBegin");
  } else if (p.payload_bytes % 4 != 0) {
    error_ = Fail(offset_, Name(p) + " payload_bytes " +
                               std::to_string(p.payload_bytes) +
                               " is not a multiple of 4");
  } else if (p.payload_bytes > remaining - kHeaderBytes) {
    error_ = Fail(offset_,
                  "truncated " + Name(p) +
                      " payload: " + std::to_string(remaining - kHeaderBytes) +
                      " of " + std::to_string(p.payload_bytes) + " bytes");
  } else {
    error_ = ValidatePacket(p);
  }
  if (!error_.ok()) return error_;
  offset_ += kHeaderBytes + p.payload_bytes;
  ++packets_;
  *packet = p;
  return Status::Ok();
}

Status DecodeTransform(const Packet& packet, double clip_from_normalized[16]) {
  VPSIM_CHECK(clip_from_normalized != nullptr);
  return DecodeDoubles(packet, Opcode::kSetTransform, "entry", 16,
                       clip_from_normalized);
}

Status DecodeViewport(const Packet& packet, double out[6]) {
  VPSIM_CHECK(out != nullptr);
  return DecodeDoubles(packet, Opcode::kSetViewport, "value", 6, out);
}

Status DecodeVertexBlockHeader(const Packet& packet, VertexBlockView* view) {
  VPSIM_CHECK(view != nullptr);
  if (Status s = RequirePacket(packet, Opcode::kVertexBlock); !s.ok()) {
    return s;
  }
  view->bits = packet.aux;
  view->count = LoadLittleEndian32(packet.payload);
  return Status::Ok();
}

Status UnpackFixedVertices(const Packet& packet, int32_t* x, int32_t* y,
                           int32_t* z) {
  VertexBlockView view;
  if (Status s = DecodeVertexBlockHeader(packet, &view); !s.ok()) return s;
  if (view.bits == stream::kFloat32Vertices) {
    return Fail(packet.offset,
                "kVertexBlock is float32, not fixed point (use "
                "UnpackFloatVertices)");
  }
  VPSIM_CHECK(view.count == 0 ||
              (x != nullptr && y != nullptr && z != nullptr));
  // The size check above guarantees 3 * count * bits bits are present.
  BitUnpacker unpacker(packet.payload + kVertexPrefixBytes,
                       packet.payload_bytes - kVertexPrefixBytes);
  unpacker.GetSignedInterleaved3(view.bits, view.count, x, y, z);
  VPSIM_CHECK(!unpacker.overrun());
  return Status::Ok();
}

Status UnpackFloatVertices(const Packet& packet, float* x, float* y, float* z) {
  VertexBlockView view;
  if (Status s = DecodeVertexBlockHeader(packet, &view); !s.ok()) return s;
  if (view.bits != stream::kFloat32Vertices) {
    return Fail(packet.offset, "kVertexBlock is " + std::to_string(view.bits) +
                                   "-bit fixed point, not float32 (use "
                                   "UnpackFixedVertices)");
  }
  VPSIM_CHECK(view.count == 0 ||
              (x != nullptr && y != nullptr && z != nullptr));
  // IEEE bit patterns are all valid floats; NaN and infinity pass through,
  // as they would through a float T&L unit.
  const uint8_t* p = packet.payload + kVertexPrefixBytes;
  for (uint32_t i = 0; i < view.count; ++i, p += 12) {
    x[i] = std::bit_cast<float>(LoadLittleEndian32(p));
    y[i] = std::bit_cast<float>(LoadLittleEndian32(p + 4));
    z[i] = std::bit_cast<float>(LoadLittleEndian32(p + 8));
  }
  return Status::Ok();
}

namespace {

// The spatial layout of a kSpatialBlock (skip 0) or kSpatioTemporalUpload
// (skip 4, after the slot).
uint32_t SpatialSkip(const Packet& packet) {
  return packet.opcode == Opcode::kSpatioTemporalUpload ? 4 : 0;
}

}  // namespace

Status DecodeSpatialBlockHeader(const Packet& packet, SpatialBlockView* view) {
  VPSIM_CHECK(view != nullptr);
  if (packet.opcode != Opcode::kSpatialBlock &&
      packet.opcode != Opcode::kSpatioTemporalUpload) {
    return Fail(
        packet.offset,
        "expected kSpatialBlock or kSpatioTemporalUpload, got " + Name(packet));
  }
  if (Status s = ValidatePacket(packet); !s.ok()) return s;
  const uint32_t skip = SpatialSkip(packet);
  const uint8_t* p = packet.payload + skip;
  view->bits = packet.aux;
  view->slot = skip != 0 ? LoadLittleEndian32(packet.payload) : 0;
  view->count = LoadLittleEndian32(p);
  view->delta_bits = LoadLittleEndian16(p + 4);
  for (int a = 0; a < 3; ++a) view->centre[a] = int32_t(LoadLittleEndian32(p + 8 + 4 * a));
  return Status::Ok();
}

Status DecodeSpatialBlock(const Packet& packet, SpatialBlockView* view, int32_t* x,
                          int32_t* y, int32_t* z) {
  if (Status s = DecodeSpatialBlockHeader(packet, view); !s.ok()) return s;
  const uint32_t prefix = SpatialSkip(packet) + kSpatialPrefixBytes;
  const uint8_t* p = packet.payload;
  VPSIM_CHECK(view->count == 0 || (x != nullptr && y != nullptr && z != nullptr));
  if (view->delta_bits == 0) {
    std::fill(x, x + view->count, 0);
    std::fill(y, y + view->count, 0);
    std::fill(z, z + view->count, 0);
  } else {
    BitUnpacker unpacker(p + prefix, packet.payload_bytes - prefix);
    unpacker.GetSignedInterleaved3(view->delta_bits, view->count, x, y, z);
    VPSIM_CHECK(!unpacker.overrun());
  }
  // centre + delta must be an n-bit raw; the first that is not is named by
  // the offset of its delta field.
  const int64_t lo = MinRaw(view->bits), hi = MaxRaw(view->bits);
  int32_t* const out[3] = {x, y, z};
  for (uint32_t i = 0; i < view->count; ++i) {
    for (int a = 0; a < 3; ++a) {
      const int64_t v = int64_t(view->centre[a]) + out[a][i];
      if (v < lo || v > hi) {
        const uint64_t bit = (3 * uint64_t(i) + uint64_t(a)) * uint64_t(view->delta_bits);
        return Fail(
            packet.offset + kHeaderBytes + prefix + bit / 8,
            Name(packet) + " vertex " + std::to_string(i) + " coordinate " +
                std::to_string(a) + ": centre + delta = " + std::to_string(v) +
                " does not fit " + std::to_string(view->bits) + " bits");
      }
    }
  }
  return Status::Ok();
}

Status DecodeTemporalDrawList(const Packet& packet,
                              std::vector<uint32_t>* slots) {
  VPSIM_CHECK(slots != nullptr);
  slots->clear();
  if (Status s = RequirePacket(packet, Opcode::kTemporalDrawList); !s.ok())
    return s;
  const uint32_t count = LoadLittleEndian32(packet.payload);
  slots->resize(count);  // safe: the payload holds count u32s (checked)
  for (uint32_t i = 0; i < count; ++i) {
    (*slots)[i] = LoadLittleEndian32(packet.payload + 4 + 4 * uint64_t(i));
  }
  return Status::Ok();
}

Status DecodeTemporal(const Packet& packet, TemporalView* view, int32_t* x, int32_t* y,
                      int32_t* z) {
  VPSIM_CHECK(view != nullptr);
  if (packet.opcode != Opcode::kTemporalUpload && packet.opcode != Opcode::kTemporalDraw) {
    return Fail(packet.offset, "expected kTemporalUpload or kTemporalDraw, got " + Name(packet));
  }
  if (Status s = ValidatePacket(packet); !s.ok()) return s;
  view->bits = packet.aux;
  view->slot = LoadLittleEndian32(packet.payload);
  view->count = LoadLittleEndian32(packet.payload + 4);
  view->upload = packet.opcode == Opcode::kTemporalUpload;
  if (view->upload && x != nullptr) {
    BitUnpacker unpacker(packet.payload + 8, packet.payload_bytes - 8);
    unpacker.GetSignedInterleaved3(view->bits, view->count, x, y, z);
    VPSIM_CHECK(!unpacker.overrun());
  }
  return Status::Ok();
}

namespace {

// The indices of a kIndexBlock, or of a kIndexBuffer after its buffer_id.
Status DecodeIndices(const Packet& packet, Opcode opcode, uint32_t skip,
                     std::vector<uint32_t>* indices) {
  VPSIM_CHECK(indices != nullptr);
  indices->clear();
  if (Status s = RequirePacket(packet, opcode); !s.ok()) {
    return s;
  }
  const int bits = packet.aux;
  const uint32_t count = LoadLittleEndian32(packet.payload + skip);
  const uint32_t base = LoadLittleEndian32(packet.payload + skip + 4);
  // Safe to size from count: the payload holds count * bits bits (checked).
  indices->resize(count);
  uint32_t* out = indices->data();
  BitUnpacker unpacker(packet.payload + skip + kIndexPrefixBytes,
                       packet.payload_bytes - skip - kIndexPrefixBytes);
  unpacker.GetUnsignedArray(bits, count, out);
  VPSIM_CHECK(!unpacker.overrun());
  // base + field must not wrap (stream_format.h); track the largest field
  // instead of branching on every index (the loop vectorises).
  uint32_t max_field = 0;
  for (uint32_t i = 0; i < count; ++i) {
    max_field = std::max(max_field, out[i]);
    out[i] += base;
  }
  if (max_field > kMaxU32 - base) {
    uint32_t i = 0;
    while (out[i] >= base) ++i;  // the first that wrapped
    indices->clear();
    return Fail(packet.offset + kHeaderBytes + skip + kIndexPrefixBytes +
                    uint64_t(i) * uint64_t(bits) / 8,
                std::string(ToString(opcode)) + " index " + std::to_string(i) + ": base " +
                    std::to_string(base) + " + field exceeds 2^32 - 1");
  }
  return Status::Ok();
}

}  // namespace

Status DecodeIndexBlock(const Packet& packet, std::vector<uint32_t>* indices) {
  return DecodeIndices(packet, Opcode::kIndexBlock, 0, indices);
}

Status DecodeIndexBuffer(const Packet& packet, uint32_t* buffer_id,
                         std::vector<uint32_t>* indices) {
  VPSIM_CHECK(buffer_id != nullptr);
  if (Status s = DecodeIndices(packet, Opcode::kIndexBuffer, kIndexBufferIdBytes,
                               indices);
      !s.ok()) {
    return s;
  }
  *buffer_id = LoadLittleEndian32(packet.payload);
  return Status::Ok();
}

Status DecodeDrawResident(const Packet& packet, DrawResidentView* view) {
  VPSIM_CHECK(view != nullptr);
  if (Status s = RequirePacket(packet, Opcode::kDrawResident); !s.ok()) return s;
  view->vertex_count = LoadLittleEndian32(packet.payload);
  view->buffer_id = LoadLittleEndian32(packet.payload + 4);
  view->first_index = LoadLittleEndian32(packet.payload + 8);
  view->index_count = LoadLittleEndian32(packet.payload + 12);
  view->vertex_base = LoadLittleEndian32(packet.payload + 16);
  return Status::Ok();
}

Status DecodeDraw(const Packet& packet, uint32_t* vertex_count,
                  uint32_t* index_count) {
  VPSIM_CHECK(vertex_count != nullptr && index_count != nullptr);
  if (Status s = RequirePacket(packet, Opcode::kDraw); !s.ok()) return s;
  *vertex_count = LoadLittleEndian32(packet.payload);
  *index_count = LoadLittleEndian32(packet.payload + 4);
  return Status::Ok();
}

Status DecodeLighting(const Packet& packet, ChipLightingSetup* setup) {
  VPSIM_CHECK(setup != nullptr);
  if (Status s = RequirePacket(packet, Opcode::kSetLighting); !s.ok()) return s;
  const uint8_t* p = packet.payload;
  const uint64_t at = packet.offset + kHeaderBytes;
  const uint32_t flags = LoadLittleEndian32(p);
  const uint32_t lights = LoadLittleEndian32(p + 4);
  const size_t n = size_t(stream::kLightingFixedF64s + stream::kLightF64s * lights);
  std::vector<double> f(n);
  for (size_t i = 0; i < n; ++i) {
    f[i] = LoadF64(p + kLightingPrefixBytes + 8 * i);
    if (!std::isfinite(f[i])) {
      return Fail(at + kLightingPrefixBytes + 8 * i,
                  "kSetLighting f64 " + std::to_string(i) + " is not finite");
    }
  }
  auto bad = [&](size_t i, const std::string& what) {
    return Fail(at + kLightingPrefixBytes + 8 * i,
                "kSetLighting " + what + " " + std::to_string(f[i]) + " out of range");
  };
  ChipLightingSetup out;
  out.enabled = flags & 1;
  out.local_viewer = flags & 2;
  out.normalize = flags & 4;
  out.alpha_from_color = flags & 8;
  out.color_material = (flags >> 4) & 0xF;
  out.colour_bits = int(LoadLittleEndian32(p + 8));
  size_t i = 0;
  for (double& v : out.eye_from_vertex) v = f[i++];
  for (double& v : out.normal_matrix) v = f[i++];
  for (double& v : out.scene_base) v = f[i++];
  for (double& v : out.scene_factor) v = f[i++];
  out.alpha = f[i++];
  if (!(f[i] >= 0 && f[i] <= 128)) return bad(i, "shininess");
  out.shininess = f[i++];
  for (uint32_t l = 0; l < lights; ++l) {
    ChipLight light;
    for (double& v : light.position) v = f[i++];
    for (double& v : light.spot_direction) v = f[i++];
    if (!(f[i] >= 0 && f[i] <= 128)) return bad(i, "spot exponent");
    light.spot_exponent = f[i++];
    if (!((f[i] >= 0 && f[i] <= 90) || f[i] == 180)) return bad(i, "spot cutoff");
    light.spot_cutoff = f[i++];
    for (double& v : light.attenuation) {
      if (!(f[i] >= 0)) return bad(i, "attenuation");
      v = f[i++];
    }
    for (double& v : light.ambient) v = f[i++];
    for (double& v : light.diffuse) v = f[i++];
    for (double& v : light.specular) v = f[i++];
    if (!(f[i] >= 0)) return bad(i, "attenuation bound");
    light.attenuation_bound = f[i++];
    out.lights.push_back(light);
  }
  *setup = std::move(out);
  return Status::Ok();
}

Status DecodeAttributeHeader(const Packet& packet, AttributeBlockView* view) {
  VPSIM_CHECK(view != nullptr);
  if (packet.opcode != Opcode::kNormalBlock && packet.opcode != Opcode::kColorBlock) {
    return Fail(packet.offset, "expected kNormalBlock or kColorBlock, got " + Name(packet));
  }
  if (Status s = ValidatePacket(packet); !s.ok()) return s;
  view->bits = packet.aux;
  view->count = LoadLittleEndian32(packet.payload);
  view->exponent = packet.opcode == Opcode::kNormalBlock
                       ? int32_t(LoadLittleEndian32(packet.payload + 4))
                       : 0;
  return Status::Ok();
}

Status UnpackNormals(const Packet& packet, double* x, double* y, double* z) {
  if (Status s = RequirePacket(packet, Opcode::kNormalBlock); !s.ok()) return s;
  AttributeBlockView view;
  if (Status s = DecodeAttributeHeader(packet, &view); !s.ok()) return s;
  const uint8_t* body = packet.payload + kNormalPrefixBytes;
  if (view.bits == 0) {
    for (uint32_t i = 0; i < view.count; ++i, body += 12) {
      x[i] = std::bit_cast<float>(LoadLittleEndian32(body));
      y[i] = std::bit_cast<float>(LoadLittleEndian32(body + 4));
      z[i] = std::bit_cast<float>(LoadLittleEndian32(body + 8));
    }
    return Status::Ok();
  }
  std::vector<int32_t> raw(3 * size_t(view.count));
  BitUnpacker unpacker(body, packet.payload_bytes - kNormalPrefixBytes);
  unpacker.GetSignedInterleaved3(view.bits, view.count, raw.data(),
                                 raw.data() + view.count, raw.data() + 2 * size_t(view.count));
  VPSIM_CHECK(!unpacker.overrun());
  const double scale = std::ldexp(1.0, view.exponent) / (std::ldexp(1.0, view.bits - 1) - 1);
  for (uint32_t i = 0; i < view.count; ++i) {
    x[i] = raw[i] * scale;
    y[i] = raw[view.count + i] * scale;
    z[i] = raw[2 * size_t(view.count) + i] * scale;
  }
  return Status::Ok();
}

Status UnpackColors(const Packet& packet, double* rgba) {
  if (Status s = RequirePacket(packet, Opcode::kColorBlock); !s.ok()) return s;
  AttributeBlockView view;
  if (Status s = DecodeAttributeHeader(packet, &view); !s.ok()) return s;
  const uint8_t* body = packet.payload + kColorPrefixBytes;
  const size_t n = 4 * size_t(view.count);
  if (view.bits == 0) {
    for (size_t i = 0; i < n; ++i, body += 4) {
      rgba[i] = std::bit_cast<float>(LoadLittleEndian32(body));
    }
    return Status::Ok();
  }
  std::vector<uint32_t> raw(n);
  BitUnpacker unpacker(body, packet.payload_bytes - kColorPrefixBytes);
  unpacker.GetUnsignedArray(view.bits, n, raw.data());
  VPSIM_CHECK(!unpacker.overrun());
  const double levels = std::ldexp(1.0, view.bits) - 1;
  for (size_t i = 0; i < n; ++i) rgba[i] = raw[i] / levels;
  return Status::Ok();
}

}  // namespace vpsim
