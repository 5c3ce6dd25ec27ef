// Lighting calls in traces (ids 100-119): every lighting call, client and
// buffer normal and colour arrays, and failing calls recorded, then replayed
// with the same statistics bit for bit and the same errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "tests/workloads/trace_test_util.h"
#include "vpsim/vp.h"
#include "workloads/trace_reader.h"
#include "workloads/trace_replay.h"

namespace vpsim {
namespace {

struct Recorded {
  std::vector<testing::LiveFrame> frames;
  uint64_t errors = 0;
};

void CountError(Recorded* r) {
  if (vpGetError() != VP_NO_ERROR) ++r->errors;
}

void EndFrame(Recorded* r) {
  vpSwapBuffers();
  testing::LiveFrame f;
  vpGetFrameStats(&f.stats);
  for (VPuint i = 0; i < vpGetStatCount(); ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    f.values.push_back(info.value);
  }
  r->frames.push_back(f);
}

Recorded RecordLitProgram(const std::string& path) {
  Recorded r;
  VPcontext* context = vpCreateContext();
  vpMakeCurrent(context);
  vpStartTrace(path.c_str());
  std::vector<float> xyz, normals, rgb;
  for (int i = 0; i < 30; ++i) {
    const float a = 0.4f * float(i);
    xyz.insert(xyz.end(), {0.6f * std::cos(a), 0.6f * std::sin(a), 0.05f * float(i % 5)});
    normals.insert(normals.end(), {0.3f * std::cos(a), 0.3f * std::sin(a), 1.5f});
    rgb.insert(rgb.end(), {0.5f + 0.5f * std::cos(a), 0.5f, 0.25f});
  }
  const uint16_t indices[9] = {0, 1, 2, 3, 4, 5, 29, 28, 27};
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-1, 1, -1, 1, 1, 10);
  vpMatrixMode(VP_MODELVIEW);
  vpTranslatef(0, 0, -3);
  const float pos[4] = {1, 2, 1, 1}, dir[3] = {-0.2f, -0.5f, -1};
  const float col[4] = {0.8f, 0.7f, 0.6f, 1};
  const VPint icol[4] = {2000000000, 1000000000, 0, 2147483647};
  vpLightfv(VP_LIGHT0, VP_POSITION, pos);
  vpLightfv(VP_LIGHT0, VP_SPOT_DIRECTION, dir);
  vpLightf(VP_LIGHT0, VP_SPOT_CUTOFF, 70);
  vpLighti(VP_LIGHT0, VP_SPOT_EXPONENT, 3);
  vpLightiv(VP_LIGHT1, VP_DIFFUSE, icol);
  vpLightfv(VP_LIGHT1, VP_SPECULAR, col);
  vpLightf(VP_LIGHT1, VP_SPOT_CUTOFF, 91);  // fails: VP_INVALID_VALUE
  CountError(&r);
  vpLightModelfv(VP_LIGHT_MODEL_AMBIENT, col);
  vpLightModeliv(VP_LIGHT_MODEL_AMBIENT, icol);
  vpLightModelf(VP_LIGHT_MODEL_LOCAL_VIEWER, 1);
  vpLightModeli(VP_LIGHT_MODEL_TWO_SIDE, 0);
  vpMaterialfv(VP_FRONT, VP_SPECULAR, col);
  vpMaterialf(VP_FRONT_AND_BACK, VP_SHININESS, 50);
  vpMaterialf(VP_FRONT, VP_SHININESS, 200);  // fails
  CountError(&r);
  vpColorMaterial(VP_FRONT, VP_DIFFUSE);
  vpShadeModel(VP_FLAT);
  vpShadeModel(VP_SMOOTH);
  vpEnable(VP_LIGHTING);
  vpEnable(VP_LIGHT0);
  vpEnable(VP_LIGHT1);
  vpEnable(VP_NORMALIZE);
  vpEnable(0x0B71);  // fails: not a capability here
  CountError(&r);
  vpIsEnabled(VP_LIGHT1);
  vpNormal3f(0, 0, 1);
  vpColor3f(0.9f, 0.2f, 0.1f);
  vpColor4f(0.9f, 0.2f, 0.1f, 2);  // fails
  CountError(&r);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, xyz.data());
  // Frame 1: client normals and size-3 colours, colour material on.
  vpEnableClientState(VP_NORMAL_ARRAY);
  vpEnableClientState(VP_COLOR_ARRAY);
  vpNormalPointer(VP_FLOAT, 0, normals.data());
  vpColorPointer(3, VP_FLOAT, 0, rgb.data());
  vpEnable(VP_COLOR_MATERIAL);
  vpDrawArrays(VP_TRIANGLES, 3, 24);
  vpDrawElements(VP_TRIANGLES, 9, VP_UNSIGNED_SHORT, indices);
  EndFrame(&r);
  // Frame 2: normals from a buffer, current colour, fixed and float32.
  VPuint buffer = 0;
  vpGenBuffers(1, &buffer);
  vpBindBuffer(VP_ARRAY_BUFFER, buffer);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(normals.size() * 4), normals.data(), VP_STATIC_DRAW);
  vpNormalPointer(VP_FLOAT, 0, nullptr);
  vpBindBuffer(VP_ARRAY_BUFFER, 0);
  vpDisableClientState(VP_COLOR_ARRAY);
  vpDrawArrays(VP_TRIANGLES, 0, 30);
  vpHint(VP_PRECISION_MODE, VP_FLOAT32);
  vpDrawElements(VP_TRIANGLES, 9, VP_UNSIGNED_SHORT, indices);
  EndFrame(&r);
  CountError(&r);
  vpStopTrace();
  vpDestroyContext(context);
  return r;
}

TEST(LightingTrace, ReplaysWithTheSameStatisticsAndErrors) {
  const std::string path = testing::TempPath("lighting.trace");
  const Recorded live = RecordLitProgram(path);
  EXPECT_EQ(live.errors, 4u);
  ASSERT_EQ(live.frames.size(), 2u);
  EXPECT_GT(live.frames[0].stats.lit_vertices, 0u);
  EXPECT_GT(live.frames[0].stats.bus_colour_bytes, 0u);
  EXPECT_GT(live.frames[1].stats.bus_normal_bytes, 0u);
  Trace trace;
  const Status read = ReadTrace(path, &trace);
  ASSERT_TRUE(read.ok()) << read.message();
  for (int run = 0; run < 2; ++run) {
    ReplayResult result;
    const Status s = ReplayTrace(trace, ReplayOptions(), &result);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(result.frames.size(), live.frames.size());
    for (size_t f = 0; f < live.frames.size(); ++f) {
      EXPECT_EQ(std::memcmp(&result.frames[f].stats, &live.frames[f].stats,
                            sizeof(VPframestats)),
                0)
          << "frame " << f;
      ASSERT_EQ(result.frames[f].all_stats.size(), live.frames[f].values.size());
      for (size_t i = 0; i < live.frames[f].values.size(); ++i) {
        EXPECT_EQ(std::memcmp(&result.frames[f].all_stats[i].second, &live.frames[f].values[i],
                              sizeof(double)),
                  0)
            << result.frames[f].all_stats[i].first;
      }
    }
    EXPECT_EQ(result.errors, live.errors);
    EXPECT_EQ(result.error_mismatches, 0u) << result.first_mismatch;
  }
  std::remove(path.c_str());
}

// A vpLightfv whose recorded parameters do not match what its pname reads
// is refused by the reader, before replay could read past them.
TEST(LightingTrace, ParameterSectionMustMatchThePname) {
  const std::string path = testing::TempPath("lighting_bad.trace");
  {
    VPcontext* context = vpCreateContext();
    vpMakeCurrent(context);
    vpStartTrace(path.c_str());
    const float dir[3] = {0, 0, -1};
    vpLightfv(VP_LIGHT0, VP_SPOT_DIRECTION, dir);  // 12 bytes recorded
    vpStopTrace();
    vpDestroyContext(context);
  }
  std::vector<uint8_t> bytes = testing::ReadBytes(path);
  // Re-label the pname as VP_POSITION (reads 16 bytes): the block's crc is
  // recomputed so that only the size rule can reject it.
  size_t at = trace::kFileHeaderBytes;
  bool patched = false;
  while (at + trace::kBlockHeaderBytes <= bytes.size()) {
    uint32_t type;
    uint64_t n;
    std::memcpy(&type, &bytes[at], 4);
    std::memcpy(&n, &bytes[at + 4], 8);
    if (type == uint32_t(trace::CallId::kLightfv)) {
      const uint32_t position = VP_POSITION;
      std::memcpy(&bytes[at + trace::kBlockHeaderBytes + 4], &position, 4);
      const uint32_t crc = trace::Crc32({bytes.data() + at, size_t(trace::kBlockHeaderBytes + n)});
      std::memcpy(&bytes[at + trace::kBlockHeaderBytes + n], &crc, 4);
      patched = true;
    }
    at += trace::kBlockHeaderBytes + n + trace::kBlockTrailerBytes;
  }
  ASSERT_TRUE(patched);
  testing::WriteBytes(path, bytes);
  Trace trace;
  const Status s = ReadTrace(path, &trace);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("vpLightfv: needs 16 bytes"), std::string::npos) << s.message();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vpsim
