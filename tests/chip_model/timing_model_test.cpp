// Tests of chip_model/timing_model.h and chip_model/simd.h: each stage's
// formula at its boundaries (N and N+1 of the unit that rounds up: bursts,
// lanes per issue, bits per lane, unpacker words), the bottleneck, a
// zero-work batch, and PackOperations' occupancy and bit utilisation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "chip_model/chip_config.h"
#include "chip_model/simd.h"
#include "chip_model/timing_model.h"

namespace vpsim {
namespace {

uint64_t Cycles(const BatchTiming& t, Stage s) { return t.stage_cycles[int(s)]; }

// A config with round numbers: 4 bus bytes per cycle, bursts of 32 bytes.
ChipConfig RoundConfig() {
  ChipConfig c;
  c.core_clock_mhz = 250.0;
  c.bus_megabytes_per_second = 1000.0;  // 4 bytes per cycle
  c.bus_burst_bytes = 32;
  c.bus_transaction_overhead_cycles = 2;
  c.command_cycles_per_packet = 3;
  c.unpack_bits_per_cycle = 96;
  c.output_vertices_per_cycle = 2;
  std::string error;
  EXPECT_TRUE(c.Validate(&error)) << error;
  return c;
}

// ------------------------------------------------------------- simd.h --

TEST(PackOperations, LanesPerIssueBoundary) {
  const ChipConfig c;  // 128 bits, lanes {4, 8, 16, 32}
  struct Case {
    int bits, lane;
  };
  for (const Case k : {Case{1, 4}, Case{4, 4}, Case{5, 8}, Case{8, 8},
                       Case{9, 16}, Case{16, 16}, Case{17, 32}, Case{32, 32}}) {
    SCOPED_TRACE(k.bits);
    const uint64_t lanes = uint64_t(128 / k.lane);
    const SimdPacking full = PackOperations(c, k.bits, lanes);
    EXPECT_EQ(full.issues, 1u);
    EXPECT_EQ(full.active_lanes, lanes);
    EXPECT_EQ(full.issued_lanes, lanes);
    EXPECT_EQ(full.lane_bits, lanes * uint64_t(k.lane));
    EXPECT_EQ(full.operand_bits, lanes * uint64_t(k.bits));
    EXPECT_EQ(full.issued_bits, 128u);
    const SimdPacking more = PackOperations(c, k.bits, lanes + 1);
    EXPECT_EQ(more.issues, 2u);
    EXPECT_EQ(more.active_lanes, lanes + 1);
    EXPECT_EQ(more.issued_lanes, 2 * lanes);
    EXPECT_EQ(more.issued_bits, 256u);
    EXPECT_EQ(PackOperations(c, k.bits, lanes - 1).issues, 1u);
  }
}

TEST(PackOperations, OccupancyAndBitUtilisation) {
  const ChipConfig c;
  // 10 ops of 10 bits: 16-bit lanes, 8 per issue -> 2 issues, 16 lanes.
  const SimdPacking p = PackOperations(c, 10, 10);
  EXPECT_EQ(p.issues, 2u);
  EXPECT_EQ(p.active_lanes, 10u);
  EXPECT_EQ(p.issued_lanes, 16u);
  EXPECT_DOUBLE_EQ(double(p.active_lanes) / double(p.issued_lanes), 10.0 / 16);
  EXPECT_EQ(p.operand_bits, 100u);
  EXPECT_EQ(p.issued_bits, 256u);
  EXPECT_DOUBLE_EQ(double(p.operand_bits) / double(p.issued_bits), 100.0 / 256);
  EXPECT_EQ(p.lane_bits, 160u);

  // Bit-sliced lanes: a 10-bit operand takes 10 bits, 12 per 128-bit issue.
  ChipConfig any = c;
  any.any_lane_width = true;
  const SimdPacking s = PackOperations(any, 10, 12);
  EXPECT_EQ(s.issues, 1u);
  EXPECT_EQ(s.issued_lanes, 12u);
  EXPECT_EQ(s.lane_bits, 120u);
  EXPECT_EQ(PackOperations(any, 10, 13).issues, 2u);

  // No operations, no issues.
  const SimdPacking none = PackOperations(c, 16, 0);
  EXPECT_EQ(none.issues, 0u);
  EXPECT_EQ(none.issued_lanes, 0u);
  EXPECT_EQ(none.issued_bits, 0u);

  SimdPacking sum = p;
  sum += s;
  EXPECT_EQ(sum.issues, 3u);
  EXPECT_EQ(sum.active_lanes, 22u);
  EXPECT_EQ(sum.issued_lanes, 28u);
  EXPECT_EQ(sum.operand_bits, 220u);
  EXPECT_EQ(sum.issued_bits, 384u);
  EXPECT_EQ(sum.lane_bits, 280u);
}

// ------------------------------------------------------------- TimeBatch --

TEST(TimeBatch, BusBurstBoundary) {
  const ChipConfig c = RoundConfig();
  for (uint64_t k : {1u, 2u, 7u}) {
    SCOPED_TRACE(k);
    BatchWork w;
    w.packets = 1;
    w.bus_bytes = k * 32;  // k bursts = 8k cycles at 4 bytes per cycle
    EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kBus), 8 * k + 2);
    w.bus_bytes = k * 32 + 1;  // one more burst
    EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kBus), 8 * (k + 1) + 2);
    w.bus_bytes = k * 32 - 1;  // still k bursts
    EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kBus), 8 * k + 2);
  }
  // A fractional bytes-per-cycle rate rounds the transfer up: the default
  // AGP 4x at 200 MHz moves 5.33 bytes per cycle; one 32-byte burst takes
  // ceil(32 / 5.33) = 7 cycles, six bursts (192 bytes) ceil(36.02) = 37.
  const ChipConfig agp;
  BatchWork w;
  w.bus_bytes = 32;
  EXPECT_EQ(Cycles(TimeBatch(agp, w), Stage::kBus),
            uint64_t(std::ceil(32 / agp.bus_bytes_per_cycle())));
  EXPECT_EQ(Cycles(TimeBatch(agp, w), Stage::kBus), 7u);
  w.bus_bytes = 192;
  EXPECT_EQ(Cycles(TimeBatch(agp, w), Stage::kBus), 37u);
  // The per-packet overhead counts per packet.
  w.packets = 5;
  EXPECT_EQ(Cycles(TimeBatch(agp, w), Stage::kBus),
            37u + 5 * uint64_t(agp.bus_transaction_overhead_cycles));
}

TEST(TimeBatch, TransformLanePackingBoundary) {
  // 192-bit datapath: 12 lanes of 16 bits, so one vertex (12 MACs) is one
  // issue and the boundary is at whole vertices; 6 lanes of 32 bits.
  ChipConfig c = RoundConfig();
  c.simd_width_bits = 192;
  c.lane_widths_bits = {16, 32};
  std::string error;
  ASSERT_TRUE(c.Validate(&error)) << error;
  BatchWork w;
  w.bits = 16;
  w.vertices = 1;
  BatchTiming t = TimeBatch(c, w);
  EXPECT_EQ(t.transform.issues, 1u);
  EXPECT_EQ(t.transform.issued_lanes, 12u);
  EXPECT_EQ(Cycles(t, Stage::kTransform), 1u);
  w.vertices = 2;
  EXPECT_EQ(TimeBatch(c, w).transform.issues, 2u);
  // 17 bits need the 32-bit lane: twice the issues.
  w.bits = 17;
  w.vertices = 1;
  t = TimeBatch(c, w);
  EXPECT_EQ(t.transform.issues, 2u);
  EXPECT_EQ(t.transform.lane_bits, 12u * 32);
  EXPECT_EQ(t.transform.operand_bits, 12u * 17);
  // float32 (bits 0) is timed as 32-bit operands.
  w.bits = 0;
  EXPECT_EQ(TimeBatch(c, w).transform.issues, 2u);
  EXPECT_EQ(TimeBatch(c, w).transform.operand_bits, 12u * 32);

  // Default 128-bit datapath: 16-bit -> 8 lanes, 17-bit -> 4 lanes.
  const ChipConfig d;
  BatchWork v;
  v.vertices = 10;  // 120 MACs
  v.bits = 16;
  EXPECT_EQ(TimeBatch(d, v).transform.issues, 15u);
  v.bits = 17;
  EXPECT_EQ(TimeBatch(d, v).transform.issues, 30u);
  // Issue rate: 2 MAC issues per cycle halves the stage, rounding up.
  ChipConfig fast = d;
  fast.simd_mac_issues_per_cycle = 2;
  v.bits = 16;
  EXPECT_EQ(Cycles(TimeBatch(fast, v), Stage::kTransform), 8u);  // ceil(15/2)
}

TEST(TimeBatch, AnyLaneWidth) {
  ChipConfig c;
  c.any_lane_width = true;
  BatchWork w;
  w.vertices = 1;  // 12 MACs
  w.bits = 10;     // 12 lanes of 10 bits in 128
  EXPECT_EQ(TimeBatch(c, w).transform.issues, 1u);
  w.bits = 11;     // 11 lanes of 11 bits: 12 MACs need 2 issues
  EXPECT_EQ(TimeBatch(c, w).transform.issues, 2u);
  EXPECT_EQ(TimeBatch(c, w).transform.lane_bits, 12u * 11);
  // Without bit slicing 10 and 11 bits both take 16-bit lanes: 2 issues.
  ChipConfig lanes;
  w.bits = 10;
  EXPECT_EQ(TimeBatch(lanes, w).transform.issues, 2u);
}

TEST(TimeBatch, DivideFetchCommandOutput) {
  const ChipConfig c = RoundConfig();  // 128-bit datapath: 4 lanes of 32
  BatchWork w;
  w.bits = 8;
  w.vertices = 9;
  w.divided = 4;  // reciprocals: 1 issue; MACs: 12 -> 3 issues
  w.packets = 2;
  w.stream_bits = 96;
  BatchTiming t = TimeBatch(c, w);
  EXPECT_EQ(t.divide.issues, 4u);
  EXPECT_EQ(t.divide.active_lanes, 16u);
  EXPECT_EQ(Cycles(t, Stage::kDivide), 1u + 3u);
  EXPECT_EQ(Cycles(t, Stage::kFetch), 1u);
  EXPECT_EQ(Cycles(t, Stage::kCommand), 6u);
  EXPECT_EQ(Cycles(t, Stage::kOutput), 5u);  // ceil(9 / 2)
  w.divided = 5;  // reciprocals: 2 issues; MACs: 15 -> 4 issues
  w.stream_bits = 97;
  w.vertices = 8;
  t = TimeBatch(c, w);
  EXPECT_EQ(Cycles(t, Stage::kDivide), 2u + 4u);
  EXPECT_EQ(Cycles(t, Stage::kFetch), 2u);
  EXPECT_EQ(Cycles(t, Stage::kOutput), 4u);
  // The divide stage does not depend on the vertex bits (32-bit lanes).
  w.bits = 32;
  EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kDivide), 6u);
  ChipConfig two = c;
  two.reciprocal_issues_per_cycle = 2;
  two.simd_mac_issues_per_cycle = 3;
  EXPECT_EQ(Cycles(TimeBatch(two, w), Stage::kDivide), 1u + 2u);
}

TEST(TimeBatch, LightingIssuesAtTheIssueRateBoundary) {
  ChipConfig c = RoundConfig();
  BatchWork w;
  w.bits = 16;
  w.vertices = 10;
  w.lit_vertices = 10;
  EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kLighting), 0u);  // no issues: unlit
  EXPECT_FALSE(w.lit());
  c.lighting_issues_per_cycle = 4;
  for (uint64_t k : {1u, 5u}) {
    SCOPED_TRACE(k);
    w.lighting_issues = 4 * k;  // N issue cycles
    EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kLighting), k);
    w.lighting_issues = 4 * k + 1;  // one more issue: one more cycle
    EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kLighting), k + 1);
    w.lighting_issues = 4 * k - 1;
    EXPECT_EQ(Cycles(TimeBatch(c, w), Stage::kLighting), k);
  }
  EXPECT_TRUE(w.lit());
  // Lighting-bound: 10 vertices of 16 bits transform in 15 cycles.
  w.lighting_issues = 64;
  const BatchTiming t = TimeBatch(c, w);
  EXPECT_EQ(Cycles(t, Stage::kTransform), 15u);
  EXPECT_EQ(Cycles(t, Stage::kLighting), 16u);
  EXPECT_EQ(t.bottleneck(), Stage::kLighting);
  w.lighting_issues = 60;  // 15 cycles: a tie goes to the transform
  EXPECT_EQ(TimeBatch(c, w).bottleneck(), Stage::kTransform);
}

TEST(TimeBatch, BottleneckIsTheSlowestStageAndFirstOnTies) {
  const ChipConfig c = RoundConfig();
  BatchWork w;
  w.bits = 16;
  w.vertices = 100;   // transform: 1200 MACs / 8 lanes = 150 cycles
  w.divided = 100;    // divide: 25 + 75 = 100
  w.packets = 1;      // command 3
  w.stream_bits = 4800;  // fetch 50
  w.bus_bytes = 600;  // bus: 19 bursts = 608 bytes = 152 cycles + 2 = 154
  BatchTiming t = TimeBatch(c, w);
  EXPECT_EQ(Cycles(t, Stage::kTransform), 150u);
  EXPECT_EQ(Cycles(t, Stage::kBus), 154u);
  EXPECT_EQ(t.bottleneck(), Stage::kBus);
  EXPECT_EQ(t.cycles(), 154u);
  w.bus_bytes = 576;  // 18 bursts: 144 + 2 = 146 < 150
  t = TimeBatch(c, w);
  EXPECT_EQ(t.bottleneck(), Stage::kTransform);
  EXPECT_EQ(t.cycles(), 150u);
  w.bus_bytes = 584;  // 19 bursts: 154
  t = TimeBatch(c, w);
  EXPECT_EQ(t.bottleneck(), Stage::kBus);
  // A tie goes to the earlier stage in pipeline order (bus before transform).
  BatchTiming tie;
  tie.stage_cycles[int(Stage::kBus)] = 10;
  tie.stage_cycles[int(Stage::kTransform)] = 10;
  EXPECT_EQ(tie.bottleneck(), Stage::kBus);
  EXPECT_EQ(tie.cycles(), 10u);
}

TEST(TimeBatch, ZeroWork) {
  const ChipConfig c;
  const BatchTiming t = TimeBatch(c, BatchWork{});
  for (int s = 0; s < kStageCount; ++s) EXPECT_EQ(t.stage_cycles[s], 0u) << s;
  EXPECT_EQ(t.cycles(), 0u);
  EXPECT_EQ(t.bottleneck(), Stage::kCommand);
  EXPECT_EQ(t.transform.issues, 0u);
  EXPECT_EQ(t.divide.issues, 0u);
}

TEST(TimeBatch, StageNamesAndFillLatency) {
  EXPECT_STREQ(ToString(Stage::kCommand), "command");
  EXPECT_STREQ(ToString(Stage::kBus), "bus");
  EXPECT_STREQ(ToString(Stage::kFetch), "fetch");
  EXPECT_STREQ(ToString(Stage::kTransform), "transform");
  EXPECT_STREQ(ToString(Stage::kLighting), "lighting");
  EXPECT_STREQ(ToString(Stage::kDivide), "divide");
  EXPECT_STREQ(ToString(Stage::kOutput), "output");
  const ChipConfig c;
  // Bus latency, command decode, the transform's three dependent multiplies
  // and an add, the reciprocal, the divide's multiply.
  EXPECT_EQ(DrawFillLatency(c),
            uint64_t(c.bus_latency_cycles + c.command_cycles_per_packet +
                     4 * c.multiply_latency_cycles + c.add_latency_cycles +
                     c.reciprocal_latency_cycles));
}

}  // namespace
}  // namespace vpsim
