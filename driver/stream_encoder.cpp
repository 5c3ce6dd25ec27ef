#include "driver/stream_encoder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/fixed_point.h"
#include "driver/bit_packer.h"

namespace vpsim {
namespace {

constexpr uint64_t kMaxU32 = std::numeric_limits<uint32_t>::max();

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

// Payload bytes before the bit string (stream_format.h): kVertexBlock has a
// u32 count, kIndexBlock a u32 count and a u32 base.
constexpr uint64_t kVertexPrefixBytes = 4;
constexpr uint64_t kIndexPrefixBytes = 8;

}  // namespace

uint64_t VertexBlockBytes(int bits, size_t count) {
  VPSIM_CHECK(
      bits == stream::kFloat32Vertices ||
      (bits >= stream::kMinVertexBits && bits <= stream::kMaxVertexBits));
  VPSIM_CHECK(count <= kMaxU32);  // the format's count is a u32
  const uint64_t n = count;
  const uint64_t body = bits == stream::kFloat32Vertices
                            ? 12 * n
                            : 4 * CeilDiv(3 * n * uint64_t(bits), 32);
  return stream::kHeaderBytes + kVertexPrefixBytes + body;
}

// u32 count, u16 delta_bits, u16 reserved, 3 x i32 centre.
constexpr uint64_t kSpatialPrefixBytes = 20;

uint64_t SpatialBlockBytes(int delta_bits, size_t count) {
  VPSIM_CHECK(delta_bits >= 0 && delta_bits <= 32);
  VPSIM_CHECK(count <= kMaxU32);
  return stream::kHeaderBytes + kSpatialPrefixBytes +
         4 * CeilDiv(3 * uint64_t(count) * uint64_t(delta_bits), 32);
}

uint64_t IndexBlockBytes(int bits, size_t count) {
  VPSIM_CHECK(bits >= 1 && bits <= 32);
  VPSIM_CHECK(count <= kMaxU32);
  return stream::kHeaderBytes + kIndexPrefixBytes +
         4 * CeilDiv(uint64_t(count) * uint64_t(bits), 32);
}

void StreamEncoder::Clear() {
  bytes_.clear();
  counts_ = StreamByteCounts();
}

void StreamEncoder::Reserve(uint64_t more) {
  const uint64_t needed = bytes_.size() + more;
  if (needed > bytes_.capacity()) {
    bytes_.reserve(std::max<uint64_t>(needed, 2 * bytes_.capacity()));
  }
}

void StreamEncoder::PutHeader(stream::Opcode opcode, uint16_t aux,
                              uint64_t payload_bytes) {
  // A packet larger than the u32 field can describe cannot be sent in v1.
  VPSIM_CHECK_MSG(payload_bytes <= kMaxU32, "packet payload exceeds 4 GiB");
  VPSIM_CHECK(payload_bytes % 4 == 0);
  Reserve(stream::kHeaderBytes + payload_bytes);
  const uint32_t opcode_and_aux =
      uint32_t(static_cast<uint16_t>(opcode)) | uint32_t(aux) << 16;
  PutU32(opcode_and_aux);
  PutU32(uint32_t(payload_bytes));
  counts_.headers += stream::kHeaderBytes;
}

void StreamEncoder::PutU32(uint32_t v) {
  const size_t n = bytes_.size();
  bytes_.resize(n + 4);
  StoreLittleEndian32(bytes_.data() + n, v);
}

void StreamEncoder::PutF64(double v) {
  const uint64_t bits = std::bit_cast<uint64_t>(v);
  PutU32(uint32_t(bits));
  PutU32(uint32_t(bits >> 32));
}

void StreamEncoder::Begin() {
  PutHeader(stream::Opcode::kStreamBegin, 0, 8);
  PutU32(stream::kMagic);
  PutU32(uint32_t{stream::kVersion});  // u16 version, u16 reserved 0
  counts_.commands += 8;
}

void StreamEncoder::SetTransform(const double clip_from_normalized[16]) {
  VPSIM_CHECK(clip_from_normalized != nullptr);
  for (int i = 0; i < 16; ++i) {
    VPSIM_CHECK_MSG(std::isfinite(clip_from_normalized[i]),
                    "non-finite transform entry");
  }
  PutHeader(stream::Opcode::kSetTransform, 0, 16 * 8);
  for (int i = 0; i < 16; ++i) PutF64(clip_from_normalized[i]);
  counts_.commands += 16 * 8;
}

void StreamEncoder::SetViewport(double x, double y, double width, double height,
                                double depth_near, double depth_far) {
  const double values[6] = {x, y, width, height, depth_near, depth_far};
  for (double v : values) {
    VPSIM_CHECK_MSG(std::isfinite(v), "non-finite viewport value");
  }
  PutHeader(stream::Opcode::kSetViewport, 0, 6 * 8);
  for (double v : values) PutF64(v);
  counts_.commands += 6 * 8;
}

void StreamEncoder::VertexBlockFixed(int bits, size_t count, const int32_t* x,
                                     const int32_t* y, const int32_t* z) {
  VPSIM_CHECK(bits >= stream::kMinVertexBits && bits <= stream::kMaxVertexBits);
  VPSIM_CHECK(count == 0 || (x != nullptr && y != nullptr && z != nullptr));
  const uint64_t payload = VertexBlockBytes(bits, count) - stream::kHeaderBytes;
  PutHeader(stream::Opcode::kVertexBlock, uint16_t(bits), payload);
  PutU32(uint32_t(count));
  {
    // stream_format.h: x0 y0 z0 x1 ... as one LSB-first bit string. The
    // packer CHECKs the raws ("array 0/1/2" = x/y/z).
    BitPacker packer(&bytes_);
    packer.PutSignedInterleaved3(bits, count, x, y, z);
    packer.Flush();
  }
  const uint64_t data =
      kVertexPrefixBytes + CeilDiv(3 * uint64_t(count) * uint64_t(bits), 8);
  counts_.positions += data;
  counts_.padding += payload - data;
}

void StreamEncoder::SpatialBlock(int bits, int delta_bits, const int32_t centre[3],
                                 size_t count, const int32_t* dx, const int32_t* dy,
                                 const int32_t* dz) {
  PutSpatial(0, bits, delta_bits, centre, count, dx, dy, dz);
}

void StreamEncoder::SpatioTemporalUpload(int bits, uint32_t slot,
                                         int delta_bits,
                                         const int32_t centre[3], size_t count,
                                         const int32_t* dx, const int32_t* dy,
                                         const int32_t* dz) {
  VPSIM_CHECK(slot > 0);
  PutSpatial(slot, bits, delta_bits, centre, count, dx, dy, dz);
}

void StreamEncoder::PutSpatial(uint32_t slot, int bits, int delta_bits,
                               const int32_t centre[3], size_t count,
                               const int32_t* dx, const int32_t* dy,
                               const int32_t* dz) {
  VPSIM_CHECK(bits >= stream::kMinVertexBits && bits <= stream::kMaxVertexBits);
  VPSIM_CHECK(delta_bits >= 0 && delta_bits <= std::min(bits + 1, 32));
  VPSIM_CHECK(count == 0 || delta_bits == 0 ||
              (dx != nullptr && dy != nullptr && dz != nullptr));
  const int32_t* const d[3] = {dx, dy, dz};
  for (int a = 0; a < 3; ++a) {
    VPSIM_CHECK(FitsSigned(centre[a], bits));
    for (size_t i = 0; i < count && delta_bits > 0; ++i) {
      VPSIM_CHECK_MSG(FitsSigned(int64_t(centre[a]) + d[a][i], bits),
                      "spatial block: centre + delta beyond the vertex bits");
    }
  }
  const uint64_t slot_bytes = slot != 0 ? 4 : 0;
  const uint64_t payload =
      SpatialBlockBytes(delta_bits, count) - stream::kHeaderBytes + slot_bytes;
  PutHeader(slot != 0 ? stream::Opcode::kSpatioTemporalUpload
                      : stream::Opcode::kSpatialBlock,
            uint16_t(bits), payload);
  if (slot != 0) PutU32(slot);
  PutU32(uint32_t(count));
  PutU32(uint32_t(delta_bits));  // u16 delta_bits, u16 reserved = 0
  for (int a = 0; a < 3; ++a) PutU32(uint32_t(centre[a]));
  if (delta_bits > 0) {
    BitPacker packer(&bytes_);
    packer.PutSignedInterleaved3(delta_bits, count, dx, dy, dz);
    packer.Flush();
  }
  const uint64_t data = 16 + CeilDiv(3 * uint64_t(count) * uint64_t(delta_bits), 8);
  counts_.commands += slot_bytes;
  counts_.positions += data;
  counts_.precision_headers += 4;
  counts_.padding += payload - slot_bytes - data - 4;
}

void StreamEncoder::TemporalUpload(int bits, uint32_t slot, size_t count, const int32_t* x,
                                   const int32_t* y, const int32_t* z) {
  VPSIM_CHECK(bits >= stream::kMinVertexBits && bits <= stream::kMaxVertexBits);
  VPSIM_CHECK(slot > 0 && count <= kMaxU32);
  const uint64_t field_bits = 3 * uint64_t(count) * uint64_t(bits);
  const uint64_t payload = 8 + 4 * CeilDiv(field_bits, 32);
  PutHeader(stream::Opcode::kTemporalUpload, uint16_t(bits), payload);
  PutU32(slot);
  PutU32(uint32_t(count));
  {
    BitPacker packer(&bytes_);
    packer.PutSignedInterleaved3(bits, count, x, y, z);
    packer.Flush();
  }
  const uint64_t data = CeilDiv(field_bits, 8);
  counts_.commands += 8;
  counts_.positions += data;
  counts_.padding += payload - 8 - data;
}

void StreamEncoder::TemporalDrawList(const uint32_t* slots, size_t count) {
  VPSIM_CHECK(count > 0 && count < kMaxU32 / 4);
  PutHeader(stream::Opcode::kTemporalDrawList, 0, 4 + 4 * uint64_t(count));
  PutU32(uint32_t(count));
  for (size_t i = 0; i < count; ++i) {
    VPSIM_CHECK(slots[i] > 0);
    PutU32(slots[i]);
  }
  counts_.commands += 4 + 4 * uint64_t(count);
}

void StreamEncoder::TemporalDraw(int bits, uint32_t slot, uint32_t count) {
  VPSIM_CHECK(bits >= stream::kMinVertexBits && bits <= stream::kMaxVertexBits);
  VPSIM_CHECK(slot > 0);
  PutHeader(stream::Opcode::kTemporalDraw, uint16_t(bits), 8);
  PutU32(slot);
  PutU32(count);
  counts_.commands += 8;
}

void StreamEncoder::VertexBlockFloat(size_t count, const float* x,
                                     const float* y, const float* z) {
  VPSIM_CHECK(count == 0 || (x != nullptr && y != nullptr && z != nullptr));
  const uint64_t payload =
      VertexBlockBytes(stream::kFloat32Vertices, count) - stream::kHeaderBytes;
  PutHeader(stream::Opcode::kVertexBlock, stream::kFloat32Vertices, payload);
  PutU32(uint32_t(count));
  // One resize, then direct stores: no per-vertex growth check.
  const size_t start = bytes_.size();
  bytes_.resize(start + 12 * count);
  uint8_t* p = bytes_.data() + start;
  for (size_t i = 0; i < count; ++i, p += 12) {
    StoreLittleEndian32(p, std::bit_cast<uint32_t>(x[i]));
    StoreLittleEndian32(p + 4, std::bit_cast<uint32_t>(y[i]));
    StoreLittleEndian32(p + 8, std::bit_cast<uint32_t>(z[i]));
  }
  counts_.positions += payload;  // float blocks have no padding
}

void StreamEncoder::IndexBlock(int bits, uint32_t base, size_t count,
                               const uint32_t* indices) {
  PutIndices(stream::Opcode::kIndexBlock, 0, bits, base, count, indices);
}

void StreamEncoder::IndexBuffer(uint32_t buffer_id, int bits, uint32_t base,
                                size_t count, const uint32_t* indices) {
  VPSIM_CHECK(buffer_id != 0);
  PutIndices(stream::Opcode::kIndexBuffer, buffer_id, bits, base, count, indices);
}

// kIndexBlock, or kIndexBuffer when buffer_id != 0 (its id goes first).
void StreamEncoder::PutIndices(stream::Opcode opcode, uint32_t buffer_id,
                               int bits, uint32_t base, size_t count,
                               const uint32_t* indices) {
  VPSIM_CHECK(bits >= 1 && bits <= 32);
  VPSIM_CHECK(count == 0 || indices != nullptr);
  const uint64_t id_bytes = buffer_id != 0 ? 4 : 0;
  const uint64_t payload =
      IndexBlockBytes(bits, count) - stream::kHeaderBytes + id_bytes;
  PutHeader(opcode, uint16_t(bits), payload);
  if (buffer_id != 0) PutU32(buffer_id);
  PutU32(uint32_t(count));
  PutU32(base);
  {
    BitPacker packer(&bytes_);  // CHECKs base <= index < base + 2^bits
    packer.PutUnsignedDeltas(bits, count, indices, base);
    packer.Flush();
  }
  const uint64_t data =
      id_bytes + kIndexPrefixBytes + CeilDiv(uint64_t(count) * uint64_t(bits), 8);
  counts_.indices += data;
  counts_.padding += payload - data;
}

void StreamEncoder::DrawResident(uint32_t vertex_count, uint32_t buffer_id,
                                 uint32_t first_index, uint32_t index_count,
                                 uint32_t vertex_base) {
  PutHeader(stream::Opcode::kDrawResident, stream::kPrimitiveTriangles, 20);
  PutU32(vertex_count);
  PutU32(buffer_id);
  PutU32(first_index);
  PutU32(index_count);
  PutU32(vertex_base);
  counts_.commands += 20;
}

void StreamEncoder::Draw(uint32_t vertex_count, uint32_t index_count) {
  PutHeader(stream::Opcode::kDraw, stream::kPrimitiveTriangles, 8);
  PutU32(vertex_count);
  PutU32(index_count);
  counts_.commands += 8;
}

void StreamEncoder::EndFrame() { PutHeader(stream::Opcode::kEndFrame, 0, 0); }

void StreamEncoder::SetLighting(const ChipLightingSetup& c) {
  VPSIM_CHECK(c.lights.size() <= size_t(stream::kMaxLightsInStream));
  VPSIM_CHECK(c.enabled || c.lights.empty());
  VPSIM_CHECK(c.colour_bits >= 1 && c.colour_bits <= stream::kMaxColorBits);
  VPSIM_CHECK(c.color_material <= 0xF);
  const uint64_t payload =
      16 + 8 * uint64_t(stream::kLightingFixedF64s + stream::kLightF64s * c.lights.size());
  PutHeader(stream::Opcode::kSetLighting, 0, payload);
  PutU32((c.enabled ? 1u : 0u) | (c.local_viewer ? 2u : 0u) | (c.normalize ? 4u : 0u) |
         (c.alpha_from_color ? 8u : 0u) | c.color_material << 4);
  PutU32(uint32_t(c.lights.size()));
  PutU32(uint32_t(c.colour_bits));
  PutU32(0);
  auto put = [&](double v) {
    VPSIM_CHECK_MSG(std::isfinite(v), "non-finite lighting value");
    PutF64(v);
  };
  for (double v : c.eye_from_vertex) put(v);
  for (double v : c.normal_matrix) put(v);
  for (double v : c.scene_base) put(v);
  for (double v : c.scene_factor) put(v);
  put(c.alpha);
  put(c.shininess);
  for (const ChipLight& l : c.lights) {
    for (double v : l.position) put(v);
    for (double v : l.spot_direction) put(v);
    put(l.spot_exponent);
    put(l.spot_cutoff);
    for (double v : l.attenuation) put(v);
    for (double v : l.ambient) put(v);
    for (double v : l.diffuse) put(v);
    for (double v : l.specular) put(v);
    put(l.attenuation_bound);
  }
  counts_.light_state += payload;
}

void StreamEncoder::NormalBlockFixed(int bits, int exponent, size_t count,
                                     const int32_t* x, const int32_t* y,
                                     const int32_t* z) {
  VPSIM_CHECK(bits >= stream::kMinVertexBits && bits <= stream::kMaxVertexBits);
  VPSIM_CHECK(exponent >= -stream::kMaxNormalExponent &&
              exponent <= stream::kMaxNormalExponent);
  VPSIM_CHECK(count <= kMaxU32);
  VPSIM_CHECK(count == 0 || (x != nullptr && y != nullptr && z != nullptr));
  const uint64_t payload = 8 + 4 * CeilDiv(3 * uint64_t(count) * uint64_t(bits), 32);
  PutHeader(stream::Opcode::kNormalBlock, uint16_t(bits), payload);
  PutU32(uint32_t(count));
  PutU32(uint32_t(int32_t(exponent)));
  {
    BitPacker packer(&bytes_);
    packer.PutSignedInterleaved3(bits, count, x, y, z);
    packer.Flush();
  }
  const uint64_t data = 8 + CeilDiv(3 * uint64_t(count) * uint64_t(bits), 8);
  counts_.normals += data;
  counts_.padding += payload - data;
}

void StreamEncoder::NormalBlockFloat(size_t count, const float* x, const float* y,
                                     const float* z) {
  VPSIM_CHECK(count <= kMaxU32);
  VPSIM_CHECK(count == 0 || (x != nullptr && y != nullptr && z != nullptr));
  const uint64_t payload = 8 + 12 * uint64_t(count);
  PutHeader(stream::Opcode::kNormalBlock, 0, payload);
  PutU32(uint32_t(count));
  PutU32(0);
  for (size_t i = 0; i < count; ++i) {
    PutU32(std::bit_cast<uint32_t>(x[i]));
    PutU32(std::bit_cast<uint32_t>(y[i]));
    PutU32(std::bit_cast<uint32_t>(z[i]));
  }
  counts_.normals += payload;
}

void StreamEncoder::ColorBlockFixed(int bits, size_t count, const uint32_t* rgba) {
  VPSIM_CHECK(bits >= 1 && bits <= stream::kMaxColorBits);
  VPSIM_CHECK(count <= kMaxU32 / 4);
  VPSIM_CHECK(count == 0 || rgba != nullptr);
  const uint64_t fields = 4 * uint64_t(count);
  const uint64_t payload = 4 + 4 * CeilDiv(fields * uint64_t(bits), 32);
  PutHeader(stream::Opcode::kColorBlock, uint16_t(bits), payload);
  PutU32(uint32_t(count));
  {
    BitPacker packer(&bytes_);  // CHECKs each raw < 2^bits
    packer.PutUnsignedDeltas(bits, size_t(fields), rgba, 0);
    packer.Flush();
  }
  const uint64_t data = 4 + CeilDiv(fields * uint64_t(bits), 8);
  counts_.colours += data;
  counts_.padding += payload - data;
}

void StreamEncoder::ColorBlockFloat(size_t count, const float* rgba) {
  VPSIM_CHECK(count <= kMaxU32 / 4);
  VPSIM_CHECK(count == 0 || rgba != nullptr);
  const uint64_t payload = 4 + 16 * uint64_t(count);
  PutHeader(stream::Opcode::kColorBlock, 0, payload);
  PutU32(uint32_t(count));
  for (size_t i = 0; i < 4 * count; ++i) PutU32(std::bit_cast<uint32_t>(rgba[i]));
  counts_.colours += payload;
}

}  // namespace vpsim
