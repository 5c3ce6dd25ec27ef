// The trace file: every call one context made to vp.h, with the memory the
// calls read, so that `vpsim replay` can issue the same calls to a fresh
// context on any chip configuration.
//
// Format version 1, little-endian throughout. Fields are unaligned: read them
// with memcpy or byte loads.
//
//   header   8 bytes magic "VPTRACE1", u32 version, u32 reserved = 0
//   blocks   u32 type | u64 payload_bytes | payload | u32 crc
//            crc: CRC-32 (IEEE 802.3, as zlib's crc32) of the type, the
//            length and the payload, so a flipped bit in any of them is found.
//
// The first block is kBegin, the last kEnd; nothing may follow kEnd. A trace
// without kEnd is truncated (the recorder writes it when the trace stops or
// the context is destroyed).
//
//   kBegin   u32 api version (kApiVersion), u32 name length, name bytes: the
//            chip configuration's name the trace was recorded on (for
//            information; replay takes the chip from its options)
//   kEnd     u64 calls recorded (the number of call blocks), u64 frames
//   any other type: one vp.h call (CallId), payload = the fixed fields its
//   signature (CallSignature) lists, then zero or more sections
//            u8 tag (Section) | u64 bytes | bytes
//   with at most one section of each tag, in any order, and no bytes left.
//
// Field codes in a signature: 'u' u32 (enums, VPuint), 'i' i32 (VPint,
// VPsizei), 'q' i64 (VPsizeiptr, VPintptr), 'f' f32, 'd' f64, 'p' a pointer
// argument: u8 PointerKind then u64 value (a buffer offset for kOffset, else
// 0), 'r' a u32 result the call returned (vpGetError, vpIsBuffer, counts).
//
// The memory a call reads is copied in as sections, only when the call read
// it (a call that fails before reading records the pointer's kind, no data):
//   vpLoadMatrix*/vpMultMatrix*  kData: 16 f32 or f64
//   vpDeleteBuffers              kData: n u32 names
//   vpBufferData/vpBufferSubData kData: exactly `size` bytes
//   vpDrawArrays, vpDrawElements with the vertex array in client memory:
//     kVertices: the vertices the draw read, packed as 3 x f32 whatever the
//     stride (vpDrawArrays: [first, first + count); vpDrawElements: [0, the
//     largest index]); vpDrawElements also kIndices: the count indices it
//     read (from client memory, or from the element buffer when the vertices
//     are in client memory, so that replay can check them against kVertices).
//     Both also carry kNormals (3 x f32) and kColors (4 x f32, alpha 1 for
//     a size-3 array) for the same vertices when those arrays are enabled in
//     client memory.
//   vpLightfv/iv, vpLightModelfv/iv, vpMaterialfv  kData: the 1, 3 or 4
//     values the pname reads (none for an unknown pname).
//   Lighting calls have ids from 100 (kFirstLightingCall); a version-1 trace
//   without them reads as before.
//   vpSwapBuffers, vpFinish (the frame markers) carry a u64 frame ordinal
//     ('q' field): 0 for the first frame the trace ends.
//
// Readers reject, with the byte offset and the reason: a short or wrong
// magic, an unknown version, a nonzero reserved field, a block header or
// payload beyond the end of the file, a bad crc, an unknown block type, a
// first block other than kBegin, a block after kEnd, a missing kEnd, a payload
// shorter or longer than its fields and sections, a section tag the call does
// not take, a repeated section, a section length beyond the payload (checked
// before anything is allocated), and section sizes that do not match the
// call's counts (e.g. vpBufferData's size, or indices not 4-byte multiples).
#ifndef VPSIM_WORKLOADS_TRACE_FORMAT_H_
#define VPSIM_WORKLOADS_TRACE_FORMAT_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace vpsim::trace {

inline constexpr char kMagic[8] = {'V', 'P', 'T', 'R', 'A', 'C', 'E', '1'};
inline constexpr uint32_t kVersion = 1;
inline constexpr size_t kFileHeaderBytes = 16;
inline constexpr size_t kBlockHeaderBytes = 12;  // u32 type + u64 length
inline constexpr size_t kBlockTrailerBytes = 4;  // u32 crc
// The vp.h revision the call layouts below describe.
inline constexpr uint32_t kApiVersion = 1;

enum class CallId : uint32_t {
  kBegin = 1,
  kEnd = 2,
  kGetError = 10,
  kGetErrorMessage,
  kMatrixMode,
  kLoadIdentity,
  kLoadMatrixf,
  kLoadMatrixd,
  kMultMatrixf,
  kMultMatrixd,
  kPushMatrix,
  kPopMatrix,
  kTranslatef,
  kTranslated,
  kRotatef,
  kRotated,
  kScalef,
  kScaled,
  kFrustum,
  kOrtho,
  kViewport,
  kDepthRange,
  kEnableClientState,
  kDisableClientState,
  kVertexPointer,
  kGenBuffers,
  kDeleteBuffers,
  kBindBuffer,
  kBufferData,
  kBufferSubData,
  kIsBuffer,
  kDrawArrays,
  kDrawElements,
  kHint,
  kPrecisionf,
  kPrecisioni,
  kGetIntegerv,
  kGetDoublev,
  kFinish,
  kSwapBuffers,
  kGetFrameStats,
  kGetStatCount,
  kGetStat,
  kGetOutputVertexCount,
  kReadOutputVertices,
  kCullFace,
  kFrontFace,
  kLastCall = kFrontFace,
  // Lighting (issue 4): explicit ids from 100, so that calls added elsewhere
  // cannot renumber them.
  kEnable = 100,
  kDisable = 101,
  kIsEnabled = 102,
  kLightf = 103,
  kLightfv = 104,
  kLighti = 105,
  kLightiv = 106,
  kLightModelf = 107,
  kLightModelfv = 108,
  kLightModeli = 109,
  kLightModeliv = 110,
  kMaterialf = 111,
  kMaterialfv = 112,
  kColorMaterial = 113,
  kShadeModel = 114,
  kNormal3f = 115,
  kColor3f = 116,
  kColor4f = 117,
  kNormalPointer = 118,
  kColorPointer = 119,
  kFirstLightingCall = kEnable,
  kLastLightingCall = kColorPointer,
};

enum class PointerKind : uint8_t {
  kNull = 0,
  kClient = 1,  // client memory; what was read is in a section
  kOffset = 2,  // an offset into the bound buffer object (the u64 value)
};

enum class Section : uint8_t {
  kData = 1,
  kIndices = 2,
  kVertices = 3,
  kNormals = 4,  // 3 x f32 per vertex
  kColors = 5,   // 4 x f32 per vertex
};
inline constexpr uint8_t kLastSection = 5;

struct CallSignature {
  const char* name;    // "vpDrawElements"
  const char* fields;  // field codes, see above
  uint8_t sections;    // bit (1 << tag) for each Section the call may carry
};

// Header-only on purpose: the recorder (api/) writes this format and the
// reader (workloads/) reads it, and api must not link workloads (DESIGN.md:
// workloads -> api -> driver).

// Indexed by CallId; kBegin, kEnd and unused ids have a null name.
inline constexpr CallSignature kSignatures[] = {
    {},
    {},
    {},
    {},
    {},
    {},
    {},
    {},
    {},
    {},
    {"vpGetError", "r", 0},
    {"vpGetErrorMessage", "", 0},
    {"vpMatrixMode", "u", 0},
    {"vpLoadIdentity", "", 0},
    {"vpLoadMatrixf", "p", 1 << 1},
    {"vpLoadMatrixd", "p", 1 << 1},
    {"vpMultMatrixf", "p", 1 << 1},
    {"vpMultMatrixd", "p", 1 << 1},
    {"vpPushMatrix", "", 0},
    {"vpPopMatrix", "", 0},
    {"vpTranslatef", "fff", 0},
    {"vpTranslated", "ddd", 0},
    {"vpRotatef", "ffff", 0},
    {"vpRotated", "dddd", 0},
    {"vpScalef", "fff", 0},
    {"vpScaled", "ddd", 0},
    {"vpFrustum", "dddddd", 0},
    {"vpOrtho", "dddddd", 0},
    {"vpViewport", "iiii", 0},
    {"vpDepthRange", "dd", 0},
    {"vpEnableClientState", "u", 0},
    {"vpDisableClientState", "u", 0},
    {"vpVertexPointer", "iuip", 0},
    {"vpGenBuffers", "ip", 0},
    {"vpDeleteBuffers", "ip", 1 << 1},
    {"vpBindBuffer", "uu", 0},
    {"vpBufferData", "uqpu", 1 << 1},
    {"vpBufferSubData", "uqqp", 1 << 1},
    {"vpIsBuffer", "ur", 0},
    {"vpDrawArrays", "uii", (1 << 3) | (1 << 4) | (1 << 5)},
    {"vpDrawElements", "uiup", (1 << 2) | (1 << 3) | (1 << 4) | (1 << 5)},
    {"vpHint", "uu", 0},
    {"vpPrecisionf", "uf", 0},
    {"vpPrecisioni", "ui", 0},
    {"vpGetIntegerv", "up", 0},
    {"vpGetDoublev", "up", 0},
    {"vpFinish", "q", 0},
    {"vpSwapBuffers", "q", 0},
    {"vpGetFrameStats", "p", 0},
    {"vpGetStatCount", "r", 0},
    {"vpGetStat", "up", 0},
    {"vpGetOutputVertexCount", "r", 0},
    {"vpReadOutputVertices", "uup", 0},
    {"vpCullFace", "u", 0},
    {"vpFrontFace", "u", 0},
};
static_assert(sizeof kSignatures / sizeof kSignatures[0] ==
              size_t(CallId::kLastCall) + 1);

// Ids from kFirstLightingCall: vpLight*v, vpLightModel*v and vpMaterialfv
// carry kData (the 1, 3 or 4 values their pname reads).
inline constexpr CallSignature kLightingSignatures[] = {
    {"vpEnable", "u", 0},
    {"vpDisable", "u", 0},
    {"vpIsEnabled", "ur", 0},
    {"vpLightf", "uuf", 0},
    {"vpLightfv", "uup", 1 << 1},
    {"vpLighti", "uui", 0},
    {"vpLightiv", "uup", 1 << 1},
    {"vpLightModelf", "uf", 0},
    {"vpLightModelfv", "up", 1 << 1},
    {"vpLightModeli", "ui", 0},
    {"vpLightModeliv", "up", 1 << 1},
    {"vpMaterialf", "uuf", 0},
    {"vpMaterialfv", "uup", 1 << 1},
    {"vpColorMaterial", "uu", 0},
    {"vpShadeModel", "u", 0},
    {"vpNormal3f", "fff", 0},
    {"vpColor3f", "fff", 0},
    {"vpColor4f", "ffff", 0},
    {"vpNormalPointer", "uip", 0},
    {"vpColorPointer", "iuip", 0},
};
static_assert(sizeof kLightingSignatures / sizeof kLightingSignatures[0] ==
              size_t(CallId::kLastLightingCall) - size_t(CallId::kFirstLightingCall) + 1);

// The signature of a call id, or nullptr for kBegin, kEnd and unknown ids.
inline const CallSignature* Signature(uint32_t id) {
  if (id >= uint32_t(CallId::kFirstLightingCall) &&
      id <= uint32_t(CallId::kLastLightingCall)) {
    return &kLightingSignatures[id - uint32_t(CallId::kFirstLightingCall)];
  }
  if (id > uint32_t(CallId::kLastCall) || kSignatures[id].name == nullptr) {
    return nullptr;
  }
  return &kSignatures[id];
}

// How many 4-byte values vpLightfv/iv, vpLightModelfv/iv and vpMaterialfv
// read for a pname (GL enum values, as in vp.h); 0 for an unknown pname.
inline constexpr int VectorValues(CallId id, uint32_t pname) {
  if (id == CallId::kLightModelfv || id == CallId::kLightModeliv) {
    return pname == 0x0B53 ? 4 : pname == 0x0B51 || pname == 0x0B52 ? 1 : 0;
  }
  if (id == CallId::kMaterialfv) {
    return pname == 0x1601 ? 1 : (pname >= 0x1200 && pname <= 0x1202) || pname == 0x1600 ||
                                         pname == 0x1602
                                     ? 4
                                     : 0;
  }
  // vpLightfv, vpLightiv
  return pname >= 0x1200 && pname <= 0x1203 ? 4
         : pname == 0x1204                  ? 3
         : pname >= 0x1205 && pname <= 0x1209 ? 1
                                              : 0;
}

// Bytes of a fixed field.
inline constexpr size_t FieldBytes(char code) {
  return code == 'q' || code == 'd' ? 8 : code == 'p' ? 9 : 4;
}

inline constexpr std::array<uint32_t, 256> kCrcTable = [] {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}();

// CRC-32 (reflected polynomial 0xEDB88320), continuing from `crc` (0 to
// start), as zlib's crc32().
inline uint32_t Crc32(std::span<const uint8_t> bytes, uint32_t crc = 0) {
  crc = ~crc;
  for (uint8_t b : bytes) crc = kCrcTable[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

}  // namespace vpsim::trace

#endif  // VPSIM_WORKLOADS_TRACE_FORMAT_H_
