// StreamDecoder: the chip's command processor front end. Splits a byte stream
// in the format of chip_model/stream_format.h (version 1) into packets and
// validates each one; the payload decoders below turn a packet into values.
//
// Everything here comes from the bus, so every defect is a Status whose
// message is "stream offset N: <reason>", N the byte offset (from the start
// of the stream) of the header or of the offending field. Nothing is read
// outside [data, data + size), and nothing is allocated from a count before
// the count has been checked against the bytes that are actually there.
//
// What Next() validates (O(1) per packet): the header is complete, the opcode
// is known, payload_bytes is a multiple of 4 and present in full, the first
// packet is kStreamBegin, aux is 0 where the format says so (the primitive of
// kDraw is kPrimitiveTriangles), magic, version and the reserved u16 of
// kStreamBegin, bits ranges, payload_bytes equal to what the counts need, and
// zero padding bits in the last word of a bit string. The payload decoders
// repeat those checks (so they are safe on any Packet) and add the ones that
// need to look at every value: finite f64s in kSetTransform and
// kSetViewport, and base + field <= 2^32 - 1 in kIndexBlock.
//
// Not validated here: the stream's semantics (indices below the vertex count,
// a kDraw after its blocks); that is the command processor's job.
#ifndef VPSIM_CHIP_MODEL_STREAM_DECODER_H_
#define VPSIM_CHIP_MODEL_STREAM_DECODER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "chip_model/lighting_unit.h"
#include "chip_model/stream_format.h"
#include "core/status.h"

namespace vpsim {

// "kVertexBlock"; "opcode 9" for a value outside the enum.
const char* ToString(stream::Opcode opcode);

struct Packet {
  stream::Opcode opcode;
  uint16_t aux;
  size_t offset;           // byte offset of the header in the stream
  const uint8_t* payload;  // payload_bytes bytes inside the decoder's span
  uint32_t payload_bytes;
};

class StreamDecoder {
 public:
  // data: `size` bytes, not owned; must outlive the decoder and its packets.
  StreamDecoder(const uint8_t* data, size_t size);

  // True when every byte has been consumed by valid packets. An empty stream
  // is at its end at once (it holds no packet to be wrong).
  bool AtEnd() const { return offset_ == size_ && error_.ok(); }

  // The next packet, validated as the header comment says. On error the
  // decoder stops: this and every later call return the same error, and
  // offset() stays at the bad packet. Calling it when AtEnd() is a bug.
  Status Next(Packet* packet);

  // Byte offset of the next packet's header.
  size_t offset() const { return offset_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
  uint64_t packets_ = 0;
  Status error_;
};

// kSetTransform: 16 doubles, column-major (stream_format.h). Rejects a
// non-finite entry.
Status DecodeTransform(const Packet& packet, double clip_from_normalized[16]);
// kSetViewport: x, y, width, height, depth near, depth far. Rejects a
// non-finite value.
Status DecodeViewport(const Packet& packet, double out[6]);

struct VertexBlockView {
  int bits;  // 2..32, or 0 (stream::kFloat32Vertices) for float32
  uint32_t count;
};
Status DecodeVertexBlockHeader(const Packet& packet, VertexBlockView* view);

// Unpack a kVertexBlock into caller-owned SoA arrays of view.count entries
// each (from DecodeVertexBlockHeader). Fixed raws are sign-extended: value
// raw / 2^(bits-1). The wrong kind of block (float for fixed, or the reverse)
// is an error. Cost: no allocation; one pass with a 64-bit accumulator.
Status UnpackFixedVertices(const Packet& packet, int32_t* x, int32_t* y,
                           int32_t* z);
Status UnpackFloatVertices(const Packet& packet, float* x, float* y, float* z);

// kSpatialBlock (§5.1) or kSpatioTemporalUpload (§5.2's combined form, the
// same layout after its slot): the header into *view and the deltas into
// caller-owned SoA arrays of view->count entries (zeros for delta_bits 0).
// Also rejects, with the offset of the delta field, a vertex whose centre +
// delta leaves the n-bit range (O(count)).
struct SpatialBlockView {
  int bits = 0;        // n
  uint32_t slot = 0;   // kSpatioTemporalUpload's (> 0); 0 for kSpatialBlock
  uint32_t count = 0;
  int delta_bits = 0;  // 0..min(n + 1, 32)
  int32_t centre[3] = {};
};
Status DecodeSpatialBlockHeader(const Packet& packet, SpatialBlockView* view);
Status DecodeSpatialBlock(const Packet& packet, SpatialBlockView* view, int32_t* x,
                          int32_t* y, int32_t* z);

// kTemporalUpload / kTemporalDraw (§5.2): slot, count, and for an upload
// with x non-null the n-bit raws into SoA arrays of count entries.
struct TemporalView {
  int bits = 0;
  uint32_t slot = 0;
  uint32_t count = 0;
  bool upload = false;
};
Status DecodeTemporal(const Packet& packet, TemporalView* view, int32_t* x, int32_t* y,
                      int32_t* z);
// kTemporalDrawList (§5.2): replaces *slots with the listed slot ids (each
// > 0, checked), reusing its capacity; cleared on error.
Status DecodeTemporalDrawList(const Packet& packet,
                              std::vector<uint32_t>* slots);

// kIndexBlock: replaces *indices with the block's absolute indices (base
// added), reusing its capacity; cleared on error.
Status DecodeIndexBlock(const Packet& packet, std::vector<uint32_t>* indices);

// kDraw: the primitive is kPrimitiveTriangles (checked).
// kIndexBuffer: the buffer id and its indices (base added).
Status DecodeIndexBuffer(const Packet& packet, uint32_t* buffer_id,
                         std::vector<uint32_t>* indices);
struct DrawResidentView {
  uint32_t vertex_count = 0;
  uint32_t buffer_id = 0;
  uint32_t first_index = 0;
  uint32_t index_count = 0;
  uint32_t vertex_base = 0;
};
Status DecodeDrawResident(const Packet& packet, DrawResidentView* view);
Status DecodeDraw(const Packet& packet, uint32_t* vertex_count,
                  uint32_t* index_count);

// kSetLighting: the lighting unit's state; rejects non-finite f64s and
// values outside the format's ranges, naming the byte offset.
Status DecodeLighting(const Packet& packet, ChipLightingSetup* setup);

// kNormalBlock and kColorBlock.
struct AttributeBlockView {
  int bits = 0;      // 0 = float32
  uint32_t count = 0;
  int exponent = 0;  // normals only
};
Status DecodeAttributeHeader(const Packet& packet, AttributeBlockView* view);
// Values into caller-owned arrays of view.count (normals, SoA) or
// 4 * view.count (colours, RGBA interleaved) doubles.
Status UnpackNormals(const Packet& packet, double* x, double* y, double* z);
Status UnpackColors(const Packet& packet, double* rgba);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_STREAM_DECODER_H_
