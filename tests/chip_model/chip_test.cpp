// Tests of chip_model/chip.h: Chip::Execute on streams written by the driver's
// StreamEncoder. Output vertices equal the unit functions applied directly;
// bus bytes by category add up to the stream; the float32 baseline equals the
// same frame sent as float32; counters reset at kEndFrame; the same stream
// gives the same statistics bit for bit; semantic errors name the offset.
#include "chip_model/chip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "chip_model/chip_config.h"
#include "chip_model/clip_divide_unit.h"
#include "chip_model/stream_format.h"
#include "chip_model/timing_model.h"
#include "chip_model/transform_unit.h"
#include "core/fixed_point.h"
#include "core/stats.h"
#include "driver/stream_encoder.h"
#include "tests/chip_model/chip_test_util.h"

namespace vpsim {
namespace {

using chip_test::Stat;
using chip_test::ViewMatrix;

// ------------------------------------------------------------- helpers --

uint64_t U(double v) { return uint64_t(v); }

// The frame's part of an output array (FrameOutput keeps its storage from
// frame to frame; only the first vertex_count() entries are the frame's).
template <typename T>
std::vector<T> Head(const std::vector<T>& v, size_t count) {
  EXPECT_LE(count, v.size());
  return std::vector<T>(v.begin(), v.begin() + std::ptrdiff_t(count));
}

struct Vertices {
  std::vector<double> u[3];     // normalised coordinates in [-1, 1]
  std::vector<int32_t> q[3];    // raws at `bits`
  std::vector<float> f[3];      // float32 of u
};

// Vertices whose normalised device coordinates are at least `margin` away
// from every clip plane (in double, with the matrix m), so that the fixed
// point and float32 paths agree on which are clipped.
Vertices MakeVertices(const double m[16], int bits, size_t count, uint64_t seed,
                      double margin = 0.02) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Vertices v;
  const double max_raw = double(MaxRaw(bits));
  while (v.u[0].size() < count) {
    double u[3] = {uni(rng), uni(rng), uni(rng)};
    if (rng() % 16 == 0) u[0] = u[1] = u[2] = 1.0;  // the largest raws
    double c[4];
    for (int row = 0; row < 4; ++row) {
      c[row] = m[row] * u[0] + m[4 + row] * u[1] + m[8 + row] * u[2] + m[12 + row];
    }
    bool near_plane = c[3] <= 0;
    for (int a = 0; a < 3 && !near_plane; ++a) {
      near_plane = std::fabs(std::fabs(c[a] / c[3]) - 1) < margin;
    }
    if (near_plane) continue;
    for (int a = 0; a < 3; ++a) {
      v.u[a].push_back(u[a]);
      v.q[a].push_back(int32_t(std::llround(u[a] * max_raw)));
      v.f[a].push_back(float(u[a]));
    }
  }
  return v;
}

struct Expected {
  std::vector<double> x, y, z, w;
  std::vector<uint8_t> clipped;
};

void AppendFixed(const double m[16], const Viewport& vp, int bits,
                 const Vertices& v, size_t first, size_t count, Expected* e) {
  const FixedTransform t = QuantizeTransform(m, bits);
  std::vector<int64_t> c[4];
  for (auto& a : c) a.resize(count);
  TransformFixed(t, count, v.q[0].data() + first, v.q[1].data() + first,
                 v.q[2].data() + first,
                 {c[0].data(), c[1].data(), c[2].data(), c[3].data()});
  const size_t base = e->x.size();
  for (auto* a : {&e->x, &e->y, &e->z, &e->w}) a->resize(base + count);
  e->clipped.resize(base + count);
  ClipDivideViewportFixed(
      t, vp, count, {c[0].data(), c[1].data(), c[2].data(), c[3].data()},
      {e->x.data() + base, e->y.data() + base, e->z.data() + base,
       e->w.data() + base, e->clipped.data() + base});
}

void AppendFloat(const double m[16], const Viewport& vp, const Vertices& v,
                 size_t first, size_t count, Expected* e) {
  const FloatTransform t = ToFloatTransform(m);
  std::vector<float> c[4];
  for (auto& a : c) a.resize(count);
  TransformFloat(t, count, v.f[0].data() + first, v.f[1].data() + first,
                 v.f[2].data() + first, c[0].data(), c[1].data(), c[2].data(),
                 c[3].data());
  const size_t base = e->x.size();
  for (auto* a : {&e->x, &e->y, &e->z, &e->w}) a->resize(base + count);
  e->clipped.resize(base + count);
  ClipDivideViewportFloat(vp, count, c[0].data(), c[1].data(), c[2].data(),
                          c[3].data(),
                          {e->x.data() + base, e->y.data() + base,
                           e->z.data() + base, e->w.data() + base,
                           e->clipped.data() + base});
}

void SetViewport(StreamEncoder& enc, const Viewport& vp) {
  enc.SetViewport(vp.x, vp.y, vp.width, vp.height, vp.depth_near, vp.depth_far);
}

// Vertices in blocks of `batch` at `bits` (0: float32), as the driver does.
void EncodeBlocks(StreamEncoder& enc, int bits, const Vertices& v, size_t first,
                  size_t count, size_t batch) {
  for (size_t start = 0; start < count; start += batch) {
    const size_t n = std::min(batch, count - start);
    const size_t i = first + start;
    if (bits == 0) {
      enc.VertexBlockFloat(n, v.f[0].data() + i, v.f[1].data() + i,
                           v.f[2].data() + i);
    } else {
      enc.VertexBlockFixed(bits, n, v.q[0].data() + i, v.q[1].data() + i,
                           v.q[2].data() + i);
    }
  }
}

Status ExecuteStream(Chip& chip, const StreamEncoder& enc) {
  return chip.Execute(enc.bytes().data(), enc.bytes().size());
}

// A frame of three draws: 10-bit fixed, 17-bit fixed (indexed) after a new
// transform, and float32; `blocks_as` != -1 sends every vertex block with
// those bits instead (0: the same frame as float32).
struct Frame {
  double m1[16], m2[16];
  Viewport vp{-20, 10, 1001, 600, 0.0, 1.0};
  Vertices v10, v17, vf;
  std::vector<uint32_t> indices;
  Frame() {
    ViewMatrix(0.3, m1);
    ViewMatrix(2.2, m2);  // partly off screen: some vertices clipped
    v10 = MakeVertices(m1, 10, 600, 1);
    v17 = MakeVertices(m2, 17, 300, 2);
    vf = MakeVertices(m1, 10, 77, 3);
    for (uint32_t i = 0; i < 300; ++i) indices.push_back((i * 7) % 300);
  }
  void Encode(StreamEncoder& enc, int blocks_as = -1) const {
    enc.Begin();
    enc.SetTransform(m1);
    SetViewport(enc, vp);
    EncodeBlocks(enc, blocks_as == -1 ? 10 : blocks_as, v10, 0, 600, 256);
    enc.Draw(600, 0);
    enc.SetTransform(m2);
    EncodeBlocks(enc, blocks_as == -1 ? 17 : blocks_as, v17, 0, 300, 256);
    enc.IndexBlock(9, 0, indices.size(), indices.data());
    enc.Draw(300, uint32_t(indices.size()));
    enc.SetTransform(m1);
    EncodeBlocks(enc, blocks_as == -1 ? 0 : blocks_as, vf, 0, 77, 256);
    enc.Draw(77, 0);
    enc.EndFrame();
  }
};

// ------------------------------------------------------------- outputs --

TEST(ChipExecute, OutputsEqualTheUnitFunctions) {
  const Frame frame;
  StreamEncoder enc;
  frame.Encode(enc);
  Chip chip{ChipConfig()};
  ASSERT_TRUE(ExecuteStream(chip, enc).ok());
  EXPECT_EQ(chip.frames_completed(), 1u);

  Expected e;
  AppendFixed(frame.m1, frame.vp, 10, frame.v10, 0, 256, &e);  // block by block
  AppendFixed(frame.m1, frame.vp, 10, frame.v10, 256, 256, &e);
  AppendFixed(frame.m1, frame.vp, 10, frame.v10, 512, 88, &e);
  AppendFixed(frame.m2, frame.vp, 17, frame.v17, 0, 300, &e);
  AppendFloat(frame.m1, frame.vp, frame.vf, 0, 77, &e);

  const FrameOutput& out = chip.last_frame_output();
  ASSERT_EQ(out.vertex_count(), 977u);
  size_t clipped = 0;
  for (size_t i = 0; i < out.vertex_count(); ++i) {
    ASSERT_EQ(out.clipped[i], e.clipped[i]) << i;
    // Bit for bit (doubles compared with ==; clipped ones are 0 in both).
    ASSERT_EQ(out.x[i], e.x[i]) << i;
    ASSERT_EQ(out.y[i], e.y[i]) << i;
    ASSERT_EQ(out.z[i], e.z[i]) << i;
    ASSERT_EQ(out.w[i], e.w[i]) << i;
    ASSERT_EQ(out.bits[i], i < 600 ? 10 : i < 900 ? 17 : 0) << i;
    clipped += out.clipped[i];
  }
  EXPECT_GT(clipped, 0u);
  ASSERT_EQ(out.draws.size(), 3u);
  EXPECT_EQ(out.draws[0].first_vertex, 0u);
  EXPECT_EQ(out.draws[0].vertex_count, 600u);
  EXPECT_EQ(out.draws[0].index_count, 0u);
  EXPECT_EQ(out.draws[1].first_vertex, 600u);
  EXPECT_EQ(out.draws[1].vertex_count, 300u);
  EXPECT_EQ(out.draws[1].first_index, 0u);
  EXPECT_EQ(out.draws[1].index_count, 300u);
  EXPECT_EQ(out.draws[2].first_vertex, 900u);
  EXPECT_EQ(out.draws[2].first_index, 300u);
  EXPECT_EQ(out.indices, frame.indices);

  const std::vector<StatValue>& s = chip.last_frame_stats();
  EXPECT_EQ(U(Stat(s, "clip", "clipped")), clipped);
  EXPECT_EQ(U(Stat(s, "clip", "divided")), 977u - clipped);
  EXPECT_EQ(U(Stat(s, "transform", "vertices")), 977u);
  EXPECT_EQ(U(Stat(s, "transform", "coordinate_bits")),
            3u * (600 * 10 + 300 * 17 + 77 * 32));
  EXPECT_DOUBLE_EQ(Stat(s, "transform", "bits_per_coordinate"),
                   (600 * 10 + 300 * 17 + 77 * 32) / 977.0);
  EXPECT_DOUBLE_EQ(Stat(s, "transform", "equivalent_32bit_ops_per_coordinate"),
                   Stat(s, "transform", "lane_bits") / 32.0 / (3 * 977.0));
  EXPECT_EQ(U(Stat(s, "timing", "batches")), 6u);
  EXPECT_EQ(U(Stat(s, "timing", "draws")), 3u);
}

// ---------------------------------------------------------- statistics --

TEST(ChipStatistics, BusBytesByCategoryAddUpToTheStream) {
  const Frame frame;
  StreamEncoder enc;
  frame.Encode(enc);
  Chip chip{ChipConfig()};
  ASSERT_TRUE(ExecuteStream(chip, enc).ok());
  const std::vector<StatValue>& s = chip.last_frame_stats();
  const uint64_t header = U(Stat(s, "bus", "header_bytes"));
  const uint64_t command = U(Stat(s, "bus", "command_bytes"));
  const uint64_t position = U(Stat(s, "bus", "position_bytes"));
  const uint64_t index = U(Stat(s, "bus", "index_bytes"));
  const uint64_t padding = U(Stat(s, "bus", "padding_bytes"));
  EXPECT_EQ(header + command + position + index + padding, enc.bytes().size());
  EXPECT_EQ(U(Stat(s, "bus", "total_bytes")), enc.bytes().size());
  // The chip's categories are the encoder's.
  const StreamByteCounts& counts = enc.counts();
  EXPECT_EQ(header, counts.headers);
  EXPECT_EQ(command, counts.commands);
  EXPECT_EQ(position, counts.positions);
  EXPECT_EQ(index, counts.indices);
  EXPECT_EQ(padding, counts.padding);
  // Begin, 3 transforms, viewport, 6 vertex blocks, index block, 3 draws, end.
  EXPECT_EQ(U(Stat(s, "bus", "packets")), 16u);
  EXPECT_EQ(header, 16u * stream::kHeaderBytes);
  // Each block's u32 count and the bytes that hold its coordinate bits:
  // 10-bit blocks of 256, 256 and 88 vertices (30 bits each), 17-bit blocks
  // of 256 and 44 (51 bits each; 2244 bits = 280.5 bytes), float32 of 77.
  EXPECT_EQ(position, 2 * (4 + 960) + (4 + 330) + (4 + 1632) + (4 + 281) +
                          (4 + 12 * 77));
}

TEST(ChipStatistics, Float32BaselineIsTheSameFrameSentAsFloat32) {
  const Frame frame;
  StreamEncoder fixed_enc, float_enc;
  frame.Encode(fixed_enc);
  frame.Encode(float_enc, 0);
  Chip fixed_chip{ChipConfig()}, float_chip{ChipConfig()};
  ASSERT_TRUE(ExecuteStream(fixed_chip, fixed_enc).ok());
  ASSERT_TRUE(ExecuteStream(float_chip, float_enc).ok());
  const std::vector<StatValue>& fs = fixed_chip.last_frame_stats();
  const std::vector<StatValue>& ff = float_chip.last_frame_stats();
  // The vertices stay clear of the planes, so both clip the same ones.
  ASSERT_EQ(Stat(fs, "clip", "clipped"), Stat(ff, "clip", "clipped"));
  // Float32 on its own is its own baseline.
  EXPECT_EQ(Stat(ff, "float32_baseline", "bus_bytes"),
            double(float_enc.bytes().size()));
  EXPECT_EQ(Stat(ff, "float32_baseline", "frame_cycles"),
            Stat(ff, "timing", "frame_cycles"));
  EXPECT_EQ(Stat(ff, "frame", "bus_bytes_ratio"), 1.0);
  EXPECT_EQ(Stat(ff, "frame", "speedup"), 1.0);
  // The fixed-point frame's baseline is the float32 frame.
  EXPECT_EQ(Stat(fs, "float32_baseline", "bus_bytes"),
            double(float_enc.bytes().size()));
  EXPECT_EQ(Stat(fs, "float32_baseline", "frame_cycles"),
            Stat(ff, "timing", "frame_cycles"));
  EXPECT_DOUBLE_EQ(Stat(fs, "frame", "bus_bytes_ratio"),
                   double(fixed_enc.bytes().size()) /
                       double(float_enc.bytes().size()));
  EXPECT_LT(Stat(fs, "frame", "bus_bytes_ratio"), 1.0);
  EXPECT_DOUBLE_EQ(Stat(fs, "frame", "speedup"),
                   Stat(ff, "timing", "frame_cycles") /
                       Stat(fs, "timing", "frame_cycles"));
  EXPECT_GT(Stat(fs, "frame", "speedup"), 1.0);
}

TEST(ChipStatistics, FrameCyclesAreSlowestStagesPlusFill) {
  // One draw of one block: the frame's cycles are the per-packet cycles of
  // TimeBatch plus one fill latency.
  double m[16];
  ViewMatrix(0, m);
  const Vertices v = MakeVertices(m, 12, 100, 4);
  StreamEncoder enc;
  enc.Begin();
  enc.SetTransform(m);
  SetViewport(enc, {0, 0, 640, 480, 0, 1});
  const size_t before_block = enc.bytes().size();
  enc.VertexBlockFixed(12, 100, v.q[0].data(), v.q[1].data(), v.q[2].data());
  const uint64_t block_bytes = enc.bytes().size() - before_block;
  enc.Draw(100, 0);
  enc.EndFrame();
  const ChipConfig config;
  Chip chip{config};
  ASSERT_TRUE(ExecuteStream(chip, enc).ok());
  const std::vector<StatValue>& s = chip.last_frame_stats();
  auto packet = [&](uint64_t bytes) {
    BatchWork w;
    w.bus_bytes = bytes;
    w.packets = 1;
    return TimeBatch(config, w).cycles();
  };
  BatchWork block;
  block.bits = 12;
  block.vertices = 100;
  block.divided = 100 - U(Stat(s, "clip", "clipped"));
  block.bus_bytes = block_bytes;
  block.packets = 1;
  block.stream_bits = (block_bytes - stream::kHeaderBytes) * 8;
  const uint64_t expected = packet(16) + packet(8 + 128) + packet(8 + 48) +
                            TimeBatch(config, block).cycles() + packet(16) +
                            packet(8) + DrawFillLatency(config);
  EXPECT_EQ(U(Stat(s, "timing", "frame_cycles")), expected);
  EXPECT_EQ(U(Stat(s, "timing", "fill_cycles")), DrawFillLatency(config));
  const BatchTiming t = TimeBatch(config, block);
  EXPECT_EQ(U(Stat(s, "transform", "issues")), t.transform.issues);
  EXPECT_EQ(U(Stat(s, "divide", "issues")), t.divide.issues);
  EXPECT_DOUBLE_EQ(Stat(s, "transform", "lane_occupancy"),
                   double(t.transform.active_lanes) /
                       double(t.transform.issued_lanes));
  EXPECT_DOUBLE_EQ(Stat(s, "transform", "bit_utilisation"),
                   double(t.transform.operand_bits) /
                       double(t.transform.issued_bits));
  EXPECT_EQ(U(Stat(s, "timing",
                   std::string(ToString(t.bottleneck())) + "_bound_batches")),
            1u);
}

TEST(ChipStatistics, CountersResetAfterEndFrame) {
  const Frame frame;
  StreamEncoder enc;
  frame.Encode(enc);
  Chip chip{ChipConfig()};
  ASSERT_TRUE(ExecuteStream(chip, enc).ok());
  EXPECT_EQ(chip.stats().bus.total_bytes(), 0u);
  EXPECT_EQ(chip.stats().transform.vertices.value(), 0u);
  EXPECT_EQ(chip.stats().timing.frame_cycles.value(), 0u);
  EXPECT_EQ(chip.stats().baseline.bus_bytes.value(), 0u);

  // A second, smaller frame (the transform and viewport are still set): its
  // statistics and output are its own.
  StreamEncoder second;
  second.Begin();
  second.VertexBlockFixed(10, 5, frame.v10.q[0].data(), frame.v10.q[1].data(),
                          frame.v10.q[2].data());
  second.Draw(5, 0);
  // Before kEndFrame the counters run and the last frame is unchanged.
  ASSERT_TRUE(ExecuteStream(chip, second).ok());
  EXPECT_EQ(chip.frames_completed(), 1u);
  EXPECT_EQ(chip.stats().transform.vertices.value(), 5u);
  EXPECT_EQ(chip.last_frame_output().vertex_count(), 977u);
  StreamEncoder end;
  end.Begin();
  end.EndFrame();
  ASSERT_TRUE(ExecuteStream(chip, end).ok());
  EXPECT_EQ(chip.frames_completed(), 2u);
  const std::vector<StatValue>& s = chip.last_frame_stats();
  EXPECT_EQ(U(Stat(s, "bus", "total_bytes")),
            second.bytes().size() + end.bytes().size());
  EXPECT_EQ(U(Stat(s, "transform", "vertices")), 5u);
  EXPECT_EQ(U(Stat(s, "timing", "draws")), 1u);
  EXPECT_EQ(chip.last_frame_output().vertex_count(), 5u);
  ASSERT_EQ(chip.last_frame_output().draws.size(), 1u);
  EXPECT_EQ(chip.last_frame_output().draws[0].first_vertex, 0u);
  Expected e;
  AppendFixed(frame.m1, frame.vp, 10, frame.v10, 0, 5, &e);
  EXPECT_EQ(Head(chip.last_frame_output().x, 5), e.x);
  EXPECT_EQ(Head(chip.last_frame_output().y, 5), e.y);
}

TEST(ChipStatistics, SameStreamGivesTheSameStatisticsBitForBit) {
  const Frame frame;
  StreamEncoder enc;
  frame.Encode(enc);
  Chip a{ChipConfig()}, b{ChipConfig()};
  ASSERT_TRUE(ExecuteStream(a, enc).ok());
  const std::vector<StatValue> first = a.last_frame_stats();
  const FrameOutput first_output = a.last_frame_output();
  ASSERT_TRUE(ExecuteStream(a, enc).ok());  // again on the same chip
  ASSERT_TRUE(ExecuteStream(b, enc).ok());  // and on another
  for (const Chip* chip : {&a, &b}) {
    const std::vector<StatValue>& again = chip->last_frame_stats();
    ASSERT_EQ(again.size(), first.size());
    for (size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(again[i].group, first[i].group);
      EXPECT_EQ(again[i].name, first[i].name);
      EXPECT_EQ(std::bit_cast<uint64_t>(again[i].value),
                std::bit_cast<uint64_t>(first[i].value))
          << first[i].group << "." << first[i].name;
    }
    const FrameOutput& out = chip->last_frame_output();
    const size_t n = first_output.vertex_count();
    ASSERT_EQ(out.vertex_count(), n);
    EXPECT_EQ(Head(out.x, n), Head(first_output.x, n));
    EXPECT_EQ(Head(out.y, n), Head(first_output.y, n));
    EXPECT_EQ(Head(out.z, n), Head(first_output.z, n));
    EXPECT_EQ(Head(out.w, n), Head(first_output.w, n));
    EXPECT_EQ(Head(out.clipped, n), Head(first_output.clipped, n));
  }
}

// ------------------------------------------------------ semantic errors --

// The message starts with the offset and contains each of `parts`.
void ExpectErrorAt(const Status& s, size_t offset,
                   const std::vector<std::string>& parts) {
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("stream offset " + std::to_string(offset) + ": ", 0),
            0u)
      << s.message();
  for (const std::string& part : parts) {
    EXPECT_NE(s.message().find(part), std::string::npos)
        << "'" << part << "' not in: " << s.message();
  }
}

TEST(ChipSemanticErrors, VertexBlockBeforeTransformOrViewport) {
  double m[16];
  ViewMatrix(0, m);
  const Vertices v = MakeVertices(m, 8, 4, 5);
  {
    StreamEncoder enc;
    enc.Begin();
    const size_t at = enc.bytes().size();
    enc.VertexBlockFixed(8, 4, v.q[0].data(), v.q[1].data(), v.q[2].data());
    Chip chip{ChipConfig()};
    ExpectErrorAt(ExecuteStream(chip, enc), at, {"vertex block before"});
  }
  {
    StreamEncoder enc;
    enc.Begin();
    enc.SetTransform(m);
    const size_t at = enc.bytes().size();
    enc.VertexBlockFloat(4, v.f[0].data(), v.f[1].data(), v.f[2].data());
    Chip chip{ChipConfig()};
    ExpectErrorAt(ExecuteStream(chip, enc), at, {"vertex block before"});
  }
  {
    StreamEncoder enc;
    enc.Begin();
    SetViewport(enc, {0, 0, 8, 8, 0, 1});
    const size_t at = enc.bytes().size();
    enc.VertexBlockFixed(8, 4, v.q[0].data(), v.q[1].data(), v.q[2].data());
    Chip chip{ChipConfig()};
    ExpectErrorAt(ExecuteStream(chip, enc), at, {"vertex block before"});
  }
}

class ChipDrawErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    ViewMatrix(0, m_);
    v_ = MakeVertices(m_, 8, 10, 6);
    enc_.Begin();
    enc_.SetTransform(m_);
    SetViewport(enc_, {0, 0, 8, 8, 0, 1});
    enc_.VertexBlockFixed(8, 10, v_.q[0].data(), v_.q[1].data(),
                          v_.q[2].data());
  }
  double m_[16];
  Vertices v_;
  StreamEncoder enc_;
  Chip chip_{ChipConfig()};
};

TEST_F(ChipDrawErrors, VertexCountMismatch) {
  const size_t at = enc_.bytes().size();
  enc_.Draw(11, 0);
  ExpectErrorAt(ExecuteStream(chip_, enc_), at,
                {"draw of 11 vertices", "sent 10"});
}

TEST_F(ChipDrawErrors, IndexCountMismatch) {
  const uint32_t indices[3] = {0, 1, 2};
  enc_.IndexBlock(4, 0, 3, indices);
  const size_t at = enc_.bytes().size();
  enc_.Draw(10, 6);
  ExpectErrorAt(ExecuteStream(chip_, enc_), at, {"6 indices", "sent 3"});
}

TEST_F(ChipDrawErrors, IndexOutOfRange) {
  const uint32_t indices[3] = {0, 9, 10};  // 10 is one past the last vertex
  enc_.IndexBlock(4, 0, 3, indices);
  const size_t at = enc_.bytes().size();
  enc_.Draw(10, 3);
  ExpectErrorAt(ExecuteStream(chip_, enc_), at,
                {"index 10 out of range", "10 vertices"});
}

TEST_F(ChipDrawErrors, LastValidIndexIsAccepted) {
  const uint32_t indices[3] = {0, 9, 9};
  enc_.IndexBlock(4, 0, 3, indices);
  enc_.Draw(10, 3);
  enc_.EndFrame();
  EXPECT_TRUE(ExecuteStream(chip_, enc_).ok());
  EXPECT_EQ(chip_.last_frame_output().vertex_count(), 10u);
}

}  // namespace
}  // namespace vpsim
