// StreamEncoder: writes the driver's packets in the byte format of
// chip_model/stream_format.h (version 1) and counts the bytes it writes by bus
// category (DESIGN.md, "Bus bytes").
//
// The encoder checks its inputs with CHECKs, not Status: every value it is
// given was produced by the driver (quantised raws, planned bit widths), so a
// value that does not fit is a driver bug. It does not check the stream's
// semantics (that the first packet is kStreamBegin, that indices stay below
// the vertex count); the chip's decoder rejects the first and the command
// processor the second.
//
// Cost: one pass over the SoA inputs that packs and range-checks together
// (driver/bit_packer.h; about 1-3 ns per vertex, 0.5 ns per index, measured
// informally); the output buffer grows geometrically, so encoding a frame
// into a reused encoder (Clear() keeps the capacity) allocates nothing in
// the steady state.
#ifndef VPSIM_DRIVER_STREAM_ENCODER_H_
#define VPSIM_DRIVER_STREAM_ENCODER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "chip_model/lighting_unit.h"
#include "chip_model/stream_format.h"

namespace vpsim {

// Bytes written, by bus category. Every byte falls in exactly one category, so
// total() == bytes().size().
//  - headers: the 8-byte packet headers.
//  - commands: payloads of kStreamBegin, kSetTransform, kSetViewport, kDraw
//    and kEndFrame.
//  - positions: kVertexBlock payloads (the u32 count included) up to the last
//    byte that holds a coordinate bit.
//  - indices: kIndexBlock payloads (count and base included), likewise.
//  - normals, colours: kNormalBlock and kColorBlock payloads, likewise.
//  - light_state: kSetLighting payloads.
//  - padding: the whole zero bytes after the last field bit of a block, up to
//    its 32-bit boundary. Zero bits that share a byte with field bits count
//    with the field (a byte is the unit here), so padding is at most 3 bytes
//    per block.
struct StreamByteCounts {
  uint64_t headers = 0;
  uint64_t commands = 0;
  uint64_t positions = 0;
  uint64_t indices = 0;
  uint64_t padding = 0;
  uint64_t precision_headers = 0;  // kSpatialBlock width words
  uint64_t normals = 0;
  uint64_t colours = 0;
  uint64_t light_state = 0;
  uint64_t total() const {
    return headers + commands + positions + indices + padding + precision_headers +
           normals + colours + light_state;
  }
};

class StreamEncoder {
 public:
  StreamEncoder() = default;

  // Empties the buffer and the counts; keeps the buffer's capacity.
  void Clear();

  // kStreamBegin: magic and version.
  void Begin();
  // kSetTransform: 16 doubles, column-major, clip coordinates from the
  // block's normalised coordinates (raw / 2^(bits-1)). Must be finite
  // (CHECKed; the decoder rejects a non-finite entry), so a NaN that a
  // client loads must be caught as an API error before it gets here.
  void SetTransform(const double clip_from_normalized[16]);
  // kSetViewport: window x, y, width, height (pixels), depth range; finite.
  void SetViewport(double x, double y, double width, double height,
                   double depth_near, double depth_far);
  // kVertexBlock of `bits` (2..32) fixed-point raws, SoA: x[i], y[i], z[i]
  // for i < count. Each raw must lie in MinRaw(bits)..MaxRaw(bits); the
  // CHECK names "array 0/1/2" (x/y/z) and the element.
  void VertexBlockFixed(int bits, size_t count, const int32_t* x,
                        const int32_t* y, const int32_t* z);
  // kSpatialBlock (§5.1): vertices of `bits` (2..32) as centre + delta, the
  // deltas SoA of `delta_bits` (0..min(bits + 1, 32); 0 sends none: every
  // vertex is the centre). The centre must fit `bits`, each delta
  // `delta_bits`, and centre + delta `bits` (CHECKed).
  void SpatialBlock(int bits, int delta_bits, const int32_t centre[3], size_t count,
                    const int32_t* dx, const int32_t* dy, const int32_t* dz);
  // kTemporalUpload (§5.2): a kVertexBlock's raws that the chip also keeps
  // under slot (> 0); kTemporalDraw: the slot's vertices again under the
  // current transform.
  void TemporalUpload(int bits, uint32_t slot, size_t count, const int32_t* x,
                      const int32_t* y, const int32_t* z);
  void TemporalDraw(int bits, uint32_t slot, uint32_t count);
  // kTemporalDrawList: a kTemporalDraw of each slot (> 0; count > 0) in one
  // packet.
  void TemporalDrawList(const uint32_t* slots, size_t count);
  // kSpatioTemporalUpload (§5.2, the combined form): a kSpatialBlock the chip
  // also keeps under slot (> 0); same rules as SpatialBlock.
  void SpatioTemporalUpload(int bits, uint32_t slot, int delta_bits,
                            const int32_t centre[3], size_t count,
                            const int32_t* dx, const int32_t* dy,
                            const int32_t* dz);
  // kVertexBlock of IEEE float32 coordinates (aux 0), SoA.
  void VertexBlockFloat(size_t count, const float* x, const float* y,
                        const float* z);
  // kIndexBlock: each indices[i] - base must fit `bits` (1..32) unsigned, so
  // indices[i] >= base.
  void IndexBlock(int bits, uint32_t base, size_t count,
                  const uint32_t* indices);
  // kIndexBuffer: indices the chip keeps in local memory under buffer_id.
  void IndexBuffer(uint32_t buffer_id, int bits, uint32_t base, size_t count,
                   const uint32_t* indices);
  // kDraw of triangles.
  void Draw(uint32_t vertex_count, uint32_t index_count);
  // kDrawResident: triangles from resident indices (stream_format.h).
  void DrawResident(uint32_t vertex_count, uint32_t buffer_id,
                    uint32_t first_index, uint32_t index_count,
                    uint32_t vertex_base);
  // kEndFrame.
  void EndFrame();
  // kSetLighting (stream_format.h); the values must be in the format's
  // ranges and finite (CHECKed: the API validated them).
  void SetLighting(const ChipLightingSetup& setup);
  // kNormalBlock: `bits`-bit raws (component raw / (2^(bits-1) - 1) *
  // 2^exponent), SoA; or float32.
  void NormalBlockFixed(int bits, int exponent, size_t count, const int32_t* x,
                        const int32_t* y, const int32_t* z);
  void NormalBlockFloat(size_t count, const float* x, const float* y,
                        const float* z);
  // kColorBlock: 4 * count unsigned `bits`-bit raws (RGBA interleaved), or
  // 4 * count floats.
  void ColorBlockFixed(int bits, size_t count, const uint32_t* rgba);
  void ColorBlockFloat(size_t count, const float* rgba);

  const std::vector<uint8_t>& bytes() const { return bytes_; }
  const StreamByteCounts& counts() const { return counts_; }

 private:
  // Makes room for `more` bytes, growing geometrically (a plain reserve per
  // block would reallocate on every block).
  void Reserve(uint64_t more);
  void PutHeader(stream::Opcode opcode, uint16_t aux, uint64_t payload_bytes);
  void PutIndices(stream::Opcode opcode, uint32_t buffer_id, int bits,
                  uint32_t base, size_t count, const uint32_t* indices);
  void PutU32(uint32_t v);
  void PutF64(double v);
  // kSpatialBlock (slot 0) or kSpatioTemporalUpload.
  void PutSpatial(uint32_t slot, int bits, int delta_bits,
                  const int32_t centre[3], size_t count, const int32_t* dx,
                  const int32_t* dy, const int32_t* dz);

  std::vector<uint8_t> bytes_;
  StreamByteCounts counts_;
};

// Size in bytes of a packet (header included), without encoding it; for the
// float32 baseline statistics. bits: 2..32 fixed point or
// stream::kFloat32Vertices (0); index bits 1..32.
uint64_t VertexBlockBytes(int bits, size_t count);
uint64_t IndexBlockBytes(int bits, size_t count);
uint64_t SpatialBlockBytes(int delta_bits, size_t count);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_STREAM_ENCODER_H_
