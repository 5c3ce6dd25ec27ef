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
    case Stage::kLighting: return "lighting";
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
  const int vertex_operand_bits =
      work.transform_bits != 0 ? work.transform_bits : operand_bits;
  if (vertex_operand_bits == operand_bits &&
      work.transform_macs_per_vertex == kTransformMacsPerVertex) {
    t.transform = PackOperations(
        config, operand_bits,
        (work.vertices + work.extra_transforms) * kTransformMacsPerVertex);
  } else {
    t.transform =
        PackOperations(config, vertex_operand_bits,
                       work.vertices * work.transform_macs_per_vertex);
    t.transform += PackOperations(
        config, operand_bits, work.extra_transforms * kTransformMacsPerVertex);
  }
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
  t.stage_cycles[int(Stage::kLighting)] =
      CeilDiv(work.lighting_issues, uint64_t(config.lighting_issues_per_cycle));
  t.stage_cycles[int(Stage::kDivide)] =
      CeilDiv(reciprocal.issues, uint64_t(config.reciprocal_issues_per_cycle)) +
      CeilDiv(t.divide.issues - reciprocal.issues,
              uint64_t(config.simd_mac_issues_per_cycle));
  t.stage_cycles[int(Stage::kOutput)] =
      CeilDiv(work.vertices, uint64_t(config.output_vertices_per_cycle));
  return t;
}

uint64_t DrawFillLatency(const ChipConfig& config, bool lit) {
  return uint64_t(config.bus_latency_cycles + config.command_cycles_per_packet +
                  3 * config.multiply_latency_cycles +
                  config.add_latency_cycles + config.reciprocal_latency_cycles +
                  config.multiply_latency_cycles) +
         (lit ? uint64_t(config.lighting_latency_cycles) : 0);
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
  auto work_of = [&](const FrameWorkItem& item) -> const BatchWork& {
    return baseline ? item.baseline : item.work;
  };
  bool draw_lit = false;
  for (size_t i = 0; i < items.size(); ++i) {
    const FrameWorkItem& item = items[i];
    const BatchWork& work = work_of(item);
    // An indexed batch belongs to the draw before it (and was looked at there).
    if (item.kind != FrameWorkItem::Kind::kIndexedBatch) draw_lit |= work.lit();
    const BatchTiming t = TimeBatch(config, work);
    for (int s = 0; s < kStageCount; ++s) f.stage_busy_cycles[s] += t.stage_cycles[s];
    f.frame_cycles += t.cycles();
    if (item.is_batch()) ++f.bottleneck_batches[int(t.bottleneck())];
    if (item.kind == FrameWorkItem::Kind::kDraw) {
      for (size_t j = i + 1;
           j < items.size() && items[j].kind == FrameWorkItem::Kind::kIndexedBatch; ++j) {
        draw_lit |= work_of(items[j]).lit();
      }
      const uint64_t fill = DrawFillLatency(config, draw_lit);
      f.fill_cycles += fill;
      f.frame_cycles += fill;
      draw_lit = false;
    }
  }
  return f;
}

}  // namespace vpsim
