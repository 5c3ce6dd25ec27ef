// kSetLighting, kNormalBlock and kColorBlock (stream_format.h): encoder and
// decoder round trip, truncation at every byte, malformed fields rejected
// with their byte offset, and the chip's rules for attribute blocks.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "chip_model/chip.h"
#include "chip_model/stream_decoder.h"
#include "chip_model/stream_format.h"
#include "driver/stream_encoder.h"

namespace vpsim {
namespace {

constexpr size_t kBeginBytes = 16;  // header + magic/version

ChipLightingSetup TwoLights() {
  ChipLightingSetup s;
  s.enabled = true;
  s.local_viewer = true;
  s.normalize = true;
  s.color_material = kColorMaterialDiffuse;
  s.alpha_from_color = true;
  s.colour_bits = 6;
  for (int i = 0; i < 16; ++i) s.eye_from_vertex[i] = 0.5 * i - 3;
  for (int i = 0; i < 9; ++i) s.normal_matrix[i] = 0.25 * i;
  s.scene_base[1] = 0.125;
  s.scene_factor[2] = 0.5;
  s.alpha = 0.75;
  s.shininess = 37.5;
  ChipLight a;
  a.position[3] = 1;
  a.spot_cutoff = 45;
  a.spot_exponent = 7;
  a.attenuation[1] = 0.5;
  a.diffuse[0] = 0.8;
  a.attenuation_bound = 2;
  ChipLight b;
  b.specular[2] = 0.3;
  s.lights = {a, b};
  return s;
}

std::vector<uint8_t> Stream() {
  StreamEncoder e;
  e.Begin();
  e.SetLighting(TwoLights());
  const int32_t x[2] = {5, -5}, y[2] = {-1, 0}, z[2] = {1023, -1023};
  e.NormalBlockFixed(11, -2, 2, x, y, z);
  const uint32_t rgba[8] = {0, 1, 2, 3, 7, 6, 5, 4};
  e.ColorBlockFixed(3, 2, rgba);
  const float fn[3] = {0.5f, -0.25f, 1};
  e.NormalBlockFloat(1, fn, fn + 1, fn + 2);
  const float fc[4] = {0.1f, 0.2f, 0.3f, 0.4f};
  e.ColorBlockFloat(1, fc);
  e.EndFrame();
  return e.bytes();
}

std::vector<Packet> Packets(const std::vector<uint8_t>& b) {
  StreamDecoder d(b.data(), b.size());
  std::vector<Packet> out;
  while (!d.AtEnd()) {
    Packet p{};
    const Status s = d.Next(&p);
    EXPECT_TRUE(s.ok()) << s.message();
    if (!s.ok()) break;
    out.push_back(p);
  }
  return out;
}

Status DecodeAll(const std::vector<uint8_t>& b) {
  StreamDecoder d(b.data(), b.size());
  while (!d.AtEnd()) {
    Packet p{};
    if (Status s = d.Next(&p); !s.ok()) return s;
    if (p.opcode == stream::Opcode::kSetLighting) {
      ChipLightingSetup setup;
      if (Status s2 = DecodeLighting(p, &setup); !s2.ok()) return s2;
    }
  }
  return Status::Ok();
}

void ExpectError(const Status& s, size_t offset, const std::string& reason) {
  ASSERT_FALSE(s.ok()) << "expected: " << reason;
  EXPECT_EQ(s.message().rfind("stream offset " + std::to_string(offset) + ": ", 0), 0u)
      << s.message();
  EXPECT_NE(s.message().find(reason), std::string::npos) << s.message();
}

void Put32(std::vector<uint8_t>* b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + size_t(i)] = uint8_t(v >> (8 * i));
}
void PutF64(std::vector<uint8_t>* b, size_t at, double v) {
  const uint64_t bits = std::bit_cast<uint64_t>(v);
  Put32(b, at, uint32_t(bits));
  Put32(b, at + 4, uint32_t(bits >> 32));
}

// Byte offset of f64 number i of the kSetLighting payload.
size_t LightingF64(size_t i) { return kBeginBytes + 8 + 16 + 8 * i; }

TEST(LightingStream, RoundTrip) {
  const std::vector<uint8_t> b = Stream();
  const std::vector<Packet> p = Packets(b);
  ASSERT_EQ(p.size(), 7u);
  ChipLightingSetup got;
  ASSERT_TRUE(DecodeLighting(p[1], &got).ok());
  const ChipLightingSetup want = TwoLights();
  EXPECT_EQ(got.enabled, want.enabled);
  EXPECT_EQ(got.local_viewer, want.local_viewer);
  EXPECT_EQ(got.normalize, want.normalize);
  EXPECT_EQ(got.color_material, want.color_material);
  EXPECT_EQ(got.alpha_from_color, want.alpha_from_color);
  EXPECT_EQ(got.colour_bits, 6);
  EXPECT_EQ(std::memcmp(got.eye_from_vertex, want.eye_from_vertex, sizeof got.eye_from_vertex), 0);
  EXPECT_EQ(std::memcmp(got.normal_matrix, want.normal_matrix, sizeof got.normal_matrix), 0);
  EXPECT_EQ(got.shininess, 37.5);
  EXPECT_EQ(got.alpha, 0.75);
  ASSERT_EQ(got.lights.size(), 2u);
  EXPECT_EQ(got.lights[0].spot_cutoff, 45);
  EXPECT_EQ(got.lights[0].attenuation[1], 0.5);
  EXPECT_EQ(got.lights[0].attenuation_bound, 2);
  EXPECT_EQ(got.lights[1].specular[2], 0.3);
  // Normals: raw / (2^10 - 1) * 2^-2.
  double x[2], y[2], z[2];
  ASSERT_TRUE(UnpackNormals(p[2], x, y, z).ok());
  EXPECT_EQ(x[0], 5.0 / 1023 / 4);
  EXPECT_EQ(y[0], -1.0 / 1023 / 4);
  EXPECT_EQ(z[1], -0.25);
  double rgba[8];
  ASSERT_TRUE(UnpackColors(p[3], rgba).ok());
  EXPECT_EQ(rgba[3], 3.0 / 7);
  EXPECT_EQ(rgba[4], 1.0);
  ASSERT_TRUE(UnpackNormals(p[4], x, y, z).ok());
  EXPECT_EQ(y[0], -0.25);
  ASSERT_TRUE(UnpackColors(p[5], rgba).ok());
  EXPECT_EQ(rgba[2], double(0.3f));
  // Each packet its exact size: lighting 16 + 8 (33 + 2 x 22).
  EXPECT_EQ(p[1].payload_bytes, 16u + 8 * (33 + 44));
  EXPECT_EQ(p[2].payload_bytes, 8u + 4 * ((3 * 2 * 11 + 31) / 32));
  EXPECT_EQ(p[3].payload_bytes, 4u + 4);
}

TEST(LightingStream, TruncatedAnywhereIsAnError) {
  const std::vector<uint8_t> b = Stream();
  for (size_t n = 1; n < b.size(); ++n) {
    const std::vector<uint8_t> cut(b.begin(), b.begin() + long(n));
    bool ends_on_packet = false;
    size_t at = 0;
    for (const Packet& p : Packets(b)) {
      at = p.offset + stream::kHeaderBytes + p.payload_bytes;
      ends_on_packet |= at == n;
    }
    if (ends_on_packet) continue;
    EXPECT_FALSE(DecodeAll(cut).ok()) << "cut at " << n;
  }
}

TEST(LightingStream, MalformedLightingRejectedWithOffset) {
  const std::vector<uint8_t> good = Stream();
  const size_t flags = kBeginBytes + 8;
  {
    auto b = good;
    Put32(&b, flags, 0x100);
    ExpectError(DecodeAll(b), flags, "reserved bits");
  }
  {
    auto b = good;
    Put32(&b, flags + 4, 9);
    ExpectError(DecodeAll(b), flags + 4, "light_count 9");
  }
  {
    auto b = good;
    Put32(&b, flags, 0);  // lighting off with two lights
    ExpectError(DecodeAll(b), flags + 4, "with lighting off");
  }
  for (uint32_t bits : {0u, 17u}) {
    auto b = good;
    Put32(&b, flags + 8, bits);
    ExpectError(DecodeAll(b), flags + 8, "colour_bits " + std::to_string(bits));
  }
  {
    auto b = good;
    Put32(&b, flags + 12, 1);
    ExpectError(DecodeAll(b), flags + 12, "reserved u32");
  }
  {
    auto b = good;
    PutF64(&b, LightingF64(3), std::numeric_limits<double>::quiet_NaN());
    ExpectError(DecodeAll(b), LightingF64(3), "f64 3 is not finite");
  }
  // shininess is f64 32; light 0 starts at 33: position 4, direction 3,
  // exponent (40), cutoff (41), attenuation (42-44), ..., bound (54).
  const struct {
    size_t index;
    double value;
    const char* what;
  } bad[] = {{32, 128.5, "shininess"},   {40, -1, "spot exponent"},
             {40, 129, "spot exponent"}, {41, 90.5, "spot cutoff"},
             {41, -1, "spot cutoff"},    {43, -0.25, "attenuation"},
             {54, -1, "attenuation bound"}};
  for (const auto& c : bad) {
    auto b = good;
    PutF64(&b, LightingF64(c.index), c.value);
    ExpectError(DecodeAll(b), LightingF64(c.index), c.what);
  }
  {
    auto b = good;
    PutF64(&b, LightingF64(41), 180);  // cutoff 180 is GL's "no spotlight"
    EXPECT_TRUE(DecodeAll(b).ok());
  }
}

TEST(LightingStream, MalformedAttributeBlocksRejectedWithOffset) {
  const std::vector<uint8_t> good = Stream();
  const std::vector<Packet> p = Packets(good);
  const size_t normal = p[2].offset, colour = p[3].offset, fnormal = p[4].offset;
  {
    auto b = good;
    b[normal + 2] = 1;  // bits 1
    ExpectError(DecodeAll(b), normal, "kNormalBlock bits 1");
  }
  {
    auto b = good;
    b[colour + 2] = 17;
    ExpectError(DecodeAll(b), colour, "kColorBlock bits 17");
  }
  {
    auto b = good;
    Put32(&b, normal + 12, uint32_t(65));
    ExpectError(DecodeAll(b), normal + 12, "exponent 65");
  }
  {
    auto b = good;
    Put32(&b, fnormal + 12, 1);
    ExpectError(DecodeAll(b), fnormal + 12, "must be 0 for float32");
  }
  {
    auto b = good;
    Put32(&b, normal + 8, 3);  // count 3 needs more payload
    ExpectError(DecodeAll(b), normal, "needs payload_bytes");
  }
  {
    auto b = good;
    // 2 colours x 4 x 3 bits = 24 field bits: bit 24 of the last word is padding.
    b[colour + 8 + 4 + 3] = 0x01;
    ExpectError(DecodeAll(b), colour + 8 + 4, "padding bits are not zero");
  }
}

// The chip: attribute blocks belong to the next vertex block.
std::vector<uint8_t> ChipStream(bool lighting, int normals, int second_normals, int vertices) {
  StreamEncoder e;
  e.Begin();
  const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  e.SetTransform(identity);
  e.SetViewport(0, 0, 64, 64, 0, 1);
  ChipLightingSetup s;
  s.enabled = lighting;
  if (lighting) s.lights.push_back(ChipLight{});
  e.SetLighting(s);
  std::vector<int32_t> q(size_t(std::max({normals, second_normals, vertices, 1})), 3);
  if (normals > 0) e.NormalBlockFixed(16, 0, size_t(normals), q.data(), q.data(), q.data());
  if (second_normals > 0) {
    e.NormalBlockFixed(16, 0, size_t(second_normals), q.data(), q.data(), q.data());
  }
  e.VertexBlockFixed(8, size_t(vertices), q.data(), q.data(), q.data());
  e.Draw(uint32_t(vertices), 0);
  e.EndFrame();
  return e.bytes();
}

TEST(LightingChip, AttributeBlockRules) {
  ChipConfig config;
  {
    Chip chip(config);
    const auto b = ChipStream(true, 3, 0, 3);
    const Status s = chip.Execute(b.data(), b.size());
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(chip.last_frame_output().vertex_count(), 3u);
  }
  {
    Chip chip(config);  // one normal shared by all vertices
    const auto b = ChipStream(true, 1, 0, 3);
    EXPECT_TRUE(chip.Execute(b.data(), b.size()).ok());
  }
  {
    Chip chip(config);
    const auto b = ChipStream(true, 0, 0, 3);
    const Status s = chip.Execute(b.data(), b.size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("no kNormalBlock"), std::string::npos) << s.message();
  }
  {
    Chip chip(config);
    const auto b = ChipStream(true, 2, 0, 3);
    const Status s = chip.Execute(b.data(), b.size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("attribute block of 2"), std::string::npos) << s.message();
  }
  {
    Chip chip(config);
    const auto b = ChipStream(true, 3, 3, 3);
    const Status s = chip.Execute(b.data(), b.size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("second kNormalBlock"), std::string::npos) << s.message();
  }
  {
    Chip chip(config);  // a normal block left over at the end of the frame
    StreamEncoder e;
    e.Begin();
    const int32_t q[1] = {1};
    e.NormalBlockFixed(8, 0, 1, q, q, q);
    e.EndFrame();
    const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("not followed by a vertex block"), std::string::npos)
        << s.message();
  }
  {
    Chip chip(config);  // lighting off: normals are allowed and unused
    const auto b = ChipStream(false, 3, 0, 3);
    EXPECT_TRUE(chip.Execute(b.data(), b.size()).ok());
    EXPECT_EQ(chip.last_frame_output().r[0], 1.0);  // white without colours
  }
}

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

double ChipStat(const Chip& chip, const std::string& group, const std::string& name) {
  for (const StatValue& v : chip.last_frame_stats()) {
    if (v.group == group && v.name == name) return v.value;
  }
  ADD_FAILURE() << "no statistic " << group << "." << name;
  return 0;
}

// A lit batch whose every vertex has a half vector shorter than 1/2 (light
// from (0.3, 0, -1), nearly behind the vertex as the infinite viewer sees
// it; normal +x, so N.L > 0 and the specular term is taken): each is
// evaluated on the fallback path and charged lighting_fallback_issues in the
// lighting stage, in both timing models; the colours do not depend on the
// charge.
TEST(LightingChip, FallbacksAreChargedInTheLightingStage) {
  constexpr int kVertices = 64;
  StreamEncoder e;
  e.Begin();
  const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  e.SetTransform(identity);
  e.SetViewport(0, 0, 64, 64, 0, 1);
  ChipLightingSetup s;
  s.enabled = true;
  s.shininess = 1;
  ChipLight l;
  l.position[0] = 0.3;
  l.position[2] = -1;  // directional; |L + (0, 0, 1)| = 0.29
  l.specular[0] = l.specular[1] = l.specular[2] = 1;
  s.lights = {l};
  e.SetLighting(s);
  const std::vector<int32_t> zero(kVertices, 0), one(kVertices, 32767), q(kVertices, 3);
  e.NormalBlockFixed(16, 0, kVertices, one.data(), zero.data(), zero.data());
  e.VertexBlockFixed(8, kVertices, q.data(), q.data(), q.data());
  e.Draw(kVertices, 0);
  e.EndFrame();
  for (const Fidelity fidelity : {Fidelity::kApproximate, Fidelity::kCycle}) {
    double cycles[2] = {}, colour[2] = {};
    for (int k = 0; k < 2; ++k) {
      ChipConfig config;
      config.lighting_fallback_issues = k == 0 ? 0 : 1000;
      Chip chip(config, fidelity);
      const Status st = chip.Execute(e.bytes().data(), e.bytes().size());
      ASSERT_TRUE(st.ok()) << st.message();
      EXPECT_EQ(ChipStat(chip, "lighting", "fallbacks"), kVertices);
      EXPECT_EQ(ChipStat(chip, "lighting", "fallback_issues"), kVertices * (k == 0 ? 0 : 1000));
      cycles[k] = ChipStat(chip, "timing", "frame_cycles");
      colour[k] = chip.last_frame_output().r[0];
    }
    // 64 000 more issues at 1 issue per cycle: the lighting stage is the
    // bottleneck then, so the frame takes at least that much longer.
    EXPECT_GE(cycles[1] - cycles[0], kVertices * 1000.0) << ToString(fidelity);
    EXPECT_EQ(colour[0], colour[1]);
  }
}

}  // namespace
}  // namespace vpsim
