// Tests of driver/bit_packer.h and driver/stream_encoder.h against the format
// of chip_model/stream_format.h: literal bytes, the golden small stream, and
// round trips through the chip's decoder for every bit width.
//
// Golden file: tests/golden/stream_v1_small.bin. To regenerate it after a
// deliberate format change (bump stream::kVersion first), run
//   VPSIM_REGENERATE_GOLDEN=1 build/tests/driver_tests
//       --gtest_filter='StreamEncoderGolden.*'
// and review the diff; the literal-byte tests below must still be updated by
// hand, so the golden file cannot drift with the code unnoticed.
#include "driver/stream_encoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "chip_model/stream_decoder.h"
#include "chip_model/stream_format.h"
#include "core/fixed_point.h"
#include "driver/bit_packer.h"

namespace vpsim {
namespace {

// ------------------------------------------------------------- BitPacker --

TEST(BitPacker, FieldsAreLsbFirstInLittleEndianWords) {
  std::vector<uint8_t> out;
  BitPacker packer(&out);
  packer.PutUnsigned(0x5, 3);   // bits 0..2  = 101
  packer.PutUnsigned(0x0, 1);   // bit  3     = 0
  packer.PutUnsigned(0xAB, 8);  // bits 4..11
  packer.PutSigned(-1, 4);      // bits 12..15 = 1111
  EXPECT_EQ(out.size(), 0u);    // no word complete yet
  packer.Flush();
  // 0xFAB5 = 1111 1010 1011 0101.
  EXPECT_EQ(out, (std::vector<uint8_t>{0xB5, 0xFA, 0x00, 0x00}));
  EXPECT_EQ(packer.padding_bits(), 16u);
  EXPECT_EQ(packer.field_bits(), 16u);
}

TEST(BitPacker, FieldStraddlesWords) {
  std::vector<uint8_t> out = {0xEE, 0xEE, 0xEE, 0xEE};  // kept as is
  BitPacker packer(&out);
  packer.PutUnsigned(0x7FFFFFFF, 31);
  packer.PutUnsigned(0x3, 2);  // bit 31 of word 0, bit 0 of word 1
  packer.Flush();
  EXPECT_EQ(out, (std::vector<uint8_t>{0xEE, 0xEE, 0xEE, 0xEE, 0xFF, 0xFF, 0xFF,
                                       0xFF, 0x01, 0x00, 0x00, 0x00}));
  EXPECT_EQ(packer.padding_bits(), 31u);
}

TEST(BitPacker, ThirtyTwoBitFieldsAndExtremes) {
  std::vector<uint8_t> out;
  BitPacker packer(&out);
  packer.PutSigned(std::numeric_limits<int32_t>::min(), 32);
  packer.PutUnsigned(0xFFFFFFFFu, 32);
  packer.PutSigned(int32_t(MinRaw(2)), 2);  // -2 = 10b
  packer.PutSigned(int32_t(MaxRaw(2)), 2);  // +1 = 01b
  packer.Flush();
  EXPECT_EQ(out, (std::vector<uint8_t>{0x00, 0x00, 0x00, 0x80, 0xFF, 0xFF, 0xFF,
                                       0xFF, 0x06, 0x00, 0x00, 0x00}));
}

TEST(BitPacker, FlushOnBoundaryAddsNothing) {
  std::vector<uint8_t> out;
  BitPacker packer(&out);
  packer.Flush();
  EXPECT_TRUE(out.empty());
  packer.PutUnsigned(1, 16);
  packer.PutUnsigned(2, 16);
  packer.Flush();
  packer.Flush();
  EXPECT_EQ(out.size(), 4u);
  EXPECT_EQ(packer.padding_bits(), 0u);
}

// The bulk calls write exactly what the same fields put one at a time do,
// also when they start and end in the middle of a word.
TEST(BitPacker, BulkCallsMatchSingleFields) {
  std::mt19937_64 rng(17);
  for (int bits = 1; bits <= 32; ++bits) {
    for (size_t count :
         {size_t{0}, size_t{1}, size_t{2}, size_t{11}, size_t{64}}) {
      for (int lead_bits : {0, 5, 31}) {
        std::uniform_int_distribution<int64_t> raw(MinRaw(bits), MaxRaw(bits));
        std::vector<int32_t> a(count), b(count), c(count);
        std::vector<uint32_t> u(count);
        for (size_t i = 0; i < count; ++i) {
          a[i] = int32_t(raw(rng));
          b[i] = int32_t(raw(rng));
          c[i] = int32_t(raw(rng));
          u[i] = 100 + uint32_t(raw(rng) - MinRaw(bits));
        }
        std::vector<uint8_t> single = {0xAA, 0xBB, 0xCC, 0xDD};
        std::vector<uint8_t> bulk = single;
        {
          BitPacker packer(&single);
          if (lead_bits > 0) packer.PutUnsigned(1, lead_bits);
          for (size_t i = 0; i < count; ++i) {
            packer.PutSigned(a[i], bits);
            packer.PutSigned(b[i], bits);
            packer.PutSigned(c[i], bits);
          }
          for (size_t i = 0; i < count; ++i)
            packer.PutUnsigned(u[i] - 100, bits);
          packer.PutUnsigned(3, 2);
          packer.Flush();
        }
        {
          BitPacker packer(&bulk);
          if (lead_bits > 0) packer.PutUnsigned(1, lead_bits);
          packer.PutSignedInterleaved3(bits, count, a.data(), b.data(),
                                       c.data());
          packer.PutUnsignedDeltas(bits, count, u.data(), 100);
          packer.PutUnsigned(3, 2);
          packer.Flush();
          EXPECT_EQ(packer.field_bits(),
                    uint64_t(lead_bits) + 4 * count * uint64_t(bits) + 2);
        }
        ASSERT_EQ(bulk, single)
            << bits << " bits, count " << count << ", lead " << lead_bits;
      }
    }
  }
}

TEST(BitPackerDeathTest, ValueThatDoesNotFitIsABug) {
  std::vector<uint8_t> out;
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutSigned(512, 10);
      },
      "does not fit");
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutSigned(-513, 10);
      },
      "does not fit");
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutUnsigned(4, 2);
      },
      "does not fit");
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutUnsigned(0, 33);
      },
      "bits");
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutUnsigned(1, 3);
      },  // destroyed without Flush()
      "not flushed");
  const int32_t ok[3] = {0, 0, 0};
  const int32_t low[3] = {0, 0, -9};
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutSignedInterleaved3(4, 3, ok, low, ok);
      },
      "array 1 element 2 = -9 does not fit 4 bits");
  const uint32_t values[2] = {7, 8};
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutUnsignedDeltas(3, 2, values, 0);  // 8 needs 4 bits
      },
      "does not fit");
  EXPECT_DEATH(
      {
        BitPacker packer(&out);
        packer.PutUnsignedDeltas(8, 2, values, 8);  // 7 is below base
      },
      "does not fit");
}

// ---------------------------------------------------- the small stream --

// The golden stream's contents. tests/chip_model/stream_decoder_test.cpp
// decodes the same file and checks the same values (kept in both on purpose:
// the chip model's tests do not link the driver).
constexpr double kTransform[16] = {2, 0, 0,  0,  0,   3,     0,   0,
                                   0, 0, -1, -1, 0.5, -0.25, 1.5, 2};
constexpr int32_t kFixedX[3] = {1, -512, 3};  // MinRaw(10) = -512
constexpr int32_t kFixedY[3] = {-1, 0, -2};
constexpr int32_t kFixedZ[3] = {511, 2, 256};  // MaxRaw(10) = 511
constexpr float kFloatX[3] = {0.5f, -1.0f, 0.25f};
constexpr float kFloatY[3] = {0.0f, 1.0f, -0.75f};
constexpr float kFloatZ[3] = {-0.5f, 0.125f, 1.0f};
constexpr uint32_t kIndexBase = 2;
constexpr uint32_t kIndices[3] = {2, 5, 3};  // fields 0, 3, 1

void EncodeSmallStream(StreamEncoder* encoder) {
  encoder->Begin();
  encoder->SetTransform(kTransform);
  encoder->SetViewport(0, 0, 640, 480, 0, 1);
  encoder->VertexBlockFixed(10, 3, kFixedX, kFixedY, kFixedZ);
  encoder->VertexBlockFloat(3, kFloatX, kFloatY, kFloatZ);
  encoder->IndexBlock(2, kIndexBase, 3, kIndices);
  encoder->Draw(6, 3);
  encoder->EndFrame();
}

// Packet offsets in the small stream (header sizes from stream_format.h).
constexpr size_t kFixedBlockOffset = 16 + 136 + 56;                    // 208
constexpr size_t kFloatBlockOffset = kFixedBlockOffset + 24;           // 232
constexpr size_t kIndexBlockOffset = kFloatBlockOffset + 48;           // 280
constexpr size_t kSmallStreamBytes = kIndexBlockOffset + 20 + 16 + 8;  // 324

std::string GoldenPath() {
  return std::string(VPSIM_SOURCE_DIR) + "/tests/golden/stream_v1_small.bin";
}

std::vector<uint8_t> Slice(const std::vector<uint8_t>& v, size_t begin,
                           size_t n) {
  return std::vector<uint8_t>(v.begin() + long(begin),
                              v.begin() + long(begin + n));
}

TEST(StreamEncoderGolden, MatchesCheckedInFile) {
  StreamEncoder encoder;
  EncodeSmallStream(&encoder);
  const std::vector<uint8_t>& bytes = encoder.bytes();
  ASSERT_EQ(bytes.size(), kSmallStreamBytes);

  const char* regenerate = std::getenv("VPSIM_REGENERATE_GOLDEN");
  if (regenerate != nullptr && std::string(regenerate) == "1") {
    std::ofstream out(GoldenPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << "cannot write " << GoldenPath();
    GTEST_SKIP() << "regenerated " << GoldenPath() << "; review the diff";
  }
  std::ifstream in(GoldenPath(), std::ios::binary);
  ASSERT_TRUE(in.good()) << "missing " << GoldenPath();
  const std::vector<uint8_t> golden((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
  ASSERT_EQ(golden.size(), bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) {
    ASSERT_EQ(int(bytes[i]), int(golden[i]))
        << "first difference at byte " << i;
  }
}

// Literal bytes worked out by hand from stream_format.h, so the golden file
// is checked against the format and not only against the encoder.
TEST(StreamEncoderGolden, HandCheckedFields) {
  StreamEncoder encoder;
  EncodeSmallStream(&encoder);
  const std::vector<uint8_t>& b = encoder.bytes();
  ASSERT_EQ(b.size(), kSmallStreamBytes);

  // kStreamBegin: opcode 1, aux 0, payload 8; 'V' 'P' 'S' '1'; version 1; 0.
  EXPECT_EQ(Slice(b, 0, 16), (std::vector<uint8_t>{
                                 0x01, 0x00, 0x00, 0x00, 0x08, 0x00, 0x00, 0x00,
                                 'V', 'P', 'S', '1', 0x01, 0x00, 0x00, 0x00}));
  // kSetTransform header, then entry 0 = 2.0 = 0x4000000000000000.
  EXPECT_EQ(Slice(b, 16, 16),
            (std::vector<uint8_t>{0x02, 0x00, 0x00, 0x00, 0x80, 0x00, 0x00,
                                  0x00, 0, 0, 0, 0, 0, 0, 0x00, 0x40}));
  // Entry 13 (column 3, row 1) = -0.25 = 0xBFD0000000000000.
  EXPECT_EQ(Slice(b, 16 + 8 + 13 * 8, 8),
            (std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0xD0, 0xBF}));
  // kSetViewport: header, then width 640.0 = 0x4084000000000000 at value 2.
  EXPECT_EQ(Slice(b, 152, 8),
            (std::vector<uint8_t>{0x03, 0, 0, 0, 48, 0, 0, 0}));
  EXPECT_EQ(Slice(b, 152 + 8 + 16, 8),
            (std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0x84, 0x40}));

  // The 10-bit block: opcode 4, aux 10, payload 4 + 12; count 3; then the
  // fields x0 y0 z0 x1 y1 z1 x2 y2 z2 = 1, -1, 511, -512, 0, 2, 3, -2, 256 as
  // 10-bit two's complement, LSB-first: 90 bits in 3 words, 6 padding bits.
  //   word 0 = 1 | 0x3FF << 10 | 0x1FF << 20 | (0x200 & 3) << 30 = 0x1FFFFC01
  //   word 1 = 0x200 >> 2 | 0 << 8 | 2 << 18 | (3 & 0xF) << 28    = 0x30080080
  //   word 2 = 3 >> 4 | 0x3FE << 6 | 0x100 << 16                   = 0x0100FF80
  EXPECT_EQ(
      Slice(b, kFixedBlockOffset, 24),
      (std::vector<uint8_t>{0x04, 0x00, 0x0A, 0x00, 0x10, 0x00, 0x00, 0x00,
                            0x03, 0x00, 0x00, 0x00, 0x01, 0xFC, 0xFF, 0x1F,
                            0x80, 0x00, 0x08, 0x30, 0x80, 0xFF, 0x00, 0x01}));
  // The float block: aux 0, payload 4 + 36; x0 = 0.5f = 0x3F000000.
  EXPECT_EQ(
      Slice(b, kFloatBlockOffset, 16),
      (std::vector<uint8_t>{0x04, 0x00, 0x00, 0x00, 0x28, 0x00, 0x00, 0x00,
                            0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x3F}));
  // The index block: aux 2, payload 12, count 3, base 2, fields 0, 3, 1 =
  // 00 | 11 << 2 | 01 << 4 = 0x1C.
  EXPECT_EQ(Slice(b, kIndexBlockOffset, 20),
            (std::vector<uint8_t>{0x05, 0x00, 0x02, 0x00, 0x0C, 0x00, 0x00,
                                  0x00, 0x03, 0x00, 0x00, 0x00, 0x02, 0x00,
                                  0x00, 0x00, 0x1C, 0x00, 0x00, 0x00}));
  // kDraw: aux 1 (triangles), 6 vertices, 3 indices; kEndFrame: no payload.
  EXPECT_EQ(
      Slice(b, kIndexBlockOffset + 20, 24),
      (std::vector<uint8_t>{0x06, 0x00, 0x01, 0x00, 0x08, 0x00, 0x00, 0x00,
                            0x06, 0x00, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00,
                            0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(StreamEncoderCounts, SmallStreamByCategory) {
  StreamEncoder encoder;
  EncodeSmallStream(&encoder);
  const StreamByteCounts& c = encoder.counts();
  EXPECT_EQ(c.headers, 8u * 8u);
  EXPECT_EQ(c.commands, 8u + 128u + 48u + 8u);
  // Fixed block: count 4 + ceil(90 / 8) = 12 bytes of fields (the 12th byte
  // holds the last 2 field bits and 6 padding bits); float block 4 + 36.
  EXPECT_EQ(c.positions, (4u + 12u) + (4u + 36u));
  EXPECT_EQ(c.indices, 8u + 1u);  // count, base, one byte of 6 field bits
  EXPECT_EQ(c.padding, 0u + 3u);  // three whole zero bytes in the index block
  EXPECT_EQ(c.total(), encoder.bytes().size());
}

TEST(StreamEncoderCounts, ClearEmptiesBufferAndCounts) {
  StreamEncoder encoder;
  EncodeSmallStream(&encoder);
  encoder.Clear();
  EXPECT_TRUE(encoder.bytes().empty());
  EXPECT_EQ(encoder.counts().total(), 0u);
  EncodeSmallStream(&encoder);
  EXPECT_EQ(encoder.bytes().size(), kSmallStreamBytes);
  EXPECT_EQ(encoder.counts().total(), kSmallStreamBytes);
}

TEST(StreamEncoderCounts, BlockBytesWithoutEncoding) {
  EXPECT_EQ(VertexBlockBytes(10, 3), 24u);
  EXPECT_EQ(VertexBlockBytes(stream::kFloat32Vertices, 3), 48u);
  EXPECT_EQ(VertexBlockBytes(2, 0), 12u);
  EXPECT_EQ(VertexBlockBytes(32, 1), 12u + 12u);
  EXPECT_EQ(IndexBlockBytes(2, 3), 20u);
  EXPECT_EQ(IndexBlockBytes(1, 0), 16u);
  EXPECT_EQ(IndexBlockBytes(1, 33), 16u + 8u);
  // The largest count the u32 field allows does not overflow the arithmetic.
  EXPECT_EQ(VertexBlockBytes(32, 0xFFFFFFFFu), 12u + 12u * 0xFFFFFFFFull);
}

// ----------------------------------------------------------- round trips --

// Decodes the single packet after kStreamBegin in `bytes`.
Packet OnlyPacket(StreamDecoder* decoder) {
  Packet packet{};
  Status s = decoder->Next(&packet);
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(packet.opcode, stream::Opcode::kStreamBegin);
  s = decoder->Next(&packet);
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(decoder->AtEnd());
  return packet;
}

std::string BitsName(const ::testing::TestParamInfo<int>& param_info) {
  return "Bits" + std::to_string(param_info.param);
}

// Counts that hit every alignment of a block's end within a word.
const size_t kCounts[] = {0, 1, 2, 3, 5, 7, 31, 32, 33, 100, 1000};

class FixedRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(FixedRoundTrip, EveryRawComesBack) {
  const int bits = GetParam();
  std::mt19937_64 rng(uint64_t(bits) * 7919);
  std::uniform_int_distribution<int64_t> raw(MinRaw(bits), MaxRaw(bits));
  for (size_t count : kCounts) {
    std::vector<int32_t> x(count), y(count), z(count);
    for (size_t i = 0; i < count; ++i) {
      x[i] = int32_t(raw(rng));
      y[i] = int32_t(raw(rng));
      z[i] = int32_t(raw(rng));
    }
    // The extremes of the range, in every coordinate.
    if (count >= 2) {
      x[0] = y[1] = z[0] = int32_t(MinRaw(bits));
      x[1] = y[0] = z[1] = int32_t(MaxRaw(bits));
    }
    if (count >= 3) x[2] = y[2] = z[2] = 0;
    if (count >= 4) x[3] = y[3] = z[3] = -1;

    StreamEncoder encoder;
    encoder.Begin();
    encoder.VertexBlockFixed(bits, count, x.data(), y.data(), z.data());
    const std::vector<uint8_t>& bytes = encoder.bytes();
    ASSERT_EQ(bytes.size(), 16 + VertexBlockBytes(bits, count));
    ASSERT_EQ(encoder.counts().total(), bytes.size());

    StreamDecoder decoder(bytes.data(), bytes.size());
    const Packet packet = OnlyPacket(&decoder);
    VertexBlockView view{};
    ASSERT_TRUE(DecodeVertexBlockHeader(packet, &view).ok());
    EXPECT_EQ(view.bits, bits);
    ASSERT_EQ(view.count, count);
    std::vector<int32_t> dx(count, 12345), dy(count, 12345), dz(count, 12345);
    const Status s =
        UnpackFixedVertices(packet, dx.data(), dy.data(), dz.data());
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(dx, x) << "count " << count;
    EXPECT_EQ(dy, y) << "count " << count;
    EXPECT_EQ(dz, z) << "count " << count;
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, FixedRoundTrip, ::testing::Range(2, 33),
                         BitsName);

TEST(FloatRoundTrip, BitPatternsComeBack) {
  const float inf = std::numeric_limits<float>::infinity();
  const float denormal = std::numeric_limits<float>::denorm_min();
  std::vector<float> x = {0.0f, -0.0f, 1.0f, -1.0f, denormal, inf};
  std::vector<float> y = {0.1f, -0.3f, 1e30f, -1e-30f, -denormal, -inf};
  std::vector<float> z = {std::nanf(""), 3.5f, 0.7f, 2.0f, 1e-40f, 6.0f};
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    x.push_back(uniform(rng));
    y.push_back(uniform(rng));
    z.push_back(uniform(rng));
  }
  StreamEncoder encoder;
  encoder.Begin();
  encoder.VertexBlockFloat(x.size(), x.data(), y.data(), z.data());
  StreamDecoder decoder(encoder.bytes().data(), encoder.bytes().size());
  const Packet packet = OnlyPacket(&decoder);
  std::vector<float> dx(x.size()), dy(x.size()), dz(x.size());
  ASSERT_TRUE(
      UnpackFloatVertices(packet, dx.data(), dy.data(), dz.data()).ok());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint32_t>(dx[i]), std::bit_cast<uint32_t>(x[i]));
    EXPECT_EQ(std::bit_cast<uint32_t>(dy[i]), std::bit_cast<uint32_t>(y[i]));
    EXPECT_EQ(std::bit_cast<uint32_t>(dz[i]), std::bit_cast<uint32_t>(z[i]));
  }
  EXPECT_EQ(encoder.counts().positions, 4u + 12u * x.size());
  EXPECT_EQ(encoder.counts().padding, 0u);
  EXPECT_EQ(encoder.counts().total(), encoder.bytes().size());
}

class IndexRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(IndexRoundTrip, EveryIndexComesBack) {
  const int bits = GetParam();
  const uint64_t max_field = (uint64_t{1} << bits) - 1;
  std::mt19937_64 rng(uint64_t(bits) * 104729);
  // Bases: 0, arbitrary, and the largest that keeps base + field in a u32.
  const uint32_t headroom = uint32_t(0xFFFFFFFFull - max_field);
  const uint32_t bases[] = {0, std::min(1000u, headroom), headroom};
  for (uint32_t base : bases) {
    for (size_t count : kCounts) {
      std::uniform_int_distribution<uint64_t> field(0, max_field);
      std::vector<uint32_t> indices(count);
      for (size_t i = 0; i < count; ++i) {
        indices[i] = base + uint32_t(field(rng));
      }
      if (count >= 2) {
        indices[0] = base;
        indices[1] = uint32_t(base + max_field);
      }
      StreamEncoder encoder;
      encoder.Begin();
      encoder.IndexBlock(bits, base, count, indices.data());
      ASSERT_EQ(encoder.bytes().size(), 16 + IndexBlockBytes(bits, count));
      ASSERT_EQ(encoder.counts().total(), encoder.bytes().size());
      StreamDecoder decoder(encoder.bytes().data(), encoder.bytes().size());
      const Packet packet = OnlyPacket(&decoder);
      std::vector<uint32_t> decoded = {7, 7, 7};  // replaced, not appended
      const Status s = DecodeIndexBlock(packet, &decoded);
      ASSERT_TRUE(s.ok()) << s.message();
      EXPECT_EQ(decoded, indices) << "base " << base << " count " << count;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, IndexRoundTrip, ::testing::Range(1, 33),
                         BitsName);

TEST(EmptyBlocks, RoundTripAndSizes) {
  StreamEncoder encoder;
  encoder.Begin();
  encoder.VertexBlockFixed(7, 0, nullptr, nullptr, nullptr);
  encoder.VertexBlockFloat(0, nullptr, nullptr, nullptr);
  encoder.IndexBlock(5, 9, 0, nullptr);
  encoder.Draw(0, 0);
  encoder.EndFrame();
  const std::vector<uint8_t>& bytes = encoder.bytes();
  EXPECT_EQ(bytes.size(), 16u + 12u + 12u + 16u + 16u + 8u);
  EXPECT_EQ(encoder.counts().padding, 0u);
  EXPECT_EQ(encoder.counts().total(), bytes.size());

  StreamDecoder decoder(bytes.data(), bytes.size());
  Packet packet{};
  ASSERT_TRUE(decoder.Next(&packet).ok());
  ASSERT_TRUE(decoder.Next(&packet).ok());
  VertexBlockView view{};
  ASSERT_TRUE(DecodeVertexBlockHeader(packet, &view).ok());
  EXPECT_EQ(view.bits, 7);
  EXPECT_EQ(view.count, 0u);
  EXPECT_TRUE(UnpackFixedVertices(packet, nullptr, nullptr, nullptr).ok());
  ASSERT_TRUE(decoder.Next(&packet).ok());
  EXPECT_TRUE(UnpackFloatVertices(packet, nullptr, nullptr, nullptr).ok());
  ASSERT_TRUE(decoder.Next(&packet).ok());
  std::vector<uint32_t> indices = {1};
  EXPECT_TRUE(DecodeIndexBlock(packet, &indices).ok());
  EXPECT_TRUE(indices.empty());
  ASSERT_TRUE(decoder.Next(&packet).ok());
  uint32_t vertex_count = 1, index_count = 1;
  EXPECT_TRUE(DecodeDraw(packet, &vertex_count, &index_count).ok());
  EXPECT_EQ(vertex_count, 0u);
  EXPECT_EQ(index_count, 0u);
  ASSERT_TRUE(decoder.Next(&packet).ok());
  EXPECT_EQ(packet.opcode, stream::Opcode::kEndFrame);
  EXPECT_TRUE(decoder.AtEnd());
}

// A mixed frame of many blocks: the categories still add up, and the
// geometric growth of the buffer does not change the bytes.
TEST(StreamEncoderCounts, ManyBlocksAddUp) {
  std::mt19937 rng(5);
  StreamEncoder encoder;
  encoder.Begin();
  uint64_t expected = 16;
  for (int block = 0; block < 200; ++block) {
    const int bits = 2 + block % 31;
    const size_t count = size_t(rng() % 70);
    std::vector<int32_t> v(count, int32_t(MaxRaw(bits)));
    encoder.VertexBlockFixed(bits, count, v.data(), v.data(), v.data());
    std::vector<uint32_t> idx(count, 3);
    encoder.IndexBlock(1 + block % 32, 2, count, idx.data());
    encoder.Draw(uint32_t(count), uint32_t(count));
    expected += VertexBlockBytes(bits, count) +
                IndexBlockBytes(1 + block % 32, count) + 16;
  }
  encoder.EndFrame();
  expected += 8;
  EXPECT_EQ(encoder.bytes().size(), expected);
  EXPECT_EQ(encoder.counts().total(), expected);
  StreamDecoder decoder(encoder.bytes().data(), encoder.bytes().size());
  Packet packet{};
  int packets = 0;
  while (!decoder.AtEnd()) {
    const Status s = decoder.Next(&packet);
    ASSERT_TRUE(s.ok()) << s.message();
    ++packets;
  }
  EXPECT_EQ(packets, 1 + 3 * 200 + 1);
}

// ---------------------------------------------------- programmer errors --

TEST(StreamEncoderDeathTest, InputsOutOfRangeAreBugs) {
  const int32_t ok[2] = {0, 0};
  const int32_t big[2] = {0, 512};
  StreamEncoder encoder;
  EXPECT_DEATH(encoder.VertexBlockFixed(10, 2, ok, ok, big),
               "array 2 element 1 = 512 does not fit 10 bits");
  EXPECT_DEATH(encoder.VertexBlockFixed(1, 1, ok, ok, ok), "bits");
  EXPECT_DEATH(encoder.VertexBlockFixed(33, 1, ok, ok, ok), "bits");
  const uint32_t below_base[1] = {4};
  EXPECT_DEATH(encoder.IndexBlock(8, 5, 1, below_base), "value - base");
  const uint32_t too_far[1] = {5 + 256};
  EXPECT_DEATH(encoder.IndexBlock(8, 5, 1, too_far), "value - base");
  EXPECT_DEATH(encoder.IndexBlock(0, 0, 1, below_base), "bits");
  const double nan_matrix[16] = {std::nan("")};
  EXPECT_DEATH(encoder.SetTransform(nan_matrix), "non-finite");
}

}  // namespace
}  // namespace vpsim
