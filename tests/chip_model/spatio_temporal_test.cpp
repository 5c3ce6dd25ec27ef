// Tests of the spatio-temporal form on the chip (§5.2 with §5.1,
// kSpatioTemporalUpload then kTemporalDraw): over many frames of a slowly
// changing matrix, a node kept as centre + deltas and retransformed by
// M'(c + d) = M c + dM c + M d + dM d is bit for bit a fresh kVertexBlock of
// the raws c + d at every width, including the LIMIT (delta width 0) and
// deltas of n + 1 bits; the local memory it reports is what it keeps; the
// lanes of its multiplies follow the wider of dM's and the deltas' widths
// (timing_model.h) and an unchanged matrix costs no multiplies; a lit
// kSpatialBlock is shaded at its vertices' positions; the decoder rejects
// malformed packets naming the offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "chip_model/chip.h"
#include "chip_model/chip_config.h"
#include "chip_model/simd.h"
#include "chip_model/stream_decoder.h"
#include "chip_model/transform_unit.h"
#include "core/fixed_point.h"
#include "core/stats.h"
#include "driver/stream_encoder.h"
#include "tests/chip_model/chip_test_util.h"

namespace vpsim {
namespace {

using chip_test::BeginFrame;
using chip_test::ExpectSameOutput;
using chip_test::Stat;
using chip_test::TurnedView;

// A node of `count` n-bit raws: a random centre and deltas of exactly
// delta_bits (0: every vertex is the centre), each centre + delta within n
// bits.
struct Node {
  int32_t centre[3] = {};
  std::vector<int32_t> d[3], q[3];
};

Node RandomNode(int n, int delta_bits, uint32_t count, std::mt19937_64& rng) {
  Node node;
  auto uniform = [&](int64_t lo, int64_t hi) {
    return lo + int64_t(rng() % uint64_t(hi - lo + 1));
  };
  const int64_t dlo = delta_bits == 0 ? 0 : MinRaw(delta_bits);
  const int64_t dhi = delta_bits == 0 ? 0 : MaxRaw(delta_bits);
  for (int a = 0; a < 3; ++a) {
    // A centre that leaves room for deltas where n bits allow it.
    const int64_t lo = std::max<int64_t>(MinRaw(n), MinRaw(n) - dlo);
    const int64_t hi = std::min<int64_t>(MaxRaw(n), MaxRaw(n) - dhi);
    node.centre[a] = int32_t(lo <= hi ? uniform(lo, hi) : 0);
    for (uint32_t i = 0; i < count; ++i) {
      const int64_t from = std::max<int64_t>(dlo, MinRaw(n) - node.centre[a]);
      const int64_t to = std::min<int64_t>(dhi, MaxRaw(n) - node.centre[a]);
      // The first vertex takes the widest delta, so the width is exact.
      const int64_t delta =
          i == 0 ? (-dlo <= dhi ? dlo : dhi) : uniform(from, to);
      const int64_t fitted = std::clamp(delta, from, to);
      node.d[a].push_back(int32_t(fitted));
      node.q[a].push_back(int32_t(node.centre[a] + fitted));
    }
  }
  return node;
}

struct WidthCase {
  int bits;
  int delta_bits;
};

void PrintTo(const WidthCase& c, std::ostream* os) {
  *os << c.bits << " bits, deltas " << c.delta_bits;
}

class SpatioTemporalWidth : public ::testing::TestWithParam<WidthCase> {};

TEST_P(SpatioTemporalWidth, KeptNodeEqualsAFreshTransformEveryFrame) {
  const int n = GetParam().bits;
  const int dbits = GetParam().delta_bits;
  std::mt19937_64 rng(700 + uint64_t(n) * 40 + uint64_t(dbits));
  constexpr uint32_t kCount = 64;
  const Node node = RandomNode(n, dbits, kCount, rng);
  Chip kept{ChipConfig()}, plain{ChipConfig()};
  StreamEncoder a, b;
  int exponents[4] = {};
  int uploads = 0, draws = 0;
  for (int frame = 0; frame < 200; ++frame) {
    double m[16];
    TurnedView(0.003 * frame, m);
    const FixedTransform t = QuantizeTransform(m, n);
    BeginFrame(a, m);
    BeginFrame(b, m);
    // As the driver: upload when the row exponents change, else draw (twice
    // in one frame too: the second draw's dM is 0).
    if (frame == 0 || !std::equal(exponents, exponents + 4, t.exponent)) {
      a.SpatioTemporalUpload(n, 9, dbits, node.centre, kCount, node.d[0].data(),
                             node.d[1].data(), node.d[2].data());
      std::copy(t.exponent, t.exponent + 4, exponents);
      ++uploads;
    } else {
      a.TemporalDraw(n, 9, kCount);
      ++draws;
    }
    a.TemporalDraw(n, 9, kCount);
    for (int k = 0; k < 2; ++k) {
      b.VertexBlockFixed(n, kCount, node.q[0].data(), node.q[1].data(),
                         node.q[2].data());
    }
    for (StreamEncoder* e : {&a, &b}) {
      e->Draw(2 * kCount, 0);
      e->EndFrame();
    }
    const Status s = kept.Execute(a.bytes().data(), a.bytes().size());
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_TRUE(plain.Execute(b.bytes().data(), b.bytes().size()).ok());
    ExpectSameOutput(kept, plain, frame);
    if (HasFatalFailure()) return;
    const std::vector<StatValue>& st = kept.last_frame_stats();
    EXPECT_EQ(uint64_t(Stat(st, "bus", "total_bytes")), a.bytes().size());
    // Deltas and their row sums per vertex; centre, its sums and the
    // matrix once (chip.h TemporalSlot).
    const uint64_t nb = uint64_t(n), db = uint64_t(dbits);
    EXPECT_EQ(uint64_t(Stat(st, "local_memory", "temporal_bytes")),
              (3 * db * kCount + 7) / 8 +
                  (db > 0 ? (4 * (nb + db + 1) * kCount + 7) / 8 : 0) +
                  (3 * nb + 4 * (2 * nb + 1) + 7) / 8 + (12 * nb + 64 + 7) / 8);
  }
  EXPECT_GT(draws, 10 * uploads) << "the exponents should rarely change";
}

std::vector<WidthCase> WidthCases() {
  std::vector<WidthCase> cases;
  for (int n : {2, 5, 10, 16, 24, 31, 32}) {
    for (int d : {0, 1, n / 2, n, std::min(n + 1, 32)}) {
      if (std::none_of(cases.begin(), cases.end(), [&](const WidthCase& c) {
            return c.bits == n && c.delta_bits == d;
          })) {
        cases.push_back({n, d});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(
    Widths, SpatioTemporalWidth, ::testing::ValuesIn(WidthCases()),
    [](const ::testing::TestParamInfo<WidthCase>& param_info) {
      return "bits" + std::to_string(param_info.param.bits) + "_delta" +
             std::to_string(param_info.param.delta_bits);
    });

// The transform issues of one frame that draws a kept node after the
// matrix turned by `turn` (0: unchanged).
struct DrawCost {
  uint64_t issues = 0;
  uint64_t cycles = 0;
  int matrix_delta_bits = 0;
};

DrawCost CostOfDraw(bool spatio, int n, int dbits, double turn) {
  std::mt19937_64 rng(5);
  constexpr uint32_t kCount = 256;
  const Node node = RandomNode(n, dbits, kCount, rng);
  Chip chip{ChipConfig()};
  StreamEncoder e;
  double m[16];
  TurnedView(0.5, m);
  BeginFrame(e, m);
  if (spatio) {
    e.SpatioTemporalUpload(n, 1, dbits, node.centre, kCount, node.d[0].data(),
                           node.d[1].data(), node.d[2].data());
  } else {
    e.TemporalUpload(n, 1, kCount, node.q[0].data(), node.q[1].data(),
                     node.q[2].data());
  }
  e.Draw(kCount, 0);
  e.EndFrame();
  EXPECT_TRUE(chip.Execute(e.bytes().data(), e.bytes().size()).ok());
  const FixedTransform before = QuantizeTransform(m, n);
  TurnedView(0.5 + turn, m);
  BeginFrame(e, m);
  e.TemporalDraw(n, 1, kCount);
  e.Draw(kCount, 0);
  e.EndFrame();
  const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
  EXPECT_TRUE(s.ok()) << s.message();
  const FixedTransform after = QuantizeTransform(m, n);
  DrawCost cost;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 3; ++col) {
      const int64_t d = after.m[row][col] - before.m[row][col];
      int w = d == 0 ? 0 : 1;
      while (d != 0 && !FitsSigned(d, w)) ++w;
      cost.matrix_delta_bits = std::max(cost.matrix_delta_bits, w);
    }
  }
  cost.issues = uint64_t(Stat(chip.last_frame_stats(), "transform", "issues"));
  cost.cycles =
      uint64_t(Stat(chip.last_frame_stats(), "timing", "frame_cycles"));
  return cost;
}

TEST(SpatioTemporalTiming, LanesFollowTheWiderOfDmAndTheDeltas) {
  const ChipConfig config;  // geforce2: lanes 4, 8, 16, 32 of 128 bits
  constexpr int kBits = 14, kDeltaBits = 6;
  constexpr uint64_t kCount = 256;
  const DrawCost spatio = CostOfDraw(true, kBits, kDeltaBits, 0.004);
  const DrawCost plain = CostOfDraw(false, kBits, kDeltaBits, 0.004);
  ASSERT_GT(spatio.matrix_delta_bits, 0);
  ASSERT_LE(spatio.matrix_delta_bits, 8)
      << "the turn should change the entries little";
  // 12 dM d multiply-adds per vertex in 8-bit lanes, dM c once at n bits.
  const uint64_t expected =
      PackOperations(config, std::max(spatio.matrix_delta_bits, kDeltaBits),
                     12 * kCount)
          .issues +
      PackOperations(config, kBits, 12).issues;
  EXPECT_EQ(spatio.issues, expected);
  // The plain temporal draw's dM q keeps the n-bit raws' 16-bit lanes.
  EXPECT_EQ(plain.issues, PackOperations(config, kBits, 12 * kCount).issues);
  EXPECT_LT(spatio.issues, plain.issues);
  EXPECT_LE(spatio.cycles, plain.cycles);
}

TEST(SpatioTemporalTiming, AnUnchangedMatrixCostsNoMultiplies) {
  for (bool spatio : {false, true}) {
    const DrawCost cost = CostOfDraw(spatio, 12, 5, 0.0);
    EXPECT_EQ(cost.matrix_delta_bits, 0);
    EXPECT_EQ(cost.issues, 0u) << (spatio ? "spatio-temporal" : "temporal");
  }
}

TEST(SpatioTemporalTiming, CycleModelAgreesWithTheApproximateModel) {
  // The same frames under both fidelities: the outputs are equal and the
  // approximate cycles are within 1% of the cycle model's (issue 5's aim).
  for (double turn : {0.0, 0.004}) {
    std::mt19937_64 rng(9);
    const Node node = RandomNode(13, 6, 256, rng);
    uint64_t cycles[2] = {};
    for (Fidelity f : {Fidelity::kApproximate, Fidelity::kCycle}) {
      Chip chip{ChipConfig(), f};
      StreamEncoder e;
      double m[16];
      for (int frame = 0; frame < 2; ++frame) {
        TurnedView(0.5 + frame * turn, m);
        BeginFrame(e, m);
        for (uint32_t k = 0; k < 8; ++k) {
          if (frame == 0) {
            e.SpatioTemporalUpload(13, k + 1, 6, node.centre, 256,
                                   node.d[0].data(), node.d[1].data(),
                                   node.d[2].data());
          } else {
            e.TemporalDraw(13, k + 1, 256);
          }
        }
        e.Draw(8 * 256, 0);
        e.EndFrame();
        ASSERT_TRUE(chip.Execute(e.bytes().data(), e.bytes().size()).ok());
      }
      cycles[f == Fidelity::kCycle] =
          uint64_t(Stat(chip.last_frame_stats(), "timing", "frame_cycles"));
    }
    EXPECT_NEAR(double(cycles[0]), double(cycles[1]), 0.01 * double(cycles[1]))
        << "turn " << turn;
  }
}

TEST(ChipSpatialBlock, LitBlockShadesLikeThePlainBlockOfTheSameRaws) {
  // A point light near the geometry: the colour depends on the position, so
  // shading the deltas instead of centre + delta would show.
  ChipLightingSetup setup;
  setup.enabled = true;
  ChipLight light;
  const double position[4] = {0.3, 0.2, 1.5, 1};
  std::copy(position, position + 4, light.position);
  light.attenuation[1] = 0.5;
  for (int k = 0; k < 3; ++k) light.diffuse[k] = 0.8;
  setup.lights.push_back(light);
  std::mt19937_64 rng(11);
  constexpr uint32_t kCount = 40;
  const Node node = RandomNode(12, 9, kCount, rng);
  std::vector<float> nx(kCount, 0.0f), ny(kCount, 0.0f), nz(kCount, 1.0f);
  double m[16];
  TurnedView(0.2, m);
  Chip spatial{ChipConfig()}, plain{ChipConfig()};
  for (bool use_spatial : {true, false}) {
    StreamEncoder e;
    BeginFrame(e, m);
    e.SetLighting(setup);
    e.NormalBlockFloat(kCount, nx.data(), ny.data(), nz.data());
    if (use_spatial) {
      e.SpatialBlock(12, 9, node.centre, kCount, node.d[0].data(),
                     node.d[1].data(), node.d[2].data());
    } else {
      e.VertexBlockFixed(12, kCount, node.q[0].data(), node.q[1].data(),
                         node.q[2].data());
    }
    e.Draw(kCount, 0);
    e.EndFrame();
    Chip& chip = use_spatial ? spatial : plain;
    const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
    ASSERT_TRUE(s.ok()) << s.message();
  }
  const FrameOutput& x = spatial.last_frame_output();
  const FrameOutput& y = plain.last_frame_output();
  ASSERT_EQ(x.vertex_count(), y.vertex_count());
  bool varies = false;
  for (size_t i = 0; i < x.vertex_count(); ++i) {
    EXPECT_EQ(x.r[i], y.r[i]) << "vertex " << i;
    EXPECT_EQ(x.g[i], y.g[i]) << "vertex " << i;
    EXPECT_EQ(x.b[i], y.b[i]) << "vertex " << i;
    varies |= y.r[i] != y.r[0];
  }
  EXPECT_TRUE(varies) << "the light should shade the vertices differently";
}

TEST(SpatioTemporalDecoder, RejectsMalformedPacketsNamingTheOffset) {
  StreamEncoder e;
  e.Begin();
  const int32_t centre[3] = {3, -2, 1};
  const int32_t d[2] = {1, -1};
  e.SpatioTemporalUpload(8, 5, 2, centre, 2, d, d, d);
  const std::vector<uint8_t> good = e.bytes();
  // Stream begin is 16 bytes; the packet's payload starts at 24: slot,
  // count, delta_bits, reserved, centre, deltas.
  auto expect = [](const std::vector<uint8_t>& bytes, uint64_t offset,
                   const std::string& reason) {
    StreamDecoder decoder(bytes.data(), bytes.size());
    Packet p;
    Status s = decoder.Next(&p);
    ASSERT_TRUE(s.ok()) << s.message();
    s = decoder.Next(&p);
    ASSERT_FALSE(s.ok()) << reason;
    EXPECT_EQ(
        s.message().rfind("stream offset " + std::to_string(offset) + ": ", 0),
        0u)
        << s.message();
    EXPECT_NE(s.message().find(reason), std::string::npos) << s.message();
  };
  {
    StreamDecoder decoder(good.data(), good.size());
    Packet p;
    ASSERT_TRUE(decoder.Next(&p).ok());
    ASSERT_TRUE(decoder.Next(&p).ok());
    EXPECT_EQ(p.opcode, stream::Opcode::kSpatioTemporalUpload);
    SpatialBlockView view;
    int32_t x[2], y[2], z[2];
    ASSERT_TRUE(DecodeSpatialBlock(p, &view, x, y, z).ok());
    EXPECT_EQ(view.slot, 5u);
    EXPECT_EQ(view.count, 2u);
    EXPECT_EQ(view.delta_bits, 2);
    EXPECT_EQ(x[1], -1);
  }
  for (size_t cut = 17; cut < good.size(); ++cut) {
    std::vector<uint8_t> b(good.begin(), good.begin() + long(cut));
    StreamDecoder decoder(b.data(), b.size());
    Packet p;
    ASSERT_TRUE(decoder.Next(&p).ok());
    const Status s = decoder.Next(&p);
    EXPECT_FALSE(s.ok()) << "truncated at " << cut;
    EXPECT_EQ(s.message().rfind("stream offset ", 0), 0u) << s.message();
  }
  {
    std::vector<uint8_t> b = good;
    b[16 + 2] = 40;  // bits
    expect(b, 16, "kSpatioTemporalUpload bits 40 outside 2..32");
  }
  {
    std::vector<uint8_t> b = good;
    b[24] = 0;  // slot 0
    expect(b, 24, "kSpatioTemporalUpload slot 0");
  }
  {
    std::vector<uint8_t> b = good;
    b[24 + 8] = 10;  // delta_bits 10 > n + 1
    expect(b, 24 + 8, "kSpatioTemporalUpload delta_bits 10 outside 0..9");
  }
  {
    std::vector<uint8_t> b = good;
    b[24 + 10] = 1;  // reserved
    expect(b, 24 + 10, "kSpatioTemporalUpload reserved u16 is 1");
  }
  {
    std::vector<uint8_t> b = good;
    b[24 + 12] = 200;  // centre x = 200 does not fit 8 bits
    expect(b, 24 + 12,
           "kSpatioTemporalUpload centre 0 = 200 does not fit 8 bits");
  }
  {
    std::vector<uint8_t> b = good;
    b[24 + 4] = 20;  // count 20: 120 field bits need four words
    expect(b, 16,
           "kSpatioTemporalUpload of 20 vertices at 2-bit deltas needs "
           "payload_bytes 40");
  }
  {
    std::vector<uint8_t> b = good;
    b[24 + 25] |= 0x80;  // bit 15 of 12 field bits: padding
    expect(b, 24 + 24, "padding bits are not zero");
  }
  {
    // centre + delta beyond n bits: the chip names the delta field.
    StreamEncoder f;
    f.Begin();
    double m[16];
    TurnedView(0, m);
    f.SetTransform(m);
    f.SetViewport(0, 0, 64, 64, 0, 1);
    const int32_t edge[3] = {127, 0, 0};
    const int32_t zero[1] = {0};
    f.SpatioTemporalUpload(8, 5, 2, edge, 1, zero, zero, zero);
    std::vector<uint8_t> b = f.bytes();
    // The packet: header, slot, spatial prefix, one word of deltas.
    const size_t packet = b.size() - (8 + 4 + 20 + 4);
    b[packet + 8 + 24] = 1;  // dx = 1: 127 + 1 does not fit 8 bits
    Chip chip{ChipConfig()};
    const Status s = chip.Execute(b.data(), b.size());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.message().rfind(
                  "stream offset " + std::to_string(packet + 8 + 24) + ": ", 0),
              0u)
        << s.message();
    EXPECT_NE(s.message().find("kSpatioTemporalUpload vertex 0 coordinate 0"),
              std::string::npos)
        << s.message();
  }
}

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

TEST(TemporalDrawList, EqualsOneDrawPerSlotBitForBitInFewerBytes) {
  std::mt19937_64 rng(21);
  constexpr uint32_t kSlots = 5, kCount = 30;
  std::vector<Node> nodes;
  for (uint32_t k = 0; k < kSlots; ++k)
    nodes.push_back(RandomNode(9 + int(k), 4, kCount, rng));
  Chip listed{ChipConfig()}, single{ChipConfig()};
  StreamEncoder a, b;
  for (int frame = 0; frame < 3; ++frame) {
    double m[16];
    TurnedView(0.4 + 0.001 * frame, m);
    BeginFrame(a, m);
    BeginFrame(b, m);
    std::vector<uint32_t> slots;
    for (uint32_t k = 0; k < kSlots; ++k) {
      const Node& node = nodes[k];
      const int n = 9 + int(k);
      for (StreamEncoder* e : {&a, &b}) {
        if (frame == 0 && k % 2 == 0) {
          e->SpatioTemporalUpload(n, 10 + k, 4, node.centre, kCount,
                                  node.d[0].data(), node.d[1].data(),
                                  node.d[2].data());
        } else if (frame == 0) {
          e->TemporalUpload(n, 10 + k, kCount, node.q[0].data(),
                            node.q[1].data(), node.q[2].data());
        }
      }
      if (frame > 0) {
        slots.push_back(10 + k);
        b.TemporalDraw(n, 10 + k, kCount);
      }
    }
    if (frame > 0) a.TemporalDrawList(slots.data(), slots.size());
    for (StreamEncoder* e : {&a, &b}) {
      e->Draw(kSlots * kCount, 0);
      e->EndFrame();
    }
    ASSERT_TRUE(listed.Execute(a.bytes().data(), a.bytes().size()).ok());
    ASSERT_TRUE(single.Execute(b.bytes().data(), b.bytes().size()).ok());
    ExpectSameOutput(listed, single, frame);
    const std::vector<StatValue>& st = listed.last_frame_stats();
    EXPECT_EQ(uint64_t(Stat(st, "bus", "total_bytes")), a.bytes().size());
    EXPECT_EQ(Stat(st, "transform", "vertices"), double(kSlots * kCount));
    if (frame > 0) {
      // One 8-byte header and a count instead of five 16-byte packets.
      EXPECT_EQ(b.bytes().size() - a.bytes().size(),
                kSlots * 16 - (8 + 4 + 4 * kSlots));
      EXPECT_EQ(Stat(st, "local_memory", "temporal_draws"), double(kSlots));
      EXPECT_EQ(Stat(st, "bus", "packets"),
                Stat(single.last_frame_stats(), "bus", "packets") -
                    double(kSlots - 1));
    }
  }
}

TEST(TemporalDrawList, RejectsMalformedListsNamingTheOffset) {
  StreamEncoder e;
  e.Begin();
  const uint32_t slots[3] = {4, 9, 2};
  e.TemporalDrawList(slots, 3);
  const std::vector<uint8_t> good = e.bytes();
  // The list's header at 16, count at 24, slots at 28, 32, 36.
  auto expect = [](const std::vector<uint8_t>& bytes, uint64_t offset,
                   const std::string& reason) {
    StreamDecoder decoder(bytes.data(), bytes.size());
    Packet p;
    ASSERT_TRUE(decoder.Next(&p).ok());
    const Status s = decoder.Next(&p);
    ASSERT_FALSE(s.ok()) << reason;
    EXPECT_EQ(
        s.message().rfind("stream offset " + std::to_string(offset) + ": ", 0),
        0u)
        << s.message();
    EXPECT_NE(s.message().find(reason), std::string::npos) << s.message();
  };
  {
    StreamDecoder decoder(good.data(), good.size());
    Packet p;
    ASSERT_TRUE(decoder.Next(&p).ok());
    ASSERT_TRUE(decoder.Next(&p).ok());
    std::vector<uint32_t> decoded;
    ASSERT_TRUE(DecodeTemporalDrawList(p, &decoded).ok());
    EXPECT_EQ(decoded, std::vector<uint32_t>(slots, slots + 3));
  }
  for (size_t cut = 17; cut < good.size(); ++cut) {
    std::vector<uint8_t> b(good.begin(), good.begin() + long(cut));
    StreamDecoder decoder(b.data(), b.size());
    Packet p;
    ASSERT_TRUE(decoder.Next(&p).ok());
    EXPECT_FALSE(decoder.Next(&p).ok()) << "truncated at " << cut;
  }
  {
    std::vector<uint8_t> b = good;
    b[16 + 2] = 1;  // aux
    expect(b, 16, "kTemporalDrawList aux is 1, must be 0");
  }
  {
    std::vector<uint8_t> b = good;
    b[24] = 0;  // count 0
    expect(b, 24, "kTemporalDrawList of 0 slots");
  }
  {
    std::vector<uint8_t> b = good;
    b[24] = 4;  // count 4
    expect(
        b, 16,
        "kTemporalDrawList of 4 slots needs payload_bytes 20, header says 16");
  }
  {
    std::vector<uint8_t> b = good;
    b[32] = 0;  // entry 1: slot 0
    expect(b, 32, "kTemporalDrawList entry 1: slot 0");
  }
  {
    // A slot the chip does not hold: the chip names the entry's field.
    StreamEncoder f;
    f.Begin();
    double m[16];
    TurnedView(0, m);
    f.SetTransform(m);
    f.SetViewport(0, 0, 64, 64, 0, 1);
    const int32_t q[1] = {1};
    f.TemporalUpload(8, 4, 1, q, q, q);
    const size_t list = f.bytes().size();
    f.TemporalDrawList(slots, 3);
    Chip chip{ChipConfig()};
    const Status s = chip.Execute(f.bytes().data(), f.bytes().size());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(
        s.message(),
        "stream offset " + std::to_string(list + 8 + 8) +
            ": kTemporalDrawList entry 1: slot 9, which the chip does not "
            "hold");
  }
}

}  // namespace
}  // namespace vpsim
