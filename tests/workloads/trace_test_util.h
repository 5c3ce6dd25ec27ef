// Shared by the trace tests: a small client program recorded to a trace, and
// a builder of hand-made trace files.
#ifndef VPSIM_TESTS_WORKLOADS_TRACE_TEST_UTIL_H_
#define VPSIM_TESTS_WORKLOADS_TRACE_TEST_UTIL_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "vpsim/vp.h"
#include "workloads/trace_format.h"

namespace vpsim::testing {

inline std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/vpsim_" +
         std::to_string(getpid()) + "_" + name;
}

inline std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

inline void WriteBytes(const std::string& path,
                       const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            std::streamsize(bytes.size()));
}

struct LiveFrame {
  VPframestats stats{};
  std::vector<double> values;  // vpGetStat rows
};

struct SmallProgram {
  std::vector<LiveFrame> frames;
  uint64_t errors = 0;  // nonzero vpGetError results
};

// A client that uses every way of supplying vertices: a static buffer drawn
// by index, client-memory vertices with a stride drawn by vpDrawArrays and by
// client indices, a vpBufferSubData update, and calls that fail on purpose.
// Records to path; returns the statistics it saw live.
inline SmallProgram RecordSmallProgram(const std::string& path,
                                       int frames = 3) {
  SmallProgram program;
  VPcontext* context = vpCreateContext();
  EXPECT_NE(context, nullptr);
  vpMakeCurrent(context);
  vpStartTrace(path.c_str());
  EXPECT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();

  constexpr int kGrid = 8;
  std::vector<float> grid;
  for (int y = 0; y < kGrid; ++y) {
    for (int x = 0; x < kGrid; ++x) {
      grid.push_back(float(x) / (kGrid - 1) - 0.5f);
      grid.push_back(float(y) / (kGrid - 1) - 0.5f);
      grid.push_back(0.1f * std::sin(float(x + y)));
    }
  }
  std::vector<uint16_t> grid_indices;
  for (int y = 0; y + 1 < kGrid; ++y) {
    for (int x = 0; x + 1 < kGrid; ++x) {
      const uint16_t a = uint16_t(y * kGrid + x), b = uint16_t(a + 1),
                     c = uint16_t(a + kGrid), d = uint16_t(c + 1);
      for (uint16_t i : {a, b, d, a, d, c}) grid_indices.push_back(i);
    }
  }
  // Interleaved xyz + 3 unused floats: stride 24.
  std::vector<float> client;
  for (int i = 0; i < 12; ++i) {
    const float v[6] = {
        float(i % 4) * 0.2f, float(i / 4) * 0.3f, 0.05f * float(i), 9, 9, 9};
    client.insert(client.end(), v, v + 6);
  }
  const uint8_t client_indices[6] = {0, 1, 5, 0, 5, 4};

  vpViewport(0, 0, 256, 256);
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-0.5, 0.5, -0.5, 0.5, 1, 20);
  vpMatrixMode(VP_MODELVIEW);
  VPuint ids[2];
  vpGenBuffers(2, ids);
  vpBindBuffer(VP_ARRAY_BUFFER, ids[0]);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(grid.size() * 4), grid.data(),
               VP_DYNAMIC_DRAW);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, ids[1]);
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER, VPsizeiptr(grid_indices.size() * 2),
               grid_indices.data(), VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpPrecisionf(VP_SCREEN_TOLERANCE, 0.5f);
  // Failing calls: replay must see the same errors.
  vpMatrixMode(0x1234);
  if (vpGetError() != VP_NO_ERROR) ++program.errors;
  vpBufferData(VP_ARRAY_BUFFER, -1, nullptr, VP_STATIC_DRAW);
  if (vpGetError() != VP_NO_ERROR) ++program.errors;

  for (int frame = 0; frame < frames; ++frame) {
    vpLoadIdentity();
    vpTranslatef(0, 0, -3);
    vpRotated(20.0 * frame, 0.2, 1, 0);
    if (frame == 1) {
      const float moved[3] = {-0.6f, -0.6f, 0.3f};
      vpBufferSubData(VP_ARRAY_BUFFER, 0, sizeof moved, moved);
    }
    vpVertexPointer(3, VP_FLOAT, 0, nullptr);  // offset 0 into ids[0]
    vpDrawElements(VP_TRIANGLES, VPsizei(grid_indices.size()),
                   VP_UNSIGNED_SHORT, nullptr);
    vpPushMatrix();
    vpScalef(0.5f, 0.5f, 0.5f);
    vpBindBuffer(VP_ARRAY_BUFFER, 0);
    vpVertexPointer(3, VP_FLOAT, 24, client.data());
    vpDrawArrays(VP_TRIANGLES, 3, 6);
    vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, 0);
    vpDrawElements(VP_TRIANGLES, 6, VP_UNSIGNED_BYTE, client_indices);
    vpDrawElements(VP_TRIANGLES, 6, VP_FLOAT, client_indices);  // bad type
    if (vpGetError() != VP_NO_ERROR) ++program.errors;
    vpPopMatrix();
    vpBindBuffer(VP_ARRAY_BUFFER, ids[0]);
    vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, ids[1]);
    vpSwapBuffers();
    if (vpGetError() != VP_NO_ERROR) ++program.errors;
    LiveFrame live;
    vpGetFrameStats(&live.stats);
    for (VPuint i = 0; i < vpGetStatCount(); ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      live.values.push_back(info.value);
    }
    program.frames.push_back(live);
  }
  vpStopTrace();
  EXPECT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  vpDestroyContext(context);
  return program;
}

// Hand-made traces: a header and blocks with correct checksums, so that the
// tests reach the checks behind the checksum.
class TraceBuilder {
 public:
  explicit TraceBuilder(uint32_t version = trace::kVersion) {
    Append(trace::kMagic, 8);
    U32(bytes_, version);
    U32(bytes_, 0);
  }
  TraceBuilder& Begin(const std::string& chip = "test") {
    std::vector<uint8_t> p;
    U32(p, trace::kApiVersion);
    U32(p, uint32_t(chip.size()));
    p.insert(p.end(), chip.begin(), chip.end());
    return Block(uint32_t(trace::CallId::kBegin), p);
  }
  TraceBuilder& End(uint64_t calls, uint64_t frames) {
    std::vector<uint8_t> p;
    U64(p, calls);
    U64(p, frames);
    return Block(uint32_t(trace::CallId::kEnd), p);
  }
  TraceBuilder& Block(uint32_t type, const std::vector<uint8_t>& payload) {
    return RawBlock(type, payload.size(), payload);
  }
  // A block whose declared length may differ from its payload.
  TraceBuilder& RawBlock(uint32_t type, uint64_t length,
                         const std::vector<uint8_t>& payload) {
    std::vector<uint8_t> header;
    U32(header, type);
    U64(header, length);
    uint32_t crc = trace::Crc32(header);
    crc = trace::Crc32(payload, crc);
    bytes_.insert(bytes_.end(), header.begin(), header.end());
    bytes_.insert(bytes_.end(), payload.begin(), payload.end());
    U32(bytes_, crc);
    return *this;
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

  static void U32(std::vector<uint8_t>& out, uint32_t v) { Put(out, &v, 4); }
  static void U64(std::vector<uint8_t>& out, uint64_t v) { Put(out, &v, 8); }
  static void Pointer(std::vector<uint8_t>& out, trace::PointerKind kind,
                      uint64_t v) {
    out.push_back(uint8_t(kind));
    U64(out, v);
  }
  static void Section(std::vector<uint8_t>& out, trace::Section tag, uint64_t n,
                      const std::vector<uint8_t>& data) {
    out.push_back(uint8_t(tag));
    U64(out, n);
    out.insert(out.end(), data.begin(), data.end());
  }

 private:
  static void Put(std::vector<uint8_t>& out, const void* p, size_t n) {
    // resize + memcpy, not insert: GCC 12 warns falsely (stringop-overflow)
    // about inserting a range into an empty vector.
    const size_t old = out.size();
    out.resize(old + n);
    std::memcpy(out.data() + old, p, n);
  }
  void Append(const void* p, size_t n) { Put(bytes_, p, n); }
  std::vector<uint8_t> bytes_;
};

// Recomputes every block's checksum in place (after a test edited a
// payload), walking the blocks by their declared lengths; stops at anything
// that does not parse as a block.
inline void FixChecksums(std::vector<uint8_t>* bytes) {
  size_t pos = trace::kFileHeaderBytes;
  while (bytes->size() - pos >=
         trace::kBlockHeaderBytes + trace::kBlockTrailerBytes) {
    uint64_t length;
    std::memcpy(&length, bytes->data() + pos + 4, 8);
    if (length > bytes->size() - pos - trace::kBlockHeaderBytes -
                     trace::kBlockTrailerBytes) {
      return;
    }
    const size_t n = trace::kBlockHeaderBytes + size_t(length);
    const uint32_t crc =
        trace::Crc32(std::span<const uint8_t>(bytes->data() + pos, n));
    std::memcpy(bytes->data() + pos + n, &crc, 4);
    pos += n + trace::kBlockTrailerBytes;
  }
}

}  // namespace vpsim::testing

#endif  // VPSIM_TESTS_WORKLOADS_TRACE_TEST_UTIL_H_
