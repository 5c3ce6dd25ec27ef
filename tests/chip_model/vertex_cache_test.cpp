// Tests of chip_model/vertex_cache.h and the Chip's index-driven fetch
// (vertex_fetch = indexed): the FIFO at its boundaries (empty, a hit and a
// miss, full at exactly N insertions, the entry evicted by the N-th
// insertion after it and not the (N-1)-th, FIFO not LRU), and on the chip:
// outputs bit-identical to stream fetch, hits skipping transform, misses
// charged in kIndexedBatch items that both timing models time, resident
// index buffers, and a timing event at N-1 and N cycles.
#include "chip_model/vertex_cache.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "chip_model/chip.h"
#include "chip_model/chip_config.h"
#include "chip_model/cycle_model.h"
#include "chip_model/timing_model.h"
#include "core/stats.h"
#include "driver/stream_encoder.h"
#include "tests/chip_model/chip_test_util.h"

namespace vpsim {
namespace {

using chip_test::Stat;
using chip_test::ViewMatrix;

// ------------------------------------------------------- VertexCache --

TEST(VertexCache, EmptyThenAMissThenAHit) {
  VertexCache cache(4);
  EXPECT_TRUE(cache.empty());
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_FALSE(cache.Access(7));  // miss: inserted
  EXPECT_FALSE(cache.empty());
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_TRUE(cache.Access(7));   // hit
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.size(), 1u);    // a hit inserts nothing
  cache.Clear();
  EXPECT_TRUE(cache.empty());
  EXPECT_FALSE(cache.Access(7));  // a cleared cache forgets
}

TEST(VertexCache, FullAtExactlyNInsertionsAndEvictionByTheNth) {
  for (int n : {1, 2, 16, 32}) {
    SCOPED_TRACE(n);
    VertexCache cache(n);
    EXPECT_FALSE(cache.Access(0));
    // N-1 more insertions: full, and vertex 0 is still resident.
    for (int i = 1; i < n; ++i) {
      EXPECT_FALSE(cache.full());
      EXPECT_FALSE(cache.Access(uint32_t(i)));
    }
    EXPECT_TRUE(cache.full());
    EXPECT_EQ(cache.size(), size_t(n));
    EXPECT_TRUE(cache.Access(0));
    // The N-th insertion after 0 evicts it; the cache stays full.
    EXPECT_FALSE(cache.Access(uint32_t(n)));
    EXPECT_TRUE(cache.full());
    EXPECT_EQ(cache.size(), size_t(n));
    EXPECT_FALSE(cache.Access(0));
    EXPECT_EQ(cache.hits(), 1u);
    EXPECT_EQ(cache.misses(), uint64_t(n) + 2);
  }
}

TEST(VertexCache, FifoNotLruAndCounts) {
  // With 2 entries, 0 1 0 2 0: the second 0 hits but does not refresh, so
  // 2 evicts 0 and the third 0 misses.
  VertexCache cache(2);
  for (uint32_t v : {0u, 1u, 0u, 2u, 0u}) cache.Access(v);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 4u);
  const std::vector<uint32_t> strip = {0, 1, 2, 1, 2, 3, 2, 3, 4};
  const VertexCacheCounts c = CountVertexCache(strip, 16);
  EXPECT_EQ(c.misses, 5u);
  EXPECT_EQ(c.hits, 4u);
  EXPECT_EQ(CountVertexCache({}, 16).misses, 0u);
  // Large, sparse indices grow the table, not the cache.
  VertexCache big(3);
  EXPECT_FALSE(big.Access(1000000));
  EXPECT_TRUE(big.Access(1000000));
  EXPECT_EQ(big.size(), 1u);
}

// ------------------------------------------------- Chip, indexed fetch --

// One frame, one indexed draw of `count` random vertices at each width in
// `widths` (one block each), drawn with `indices`; partly outside the view.
std::vector<uint8_t> IndexedFrame(const std::vector<int>& widths, size_t count,
                                  const std::vector<uint32_t>& indices, bool resident = false) {
  std::mt19937 rng(11);
  StreamEncoder enc;
  enc.Begin();
  double m[16];
  ViewMatrix(0.8, m);
  enc.SetTransform(m);
  enc.SetViewport(0, 0, 640, 480, 0, 1);
  uint32_t sent = 0;
  for (int bits : widths) {
    std::vector<int32_t> q[3];
    if (bits == 0) {
      std::uniform_real_distribution<float> u(-1, 1);
      std::vector<float> f[3];
      for (auto& a : f) {
        a.resize(count);
        for (float& x : a) x = u(rng);
      }
      enc.VertexBlockFloat(count, f[0].data(), f[1].data(), f[2].data());
    } else {
      const int32_t max = (int32_t(1) << (bits - 1)) - 1;
      std::uniform_int_distribution<int32_t> raw(-max, max);
      for (auto& a : q) {
        a.resize(count);
        for (int32_t& x : a) x = raw(rng);
      }
      enc.VertexBlockFixed(bits, count, q[0].data(), q[1].data(), q[2].data());
    }
    sent += uint32_t(count);
  }
  const int index_bits = 32 - std::countl_zero(sent);
  if (resident) {
    enc.IndexBuffer(3, index_bits, 0, indices.size(), indices.data());
    enc.DrawResident(sent, 3, 0, uint32_t(indices.size()), 0);
  } else {
    enc.IndexBlock(index_bits, 0, indices.size(), indices.data());
    enc.Draw(sent, uint32_t(indices.size()));
  }
  enc.EndFrame();
  return enc.bytes();
}

ChipConfig Indexed(int entries) {
  ChipConfig c;
  c.vertex_fetch = "indexed";
  c.vertex_cache_entries = entries;
  std::string error;
  EXPECT_TRUE(c.Validate(&error)) << error;
  return c;
}

std::vector<uint32_t> RandomIndices(size_t n, uint32_t vertices, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> index(0, vertices - 1);
  std::vector<uint32_t> out(n);
  for (uint32_t& i : out) i = index(rng);
  return out;
}

void ExpectSameOutputs(const Chip& a, const Chip& b) {
  const FrameOutput& x = a.last_frame_output();
  const FrameOutput& y = b.last_frame_output();
  ASSERT_EQ(x.vertex_count(), y.vertex_count());
  for (size_t i = 0; i < x.vertex_count(); ++i) {
    ASSERT_EQ(std::bit_cast<uint64_t>(x.x[i]), std::bit_cast<uint64_t>(y.x[i])) << i;
    ASSERT_EQ(std::bit_cast<uint64_t>(x.y[i]), std::bit_cast<uint64_t>(y.y[i])) << i;
    ASSERT_EQ(std::bit_cast<uint64_t>(x.z[i]), std::bit_cast<uint64_t>(y.z[i])) << i;
    ASSERT_EQ(std::bit_cast<uint64_t>(x.w[i]), std::bit_cast<uint64_t>(y.w[i])) << i;
    ASSERT_EQ(x.clipped[i], y.clipped[i]) << i;
  }
  EXPECT_EQ(x.indices, y.indices);
}

uint64_t ItemVertices(const std::vector<FrameWorkItem>& items, FrameWorkItem::Kind kind) {
  uint64_t n = 0;
  for (const FrameWorkItem& i : items) n += i.kind == kind ? i.work.vertices : 0;
  return n;
}

TEST(IndexedFetch, HitsSkipTransformAndOutputsAreBitIdentical) {
  // Vertices 0..3 of 8, indices 0 1 2 | 2 1 3 | 0 3 1: with 16 entries only
  // the first use of each of 0..3 misses; 4..7 are never transformed.
  const std::vector<uint32_t> indices = {0, 1, 2, 2, 1, 3, 0, 3, 1};
  for (bool resident : {false, true}) {
    SCOPED_TRACE(resident ? "resident" : "index block");
    const std::vector<uint8_t> stream = IndexedFrame({12}, 8, indices, resident);
    for (Fidelity fidelity : {Fidelity::kApproximate, Fidelity::kCycle}) {
      SCOPED_TRACE(ToString(fidelity));
      Chip stream_fetch(ChipConfig(), fidelity), indexed(Indexed(16), fidelity);
      ASSERT_TRUE(stream_fetch.Execute(stream.data(), stream.size()).ok());
      ASSERT_TRUE(indexed.Execute(stream.data(), stream.size()).ok());
      ExpectSameOutputs(stream_fetch, indexed);
      const std::vector<StatValue>& s = stream_fetch.last_frame_stats();
      const std::vector<StatValue>& x = indexed.last_frame_stats();
      EXPECT_EQ(Stat(s, "transform", "vertices"), 8.0);
      EXPECT_EQ(Stat(x, "transform", "vertices"), 4.0);
      EXPECT_EQ(Stat(x, "vertex_cache", "misses"), 4.0);
      EXPECT_EQ(Stat(x, "vertex_cache", "hits"), 5.0);
      EXPECT_EQ(Stat(x, "vertex_cache", "indexed_draws"), 1.0);
      EXPECT_EQ(Stat(s, "vertex_cache", "misses"), 0.0);  // stream fetch: not walked
      // The same bytes cross the bus; the transform did half the work.
      EXPECT_EQ(Stat(x, "bus", "total_bytes"), Stat(s, "bus", "total_bytes"));
      EXPECT_EQ(Stat(x, "transform", "issues"), 6.0);  // 48 MACs, 16-bit lanes, 8 per issue
      EXPECT_EQ(Stat(s, "transform", "issues"), 12.0);
      const std::vector<FrameWorkItem>& work = indexed.last_frame_work();
      EXPECT_EQ(ItemVertices(work, FrameWorkItem::Kind::kVertexBlock), 0u);
      EXPECT_EQ(ItemVertices(work, FrameWorkItem::Kind::kIndexedBatch), 4u);
      for (const FrameWorkItem& i : work) {
        if (i.kind == FrameWorkItem::Kind::kDraw) {
          EXPECT_EQ(i.cache_hits, 5u);
          EXPECT_EQ(i.cache_misses, 4u);
        }
      }
    }
  }
}

TEST(IndexedFetch, EvictionAtTheCacheSizeCostsATransform) {
  // 0 1 2 3 0 with 4 entries hits; with 3 entries 0 was evicted by 3.
  const std::vector<uint32_t> indices = {0, 1, 2, 3, 0, 0, 0};
  const std::vector<uint8_t> stream = IndexedFrame({16}, 4, indices);
  Chip four(Indexed(4)), three(Indexed(3));
  ASSERT_TRUE(four.Execute(stream.data(), stream.size()).ok());
  ASSERT_TRUE(three.Execute(stream.data(), stream.size()).ok());
  EXPECT_EQ(Stat(four.last_frame_stats(), "vertex_cache", "misses"), 4.0);
  EXPECT_EQ(Stat(four.last_frame_stats(), "vertex_cache", "hits"), 3.0);
  EXPECT_EQ(Stat(three.last_frame_stats(), "vertex_cache", "misses"), 5.0);
  EXPECT_EQ(Stat(three.last_frame_stats(), "vertex_cache", "hits"), 2.0);
  EXPECT_EQ(Stat(three.last_frame_stats(), "transform", "vertices"), 5.0);
}

// The frame's statistics are what both models give over the recorded
// items, the misses are what the cycle model outputs, and the float32
// baseline walks the same misses.
TEST(IndexedFetch, BothTimingModelsChargeTheMisses) {
  const uint32_t vertices = 3 * 300;
  const std::vector<uint32_t> indices = RandomIndices(3000, vertices, 4);
  const std::vector<uint8_t> stream = IndexedFrame({9, 14, 0}, 300, indices);
  const ChipConfig c = Indexed(16);
  Chip approximate(c, Fidelity::kApproximate), cycle(c, Fidelity::kCycle);
  ASSERT_TRUE(approximate.Execute(stream.data(), stream.size()).ok());
  ASSERT_TRUE(cycle.Execute(stream.data(), stream.size()).ok());
  ExpectSameOutputs(approximate, cycle);
  const std::vector<StatValue>& a = approximate.last_frame_stats();
  const std::vector<StatValue>& y = cycle.last_frame_stats();
  const std::vector<FrameWorkItem>& work = approximate.last_frame_work();
  const VertexCacheCounts counts = CountVertexCache(indices, 16);
  EXPECT_EQ(Stat(a, "vertex_cache", "misses"), double(counts.misses));
  EXPECT_EQ(Stat(a, "transform", "vertices"), double(counts.misses));
  const FrameTiming replay = TimeFrameApproximate(c, work);
  EXPECT_EQ(Stat(a, "timing", "frame_cycles"), double(replay.frame_cycles));
  EXPECT_EQ(Stat(a, "float32_baseline", "frame_cycles"),
            double(TimeFrameApproximate(c, work, true).frame_cycles));
  for (int s = 0; s < kStageCount; ++s) {
    const std::string stage = ToString(static_cast<Stage>(s));
    EXPECT_EQ(Stat(a, "timing", stage + "_cycles"), double(replay.stage_busy_cycles[s]));
  }
  // Batches of one width, at most batch_vertices, no bus bytes of their own.
  for (const FrameWorkItem& i : work) {
    if (i.kind != FrameWorkItem::Kind::kIndexedBatch) continue;
    EXPECT_LE(i.work.vertices, uint64_t(c.batch_vertices));
    EXPECT_EQ(i.work.bus_bytes, 0u);
    EXPECT_EQ(i.work.packets, 0u);
    EXPECT_EQ(i.work.stream_bits, (i.work.bits == 0 ? 96u : 3u * i.work.bits) * i.work.vertices);
    EXPECT_EQ(i.baseline.vertices, i.work.vertices);
    EXPECT_EQ(i.baseline.bits, 0);
  }
  const std::span<const uint8_t> flags(cycle.last_frame_output().clipped.data(),
                                       cycle.last_frame_output().vertex_count());
  const CycleTiming t = RunCycleModel(c, cycle.last_frame_work(), flags);
  EXPECT_EQ(t.vertices_out, counts.misses);
  EXPECT_EQ(Stat(y, "timing", "frame_cycles"), double(t.timing.frame_cycles));
  EXPECT_EQ(Stat(y, "cycle_model", "approximate_frame_cycles"), Stat(a, "timing", "frame_cycles"));
  // Divided vertices: the misses inside the view volume.
  uint64_t divided = 0;
  for (const FrameWorkItem& i : work) divided += i.work.divided;
  const FrameOutput& o = approximate.last_frame_output();
  uint64_t expected = 0;
  VertexCache walk(16);
  for (uint32_t i : indices) expected += !walk.Access(i) && o.clipped[i] == 0;
  EXPECT_EQ(divided, expected);
  EXPECT_GT(expected, 0u);
  EXPECT_LT(expected, counts.misses);  // some misses are clipped
}

// An indexed batch's fetch re-reads its misses' packed bits at
// unpack_bits_per_cycle: 8 misses of 16 bits are 384 bits, 3 cycles of 128;
// the ninth is the 4th cycle, in both models.
TEST(IndexedFetch, RereadAtNMinusOneAndNCycles) {
  ChipConfig c = Indexed(16);
  c.bus_megabytes_per_second = 100000;  // the bus never binds
  c.simd_mac_issues_per_cycle = 8;      // nor the transform
  c.output_vertices_per_cycle = 8;
  c.reciprocal_issues_per_cycle = 8;
  for (uint64_t misses : {8u, 9u}) {
    SCOPED_TRACE(misses);
    std::vector<uint32_t> indices;
    for (uint32_t i = 0; i < misses; ++i) indices.push_back(i);
    const std::vector<uint8_t> stream = IndexedFrame({16}, misses, indices);
    Chip chip(c, Fidelity::kCycle);
    ASSERT_TRUE(chip.Execute(stream.data(), stream.size()).ok());
    const uint64_t expected = misses == 8 ? 3 : 4;
    for (const FrameWorkItem& i : chip.last_frame_work()) {
      if (i.kind != FrameWorkItem::Kind::kIndexedBatch) continue;
      EXPECT_EQ(TimeBatch(c, i.work).stage_cycles[int(Stage::kFetch)], expected);
      const CycleTiming alone = RunCycleModel(c, std::vector<FrameWorkItem>{i});
      EXPECT_EQ(alone.timing.stage_busy_cycles[int(Stage::kFetch)], expected);
      EXPECT_EQ(alone.timing.stage_busy_cycles[int(Stage::kBus)], 0u);
      EXPECT_EQ(alone.timing.stage_busy_cycles[int(Stage::kCommand)], 0u);
      EXPECT_EQ(alone.vertices_out, misses);
    }
  }
}

// A long indexed stream: both models within 1% (the issue's target).
TEST(IndexedFetch, ModelsAgreeOnALongIndexedDraw) {
  // A triangle-strip-like walk: each new vertex is used by three triangles.
  const uint32_t vertices = 4000;
  std::vector<uint32_t> indices;
  for (uint32_t v = 0; v + 2 < vertices; ++v) {
    for (uint32_t k : {v, v + 1, v + 2}) indices.push_back(k);
  }
  std::vector<int> widths(vertices / 250, 13);
  const std::vector<uint8_t> stream = IndexedFrame(widths, 250, indices);
  for (const char* name : {"geforce2", "pci"}) {
    SCOPED_TRACE(name);
    ChipConfig c = Indexed(16);
    if (std::string(name) == "pci") c.bus_megabytes_per_second = 133;
    Chip chip(c, Fidelity::kCycle);
    ASSERT_TRUE(chip.Execute(stream.data(), stream.size()).ok());
    const double error = Stat(chip.last_frame_stats(), "cycle_model", "approximate_error");
    EXPECT_LT(std::fabs(error), 0.01) << error;
    EXPECT_EQ(Stat(chip.last_frame_stats(), "vertex_cache", "misses"), double(vertices));
  }
}

}  // namespace
}  // namespace vpsim
