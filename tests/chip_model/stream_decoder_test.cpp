// Tests of chip_model/bit_unpacker.h and chip_model/stream_decoder.h against
// the format of chip_model/stream_format.h: the golden small stream, every
// truncation of it, malformed headers and payloads, and round trips through a
// deliberately naive bit-at-a-time reference packer written here (the chip
// model's tests do not link the driver's encoder).
//
// Inputs are copied into buffers of exactly their length, so that under
// -DVPSIM_SANITIZE=ON a read one byte past the end is reported.
#include "chip_model/stream_decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "chip_model/bit_unpacker.h"
#include "chip_model/stream_format.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

using stream::Opcode;

// ------------------------------------------------------------- helpers --

// Bytes in a heap block of exactly their size (vector capacity may be more,
// which would hide an overread from AddressSanitizer).
class ExactBuffer {
 public:
  explicit ExactBuffer(const std::vector<uint8_t>& bytes, size_t n)
      : size_(n), data_(new uint8_t[n == 0 ? 1 : n]) {
    std::memcpy(data_.get(), bytes.data(), n);
  }
  explicit ExactBuffer(const std::vector<uint8_t>& bytes)
      : ExactBuffer(bytes, bytes.size()) {}
  const uint8_t* data() const { return size_ == 0 ? nullptr : data_.get(); }
  size_t size() const { return size_; }

 private:
  size_t size_;
  std::unique_ptr<uint8_t[]> data_;
};

// Little-endian byte writer and a bit-at-a-time reference packer: the format
// spelled out as plainly as possible, independent of driver/bit_packer.h.
struct Bytes {
  std::vector<uint8_t> b;
  void U16(uint16_t v) {
    b.push_back(uint8_t(v));
    b.push_back(uint8_t(v >> 8));
  }
  void U32(uint32_t v) {
    U16(uint16_t(v));
    U16(uint16_t(v >> 16));
  }
  void F64(double v) {
    const uint64_t u = std::bit_cast<uint64_t>(v);
    U32(uint32_t(u));
    U32(uint32_t(u >> 32));
  }
  void Header(Opcode opcode, uint16_t aux, uint32_t payload_bytes) {
    U16(static_cast<uint16_t>(opcode));
    U16(aux);
    U32(payload_bytes);
  }
  void Begin() {
    Header(Opcode::kStreamBegin, 0, 8);
    U32(stream::kMagic);
    U16(stream::kVersion);
    U16(0);
  }
  // fields[i] is a value of widths[i] bits; bit k of the string goes to bit
  // k % 8 of byte k / 8 (LSB-first words stored little-endian are exactly
  // this), then zero bytes to a 4-byte boundary.
  void Bits(const std::vector<uint32_t>& fields,
            const std::vector<int>& widths) {
    std::vector<uint8_t> bits_out;
    uint64_t k = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      for (int j = 0; j < widths[i]; ++j, ++k) {
        if (k % 8 == 0) bits_out.push_back(0);
        if ((fields[i] >> j) & 1u) bits_out.back() |= uint8_t(1u << (k % 8));
      }
    }
    while (bits_out.size() % 4 != 0) bits_out.push_back(0);
    b.insert(b.end(), bits_out.begin(), bits_out.end());
  }
};

// The golden stream's contents; tests/driver/stream_encoder_test.cpp encodes
// the same values (kept in both on purpose).
constexpr double kTransform[16] = {2, 0, 0,  0,  0,   3,     0,   0,
                                   0, 0, -1, -1, 0.5, -0.25, 1.5, 2};
constexpr double kViewport[6] = {0, 0, 640, 480, 0, 1};
constexpr int32_t kFixedX[3] = {1, -512, 3};
constexpr int32_t kFixedY[3] = {-1, 0, -2};
constexpr int32_t kFixedZ[3] = {511, 2, 256};
constexpr float kFloatX[3] = {0.5f, -1.0f, 0.25f};
constexpr float kFloatY[3] = {0.0f, 1.0f, -0.75f};
constexpr float kFloatZ[3] = {-0.5f, 0.125f, 1.0f};
const std::vector<uint32_t> kIndices = {2, 5, 3};

// Packet offsets in the golden stream.
constexpr size_t kTransformOffset = 16;
constexpr size_t kViewportOffset = 152;
constexpr size_t kFixedBlockOffset = 208;
constexpr size_t kFloatBlockOffset = 232;
constexpr size_t kIndexBlockOffset = 280;
constexpr size_t kDrawOffset = 300;
constexpr size_t kEndFrameOffset = 316;
constexpr size_t kSmallStreamBytes = 324;
const size_t kPacketEnds[] = {16, 152, 208, 232, 280, 300, 316, 324};

std::vector<uint8_t> Golden() {
  const std::string path =
      std::string(VPSIM_SOURCE_DIR) + "/tests/golden/stream_v1_small.bin";
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "missing " << path;
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

void Put32(std::vector<uint8_t>* b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + size_t(i)] = uint8_t(v >> (8 * i));
}
void Put16(std::vector<uint8_t>* b, size_t at, uint16_t v) {
  (*b)[at] = uint8_t(v);
  (*b)[at + 1] = uint8_t(v >> 8);
}

// Runs the decoder over all of `bytes`; the first error, or OK at the end.
Status DecodeAll(const std::vector<uint8_t>& bytes, size_t* packets = nullptr) {
  const ExactBuffer buffer(bytes);
  StreamDecoder decoder(buffer.data(), buffer.size());
  size_t n = 0;
  while (!decoder.AtEnd()) {
    Packet packet{};
    if (Status s = decoder.Next(&packet); !s.ok()) return s;
    ++n;
  }
  if (packets != nullptr) *packets = n;
  return Status::Ok();
}

// Error expected with "stream offset <offset>: " and `reason` in it.
void ExpectError(const Status& s, size_t offset, const std::string& reason) {
  ASSERT_FALSE(s.ok()) << "expected an error: " << reason;
  const std::string prefix = "stream offset " + std::to_string(offset) + ": ";
  EXPECT_EQ(s.message().rfind(prefix, 0), 0u) << s.message();
  EXPECT_NE(s.message().find(reason), std::string::npos) << s.message();
}

// The packet at `offset` of `bytes` (all packets before it valid).
Packet PacketAt(const ExactBuffer& buffer, size_t offset) {
  StreamDecoder decoder(buffer.data(), buffer.size());
  Packet packet{};
  while (decoder.offset() <= offset) {
    const Status s = decoder.Next(&packet);
    EXPECT_TRUE(s.ok()) << s.message();
    if (!s.ok()) break;
  }
  EXPECT_EQ(packet.offset, offset);
  return packet;
}

// "stream offset <digits>: <reason>" -> the offset.
bool ParseOffset(const std::string& message, size_t* offset) {
  const std::string prefix = "stream offset ";
  if (message.rfind(prefix, 0) != 0) return false;
  size_t i = prefix.size();
  const size_t digits_begin = i;
  while (i < message.size() && message[i] >= '0' && message[i] <= '9') ++i;
  if (i == digits_begin || message.compare(i, 2, ": ") != 0 ||
      message.size() <= i + 2) {
    return false;
  }
  *offset = std::stoul(message.substr(digits_begin, i - digits_begin));
  return true;
}

std::string BitsName(const ::testing::TestParamInfo<int>& param_info) {
  return "Bits" + std::to_string(param_info.param);
}

// ---------------------------------------------------------- BitUnpacker --

TEST(BitUnpacker, ReadsTheHandPackedTenBitBlock) {
  // The words of the golden 10-bit block (worked out in
  // tests/driver/stream_encoder_test.cpp, HandCheckedFields).
  const std::vector<uint8_t> words = {0x01, 0xFC, 0xFF, 0x1F, 0x80, 0x00,
                                      0x08, 0x30, 0x80, 0xFF, 0x00, 0x01};
  const ExactBuffer buffer(words);
  BitUnpacker unpacker(buffer.data(), buffer.size());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(unpacker.GetSigned(10), kFixedX[i]);
    EXPECT_EQ(unpacker.GetSigned(10), kFixedY[i]);
    EXPECT_EQ(unpacker.GetSigned(10), kFixedZ[i]);
  }
  EXPECT_TRUE(unpacker.RemainingBitsAreZero());
  EXPECT_FALSE(unpacker.overrun());
  EXPECT_EQ(unpacker.GetUnsigned(6), 0u);  // the 6 padding bits
  EXPECT_FALSE(unpacker.overrun());
  EXPECT_EQ(unpacker.GetUnsigned(1), 0u);
  EXPECT_TRUE(unpacker.overrun());
}

TEST(BitUnpacker, OverrunIsStickyAndStaysInBounds) {
  const std::vector<uint8_t> words = {0xFF, 0xFF, 0xFF, 0xFF};
  const ExactBuffer buffer(words);
  BitUnpacker unpacker(buffer.data(), buffer.size());
  EXPECT_EQ(unpacker.GetUnsigned(20), 0xFFFFFu);
  EXPECT_EQ(unpacker.GetUnsigned(13), 0u);  // needs 1 bit past the end
  EXPECT_TRUE(unpacker.overrun());
  EXPECT_EQ(unpacker.GetUnsigned(32), 0u);
  EXPECT_EQ(unpacker.GetUnsigned(1), 0u);
  EXPECT_TRUE(unpacker.overrun());

  BitUnpacker empty(nullptr, 0);
  EXPECT_TRUE(empty.RemainingBitsAreZero());
  EXPECT_EQ(empty.GetSigned(2), 0);
  EXPECT_TRUE(empty.overrun());
}

TEST(BitUnpacker, RemainingBitsAreZeroSeesALateBit) {
  const std::vector<uint8_t> words = {0x01, 0, 0, 0, 0, 0, 0, 0x80};
  const ExactBuffer buffer(words);
  BitUnpacker unpacker(buffer.data(), buffer.size());
  EXPECT_EQ(unpacker.GetUnsigned(1), 1u);
  EXPECT_FALSE(unpacker.RemainingBitsAreZero());  // bit 63
  EXPECT_EQ(unpacker.GetUnsigned(32), 0u);
  EXPECT_EQ(unpacker.GetUnsigned(30), 0u);
  EXPECT_FALSE(unpacker.RemainingBitsAreZero());
  EXPECT_EQ(unpacker.GetUnsigned(1), 1u);
  EXPECT_TRUE(unpacker.RemainingBitsAreZero());
}

class BitUnpackerWidth : public ::testing::TestWithParam<int> {};

// Sign extension and unsigned reads at every width, across word boundaries.
TEST_P(BitUnpackerWidth, ExtremesAndRandomFields) {
  const int bits = GetParam();
  const uint32_t mask = uint32_t((uint64_t{1} << bits) - 1);
  std::vector<int32_t> values = {int32_t(MinRaw(bits)), int32_t(MaxRaw(bits)),
                                 0, -1};
  std::mt19937_64 rng{uint64_t(bits)};
  std::uniform_int_distribution<int64_t> raw(MinRaw(bits), MaxRaw(bits));
  for (int i = 0; i < 200; ++i) values.push_back(int32_t(raw(rng)));
  Bytes b;
  std::vector<uint32_t> fields;
  for (int32_t v : values) fields.push_back(uint32_t(v) & mask);
  b.Bits(fields, std::vector<int>(fields.size(), bits));
  const ExactBuffer buffer(b.b);
  BitUnpacker signed_reader(buffer.data(), buffer.size());
  BitUnpacker unsigned_reader(buffer.data(), buffer.size());
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(signed_reader.GetSigned(bits), values[i]) << "field " << i;
    ASSERT_EQ(unsigned_reader.GetUnsigned(bits), fields[i]) << "field " << i;
  }
  EXPECT_FALSE(signed_reader.overrun());
  EXPECT_TRUE(signed_reader.RemainingBitsAreZero());
}

// The bulk calls read what the same fields read one at a time do: from a
// word boundary (the width-specialised kernels) and from inside a word (the
// generic path), and on a span that ends early (overrun, never a read past
// the end).
TEST_P(BitUnpackerWidth, BulkCallsMatchSingleFields) {
  const int bits = GetParam();
  const uint32_t mask = uint32_t((uint64_t{1} << bits) - 1);
  std::mt19937_64 rng{uint64_t(bits) + 1000};
  const size_t count = 3 * 32 + 7;  // three kernel groups and a tail
  for (int lead_bits : {0, 3}) {
    for (size_t cut_words : {size_t{0}, size_t{1}, size_t{40}}) {
      std::vector<uint32_t> fields;
      std::vector<int> widths;
      if (lead_bits > 0) {
        fields.push_back(5);
        widths.push_back(lead_bits);
      }
      for (size_t i = 0; i < 4 * count;
           ++i) {  // 3 * count signed, count unsigned
        fields.push_back(uint32_t(rng()) & mask);
        widths.push_back(bits);
      }
      Bytes b;
      b.Bits(fields, widths);
      const size_t size = b.b.size() - std::min(b.b.size(), 4 * cut_words);
      const ExactBuffer buffer(b.b, size);
      BitUnpacker single(buffer.data(), buffer.size());
      BitUnpacker bulk(buffer.data(), buffer.size());
      if (lead_bits > 0) {
        single.GetUnsigned(lead_bits);
        bulk.GetUnsigned(lead_bits);
      }
      std::vector<int32_t> sa(count), sb(count), sc(count);
      std::vector<uint32_t> su(count);
      for (size_t i = 0; i < count; ++i) {
        sa[i] = single.GetSigned(bits);
        sb[i] = single.GetSigned(bits);
        sc[i] = single.GetSigned(bits);
      }
      for (size_t i = 0; i < count; ++i) su[i] = single.GetUnsigned(bits);
      std::vector<int32_t> ba(count, 99), bb(count, 99), bc(count, 99);
      std::vector<uint32_t> bu(count, 99);
      bulk.GetSignedInterleaved3(bits, count, ba.data(), bb.data(), bc.data());
      bulk.GetUnsignedArray(bits, count, bu.data());
      const std::string where = "lead " + std::to_string(lead_bits) + ", cut " +
                                std::to_string(cut_words);
      EXPECT_EQ(ba, sa) << where;
      EXPECT_EQ(bb, sb) << where;
      EXPECT_EQ(bc, sc) << where;
      EXPECT_EQ(bu, su) << where;
      EXPECT_EQ(bulk.overrun(), single.overrun()) << where;
      EXPECT_EQ(bulk.overrun(), cut_words > 0) << where;
      if (cut_words == 0 && lead_bits == 0) {
        // Spot-check the values themselves, not just the agreement.
        const int32_t first = int32_t(fields[0] << (32 - bits)) >> (32 - bits);
        EXPECT_EQ(ba[0], first);
        EXPECT_EQ(bu[count - 1], fields.back());
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, BitUnpackerWidth, ::testing::Range(1, 33),
                         BitsName);

// ---------------------------------------------------------- golden file --

TEST(StreamDecoderGolden, DecodesEveryPacket) {
  const std::vector<uint8_t> golden = Golden();
  ASSERT_EQ(golden.size(), kSmallStreamBytes);
  const ExactBuffer buffer(golden);
  StreamDecoder decoder(buffer.data(), buffer.size());
  Packet p{};

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.opcode, Opcode::kStreamBegin);
  EXPECT_EQ(p.offset, 0u);
  EXPECT_EQ(p.payload, buffer.data() + 8);
  EXPECT_EQ(p.payload_bytes, 8u);

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.offset, kTransformOffset);
  double m[16];
  ASSERT_TRUE(DecodeTransform(p, m).ok());
  for (int i = 0; i < 16; ++i) EXPECT_EQ(m[i], kTransform[i]) << i;

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.offset, kViewportOffset);
  double viewport[6];
  ASSERT_TRUE(DecodeViewport(p, viewport).ok());
  for (int i = 0; i < 6; ++i) EXPECT_EQ(viewport[i], kViewport[i]) << i;

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.offset, kFixedBlockOffset);
  VertexBlockView view{};
  ASSERT_TRUE(DecodeVertexBlockHeader(p, &view).ok());
  EXPECT_EQ(view.bits, 10);
  ASSERT_EQ(view.count, 3u);
  int32_t x[3], y[3], z[3];
  ASSERT_TRUE(UnpackFixedVertices(p, x, y, z).ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(x[i], kFixedX[i]);
    EXPECT_EQ(y[i], kFixedY[i]);
    EXPECT_EQ(z[i], kFixedZ[i]);
  }
  float fx[3], fy[3], fz[3];
  ExpectError(UnpackFloatVertices(p, fx, fy, fz), kFixedBlockOffset,
              "not float32");

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.offset, kFloatBlockOffset);
  ASSERT_TRUE(DecodeVertexBlockHeader(p, &view).ok());
  EXPECT_EQ(view.bits, stream::kFloat32Vertices);
  ASSERT_EQ(view.count, 3u);
  ASSERT_TRUE(UnpackFloatVertices(p, fx, fy, fz).ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fx[i], kFloatX[i]);
    EXPECT_EQ(fy[i], kFloatY[i]);
    EXPECT_EQ(fz[i], kFloatZ[i]);
  }
  ExpectError(UnpackFixedVertices(p, x, y, z), kFloatBlockOffset,
              "not fixed point");

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.offset, kIndexBlockOffset);
  std::vector<uint32_t> indices;
  ASSERT_TRUE(DecodeIndexBlock(p, &indices).ok());
  EXPECT_EQ(indices, kIndices);

  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.offset, kDrawOffset);
  uint32_t vertex_count = 0, index_count = 0;
  ASSERT_TRUE(DecodeDraw(p, &vertex_count, &index_count).ok());
  EXPECT_EQ(vertex_count, 6u);
  EXPECT_EQ(index_count, 3u);
  EXPECT_EQ(p.aux, stream::kPrimitiveTriangles);

  EXPECT_FALSE(decoder.AtEnd());
  ASSERT_TRUE(decoder.Next(&p).ok());
  EXPECT_EQ(p.opcode, Opcode::kEndFrame);
  EXPECT_EQ(p.offset, kEndFrameOffset);
  EXPECT_EQ(p.payload_bytes, 0u);
  EXPECT_TRUE(decoder.AtEnd());
  EXPECT_EQ(decoder.offset(), kSmallStreamBytes);
}

// The golden file equals the same stream written out field by field here.
TEST(StreamDecoderGolden, MatchesReferenceWriter) {
  Bytes b;
  b.Begin();
  b.Header(Opcode::kSetTransform, 0, 128);
  for (double v : kTransform) b.F64(v);
  b.Header(Opcode::kSetViewport, 0, 48);
  for (double v : kViewport) b.F64(v);
  b.Header(Opcode::kVertexBlock, 10, 16);
  b.U32(3);
  std::vector<uint32_t> fields;
  for (int i = 0; i < 3; ++i) {
    fields.push_back(uint32_t(kFixedX[i]) & 0x3FF);
    fields.push_back(uint32_t(kFixedY[i]) & 0x3FF);
    fields.push_back(uint32_t(kFixedZ[i]) & 0x3FF);
  }
  b.Bits(fields, std::vector<int>(9, 10));
  b.Header(Opcode::kVertexBlock, stream::kFloat32Vertices, 40);
  b.U32(3);
  for (int i = 0; i < 3; ++i) {
    b.U32(std::bit_cast<uint32_t>(kFloatX[i]));
    b.U32(std::bit_cast<uint32_t>(kFloatY[i]));
    b.U32(std::bit_cast<uint32_t>(kFloatZ[i]));
  }
  b.Header(Opcode::kIndexBlock, 2, 12);
  b.U32(3);
  b.U32(2);
  b.Bits({0, 3, 1}, {2, 2, 2});
  b.Header(Opcode::kDraw, stream::kPrimitiveTriangles, 8);
  b.U32(6);
  b.U32(3);
  b.Header(Opcode::kEndFrame, 0, 0);
  EXPECT_EQ(b.b, Golden());
}

// ------------------------------------------------------------ truncation --

TEST(StreamDecoderTruncation, EveryLengthIsAnErrorOrAPacketBoundary) {
  const std::vector<uint8_t> golden = Golden();
  ASSERT_EQ(golden.size(), kSmallStreamBytes);
  for (size_t length = 0; length <= golden.size(); ++length) {
    const ExactBuffer buffer(golden, length);
    StreamDecoder decoder(buffer.data(), buffer.size());
    Status s;
    while (!decoder.AtEnd() && s.ok()) {
      Packet packet{};
      s = decoder.Next(&packet);
    }
    const bool at_boundary =
        length == 0 || std::find(std::begin(kPacketEnds), std::end(kPacketEnds),
                                 length) != std::end(kPacketEnds);
    if (at_boundary) {
      EXPECT_TRUE(s.ok()) << "length " << length << ": " << s.message();
      EXPECT_TRUE(decoder.AtEnd()) << "length " << length;
      continue;
    }
    ASSERT_FALSE(s.ok()) << "length " << length;
    EXPECT_FALSE(decoder.AtEnd());
    size_t named = 0;
    ASSERT_TRUE(ParseOffset(s.message(), &named))
        << "length " << length << ": " << s.message();
    // The named offset is the start of the cut packet, inside the data.
    EXPECT_LT(named, length) << s.message();
    EXPECT_EQ(named, decoder.offset()) << s.message();
    EXPECT_NE(s.message().find("truncated"), std::string::npos)
        << "length " << length << ": " << s.message();
  }
}

// ------------------------------------------------------------- malformed --

TEST(StreamDecoderMalformed, UnknownOpcode) {
  // 13 and 14 are reserved for lighting, 15-19 for coherence: unknown now.
  for (uint16_t opcode : {uint16_t{0}, uint16_t{13}, uint16_t{20}, uint16_t{0xFFFF}}) {
    std::vector<uint8_t> b = Golden();
    Put16(&b, kViewportOffset, opcode);
    ExpectError(DecodeAll(b), kViewportOffset,
                "unknown opcode " + std::to_string(opcode));
  }
}

TEST(StreamDecoderMalformed, BadMagic) {
  std::vector<uint8_t> b = Golden();
  b[8] = 'X';
  ExpectError(DecodeAll(b), 8, "bad magic");
}

TEST(StreamDecoderMalformed, BadVersion) {
  for (uint16_t version : {uint16_t{0}, uint16_t{2}, uint16_t{0x0100}}) {
    std::vector<uint8_t> b = Golden();
    Put16(&b, 12, version);
    ExpectError(DecodeAll(b), 12,
                "unsupported stream version " + std::to_string(version));
  }
}

TEST(StreamDecoderMalformed, BeginReservedFieldNotZero) {
  std::vector<uint8_t> b = Golden();
  b[15] = 1;
  ExpectError(DecodeAll(b), 14, "reserved");
}

TEST(StreamDecoderMalformed, BeginWrongSize) {
  Bytes b;
  b.Header(Opcode::kStreamBegin, 0, 12);
  b.U32(stream::kMagic);
  b.U32(stream::kVersion);
  b.U32(0);
  ExpectError(DecodeAll(b.b), 0, "payload_bytes is 12, must be 8");
}

TEST(StreamDecoderMalformed, FirstPacketNotStreamBegin) {
  std::vector<uint8_t> b = Golden();
  b.erase(b.begin(), b.begin() + 16);
  ExpectError(DecodeAll(b), 0, "first packet is kSetTransform");
  Bytes end_only;
  end_only.Header(Opcode::kEndFrame, 0, 0);
  ExpectError(DecodeAll(end_only.b), 0, "first packet is kEndFrame");
}

// A second kStreamBegin (concatenated streams) is allowed, and validated.
TEST(StreamDecoderMalformed, LaterStreamBeginIsValidated) {
  std::vector<uint8_t> b = Golden();
  const std::vector<uint8_t> golden = Golden();
  b.insert(b.end(), golden.begin(), golden.end());
  size_t packets = 0;
  ASSERT_TRUE(DecodeAll(b, &packets).ok());
  EXPECT_EQ(packets, 16u);
  b[kSmallStreamBytes + 8] = 0;
  ExpectError(DecodeAll(b), kSmallStreamBytes + 8, "bad magic");
}

TEST(StreamDecoderMalformed, PayloadBytesNotMultipleOfFour) {
  std::vector<uint8_t> b = Golden();
  Put32(&b, kTransformOffset + 4, 127);
  ExpectError(DecodeAll(b), kTransformOffset,
              "kSetTransform payload_bytes 127 is not a multiple of 4");
  b = Golden();
  Put32(&b, kEndFrameOffset + 4, 2);
  b.push_back(0);
  b.push_back(0);
  ExpectError(DecodeAll(b), kEndFrameOffset, "not a multiple of 4");
}

TEST(StreamDecoderMalformed, FixedSizePayloadsWrongSize) {
  struct Case {
    size_t offset;
    uint32_t payload_bytes;
    const char* reason;
  };
  // Grow each packet by one zero word (so the bytes are there) and say so.
  for (const Case& c :
       {Case{kTransformOffset, 132,
             "kSetTransform payload_bytes is 132, must be 128"},
        Case{kViewportOffset, 52,
             "kSetViewport payload_bytes is 52, must be 48"},
        Case{kDrawOffset, 12, "kDraw payload_bytes is 12, must be 8"},
        Case{kEndFrameOffset, 4, "kEndFrame payload_bytes is 4, must be 0"}}) {
    std::vector<uint8_t> b = Golden();
    Put32(&b, c.offset + 4, c.payload_bytes);
    b.insert(b.begin() + long(c.offset + 8 + c.payload_bytes - 4), 4, 0);
    ExpectError(DecodeAll(b), c.offset, c.reason);
  }
}

TEST(StreamDecoderMalformed, VertexCountDoesNotMatchPayload) {
  // Count 4 needs 4 + ceil(120 / 32) * 4 = 20 bytes; the header says 16.
  std::vector<uint8_t> b = Golden();
  Put32(&b, kFixedBlockOffset + 8, 4);
  ExpectError(DecodeAll(b), kFixedBlockOffset,
              "kVertexBlock of 4 vertices at 10 bits needs payload_bytes 20, "
              "header says 16");
  // Count 2 needs 12.
  b = Golden();
  Put32(&b, kFixedBlockOffset + 8, 2);
  ExpectError(DecodeAll(b), kFixedBlockOffset, "needs payload_bytes 12");
  // payload_bytes too large for the count (an extra zero word present).
  b = Golden();
  Put32(&b, kFixedBlockOffset + 4, 20);
  b.insert(b.begin() + long(kFloatBlockOffset), 4, 0);
  ExpectError(DecodeAll(b), kFixedBlockOffset,
              "needs payload_bytes 16, header says 20");
  // payload_bytes too small for the count (the last word removed).
  b = Golden();
  Put32(&b, kFixedBlockOffset + 4, 12);
  b.erase(b.begin() + long(kFloatBlockOffset - 4),
          b.begin() + long(kFloatBlockOffset));
  ExpectError(DecodeAll(b), kFixedBlockOffset,
              "needs payload_bytes 16, header says 12");
  // Float block: count 4 needs 52.
  b = Golden();
  Put32(&b, kFloatBlockOffset + 8, 4);
  ExpectError(DecodeAll(b), kFloatBlockOffset,
              "kVertexBlock of 4 vertices at float32 needs payload_bytes 52");
  // No room for the count at all.
  Bytes empty_block;
  empty_block.Begin();
  empty_block.Header(Opcode::kVertexBlock, 10, 0);
  ExpectError(DecodeAll(empty_block.b), 16, "no room for its u32 count");
}

TEST(StreamDecoderMalformed, IndexCountDoesNotMatchPayload) {
  std::vector<uint8_t> b = Golden();
  Put32(&b, kIndexBlockOffset + 8, 17);  // 17 * 2 bits = 2 words
  ExpectError(DecodeAll(b), kIndexBlockOffset,
              "kIndexBlock of 17 indices at 2 bits needs payload_bytes 16, "
              "header says 12");
  b = Golden();
  Put32(&b, kIndexBlockOffset + 8, 0);
  ExpectError(DecodeAll(b), kIndexBlockOffset, "needs payload_bytes 8");
  Bytes short_block;
  short_block.Begin();
  short_block.Header(Opcode::kIndexBlock, 8, 4);
  short_block.U32(0);
  ExpectError(DecodeAll(short_block.b), 16,
              "no room for its u32 count and base");
}

TEST(StreamDecoderMalformed, FixedVertexBitsOutOfRange) {
  for (uint16_t bits : {uint16_t{1}, uint16_t{33}, uint16_t{0xFFFF}}) {
    std::vector<uint8_t> b = Golden();
    Put16(&b, kFixedBlockOffset + 2, bits);
    ExpectError(DecodeAll(b), kFixedBlockOffset,
                "kVertexBlock bits " + std::to_string(bits) + " outside 2..32");
  }
  // bits 0 means float32: the 10-bit block's payload is then the wrong size.
  std::vector<uint8_t> b = Golden();
  Put16(&b, kFixedBlockOffset + 2, 0);
  ExpectError(DecodeAll(b), kFixedBlockOffset,
              "kVertexBlock of 3 vertices at float32 needs payload_bytes 40, "
              "header says 16");
}

TEST(StreamDecoderMalformed, IndexBitsOutOfRange) {
  for (uint16_t bits : {uint16_t{0}, uint16_t{33}}) {
    std::vector<uint8_t> b = Golden();
    Put16(&b, kIndexBlockOffset + 2, bits);
    ExpectError(DecodeAll(b), kIndexBlockOffset,
                "kIndexBlock bits " + std::to_string(bits) + " outside 1..32");
  }
}

TEST(StreamDecoderMalformed, NonzeroPaddingBits) {
  // Fixed block: 90 field bits, so bits 26..31 of the last word (bytes
  // 228..231 of the stream) are padding.
  for (uint8_t top_byte : {uint8_t{0x05}, uint8_t{0x81}}) {
    std::vector<uint8_t> b = Golden();
    ASSERT_EQ(b[kFixedBlockOffset + 23], 0x01);
    b[kFixedBlockOffset + 23] = top_byte;
    ExpectError(DecodeAll(b), kFixedBlockOffset + 20,
                "kVertexBlock padding bits are not zero");
  }
  // Index block: 6 field bits in the word at 296.
  std::vector<uint8_t> b = Golden();
  ASSERT_EQ(b[kIndexBlockOffset + 16], 0x1C);
  b[kIndexBlockOffset + 16] = 0x5C;
  ExpectError(DecodeAll(b), kIndexBlockOffset + 16,
              "kIndexBlock padding bits are not zero");
  b = Golden();
  b[kIndexBlockOffset + 19] = 0x80;
  ExpectError(DecodeAll(b), kIndexBlockOffset + 16, "padding bits");
}

TEST(StreamDecoderMalformed, AuxMustBeZeroOrAKnownPrimitive) {
  for (size_t offset :
       {size_t{0}, kTransformOffset, kViewportOffset, kEndFrameOffset}) {
    std::vector<uint8_t> b = Golden();
    Put16(&b, offset + 2, 1);
    ExpectError(DecodeAll(b), offset, "aux is 1, must be 0");
  }
  for (uint16_t primitive : {uint16_t{0}, uint16_t{2}}) {
    std::vector<uint8_t> b = Golden();
    Put16(&b, kDrawOffset + 2, primitive);
    ExpectError(DecodeAll(b), kDrawOffset,
                "kDraw primitive " + std::to_string(primitive) + " unknown");
  }
}

// A count that would need more bytes than the stream has is rejected from the
// header and the count alone, before anything is allocated from it (a
// 2^32-entry vector would be 16 GiB; AddressSanitizer would also report it).
TEST(StreamDecoderMalformed, HugeCountsRejectedBeforeAllocation) {
  std::vector<uint8_t> b = Golden();
  Put32(&b, kIndexBlockOffset + 8, 0xFFFFFFFFu);
  ExpectError(DecodeAll(b), kIndexBlockOffset,
              "kIndexBlock of 4294967295 indices at 2 bits needs payload_bytes "
              "1073741832, header says 12");
  b = Golden();
  Put32(&b, kFixedBlockOffset + 8, 0xFFFFFFFFu);
  ExpectError(DecodeAll(b), kFixedBlockOffset,
              "needs payload_bytes 16106127364");
  // payload_bytes itself beyond the stream.
  b = Golden();
  Put32(&b, kIndexBlockOffset + 4, 0xFFFFFFFCu);
  ExpectError(DecodeAll(b), kIndexBlockOffset,
              "truncated kIndexBlock payload: 36 of 4294967292 bytes");

  // The payload decoders, given such a packet directly, reject it too.
  const std::vector<uint8_t> payload = {0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0};
  const ExactBuffer buffer(payload);
  const Packet index_packet{Opcode::kIndexBlock, 32, 1000, buffer.data(), 8};
  std::vector<uint32_t> indices = {1, 2};
  ExpectError(DecodeIndexBlock(index_packet, &indices), 1000,
              "needs payload_bytes");
  EXPECT_TRUE(indices.empty());
  const Packet vertex_packet{Opcode::kVertexBlock, 32, 1000, buffer.data(), 8};
  int32_t x[1], y[1], z[1];
  ExpectError(UnpackFixedVertices(vertex_packet, x, y, z), 1000,
              "needs payload_bytes");
  VertexBlockView view{};
  ExpectError(DecodeVertexBlockHeader(vertex_packet, &view), 1000,
              "needs payload_bytes");
}

TEST(StreamDecoderMalformed, IndexBaseOverflow) {
  // base 2^32 - 2 with 2-bit fields 0, 3, 1: the second wraps.
  std::vector<uint8_t> b = Golden();
  Put32(&b, kIndexBlockOffset + 12, 0xFFFFFFFEu);
  const ExactBuffer buffer(b);
  const Packet packet = PacketAt(buffer, kIndexBlockOffset);  // Next() is O(1)
  std::vector<uint32_t> indices;
  ExpectError(DecodeIndexBlock(packet, &indices), kIndexBlockOffset + 16,
              "kIndexBlock index 1: base 4294967294 + field exceeds 2^32 - 1");
  EXPECT_TRUE(indices.empty());
  // base 2^32 - 4 is the largest that fits field 3.
  Put32(&b, kIndexBlockOffset + 12, 0xFFFFFFFCu);
  const ExactBuffer ok_buffer(b);
  ASSERT_TRUE(
      DecodeIndexBlock(PacketAt(ok_buffer, kIndexBlockOffset), &indices).ok());
  EXPECT_EQ(indices,
            (std::vector<uint32_t>{0xFFFFFFFCu, 0xFFFFFFFFu, 0xFFFFFFFDu}));
}

TEST(StreamDecoderMalformed, NonFiniteTransformAndViewport) {
  std::vector<uint8_t> b = Golden();
  // Entry 5 of the matrix := +infinity.
  const uint64_t inf =
      std::bit_cast<uint64_t>(std::numeric_limits<double>::infinity());
  Put32(&b, kTransformOffset + 8 + 5 * 8, uint32_t(inf));
  Put32(&b, kTransformOffset + 8 + 5 * 8 + 4, uint32_t(inf >> 32));
  // Viewport value 3 (height) := NaN.
  const uint64_t nan = std::bit_cast<uint64_t>(std::nan(""));
  Put32(&b, kViewportOffset + 8 + 3 * 8, uint32_t(nan));
  Put32(&b, kViewportOffset + 8 + 3 * 8 + 4, uint32_t(nan >> 32));
  const ExactBuffer buffer(b);
  double m[16] = {7};
  ExpectError(DecodeTransform(PacketAt(buffer, kTransformOffset), m),
              kTransformOffset + 8 + 5 * 8,
              "kSetTransform entry 5 is not finite");
  EXPECT_EQ(m[0], 7);  // untouched on error
  double v[6];
  ExpectError(DecodeViewport(PacketAt(buffer, kViewportOffset), v),
              kViewportOffset + 8 + 3 * 8,
              "kSetViewport value 3 is not finite");
}

TEST(StreamDecoderMalformed, PayloadDecoderGivenTheWrongPacket) {
  const std::vector<uint8_t> golden = Golden();
  const ExactBuffer buffer(golden);
  const Packet draw = PacketAt(buffer, kDrawOffset);
  double m[16];
  ExpectError(DecodeTransform(draw, m), kDrawOffset,
              "expected kSetTransform, got kDraw");
  double v[6];
  ExpectError(DecodeViewport(draw, v), kDrawOffset, "expected kSetViewport");
  VertexBlockView view{};
  ExpectError(DecodeVertexBlockHeader(draw, &view), kDrawOffset,
              "expected kVertexBlock");
  std::vector<uint32_t> indices;
  ExpectError(DecodeIndexBlock(draw, &indices), kDrawOffset,
              "expected kIndexBlock");
  uint32_t a = 0, c = 0;
  ExpectError(DecodeDraw(PacketAt(buffer, kIndexBlockOffset), &a, &c),
              kIndexBlockOffset, "expected kDraw, got kIndexBlock");
  Packet bogus = draw;
  bogus.opcode = static_cast<Opcode>(42);
  ExpectError(DecodeDraw(bogus, &a, &c), kDrawOffset,
              "expected kDraw, got opcode 42");
}

// kIndexBuffer and kDrawResident: static index data the chip keeps.
TEST(StreamDecoderResident, IndexBufferAndDrawResidentRoundTrip) {
  Bytes s;
  s.Begin();
  s.Header(Opcode::kIndexBuffer, 3, 16);  // id, count, base, one word
  s.U32(7);
  s.U32(3);
  s.U32(10);
  s.Bits({0, 5, 7}, {3, 3, 3});
  s.Header(Opcode::kDrawResident, stream::kPrimitiveTriangles, 20);
  for (uint32_t v : {4u, 7u, 1u, 2u, 10u}) s.U32(v);
  const ExactBuffer buffer(s.b);
  StreamDecoder decoder(buffer.data(), buffer.size());
  Packet packet{};
  ASSERT_TRUE(decoder.Next(&packet).ok());
  ASSERT_TRUE(decoder.Next(&packet).ok());
  uint32_t id = 0;
  std::vector<uint32_t> indices;
  ASSERT_TRUE(DecodeIndexBuffer(packet, &id, &indices).ok());
  EXPECT_EQ(id, 7u);
  EXPECT_EQ(indices, (std::vector<uint32_t>{10, 15, 17}));
  ASSERT_TRUE(decoder.Next(&packet).ok());
  DrawResidentView view;
  ASSERT_TRUE(DecodeDrawResident(packet, &view).ok());
  EXPECT_EQ(view.vertex_count, 4u);
  EXPECT_EQ(view.buffer_id, 7u);
  EXPECT_EQ(view.first_index, 1u);
  EXPECT_EQ(view.index_count, 2u);
  EXPECT_EQ(view.vertex_base, 10u);
  EXPECT_TRUE(decoder.AtEnd());
}

TEST(StreamDecoderResident, MalformedPacketsNameTheOffset) {
  Bytes zero_id;
  zero_id.Begin();
  zero_id.Header(Opcode::kIndexBuffer, 3, 12);
  zero_id.U32(0);
  zero_id.U32(0);
  zero_id.U32(0);
  ExpectError(DecodeAll(zero_id.b), 16 + 8, "kIndexBuffer buffer_id 0");

  Bytes wrong_size;
  wrong_size.Begin();
  wrong_size.Header(Opcode::kIndexBuffer, 3, 12);  // 3 indices need a word
  wrong_size.U32(1);
  wrong_size.U32(3);
  wrong_size.U32(0);
  ExpectError(DecodeAll(wrong_size.b), 16,
              "kIndexBuffer of 3 indices at 3 bits needs payload_bytes 16");

  Bytes no_room;
  no_room.Begin();
  no_room.Header(Opcode::kIndexBuffer, 3, 4);
  no_room.U32(1);
  ExpectError(DecodeAll(no_room.b), 16, "no room for its u32 count and base");

  Bytes short_draw;
  short_draw.Begin();
  short_draw.Header(Opcode::kDrawResident, stream::kPrimitiveTriangles, 8);
  short_draw.U32(0);
  short_draw.U32(0);
  ExpectError(DecodeAll(short_draw.b), 16, "payload_bytes");

  Bytes bad_primitive;
  bad_primitive.Begin();
  bad_primitive.Header(Opcode::kDrawResident, 2, 20);
  for (int i = 0; i < 5; ++i) bad_primitive.U32(0);
  ExpectError(DecodeAll(bad_primitive.b), 16, "kDrawResident primitive 2");
}

// ------------------------------------------------------ kSpatialBlock --

// A kSpatialBlock of n-bit vertices: count, delta width, centre, deltas.
void SpatialBlock(Bytes* s, int bits, int delta_bits, const int32_t centre[3],
                  const std::vector<int32_t>& deltas_xyz) {
  const uint32_t count = uint32_t(deltas_xyz.size() / 3);
  const uint64_t field_bits = uint64_t(deltas_xyz.size()) * uint64_t(delta_bits);
  s->Header(Opcode::kSpatialBlock, uint16_t(bits), uint32_t(20 + 4 * ((field_bits + 31) / 32)));
  s->U32(count);
  s->U16(uint16_t(delta_bits));
  s->U16(0);
  for (int a = 0; a < 3; ++a) s->U32(uint32_t(centre[a]));
  if (delta_bits > 0) {
    std::vector<uint32_t> fields;
    for (int32_t d : deltas_xyz) {
      fields.push_back(delta_bits == 32 ? uint32_t(d)
                                        : uint32_t(d) & ((uint32_t{1} << delta_bits) - 1));
    }
    s->Bits(fields, std::vector<int>(fields.size(), delta_bits));
  }
}

TEST(StreamDecoderSpatial, RoundTripAtEveryWidth) {
  std::mt19937_64 rng(77);
  for (int n = 2; n <= 32; ++n) {
    for (int d = 0; d <= std::min(n + 1, 32); ++d) {
      SCOPED_TRACE("n " + std::to_string(n) + " delta bits " + std::to_string(d));
      const uint32_t count = 1 + uint32_t(rng() % 40);
      // A centre and deltas whose sums stay within n bits.
      int32_t centre[3];
      std::vector<int32_t> deltas;
      for (int a = 0; a < 3; ++a) centre[a] = d == 0 ? int32_t(MinRaw(n)) : 0;
      const int64_t lo = d == 0 ? 0 : std::max(MinRaw(d), MinRaw(n));
      const int64_t hi = d == 0 ? 0 : std::min(MaxRaw(d), MaxRaw(n));
      for (uint32_t i = 0; i < 3 * count; ++i) {
        const int64_t span = hi - lo + 1;
        deltas.push_back(int32_t(lo + int64_t(rng() % uint64_t(span))));
      }
      Bytes s;
      s.Begin();
      SpatialBlock(&s, n, d, centre, deltas);
      const ExactBuffer buffer(s.b);
      const Packet packet = PacketAt(buffer, 16);
      SpatialBlockView view;
      std::vector<int32_t> x(count), y(count), z(count);
      ASSERT_TRUE(DecodeSpatialBlock(packet, &view, x.data(), y.data(), z.data()).ok());
      EXPECT_EQ(view.bits, n);
      EXPECT_EQ(view.delta_bits, d);
      EXPECT_EQ(view.count, count);
      for (uint32_t i = 0; i < count; ++i) {
        ASSERT_EQ(x[i], deltas[3 * i]);
        ASSERT_EQ(y[i], deltas[3 * i + 1]);
        ASSERT_EQ(z[i], deltas[3 * i + 2]);
      }
    }
  }
}

TEST(StreamDecoderSpatial, MalformedPacketsNameTheOffset) {
  const int32_t centre[3] = {1, -2, 3};
  const std::vector<int32_t> deltas = {1, -1, 0, 2, -2, 1};
  auto block = [&](int bits, int delta_bits) {
    Bytes s;
    s.Begin();
    SpatialBlock(&s, bits, delta_bits, centre, deltas);
    return s.b;
  };
  ExpectError(DecodeAll(block(1, 3)), 16, "kSpatialBlock bits 1 outside 2..32");
  ExpectError(DecodeAll(block(33, 3)), 16, "kSpatialBlock bits 33 outside 2..32");
  // delta_bits beyond n + 1 (or 32): the width word sits at payload + 4.
  ExpectError(DecodeAll(block(4, 6)), 16 + 8 + 4, "kSpatialBlock delta_bits 6 outside 0..5");
  {
    std::vector<uint8_t> b = block(8, 3);
    Put16(&b, 16 + 8 + 6, 1);
    ExpectError(DecodeAll(b), 16 + 8 + 6, "kSpatialBlock reserved u16 is 1");
  }
  {
    // Centre y of 200 does not fit 8 bits.
    std::vector<uint8_t> b = block(8, 3);
    Put32(&b, 16 + 8 + 12, 200);
    ExpectError(DecodeAll(b), 16 + 8 + 12, "kSpatialBlock centre 1 = 200 does not fit 8 bits");
  }
  {
    // The count says 4 vertices (36 field bits, two words); the payload
    // holds one word.
    std::vector<uint8_t> b = block(8, 3);
    Put32(&b, 16 + 8, 4);
    ExpectError(DecodeAll(b), 16,
                "kSpatialBlock of 4 vertices at 3-bit deltas needs payload_bytes 28");
  }
  {
    Bytes s;
    s.Begin();
    s.Header(Opcode::kSpatialBlock, 8, 12);
    for (int i = 0; i < 3; ++i) s.U32(0);
    ExpectError(DecodeAll(s.b), 16, "no room for its count, widths and centre");
  }
  {
    // 18 field bits: bit 18 of the last word must be zero.
    std::vector<uint8_t> b = block(8, 3);
    b[16 + 8 + 20 + 2] |= 0x04;
    ExpectError(DecodeAll(b), 16 + 8 + 20, "kSpatialBlock padding bits are not zero");
  }
  {
    // centre + delta beyond n bits: centre x = 7 at 4 bits, delta +1 -> 8.
    Bytes s;
    s.Begin();
    const int32_t top[3] = {7, 0, 0};
    SpatialBlock(&s, 4, 3, top, {0, 0, 0, 1, 0, 0});
    const ExactBuffer buffer(s.b);
    const Packet packet = PacketAt(buffer, 16);
    SpatialBlockView view;
    int32_t x[2], y[2], z[2];
    // Vertex 1's x field starts at bit 9 of the deltas: byte 1.
    ExpectError(DecodeSpatialBlock(packet, &view, x, y, z), 16 + 8 + 20 + 1,
                "kSpatialBlock vertex 1 coordinate 0: centre + delta = 8 does not fit 4 bits");
  }
}

TEST(StreamDecoder, ErrorIsSticky) {
  std::vector<uint8_t> b = Golden();
  b[8] = 0;
  const ExactBuffer buffer(b);
  StreamDecoder decoder(buffer.data(), buffer.size());
  Packet packet{};
  const Status first = decoder.Next(&packet);
  ExpectError(first, 8, "bad magic");
  const Status second = decoder.Next(&packet);
  EXPECT_EQ(second.message(), first.message());
  EXPECT_EQ(decoder.offset(), 0u);
  EXPECT_FALSE(decoder.AtEnd());
}

TEST(StreamDecoder, EmptyStreamIsAtEnd) {
  StreamDecoder decoder(nullptr, 0);
  EXPECT_TRUE(decoder.AtEnd());
  EXPECT_EQ(decoder.offset(), 0u);
}

TEST(StreamDecoder, OpcodeNames) {
  EXPECT_STREQ(ToString(Opcode::kStreamBegin), "kStreamBegin");
  EXPECT_STREQ(ToString(Opcode::kEndFrame), "kEndFrame");
  EXPECT_STREQ(ToString(static_cast<Opcode>(99)), "unknown opcode");
}

// ------------------------------------------------------------ round trip --

class StreamDecoderFixedBlock : public ::testing::TestWithParam<int> {};

// A block written by the reference writer decodes to the same raws, for every
// width and for counts that end a block at every position within a word.
TEST_P(StreamDecoderFixedBlock, ReferenceWriterRoundTrip) {
  const int bits = GetParam();
  const uint32_t mask = uint32_t((uint64_t{1} << bits) - 1);
  std::mt19937_64 rng(uint64_t(bits) * 31);
  std::uniform_int_distribution<int64_t> raw(MinRaw(bits), MaxRaw(bits));
  for (uint32_t count = 0; count <= 33; ++count) {
    std::vector<int32_t> v(3 * size_t(count));
    for (int32_t& r : v) r = int32_t(raw(rng));
    if (count >= 1) {
      v[0] = int32_t(MinRaw(bits));
      v[1] = int32_t(MaxRaw(bits));
    }
    std::vector<uint32_t> fields;
    for (int32_t r : v) fields.push_back(uint32_t(r) & mask);
    Bytes b;
    b.Begin();
    const uint64_t words = (uint64_t(count) * 3 * uint64_t(bits) + 31) / 32;
    b.Header(Opcode::kVertexBlock, uint16_t(bits), uint32_t(4 + 4 * words));
    b.U32(count);
    b.Bits(fields, std::vector<int>(fields.size(), bits));
    const ExactBuffer buffer(b.b);
    const Packet packet = PacketAt(buffer, 16);
    std::vector<int32_t> x(count), y(count), z(count);
    const Status s = UnpackFixedVertices(packet, x.data(), y.data(), z.data());
    ASSERT_TRUE(s.ok()) << s.message();
    for (uint32_t i = 0; i < count; ++i) {
      ASSERT_EQ(x[i], v[3 * i]) << "count " << count << " vertex " << i;
      ASSERT_EQ(y[i], v[3 * i + 1]) << "count " << count << " vertex " << i;
      ASSERT_EQ(z[i], v[3 * i + 2]) << "count " << count << " vertex " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Bits, StreamDecoderFixedBlock, ::testing::Range(2, 33),
                         BitsName);

}  // namespace
}  // namespace vpsim
