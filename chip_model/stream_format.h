// The byte stream the driver sends over the bus and the chip's command
// processor reads: the bus carries bytes, not structs.
//
// Format version 1, little-endian throughout.
//
// A stream is a sequence of packets, the first of them kStreamBegin (a later
// kStreamBegin, as in two concatenated streams, is checked like the first).
// Every packet is an 8-byte header
//   u16 opcode | u16 aux | u32 payload_bytes
// followed by payload_bytes of payload; payload_bytes is always a multiple of
// 4 (packets stay 32-bit aligned; the zero bytes that make it so are padding,
// counted as such) and exactly what the opcode and its counts need: no
// trailing words. Packets are only 4-byte aligned, so an f64 may sit at 4 mod
// 8: read fields with memcpy or byte loads, never through a cast pointer.
//
//   kStreamBegin   aux = 0   u32 magic 'VPS1' (0x31535056), u16 version,
//                            u16 reserved = 0
//   kSetTransform  aux = 0   16 x f64, column-major: clip coordinates from the
//                            buffer's normalised coordinates (the driver folds
//                            projection, modelview and the bounding-cube
//                            normalisation into one full-precision matrix,
//                            §7.2)
//   kSetViewport   aux = 0   6 x f64: x, y, width, height, depth near, far
//   kVertexBlock   aux = bits per coordinate: 2..32 for fixed point, 0 for
//                  IEEE float32.
//                  u32 count, then count vertices x, y, z:
//                   fixed: each coordinate a `bits`-bit two's complement raw
//                          whose normalised coordinate is
//                          u = raw / (2^(bits-1) - 1) in [-1, 1] (so that
//                          u = 1 is representable), packed LSB-first into a
//                          continuous bit string x0 y0 z0 x1 ...; the last
//                          word is zero-filled to a 32-bit boundary.
//                   float: 3 x f32 per vertex.
//   kIndexBlock    aux = bits per index (1..32)
//                  u32 count, u32 base; then count indices, each (index - base)
//                  as an unsigned `bits`-bit field packed LSB-first, zero
//                  filled to a 32-bit boundary; base + field must not exceed
//                  2^32 - 1 (it would wrap). Indices refer to the vertices
//                  of the vertex blocks since the last kDraw, in order.
//   kDraw          aux = primitive (1 = triangles)
//                  u32 vertex_count, u32 index_count (0 for non-indexed)
//   kEndFrame      aux = 0   no payload
//   kIndexBuffer   aux = bits per index (1..32)
//                  u32 buffer_id (> 0), then the layout of kIndexBlock (u32
//                  count, u32 base, packed fields). The chip keeps the
//                  indices in its local memory under buffer_id, replacing
//                  any it held: static index data crosses the bus once.
//   kDrawResident  aux = primitive (1 = triangles)
//                  u32 vertex_count, u32 buffer_id, u32 first_index,
//                  u32 index_count, u32 vertex_base: triangles from the
//                  resident indices [first_index, first_index + index_count)
//                  of buffer_id; index v names the vertex v - vertex_base of
//                  the vertex blocks since the last draw.
//   kSpatialBlock  aux = bits n per coordinate (2..32) of the vertices it
//                  carries (§5.1, spatial coherence). u32 count, u16
//                  delta_bits (0..min(n + 1, 32)), u16 reserved = 0, i32
//                  centre x, y, z (n-bit raws in the kVertexBlock encoding),
//                  then count deltas dx, dy, dz, each a delta_bits-bit two's
//                  complement field, packed LSB-first x0 y0 z0 x1 ...,
//                  zero-filled to a 32-bit boundary. Vertex i's raws are
//                  centre + delta, each of which must lie in the n-bit range
//                  (the chip rejects one that does not, naming the field's
//                  offset). delta_bits 0 sends no fields: every vertex is the
//                  centre (the LIMIT of §5.1, below which children take their
//                  parent's value). The chip transforms the centre once and
//                  each delta, and sums them exactly: the output is bit for
//                  bit that of a kVertexBlock of the same raws at n bits.
//   kTemporalUpload aux = bits n (2..32). u32 slot (> 0), u32 count, then
//                  count vertices packed exactly as in a kVertexBlock of n
//                  bits. The chip transforms and outputs them as a
//                  kVertexBlock, and keeps in its local memory under `slot`
//                  (replacing what it held) the raws, each row's exact sum
//                  sum_j m_ij q_j before the rounding, and the transform's
//                  n-bit row entries and exponents it used (§5.2).
//   kTemporalDraw  aux = bits n. u32 slot, u32 count: the slot's vertices
//                  again under the current transform, from the kept sums:
//                  S' = S + (M' - M) q (§5.2, M'x = Mx + dM x), exactly, so
//                  the output is bit for bit a fresh transform. The slot
//                  must hold count vertices at n bits whose row exponents
//                  equal the current transform's at n (the chip rejects
//                  anything else, naming the packet). For a slot that a
//                  kSpatioTemporalUpload filled, the combined form below.
//   kSpatioTemporalUpload aux = bits n (2..32). u32 slot (> 0), then the
//                  payload of a kSpatialBlock of n bits (count, delta_bits,
//                  reserved, centre c, deltas d), with its rules. The chip
//                  outputs the vertices as that kSpatialBlock and keeps under
//                  `slot` (replacing what it held) the centre, its exact row
//                  sums M c, the deltas, each delta's exact row sums M d, and
//                  the matrix. A kTemporalDraw of the slot updates both by
//                  the change of matrix, M'(c + d) = M c + dM c + M d + dM d
//                  (§5.2's spatio-temporal form): dM c once per slot, dM d per
//                  vertex, whose operands are both narrow. Exact, so the output
//                  is bit for bit a fresh transform of the raws c + d.
//   kTemporalDrawList aux = 0. u32 count (> 0), then count u32 slots (each
//                  > 0): a kTemporalDraw of each slot in turn at the bits and
//                  count it holds, in one packet (4 bytes a slot instead of a
//                  16-byte packet: on small leaves the headers were most of
//                  the temporal stream). The same checks as kTemporalDraw,
//                  an error naming the slot's field.
//   kSetLighting   aux = 0   the lighting unit's state (§6; chip_model/
//                  lighting_unit.h ChipLightingSetup), replacing the last:
//                  u32 flags (bit 0 lighting on, 1 local viewer, 2 normalise,
//                  3 alpha from the vertex colour, 4-7 colour material for
//                  emission, ambient, diffuse, specular; others 0),
//                  u32 light_count (0..8; 0 when lighting is off),
//                  u32 colour_bits (1..16), u32 reserved = 0, then f64s:
//                  16 eye_from_vertex (column-major), 9 normal matrix
//                  (column-major), 3 scene_base, 3 scene_factor, alpha,
//                  shininess ([0, 128]); then per light 22 f64: position (4,
//                  eye space), spot direction (3, unit), spot exponent
//                  ([0, 128]), spot cutoff (degrees, [0, 90] or 180),
//                  attenuation kc, kl, kq (>= 0), ambient, diffuse,
//                  specular products (3 each), attenuation bound (>= 0).
//                  Every f64 finite.
//   kNormalBlock   aux = bits per component: 2..32 fixed, 0 float32.
//                  u32 count, i32 exponent (-64..64 fixed; 0 float32), then
//                  count normals x, y, z laid out as in kVertexBlock; a fixed
//                  component is raw / (2^(bits-1) - 1) * 2^exponent. The
//                  normals of the next kVertexBlock: count equals its count,
//                  or is 1 for one normal shared by all its vertices.
//   kColorBlock    aux = bits per channel: 1..16 fixed, 0 float32.
//                  u32 count, then count colours R, G, B, A: fixed, each an
//                  unsigned `bits`-bit field (value raw / (2^bits - 1)),
//                  packed LSB-first R0 G0 B0 A0 R1 ..., zero filled to a
//                  32-bit boundary; float32, 4 x f32 per colour. The colours
//                  of the next kVertexBlock, counted like kNormalBlock's.
//                  Without one, a vertex block's colour is white.
// A kVertexBlock with lighting on needs a kNormalBlock before it; pending
// normal or colour blocks whose count does not fit the vertex block, or a
// second one of a kind before the vertex block, or one still waiting at
// kEndFrame, are errors (the command processor's, with the offset).
//
// Counts are u32 and payload_bytes is a u32, so a block whose payload would
// exceed 2^32 - 4 bytes cannot be sent in one packet (the encoder
// CHECK-fails; the driver batches far below that, §7.1). Decoders compute
// sizes from counts in 64 bits, so a huge count cannot wrap into a match.
//
// Decoders reject, with the byte offset and the reason: a truncated header or
// payload, an unknown opcode, a first packet other than kStreamBegin, a bad
// magic or version, a nonzero reserved field or aux where the format says 0,
// a kSpatialBlock centre outside its n bits or delta_bits out of range,
// a kDraw primitive other than kPrimitiveTriangles, payload_bytes that does
// not match what the opcode's counts require, bits outside their range, a
// nonzero padding bit, an index whose base + field wraps, a non-finite
// f64 in kSetTransform, kSetViewport or kSetLighting (no fixed-point image
// exists for it), and kSetLighting values outside the ranges above.
#ifndef VPSIM_CHIP_MODEL_STREAM_FORMAT_H_
#define VPSIM_CHIP_MODEL_STREAM_FORMAT_H_

#include <cstdint>

namespace vpsim::stream {

inline constexpr uint32_t kMagic = 0x31535056;  // "VPS1"
inline constexpr uint16_t kVersion = 1;
inline constexpr int kHeaderBytes = 8;

enum class Opcode : uint16_t {
  kStreamBegin = 1,
  kSetTransform = 2,
  kSetViewport = 3,
  kVertexBlock = 4,
  kIndexBlock = 5,
  kDraw = 6,
  kEndFrame = 7,
  kIndexBuffer = 8,
  kDrawResident = 9,
  kSetLighting = 10,
  kNormalBlock = 11,
  kColorBlock = 12,
  // 13-14 reserved (lighting, §6).
  kSpatialBlock = 15,
  kTemporalUpload = 16,
  kTemporalDraw = 17,
  kSpatioTemporalUpload = 18,
  kTemporalDrawList = 19,
};

inline constexpr int kMaxLightsInStream = 8;
inline constexpr uint32_t kLightingFlagsMask = 0xFF;
inline constexpr int kLightingFixedF64s = 16 + 9 + 3 + 3 + 2;
inline constexpr int kLightF64s = 22;
inline constexpr int kMaxNormalExponent = 64;
inline constexpr int kMaxColorBits = 16;

inline constexpr uint16_t kPrimitiveTriangles = 1;
inline constexpr int kMinVertexBits = 2;
inline constexpr int kMaxVertexBits = 32;
inline constexpr uint16_t kFloat32Vertices = 0;  // kVertexBlock aux

}  // namespace vpsim::stream

#endif  // VPSIM_CHIP_MODEL_STREAM_FORMAT_H_
