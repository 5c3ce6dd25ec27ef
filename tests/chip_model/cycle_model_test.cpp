// Tests of chip_model/cycle_model.h and the Chip's fidelity selection: the
// timing rules at their boundaries (a FIFO exactly full and one more, an entry
// at latency N-1 and N, a packet of k bursts and one byte more, an empty input
// that idles, a full output that stalls), determinism, agreement with the
// approximate model on steady-state streams where both should give the same
// throughput, and identical output vertices in both fidelities.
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
#include "chip_model/fidelity.h"
#include "chip_model/timing_model.h"
#include "core/stats.h"
// The encoder's definitions are compiled into chip_model_tests by
// chip_test.cpp (see there); this file needs only its declarations.
#include "driver/stream_encoder.h"
#include "tests/chip_model/chip_test_util.h"

namespace vpsim {
namespace {

using chip_test::Stat;
using chip_test::ViewMatrix;

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

ChipConfig Valid(const ChipConfig& c) {
  std::string error;
  EXPECT_TRUE(c.Validate(&error)) << error;
  return c;
}

// The float32 form of a block: count and 12 bytes per vertex.
BatchWork Block0(uint64_t vertices, uint64_t divided) {
  BatchWork w;
  w.vertices = vertices;
  w.divided = divided;
  w.bus_bytes = 8 + 4 + 12 * vertices;
  w.packets = 1;
  w.stream_bits = (4 + 12 * vertices) * 8;
  return w;
}

// A vertex block as the chip records it: header, 32-bit count, 3 * bits per
// vertex, padded to 32 bits; `divided` of the vertices inside the volume.
FrameWorkItem Block(int bits, uint64_t vertices, uint64_t divided) {
  FrameWorkItem item;
  item.kind = FrameWorkItem::Kind::kVertexBlock;
  BatchWork& w = item.work;
  w.bits = bits;
  w.vertices = vertices;
  w.divided = divided;
  const uint64_t per_vertex = bits == 0 ? 96 : 3 * uint64_t(bits);
  const uint64_t payload = 4 * CeilDiv(32 + per_vertex * vertices, 32);
  w.bus_bytes = 8 + payload;
  w.packets = 1;
  w.stream_bits = payload * 8;
  item.baseline = Block0(vertices, divided);
  return item;
}

// The same block with lighting work: `issues` lighting issues over its first
// `lit` vertices (as the lighting unit of issue 4 will record them).
FrameWorkItem LitBlock(int bits, uint64_t vertices, uint64_t divided, uint64_t lit,
                       uint64_t issues) {
  FrameWorkItem item = Block(bits, vertices, divided);
  item.work.lit_vertices = item.baseline.lit_vertices = lit;
  item.work.lighting_issues = item.baseline.lighting_issues = issues;
  return item;
}

FrameWorkItem StatePacket(uint64_t payload_bytes, FrameWorkItem::Kind kind =
                                                      FrameWorkItem::Kind::kPacket) {
  FrameWorkItem item;
  item.kind = kind;
  item.work.bus_bytes = 8 + payload_bytes;
  item.work.packets = 1;
  item.baseline = item.work;
  return item;
}

// `blocks` full batches of one draw, framed like a driver frame; each with
// `lighting_issues_per_vertex` lighting issues per vertex (0: unlit).
std::vector<FrameWorkItem> Stream(int bits, int blocks, uint64_t per_block,
                                  double divided_fraction = 1.0,
                                  double lighting_issues_per_vertex = 0) {
  std::vector<FrameWorkItem> items;
  items.push_back(StatePacket(8));    // stream begin
  items.push_back(StatePacket(128));  // transform
  items.push_back(StatePacket(48));   // viewport
  for (int b = 0; b < blocks; ++b) {
    const uint64_t divided = uint64_t(std::llround(divided_fraction * double(per_block)));
    const uint64_t issues =
        uint64_t(std::llround(lighting_issues_per_vertex * double(per_block)));
    items.push_back(issues > 0 ? LitBlock(bits, per_block, divided, per_block, issues)
                               : Block(bits, per_block, divided));
  }
  items.push_back(StatePacket(8, FrameWorkItem::Kind::kDraw));
  items.push_back(StatePacket(0));  // end frame
  return items;
}

double PercentDifference(uint64_t approximate, uint64_t cycle) {
  return 100.0 * (double(approximate) - double(cycle)) / double(cycle);
}

// ---------------------------------------------------------- VertexFifo --

TEST(VertexFifo, ExactlyFullAndOneMore) {
  for (int depth : {1, 2, 32}) {
    SCOPED_TRACE(depth);
    VertexFifo fifo(depth);
    for (int i = 0; i < depth - 1; ++i) {
      ASSERT_TRUE(fifo.CanReserve());
      fifo.Reserve();
      fifo.Push(0);
    }
    // One slot left: a reservation holds it just as an entry does.
    ASSERT_TRUE(fifo.CanReserve());
    fifo.Reserve();
    EXPECT_FALSE(fifo.CanReserve());
    fifo.Push(0);
    EXPECT_FALSE(fifo.CanReserve());
    EXPECT_EQ(fifo.size(), size_t(depth));
    fifo.Pop();
    EXPECT_TRUE(fifo.CanReserve());
  }
}

TEST(VertexFifo, EntryReadyAtLatencyNotBefore) {
  VertexFifo fifo(4);
  EXPECT_FALSE(fifo.FrontReady(0));  // empty
  const uint64_t issue = 100, latency = 7;
  fifo.Reserve();
  fifo.Push(issue + latency);
  EXPECT_FALSE(fifo.FrontReady(issue + latency - 1));
  EXPECT_TRUE(fifo.FrontReady(issue + latency));
  // In order: a later entry that is ready sooner waits behind the front.
  fifo.Reserve();
  fifo.Push(issue + 1);
  fifo.Pop();
  EXPECT_TRUE(fifo.FrontReady(issue + 1));
  fifo.Pop();
  EXPECT_FALSE(fifo.FrontReady(issue + 1000));
}

// ------------------------------------------------------- model rules --

// A bus fast enough that one packet arrives in a cycle.
ChipConfig FastBus() {
  ChipConfig c;
  c.bus_megabytes_per_second = 100000;  // 500 bytes per cycle
  c.bus_latency_cycles = 5;
  c.bus_transaction_overhead_cycles = 0;
  return Valid(c);
}

TEST(CycleModel, TransformStallsExactlyWhenItsOutputFifoIsFull) {
  // 16 four-bit vertices: the transform (32 lanes, 12 MACs each) issues all
  // of them in 6 cycles, before the first result leaves its 10-cycle
  // pipeline, so its output FIFO must hold all 16 at once.
  const std::vector<FrameWorkItem> items = {Block(4, 16, 16)};
  ChipConfig c = FastBus();
  ASSERT_EQ(TransformLatencyCycles(c), 10u);
  c.fifo_depth_vertices = 16;
  const CycleTiming fits = RunCycleModel(Valid(c), items);
  EXPECT_EQ(fits.stalled_cycles[int(Stage::kTransform)], 0u);
  EXPECT_EQ(fits.timing.stage_busy_cycles[int(Stage::kTransform)], 6u);
  c.fifo_depth_vertices = 15;
  const CycleTiming full = RunCycleModel(Valid(c), items);
  EXPECT_GT(full.stalled_cycles[int(Stage::kTransform)], 0u);
  EXPECT_GE(full.timing.frame_cycles, fits.timing.frame_cycles);
  EXPECT_EQ(full.vertices_out, 16u);
}

TEST(CycleModel, LatencyAddsExactlyItsCyclesToAOneVertexFrame) {
  const std::vector<FrameWorkItem> items = {Block(16, 1, 1)};
  ChipConfig c = FastBus();
  const uint64_t base = RunCycleModel(c, items).timing.frame_cycles;
  // Transform: 3 multiplies + add; divide: reciprocal + multiply.
  c.multiply_latency_cycles += 1;
  EXPECT_EQ(RunCycleModel(Valid(c), items).timing.frame_cycles, base + 4);
  c = FastBus();
  c.reciprocal_latency_cycles += 1;
  EXPECT_EQ(RunCycleModel(Valid(c), items).timing.frame_cycles, base + 1);
  c = FastBus();
  c.bus_latency_cycles += 3;
  EXPECT_EQ(RunCycleModel(Valid(c), items).timing.frame_cycles, base + 3);
  // A clipped vertex skips the divider's latency (it only bypasses it).
  const std::vector<FrameWorkItem> clipped = {Block(16, 1, 0)};
  EXPECT_EQ(RunCycleModel(FastBus(), clipped).timing.frame_cycles,
            base - DivideLatencyCycles(FastBus()) + 1);
}

TEST(CycleModel, BusBurstBoundary) {
  ChipConfig c;
  c.core_clock_mhz = 250.0;
  c.bus_megabytes_per_second = 1000.0;  // 4 bytes per cycle: 8 per burst
  c.bus_burst_bytes = 32;
  c.bus_transaction_overhead_cycles = 2;
  Valid(c);
  for (uint64_t k : {1u, 2u, 7u}) {
    SCOPED_TRACE(k);
    const std::vector<FrameWorkItem> exact = {StatePacket(k * 32 - 8)};
    const std::vector<FrameWorkItem> more = {StatePacket(k * 32 - 7)};
    const CycleTiming a = RunCycleModel(c, exact);
    const CycleTiming b = RunCycleModel(c, more);
    EXPECT_EQ(a.bus_bursts, k);
    EXPECT_EQ(b.bus_bursts, k + 1);
    EXPECT_EQ(a.timing.stage_busy_cycles[int(Stage::kBus)], 8 * k + 2);
    EXPECT_EQ(b.timing.stage_busy_cycles[int(Stage::kBus)], 8 * (k + 1) + 2);
    // The same as the approximate model's bus stage.
    EXPECT_EQ(a.timing.stage_busy_cycles[int(Stage::kBus)],
              TimeBatch(c, exact[0].work).stage_cycles[int(Stage::kBus)]);
    EXPECT_EQ(b.timing.frame_cycles, a.timing.frame_cycles + 8);
  }
}

TEST(CycleModel, EmptyInputIdlesAndFullOutputStalls) {
  // PCI: the bus delivers a 12-bit vertex every 7 cycles, far slower than the
  // transform takes it, so the transform idles (its input is empty) and never
  // stalls.
  ChipConfig pci;
  pci.bus_megabytes_per_second = 133;
  const CycleTiming starved = RunCycleModel(Valid(pci), Stream(12, 4, 256));
  EXPECT_GT(starved.idle_cycles[int(Stage::kTransform)],
            starved.timing.stage_busy_cycles[int(Stage::kTransform)]);
  EXPECT_EQ(starved.stalled_cycles[int(Stage::kTransform)], 0u);
  EXPECT_EQ(starved.timing.bottleneck(), Stage::kBus);
  EXPECT_EQ(starved.timing.bottleneck_batches[int(Stage::kBus)], 4u);

  // 4-bit vertices on a fast bus: the transform (2.67 vertices per cycle)
  // outruns the divider (1 per cycle), fills the FIFO between them and stalls.
  const CycleTiming fast = RunCycleModel(FastBus(), Stream(4, 4, 256));
  EXPECT_GT(fast.stalled_cycles[int(Stage::kTransform)], 0u);
  EXPECT_EQ(fast.timing.bottleneck(), Stage::kDivide);
}

TEST(CycleModel, CountsEveryCycleOnceAndEveryVertexOnce) {
  const std::vector<FrameWorkItem> items = Stream(10, 5, 200, 0.75);
  const CycleTiming t = RunCycleModel(ChipConfig(), items);
  for (int s = 0; s < kStageCount; ++s) {
    EXPECT_EQ(t.timing.stage_busy_cycles[s] + t.stalled_cycles[s] + t.idle_cycles[s],
              t.timing.frame_cycles)
        << ToString(static_cast<Stage>(s));
  }
  EXPECT_EQ(t.vertices_out, 1000u);
  uint64_t batches = 0;
  for (uint64_t b : t.timing.bottleneck_batches) batches += b;
  EXPECT_EQ(batches, 5u);
  EXPECT_GT(t.timing.fill_cycles, 0u);
  EXPECT_LT(t.timing.fill_cycles, t.timing.frame_cycles);
  EXPECT_EQ(RunCycleModel(ChipConfig(), {}).timing.frame_cycles, 0u);
}

TEST(CycleModel, Deterministic) {
  std::vector<FrameWorkItem> items = Stream(9, 7, 256, 0.6);
  items.push_back(Block(23, 17, 5));
  for (const char* name : {"default", "pci"}) {
    SCOPED_TRACE(name);
    ChipConfig c;
    if (std::string(name) == "pci") c.bus_megabytes_per_second = 133;
    const CycleTiming a = RunCycleModel(c, items);
    const CycleTiming b = RunCycleModel(c, items);
    EXPECT_EQ(a.timing.frame_cycles, b.timing.frame_cycles);
    EXPECT_EQ(a.timing.fill_cycles, b.timing.fill_cycles);
    EXPECT_EQ(a.bus_bursts, b.bus_bursts);
    for (int s = 0; s < kStageCount; ++s) {
      EXPECT_EQ(a.timing.stage_busy_cycles[s], b.timing.stage_busy_cycles[s]);
      EXPECT_EQ(a.stalled_cycles[s], b.stalled_cycles[s]);
      EXPECT_EQ(a.idle_cycles[s], b.idle_cycles[s]);
      EXPECT_EQ(a.timing.bottleneck_batches[s], b.timing.bottleneck_batches[s]);
    }
  }
}

TEST(VertexCache, HitAndMissAtTheFifoBoundary) {
  for (int entries : {1, 2, 16}) {
    SCOPED_TRACE(entries);
    // Vertex 0, then entries - 1 others: 0 is still among the last `entries`
    // insertions and hits; one other more and it has been evicted.
    std::vector<uint32_t> hit = {0};
    for (int i = 1; i < entries; ++i) hit.push_back(uint32_t(i));
    hit.push_back(0);
    VertexCacheCounts c = CountVertexCache(hit, entries);
    EXPECT_EQ(c.hits, 1u);
    EXPECT_EQ(c.misses, uint64_t(entries));
    std::vector<uint32_t> miss = hit;
    miss.insert(miss.end() - 1, uint32_t(entries));
    c = CountVertexCache(miss, entries);
    EXPECT_EQ(c.hits, 0u);
    EXPECT_EQ(c.misses, uint64_t(entries) + 2);
  }
  // FIFO, not LRU: a hit does not refresh the entry. With 2 entries,
  // 0 1 0 2 0: the third 0 misses (0 was inserted before 1 and 2).
  const std::vector<uint32_t> fifo = {0, 1, 0, 2, 0};
  const VertexCacheCounts c = CountVertexCache(fifo, 2);
  EXPECT_EQ(c.hits, 1u);
  EXPECT_EQ(c.misses, 4u);
  EXPECT_EQ(CountVertexCache({}, 16).misses, 0u);
}

// ------------------------------------------------- against the approximate --

struct SteadyCase {
  const char* name;
  int bits;
  double mb_per_s;
  int simd_width_bits;
  Stage bottleneck;
  double lighting_issues_per_vertex = 0;
};

class SteadyStateAgreement : public testing::TestWithParam<SteadyCase> {};

// On a long stream of identical batches both models are bound by the same
// stage at the same rate; they differ only by the pipeline's fill and drain
// (once per frame in the cycle model, once per draw in the approximate one)
// and by the divide stage's rounding (the approximate model rounds
// reciprocal and MAC issues up separately per batch). Over 100 batches of
// 256 vertices that is well under 1%, the issue's target.
TEST_P(SteadyStateAgreement, WithinOnePercent) {
  const SteadyCase& k = GetParam();
  ChipConfig c;
  c.bus_megabytes_per_second = k.mb_per_s;
  c.simd_width_bits = k.simd_width_bits;
  Valid(c);
  const std::vector<FrameWorkItem> items =
      Stream(k.bits, 100, 256, 1.0, k.lighting_issues_per_vertex);
  const FrameTiming approximate = TimeFrameApproximate(c, items);
  const CycleTiming cycle = RunCycleModel(c, items);
  EXPECT_EQ(approximate.bottleneck(), k.bottleneck);
  EXPECT_EQ(cycle.timing.bottleneck(), k.bottleneck);
  EXPECT_EQ(cycle.timing.bottleneck_batches[int(k.bottleneck)], 100u);
  EXPECT_LT(std::fabs(PercentDifference(approximate.frame_cycles,
                                        cycle.timing.frame_cycles)),
            1.0)
      << "approximate " << approximate.frame_cycles << ", cycle "
      << cycle.timing.frame_cycles;
  // The bottleneck stage is busy for the same cycles in both, give or take
  // one per batch (an issue split by a starved input at the stream's start).
  const double busy_cycle = double(cycle.timing.stage_busy_cycles[int(k.bottleneck)]);
  const double busy_approximate = double(approximate.stage_busy_cycles[int(k.bottleneck)]);
  EXPECT_NEAR(busy_cycle, busy_approximate, 100.0);
}

INSTANTIATE_TEST_SUITE_P(
    Streams, SteadyStateAgreement,
    testing::Values(SteadyCase{"transform_16bit", 16, 1066, 128, Stage::kTransform},
                    SteadyCase{"transform_float32", 0, 4000, 128, Stage::kTransform},
                    SteadyCase{"bus_pci_12bit", 12, 133, 128, Stage::kBus},
                    SteadyCase{"output_8bit_wide", 8, 4000, 256, Stage::kOutput},
                    SteadyCase{"divide_4bit", 4, 4000, 128, Stage::kDivide},
                    // Lighting work (synthetic: the lighting unit of issue 4
                    // will fill these fields): bound by it at 6 issues per
                    // vertex, still by the transform at 1.
                    SteadyCase{"lighting_bound_16bit", 16, 1066, 128, Stage::kLighting, 6.0},
                    SteadyCase{"lit_transform_bound_16bit", 16, 1066, 128, Stage::kTransform,
                               1.0},
                    SteadyCase{"lit_bus_pci_12bit", 12, 133, 128, Stage::kBus, 2.5}),
    [](const testing::TestParamInfo<SteadyCase>& p) {
      return std::string(p.param.name);
    });

// Where the two models part, by design: the approximate model sums each
// batch's slowest stage, so when consecutive batches are bound by different
// stages (a transform-bound vertex block, then a bus-bound index upload) it
// charges both in full, while the cycle model overlaps them as far as the
// FIFOs allow. And the cycle model's input buffer (12 bytes per FIFO vertex)
// must cover the bus's bandwidth-delay product; below it the bus latency
// shows on every burst, which the approximate model pays once per draw.
TEST(CycleModel, WhereTheModelsDiffer) {
  std::vector<FrameWorkItem> mixed;
  for (int i = 0; i < 50; ++i) {
    mixed.push_back(Block(16, 256, 256));  // transform: 384 cycles, bus 298
    FrameWorkItem upload = StatePacket(2000);
    upload.work.stream_bits = upload.baseline.stream_bits = 2000 * 8;
    mixed.push_back(upload);  // bus: 378 cycles, nothing to transform
  }
  ChipConfig c;
  const uint64_t approximate = TimeFrameApproximate(c, mixed).frame_cycles;
  EXPECT_GT(PercentDifference(approximate, RunCycleModel(c, mixed).timing.frame_cycles), 5.0);

  // 40 cycles of latency at 5.33 bytes per cycle want 213 bytes in flight.
  c.fifo_depth_vertices = 8;  // a 96-byte input buffer
  const std::vector<FrameWorkItem> stream = Stream(16, 20, 256);
  const CycleTiming starved = RunCycleModel(Valid(c), stream);
  EXPECT_LT(PercentDifference(TimeFrameApproximate(c, stream).frame_cycles,
                              starved.timing.frame_cycles),
            -10.0);
  EXPECT_GT(starved.stalled_cycles[int(Stage::kBus)], 0u);
}

// ---------------------------------------------------------- lighting --

TEST(CycleModelLighting, UnlitFramesDoNotSeeTheLightingUnit) {
  // Without lighting work the lighting keys change nothing, in either model,
  // and the lighting stage idles every cycle.
  const std::vector<FrameWorkItem> items = Stream(10, 5, 200, 0.75);
  ChipConfig slow;
  slow.lighting_issues_per_cycle = 1;
  slow.lighting_latency_cycles = 1000;
  ChipConfig fast;
  fast.lighting_issues_per_cycle = 64;
  fast.lighting_latency_cycles = 1;
  const CycleTiming a = RunCycleModel(Valid(slow), items);
  const CycleTiming b = RunCycleModel(Valid(fast), items);
  EXPECT_EQ(a.timing.frame_cycles, b.timing.frame_cycles);
  EXPECT_EQ(a.timing.fill_cycles, b.timing.fill_cycles);
  for (int s = 0; s < kStageCount; ++s) {
    EXPECT_EQ(a.timing.stage_busy_cycles[s], b.timing.stage_busy_cycles[s]);
    EXPECT_EQ(a.stalled_cycles[s], b.stalled_cycles[s]);
  }
  EXPECT_EQ(a.timing.stage_busy_cycles[int(Stage::kLighting)], 0u);
  EXPECT_EQ(a.stalled_cycles[int(Stage::kLighting)], 0u);
  EXPECT_EQ(a.idle_cycles[int(Stage::kLighting)], a.timing.frame_cycles);
  EXPECT_EQ(TimeFrameApproximate(slow, items).frame_cycles,
            TimeFrameApproximate(fast, items).frame_cycles);
}

TEST(CycleModelLighting, LatencyAndIssuesAddExactlyTheirCycles) {
  // One lit vertex: it leaves the lighting unit lighting_latency_cycles
  // after its last issue; k issues at one per cycle take k - 1 more cycles.
  const ChipConfig c = FastBus();
  const uint64_t unlit = RunCycleModel(c, std::vector<FrameWorkItem>{Block(16, 1, 1)}).timing.frame_cycles;
  for (uint64_t issues : {1u, 3u}) {
    SCOPED_TRACE(issues);
    const std::vector<FrameWorkItem> lit = {LitBlock(16, 1, 1, 1, issues)};
    const CycleTiming t = RunCycleModel(c, lit);
    EXPECT_EQ(t.timing.frame_cycles,
              unlit + uint64_t(c.lighting_latency_cycles) + issues - 1);
    EXPECT_EQ(t.timing.stage_busy_cycles[int(Stage::kLighting)], issues);
    ChipConfig later = c;
    later.lighting_latency_cycles += 1;  // N and N + 1 cycles of latency
    EXPECT_EQ(RunCycleModel(Valid(later), lit).timing.frame_cycles, t.timing.frame_cycles + 1);
  }
  // The approximate model pays the latency in the fill of a lit draw only.
  std::vector<FrameWorkItem> draw = {LitBlock(16, 8, 8, 8, 4),
                                     StatePacket(8, FrameWorkItem::Kind::kDraw)};
  EXPECT_EQ(TimeFrameApproximate(c, draw).fill_cycles, DrawFillLatency(c, true));
  EXPECT_EQ(DrawFillLatency(c, true), DrawFillLatency(c) + uint64_t(c.lighting_latency_cycles));
  draw[0] = Block(16, 8, 8);
  EXPECT_EQ(TimeFrameApproximate(c, draw).fill_cycles, DrawFillLatency(c));
}

TEST(CycleModelLighting, StallsExactlyWhenItsOutputFifoIsFull) {
  // 16 lit vertices, one lighting issue each at 16 per cycle, 100 cycles of
  // latency: the lighting unit starts all 16 before the first leaves, so the
  // FIFO to the divider must hold 16 (and the transform's, as in
  // TransformStallsExactlyWhenItsOutputFifoIsFull, 16 too).
  const std::vector<FrameWorkItem> items = {LitBlock(4, 16, 16, 16, 16)};
  ChipConfig c = FastBus();
  c.lighting_issues_per_cycle = 16;
  c.lighting_latency_cycles = 100;
  c.fifo_depth_vertices = 16;
  const CycleTiming fits = RunCycleModel(Valid(c), items);
  EXPECT_EQ(fits.stalled_cycles[int(Stage::kLighting)], 0u);
  c.fifo_depth_vertices = 15;
  const CycleTiming full = RunCycleModel(Valid(c), items);
  EXPECT_GT(full.stalled_cycles[int(Stage::kLighting)], 0u);
  EXPECT_GT(full.timing.frame_cycles, fits.timing.frame_cycles);
  EXPECT_EQ(full.vertices_out, 16u);
}

TEST(CycleModelLighting, PartlyLitBatchesAndAlternatingLitUnlitStreams) {
  // A batch whose last vertices are unlit: they pass the unit without cost.
  const ChipConfig c;
  const CycleTiming part = RunCycleModel(c, std::vector<FrameWorkItem>{LitBlock(16, 10, 10, 4, 40)});
  EXPECT_EQ(part.vertices_out, 10u);
  EXPECT_EQ(part.timing.stage_busy_cycles[int(Stage::kLighting)], 40u);
  // Lit and unlit batches alternating (lighting-bound, then transform-bound):
  // the unlit ones wait for the lit ones to leave the unit, and the
  // approximate model charges each batch's slowest stage in full, while the
  // cycle model overlaps the transform of one batch with the lighting of the
  // one before. Both name lighting the bottleneck; the frame cycles part
  // (as WhereTheModelsDiffer), by less than the whole transform time.
  std::vector<FrameWorkItem> mixed = Stream(16, 0, 0);
  mixed.erase(mixed.end() - 2, mixed.end());
  for (int i = 0; i < 40; ++i) {
    mixed.push_back(LitBlock(16, 256, 256, 256, 4 * 256));  // lighting 1024 cycles
    mixed.push_back(Block(16, 256, 256));                   // transform 384
  }
  mixed.push_back(StatePacket(8, FrameWorkItem::Kind::kDraw));
  const CycleTiming t = RunCycleModel(c, mixed);
  const FrameTiming a = TimeFrameApproximate(c, mixed);
  EXPECT_EQ(t.timing.bottleneck(), Stage::kLighting);
  EXPECT_EQ(a.bottleneck(), Stage::kLighting);
  EXPECT_EQ(t.timing.bottleneck_batches[int(Stage::kLighting)], 40u);
  EXPECT_EQ(a.bottleneck_batches[int(Stage::kLighting)], 40u);
  EXPECT_EQ(t.vertices_out, 80u * 256);
  const double diff = PercentDifference(a.frame_cycles, t.timing.frame_cycles);
  EXPECT_GT(diff, 0.0);   // the approximate model never overlaps batches
  EXPECT_LT(diff, 30.0);  // nor charges more than both stages in full
}

// ------------------------------------------------------------ Chip --

// Two frames: indexed blocks of several widths, a float32 block, partly
// outside the view volume.
std::vector<uint8_t> TestStream() {
  std::mt19937 rng(5);
  StreamEncoder enc;
  enc.Begin();
  for (int frame = 0; frame < 2; ++frame) {
    double m[16];
    ViewMatrix(frame == 0 ? 0.0 : 1.5, m);
    enc.SetTransform(m);
    enc.SetViewport(0, 0, 640, 480, 0, 1);
    uint32_t sent = 0;
    for (int bits : {6, 11, 16, 24}) {
      const int32_t max = (int32_t(1) << (bits - 1)) - 1;
      std::uniform_int_distribution<int32_t> raw(-max, max);
      const size_t n = 100 + size_t(bits) * 5;
      std::vector<int32_t> x(n), y(n), z(n);
      for (size_t i = 0; i < n; ++i) {
        x[i] = raw(rng);
        y[i] = raw(rng);
        z[i] = raw(rng);
      }
      enc.VertexBlockFixed(bits, n, x.data(), y.data(), z.data());
      sent += uint32_t(n);
    }
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<float> fx(50), fy(50), fz(50);
    for (size_t i = 0; i < 50; ++i) {
      fx[i] = u(rng);
      fy[i] = u(rng);
      fz[i] = u(rng);
    }
    enc.VertexBlockFloat(50, fx.data(), fy.data(), fz.data());
    sent += 50;
    std::vector<uint32_t> indices(3 * 200);
    std::uniform_int_distribution<uint32_t> index(0, sent - 1);
    for (uint32_t& i : indices) i = index(rng);
    enc.IndexBlock(32 - std::countl_zero(sent - 1), 0, indices.size(), indices.data());
    enc.Draw(sent, uint32_t(indices.size()));
    enc.EndFrame();
  }
  return enc.bytes();
}

TEST(ChipFidelity, SameOutputsAndApproximateStatsUnchanged) {
  const std::vector<uint8_t> stream = TestStream();
  for (const char* name : {"geforce2", "pci"}) {
    SCOPED_TRACE(name);
    ChipConfig c;
    if (std::string(name) == "pci") c.bus_megabytes_per_second = 133;
    Chip plain(c);  // the default fidelity
    Chip approximate(c, Fidelity::kApproximate);
    Chip cycle(c, Fidelity::kCycle);
    ASSERT_EQ(plain.fidelity(), Fidelity::kApproximate);
    for (Chip* chip : {&plain, &approximate, &cycle}) {
      ASSERT_TRUE(chip->Execute(stream.data(), stream.size()).ok());
      ASSERT_EQ(chip->frames_completed(), 2u);
    }
    // Outputs identical, bit for bit.
    const FrameOutput& a = approximate.last_frame_output();
    const FrameOutput& b = cycle.last_frame_output();
    ASSERT_EQ(a.vertex_count(), b.vertex_count());
    size_t clipped = 0;
    for (size_t i = 0; i < a.vertex_count(); ++i) {
      ASSERT_EQ(std::bit_cast<uint64_t>(a.x[i]), std::bit_cast<uint64_t>(b.x[i])) << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(a.y[i]), std::bit_cast<uint64_t>(b.y[i])) << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(a.z[i]), std::bit_cast<uint64_t>(b.z[i])) << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(a.w[i]), std::bit_cast<uint64_t>(b.w[i])) << i;
      ASSERT_EQ(a.clipped[i], b.clipped[i]) << i;
      clipped += a.clipped[i];
    }
    EXPECT_GT(clipped, 0u);  // the divide stage sees both kinds
    EXPECT_EQ(a.indices, b.indices);

    // Approximate: the statistics of a chip built without a fidelity, row
    // for row, and the same sums as TimeFrameApproximate over the recorded
    // work.
    const std::vector<StatValue>& p = plain.last_frame_stats();
    const std::vector<StatValue>& s = approximate.last_frame_stats();
    ASSERT_EQ(p.size(), s.size());
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(p[i].group + "." + p[i].name, s[i].group + "." + s[i].name);
      EXPECT_EQ(p[i].value, s[i].value) << p[i].group << "." << p[i].name;
    }
    const FrameTiming replay = TimeFrameApproximate(c, approximate.last_frame_work());
    EXPECT_EQ(double(replay.frame_cycles), Stat(s, "timing", "frame_cycles"));
    EXPECT_EQ(double(replay.fill_cycles), Stat(s, "timing", "fill_cycles"));
    EXPECT_EQ(double(TimeFrameApproximate(c, approximate.last_frame_work(), true).frame_cycles),
              Stat(s, "float32_baseline", "frame_cycles"));
    for (int st = 0; st < kStageCount; ++st) {
      const std::string stage = ToString(static_cast<Stage>(st));
      EXPECT_EQ(double(replay.stage_busy_cycles[st]), Stat(s, "timing", stage + "_cycles"));
      EXPECT_EQ(double(replay.bottleneck_batches[st]),
                Stat(s, "timing", stage + "_bound_batches"));
    }

    // Cycle: the cycle model's frame cycles, the approximate ones beside.
    const std::vector<StatValue>& y = cycle.last_frame_stats();
    const std::span<const uint8_t> flags(b.clipped.data(), b.vertex_count());
    const CycleTiming reference = RunCycleModel(c, cycle.last_frame_work(), flags);
    EXPECT_EQ(Stat(y, "timing", "frame_cycles"), double(reference.timing.frame_cycles));
    EXPECT_EQ(Stat(y, "cycle_model", "approximate_frame_cycles"),
              Stat(s, "timing", "frame_cycles"));
    EXPECT_EQ(Stat(y, "float32_baseline", "frame_cycles"),
              double(RunCycleModel(c, cycle.last_frame_work(), flags, true).timing.frame_cycles));
    // The cache counts see every index once.
    EXPECT_EQ(Stat(y, "cycle_model", "vertex_cache_hits") +
                  Stat(y, "cycle_model", "vertex_cache_misses"),
              600.0);
    EXPECT_GT(Stat(y, "cycle_model", "vertex_cache_misses"), 0.0);
    // Counts that do not depend on timing are the same.
    EXPECT_EQ(Stat(y, "bus", "total_bytes"), Stat(s, "bus", "total_bytes"));
    EXPECT_EQ(Stat(y, "transform", "issues"), Stat(s, "transform", "issues"));
    EXPECT_EQ(Stat(y, "timing", "batches"), Stat(s, "timing", "batches"));
    // Same frames in both fidelities: close, not equal (several draws of
    // short batches, so fill and drain matter; see the README).
    EXPECT_LT(std::fabs(Stat(y, "cycle_model", "approximate_error")), 0.25);
  }
}

// Timing-only: the same statistics bit for bit (clip flags included, so
// the same vertices divided), in both fidelities and both fetch modes; only
// the window coordinates are missing.
TEST(ChipTimingOnly, SameStatisticsAndClipFlagsWithoutWindowCoordinates) {
  const std::vector<uint8_t> stream = TestStream();
  for (const char* fetch : {"stream", "indexed"}) {
    for (Fidelity fidelity : {Fidelity::kApproximate, Fidelity::kCycle}) {
      SCOPED_TRACE(std::string(fetch) + " " + ToString(fidelity));
      ChipConfig c;
      c.vertex_fetch = fetch;
      Chip full(Valid(c), fidelity), timing(c, fidelity);
      timing.set_timing_only(true);
      EXPECT_TRUE(timing.timing_only());
      ASSERT_TRUE(full.Execute(stream.data(), stream.size()).ok());
      ASSERT_TRUE(timing.Execute(stream.data(), stream.size()).ok());
      const std::vector<StatValue>& a = full.last_frame_stats();
      const std::vector<StatValue>& b = timing.last_frame_stats();
      ASSERT_EQ(a.size(), b.size());
      for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].group + "." + a[i].name, b[i].group + "." + b[i].name);
        EXPECT_EQ(std::bit_cast<uint64_t>(a[i].value), std::bit_cast<uint64_t>(b[i].value))
            << a[i].group << "." << a[i].name;
      }
      const FrameOutput& x = full.last_frame_output();
      const FrameOutput& y = timing.last_frame_output();
      EXPECT_FALSE(x.timing_only);
      EXPECT_TRUE(y.timing_only);
      ASSERT_EQ(x.vertex_count(), y.vertex_count());
      size_t clipped = 0;
      for (size_t i = 0; i < x.vertex_count(); ++i) {
        ASSERT_EQ(x.clipped[i], y.clipped[i]) << i;
        ASSERT_EQ(x.bits[i], y.bits[i]) << i;
        clipped += x.clipped[i];
      }
      EXPECT_GT(clipped, 0u);
      EXPECT_LT(clipped, x.vertex_count());
      EXPECT_EQ(x.indices, y.indices);
    }
  }
  // Set between frames, it applies from the next frame; mid-frame, from the
  // frame after.
  Chip chip(ChipConfig{});
  ASSERT_TRUE(chip.Execute(stream.data(), stream.size()).ok());
  EXPECT_FALSE(chip.last_frame_output().timing_only);
  chip.set_timing_only(true);
  ASSERT_TRUE(chip.Execute(stream.data(), stream.size()).ok());
  EXPECT_TRUE(chip.last_frame_output().timing_only);
}

TEST(ChipFidelity, SetterAndDefault) {
  ChipConfig c;
  Chip chip(c, Fidelity::kCycle);
  chip.set_fidelity(Fidelity::kApproximate);
  EXPECT_EQ(chip.fidelity(), Fidelity::kApproximate);
  const Fidelity previous = DefaultFidelity();
  SetDefaultFidelity(Fidelity::kCycle);
  EXPECT_EQ(Chip(c).fidelity(), Fidelity::kCycle);
  SetDefaultFidelity(previous);
  Fidelity f;
  EXPECT_TRUE(ParseFidelity("cycle", &f).ok());
  EXPECT_EQ(f, Fidelity::kCycle);
  EXPECT_TRUE(ParseFidelity("approximate", &f).ok());
  EXPECT_EQ(f, Fidelity::kApproximate);
  const Status bad = ParseFidelity("exact", &f);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("exact"), std::string::npos);
}

}  // namespace
}  // namespace vpsim
