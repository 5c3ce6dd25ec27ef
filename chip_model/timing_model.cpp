#include "chip_model/timing_model.h"

#include <cmath>

namespace vpsim {
namespace {

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

}  // namespace

const char* ToString(Stage stage) {
  switch (stage) {
    case Stage::kCommand: return "command";
    case Stage::kBus: return "bus";
    case Stage::kFetch: return "fetch";
    case Stage::kTransform: return "transform";
    case Stage::kDivide: return "divide";
    case Stage::kOutput: return "output";
  }
  return "unknown";
}

uint64_t BatchTiming::cycles() const {
  uint64_t longest = 0;
  for (uint64_t c : stage_cycles) longest = c > longest ? c : longest;
  return longest;
}

Stage BatchTiming::bottleneck() const {
  int best = 0;
  for (int s = 1; s < kStageCount; ++s) {
    if (stage_cycles[s] > stage_cycles[best]) best = s;
  }
  return static_cast<Stage>(best);
}

BatchTiming TimeBatch(const ChipConfig& config, const BatchWork& work) {
  BatchTiming t;
  const int operand_bits = work.bits == 0 ? 32 : work.bits;
  t.transform = PackOperations(config, operand_bits,
                               (work.vertices + work.extra_transforms) *
                                   kTransformMacsPerVertex);
  // Reciprocals and multiply-adds share the divide unit's lanes.
  const SimdPacking reciprocal =
      PackOperations(config, kDivideOperandBits, work.divided);
  t.divide = PackOperations(config, kDivideOperandBits,
                            work.divided * kDivideMacsPerVertex);
  t.divide += reciprocal;

  // Whole bursts cross the bus.
  const uint64_t burst = uint64_t(config.bus_burst_bytes);
  const double bus_bytes = double(CeilDiv(work.bus_bytes, burst) * burst);
  t.stage_cycles[int(Stage::kBus)] =
      uint64_t(std::ceil(bus_bytes / config.bus_bytes_per_cycle())) +
      work.packets * uint64_t(config.bus_transaction_overhead_cycles);
  t.stage_cycles[int(Stage::kCommand)] =
      work.packets * uint64_t(config.command_cycles_per_packet);
  t.stage_cycles[int(Stage::kFetch)] =
      CeilDiv(work.stream_bits, uint64_t(config.unpack_bits_per_cycle));
  t.stage_cycles[int(Stage::kTransform)] =
      CeilDiv(t.transform.issues, uint64_t(config.simd_mac_issues_per_cycle));
  t.stage_cycles[int(Stage::kDivide)] =
      CeilDiv(reciprocal.issues, uint64_t(config.reciprocal_issues_per_cycle)) +
      CeilDiv(t.divide.issues - reciprocal.issues,
              uint64_t(config.simd_mac_issues_per_cycle));
  t.stage_cycles[int(Stage::kOutput)] =
      CeilDiv(work.vertices, uint64_t(config.output_vertices_per_cycle));
  return t;
}

uint64_t DrawFillLatency(const ChipConfig& config) {
  return uint64_t(config.bus_latency_cycles + config.command_cycles_per_packet +
                  3 * config.multiply_latency_cycles +
                  config.add_latency_cycles + config.reciprocal_latency_cycles +
                  config.multiply_latency_cycles);
}

Stage FrameTiming::bottleneck() const {
  int best = 0;
  for (int s = 1; s < kStageCount; ++s) {
    if (stage_busy_cycles[s] > stage_busy_cycles[best]) best = s;
  }
  return static_cast<Stage>(best);
}

FrameTiming TimeFrameApproximate(const ChipConfig& config,
                                 std::span<const FrameWorkItem> items,
                                 bool baseline) {
  FrameTiming f;
  const uint64_t fill = DrawFillLatency(config);
  for (const FrameWorkItem& item : items) {
    const BatchTiming t = TimeBatch(config, baseline ? item.baseline : item.work);
    for (int s = 0; s < kStageCount; ++s) f.stage_busy_cycles[s] += t.stage_cycles[s];
    f.frame_cycles += t.cycles();
    if (item.kind == FrameWorkItem::Kind::kVertexBlock) {
      ++f.bottleneck_batches[int(t.bottleneck())];
    }
    if (item.kind == FrameWorkItem::Kind::kDraw) {
      f.fill_cycles += fill;
      f.frame_cycles += fill;
    }
  }
  return f;
}

}  // namespace vpsim
