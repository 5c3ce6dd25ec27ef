// Tests of temporal coherence on the chip (§5.2, kTemporalUpload and
// kTemporalDraw): over many frames of a slowly changing matrix, vertices
// kept in local memory and retransformed by dM are bit for bit a fresh
// kVertexBlock of the same raws; the local-memory size is what the format
// says is kept; a draw of a slot the chip does not hold, of another size, or
// after a row exponent changed is an error naming the offset; the decoder
// rejects malformed packets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "chip_model/chip.h"
#include "chip_model/chip_config.h"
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

class TemporalWidth : public ::testing::TestWithParam<int> {};

TEST_P(TemporalWidth, KeptVerticesEqualAFreshTransformEveryFrame) {
  const int n = GetParam();
  std::mt19937_64 rng(600 + uint64_t(n));
  constexpr uint32_t kCount = 100;
  std::vector<int32_t> q[3];
  for (auto& a : q) {
    for (uint32_t i = 0; i < kCount; ++i) {
      a.push_back(int32_t(
          MinRaw(n) + int64_t(rng() % uint64_t(MaxRaw(n) - MinRaw(n) + 1))));
    }
  }
  Chip temporal{ChipConfig()}, plain{ChipConfig()};
  StreamEncoder a, b;
  int exponents[4] = {};
  int uploads = 0, draws = 0;
  for (int frame = 0; frame < 400; ++frame) {
    double m[16];
    TurnedView(0.002 * frame, m);
    const FixedTransform t = QuantizeTransform(m, n);
    BeginFrame(a, m);
    BeginFrame(b, m);
    // As the driver: upload when the row exponents change, else draw.
    if (frame == 0 || !std::equal(exponents, exponents + 4, t.exponent)) {
      a.TemporalUpload(n, 7, kCount, q[0].data(), q[1].data(), q[2].data());
      std::copy(t.exponent, t.exponent + 4, exponents);
      ++uploads;
    } else {
      a.TemporalDraw(n, 7, kCount);
      ++draws;
    }
    b.VertexBlockFixed(n, kCount, q[0].data(), q[1].data(), q[2].data());
    for (StreamEncoder* e : {&a, &b}) {
      e->Draw(kCount, 0);
      e->EndFrame();
    }
    const Status s = temporal.Execute(a.bytes().data(), a.bytes().size());
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_TRUE(plain.Execute(b.bytes().data(), b.bytes().size()).ok());
    ExpectSameOutput(temporal, plain, frame);
    const std::vector<StatValue>& st = temporal.last_frame_stats();
    EXPECT_EQ(uint64_t(Stat(st, "bus", "total_bytes")), a.bytes().size());
    // Raws, row sums, matrix (chip_stats.h).
    const uint64_t bits = uint64_t(n);
    EXPECT_EQ(uint64_t(Stat(st, "local_memory", "temporal_bytes")),
              (3 * bits * kCount + 7) / 8 +
                  (4 * (2 * bits + 1) * kCount + 7) / 8 +
                  (12 * bits + 64 + 7) / 8);
  }
  EXPECT_GT(draws, 10 * uploads) << "the exponents should rarely change";
}

INSTANTIATE_TEST_SUITE_P(Bits, TemporalWidth,
                         ::testing::Values(2, 5, 10, 16, 24, 31, 32),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return "bits" + std::to_string(param_info.param);
                         });

TEST(ChipTemporal, BadDrawsAreErrorsNamingTheOffset) {
  double m[16];
  TurnedView(0, m);
  const int32_t q[2] = {1, -1};
  Chip chip{ChipConfig()};
  StreamEncoder e;
  auto run = [&](auto add) {
    BeginFrame(e, m);
    const size_t at = e.bytes().size();
    add();
    e.EndFrame();
    const Status s = chip.Execute(e.bytes().data(), e.bytes().size());
    return std::make_pair(s, at);
  };
  auto [unknown, at1] = run([&] { e.TemporalDraw(12, 3, 2); });
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.message().rfind(
                "stream offset " + std::to_string(at1) +
                    ": kTemporalDraw of slot 3, which the chip does not hold",
                0),
            0u)
      << unknown.message();
  auto [ok, at2] = run([&] {
    e.TemporalUpload(12, 3, 2, q, q, q);
    e.Draw(2, 0);
  });
  ASSERT_TRUE(ok.ok()) << ok.message();
  auto [wrong_count, at3] = run([&] { e.TemporalDraw(12, 3, 5); });
  ASSERT_FALSE(wrong_count.ok());
  EXPECT_NE(
      wrong_count.message().find("5 vertices at 12 bits, but it holds 2 at 12"),
      std::string::npos)
      << wrong_count.message();
  // A quarter turn changes the x row's exponent: dM would be meaningless.
  TurnedView(std::numbers::pi / 4, m);
  auto [rescaled, at4] = run([&] { e.TemporalDraw(12, 3, 2); });
  ASSERT_FALSE(rescaled.ok());
  EXPECT_NE(
      rescaled.message().find("exponent changed since its sums were made"),
      std::string::npos)
      << rescaled.message();
  EXPECT_EQ(rescaled.message().rfind("stream offset " + std::to_string(at4), 0),
            0u);
}

TEST(StreamDecoderTemporal, MalformedPacketsNameTheOffset) {
  StreamEncoder e;
  e.Begin();
  const int32_t q[2] = {1, -1};
  e.TemporalUpload(8, 1, 2, q, q, q);  // at 16: 8 payload + 48 bits
  std::vector<uint8_t> good = e.bytes();
  auto expect = [](std::vector<uint8_t> b, size_t offset,
                   const std::string& reason) {
    StreamDecoder decoder(b.data(), b.size());
    Packet p{};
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
    std::vector<uint8_t> b = good;
    b[16 + 2] = 40;  // bits
    expect(b, 16, "kTemporalUpload bits 40 outside 2..32");
  }
  {
    std::vector<uint8_t> b = good;
    b[16 + 8] = 0;  // slot 0
    expect(b, 16 + 8, "kTemporalUpload slot 0");
  }
  {
    std::vector<uint8_t> b = good;
    b[16 + 12] = 3;  // count 3: 72 bits need three words
    expect(b, 16, "kTemporalUpload of 3 vertices needs payload_bytes 20");
  }
  {
    std::vector<uint8_t> b = good;
    b[16 + 8 + 8 + 7] |= 0x80;  // bit 63 of 48 field bits: padding
    expect(b, 16 + 8 + 12, "padding bits are not zero");
  }
  {
    StreamEncoder d;
    d.Begin();
    d.TemporalDraw(8, 2, 5);
    std::vector<uint8_t> b = d.bytes();
    b[16 + 4] = 12;  // payload_bytes 12
    b.resize(b.size() + 4);
    expect(b, 16, "kTemporalDraw of 5 vertices needs payload_bytes 8");
  }
}

}  // namespace
}  // namespace vpsim
