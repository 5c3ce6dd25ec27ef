// Tests of spatial coherence on the chip (§5.1, kSpatialBlock): the same
// raws sent as a node centre plus deltas give bit for bit the outputs of a
// kVertexBlock, at every width, for deltas up to n + 1 bits and for the
// LIMIT form (delta width 0); TransformFixedFromCentre equals TransformFixed;
// bus bytes by category add up; a centre + delta beyond n bits is an error
// naming the offset.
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
#include "chip_model/transform_unit.h"
#include "core/fixed_point.h"
#include "core/stats.h"
#include "driver/stream_encoder.h"
#include "tests/chip_model/chip_test_util.h"

namespace vpsim {
namespace {

using chip_test::Stat;

// A random perspective view of the cube [-1, 1]^3 (column-major).
void RandomView(std::mt19937_64& rng, double m[16]) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double f =
      1.0 / std::tan((25.0 + 20 * u(rng)) * std::numbers::pi / 180.0);
  const double n = 0.5, fa = 50, distance = 3 + 2 * u(rng);
  const double a = u(rng) * std::numbers::pi, c = std::cos(a), s = std::sin(a);
  const double scale = std::exp(u(rng));
  for (int i = 0; i < 16; ++i) m[i] = 0;
  // Rotation about y, a scale, then the frustum at `distance`.
  const double r[3][3] = {{c, 0, s}, {0, 1, 0}, {-s, 0, c}};
  for (int col = 0; col < 3; ++col) {
    m[4 * col + 0] = f * scale * r[0][col];
    m[4 * col + 1] = f * scale * r[1][col];
    m[4 * col + 2] = -(fa + n) / (fa - n) * scale * r[2][col];
    m[4 * col + 3] = -scale * r[2][col];
  }
  m[12] = f * 0.3 * u(rng);
  m[13] = f * 0.3 * u(rng);
  m[14] = (fa + n) / (fa - n) * distance - 2 * fa * n / (fa - n);
  m[15] = distance;
}

struct Block {
  std::vector<int32_t> q[3];
};

// Vertices of a block clustered around a random point (as an octree node's
// are), sometimes spanning the whole n-bit range (deltas of n + 1 bits), and
// sometimes all equal (delta width 0).
Block RandomBlock(std::mt19937_64& rng, int n, size_t count) {
  Block b;
  const uint64_t kind = rng() % 4;
  const int64_t lo = MinRaw(n), hi = MaxRaw(n);
  for (int a = 0; a < 3; ++a) {
    const int64_t centre = lo + int64_t(rng() % uint64_t(hi - lo + 1));
    const int64_t spread = kind == 0   ? 0
                           : kind == 1 ? hi - lo
                                       : int64_t(rng() % 64);
    for (size_t i = 0; i < count; ++i) {
      int64_t v =
          kind == 1
              ? (i % 2 == 0 ? lo : hi)
              : centre +
                    (spread == 0
                         ? 0
                         : int64_t(rng() % uint64_t(2 * spread + 1)) - spread);
      v = std::clamp(v, lo, hi);
      b.q[a].push_back(int32_t(v));
    }
  }
  return b;
}

// The driver's rule (driver.cpp, EncodeSpatial): centre = midpoint, deltas
// at the fewest bits that hold them, a plain block where they would need
// more than the format's min(n + 1, 32).
void EncodeSpatial(StreamEncoder& enc, int n, const Block& b,
                   int* delta_bits_out) {
  int32_t centre[3];
  std::vector<int32_t> d[3];
  int64_t d_lo = 0, d_hi = 0;
  for (int a = 0; a < 3; ++a) {
    const auto [lo, hi] = std::minmax_element(b.q[a].begin(), b.q[a].end());
    centre[a] = int32_t((int64_t(*lo) + int64_t(*hi)) >> 1);
    // In 64 bits: a 33-bit delta (the fallback below) would overflow int32.
    for (int32_t v : b.q[a]) d[a].push_back(int32_t(int64_t(v) - centre[a]));
    d_lo = std::min<int64_t>(d_lo, int64_t(*lo) - centre[a]);
    d_hi = std::max<int64_t>(d_hi, int64_t(*hi) - centre[a]);
  }
  int delta_bits = 0;
  if (d_lo != 0 || d_hi != 0) {
    delta_bits = 1;
    while (!(FitsSigned(d_lo, delta_bits) && FitsSigned(d_hi, delta_bits)))
      ++delta_bits;
  }
  *delta_bits_out = delta_bits;
  if (delta_bits > std::min(n + 1, 32)) {
    // 33-bit deltas (32-bit vertices spanning their range): a plain block.
    enc.VertexBlockFixed(n, b.q[0].size(), b.q[0].data(), b.q[1].data(),
                         b.q[2].data());
    return;
  }
  enc.SpatialBlock(n, delta_bits, centre, b.q[0].size(), d[0].data(),
                   d[1].data(), d[2].data());
}

class SpatialBlockWidth : public ::testing::TestWithParam<int> {};

TEST_P(SpatialBlockWidth, OutputsEqualThePlainBlockBitForBit) {
  const int n = GetParam();
  std::mt19937_64 rng(500 + uint64_t(n));
  int widths_seen_max = 0, limit_blocks = 0;
  for (int trial = 0; trial < 12; ++trial) {
    double m[16];
    RandomView(rng, m);
    StreamEncoder plain, spatial;
    for (StreamEncoder* e : {&plain, &spatial}) {
      e->Begin();
      e->SetTransform(m);
      e->SetViewport(0, 0, 1024, 768, 0, 1);
    }
    size_t vertices = 0;
    for (int block = 0; block < 6; ++block) {
      const size_t count = 1 + rng() % 80;
      const Block b = RandomBlock(rng, n, count);
      plain.VertexBlockFixed(n, count, b.q[0].data(), b.q[1].data(),
                             b.q[2].data());
      int delta_bits = 0;
      EncodeSpatial(spatial, n, b, &delta_bits);
      widths_seen_max = std::max(widths_seen_max, delta_bits);
      limit_blocks += delta_bits == 0;
      vertices += count;
    }
    for (StreamEncoder* e : {&plain, &spatial}) {
      e->Draw(uint32_t(vertices), 0);
      e->EndFrame();
    }
    Chip a{ChipConfig()}, b{ChipConfig()};
    ASSERT_TRUE(a.Execute(plain.bytes().data(), plain.bytes().size()).ok());
    const Status s = b.Execute(spatial.bytes().data(), spatial.bytes().size());
    ASSERT_TRUE(s.ok()) << s.message();
    const FrameOutput& x = a.last_frame_output();
    const FrameOutput& y = b.last_frame_output();
    ASSERT_EQ(x.vertex_count(), vertices);
    ASSERT_EQ(y.vertex_count(), vertices);
    for (size_t i = 0; i < vertices; ++i) {
      ASSERT_EQ(x.clipped[i], y.clipped[i])
          << "trial " << trial << " vertex " << i;
      ASSERT_EQ(x.x[i], y.x[i]) << "trial " << trial << " vertex " << i;
      ASSERT_EQ(x.y[i], y.y[i]) << "trial " << trial << " vertex " << i;
      ASSERT_EQ(x.z[i], y.z[i]) << "trial " << trial << " vertex " << i;
      ASSERT_EQ(x.w[i], y.w[i]) << "trial " << trial << " vertex " << i;
      ASSERT_EQ(x.bits[i], y.bits[i]);
    }
    // The categories add up to the stream, and agree with the encoder.
    const std::vector<StatValue>& st = b.last_frame_stats();
    EXPECT_EQ(uint64_t(Stat(st, "bus", "total_bytes")), spatial.bytes().size());
    EXPECT_EQ(uint64_t(Stat(st, "bus", "position_bytes")),
              spatial.counts().positions);
    EXPECT_EQ(uint64_t(Stat(st, "bus", "precision_header_bytes")),
              spatial.counts().precision_headers);
    EXPECT_EQ(uint64_t(Stat(st, "bus", "padding_bytes")),
              spatial.counts().padding);
    EXPECT_LE(uint64_t(Stat(st, "coherence", "spatial_blocks")), 6u);
  }
  // The trials reached the widest deltas and the LIMIT form.
  EXPECT_EQ(widths_seen_max, n + 1);
  EXPECT_GT(limit_blocks, 0);
}

INSTANTIATE_TEST_SUITE_P(Bits, SpatialBlockWidth, ::testing::Range(2, 33),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return "bits" + std::to_string(param_info.param);
                         });

TEST(TransformFixedFromCentre, EqualsTransformFixedForAnyCentre) {
  std::mt19937_64 rng(9);
  for (int n : {2, 5, 12, 24, 31, 32}) {
    double m[16];
    RandomView(rng, m);
    const FixedTransform t = QuantizeTransform(m, n);
    constexpr size_t kCount = 50;
    std::vector<int32_t> q[3], d[3];
    int32_t centre[3];
    for (int a = 0; a < 3; ++a) {
      // Any n-bit centre, even one far from the vertices: the modular sums
      // still come out exact. (At 32 bits the deltas must fit int32, the
      // format's widest field: vertices and centre within half the range.)
      const int64_t lo = n == 32 ? MinRaw(n) / 2 : MinRaw(n);
      const int64_t hi = n == 32 ? MaxRaw(n) / 2 : MaxRaw(n);
      centre[a] = int32_t(a == 0 ? lo : hi);
      for (size_t i = 0; i < kCount; ++i) {
        const int64_t v = lo + int64_t(rng() % uint64_t(hi - lo + 1));
        q[a].push_back(int32_t(v));
        d[a].push_back(int32_t(v - centre[a]));  // within n + 1 bits
      }
    }
    std::vector<int64_t> c1[4], c2[4];
    for (int r = 0; r < 4; ++r) {
      c1[r].resize(kCount);
      c2[r].resize(kCount);
    }
    const int64_t l1 = TransformFixed(
        t, kCount, q[0].data(), q[1].data(), q[2].data(),
        {c1[0].data(), c1[1].data(), c1[2].data(), c1[3].data()});
    const int64_t l2 = TransformFixedFromCentre(
        t, centre, kCount, d[0].data(), d[1].data(), d[2].data(),
        {c2[0].data(), c2[1].data(), c2[2].data(), c2[3].data()});
    EXPECT_EQ(l1, l2);
    for (int r = 0; r < 4; ++r)
      EXPECT_EQ(c1[r], c2[r]) << "n " << n << " row " << r;
  }
}

TEST(ChipSpatialBlock, CentrePlusDeltaBeyondTheVertexBitsIsAnError) {
  // The encoder CHECKs this, so the packet is made by hand: 4-bit vertices,
  // centre x = 7, a 3-bit delta of +1 for vertex 1.
  StreamEncoder enc;
  enc.Begin();
  double m[16] = {};
  m[0] = m[5] = m[10] = m[15] = 1;
  enc.SetTransform(m);
  enc.SetViewport(0, 0, 64, 64, 0, 1);
  const int32_t centre[3] = {6, 0, 0};
  const int32_t dx[2] = {0, 1}, dy[2] = {0, 0}, dz[2] = {0, 0};
  const size_t at = enc.bytes().size();
  enc.SpatialBlock(4, 3, centre, 2, dx, dy, dz);
  std::vector<uint8_t> bytes = enc.bytes();
  bytes[at + 8 + 8] = 7;  // centre x: 6 -> 7, so vertex 1's x is 8
  Chip chip{ChipConfig()};
  const Status s = chip.Execute(bytes.data(), bytes.size());
  ASSERT_FALSE(s.ok());
  const std::string expected = "stream offset " +
                               std::to_string(at + 8 + 20 + 1) +
                               ": kSpatialBlock vertex 1 coordinate 0";
  EXPECT_EQ(s.message().rfind(expected, 0), 0u) << s.message();
}

}  // namespace
}  // namespace vpsim
