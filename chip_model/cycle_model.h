// Cycle-level timing of the T&L unit (the "cycle" fidelity, DESIGN.md): the
// timing reference the per-batch analytic model (timing_model.h) is measured
// against. It steps one core cycle at a time through
//
//   bus -> command processor -> fetch/unpack -> transform -> lighting ->
//   clip/divide -> output
//
// driven by a frame's recorded work items (FrameWorkItem, in stream order),
// so it never redoes the arithmetic: timing depends on counts, bit widths and
// which vertices were clipped, not on the values.
//
// The rules, each a parameter of ChipConfig and each the rate the
// approximate model uses, so that the two agree on throughput:
// - Bus: per packet, bus_transaction_overhead_cycles, then whole bursts of
//   bus_burst_bytes at bus_bytes_per_cycle(); burst i of a packet completes
//   at transfer cycle ceil(i * burst / rate) and reaches the chip
//   bus_latency_cycles later. The chip's input buffer holds
//   fifo_depth_vertices float32 vertices (12 bytes each, at least one burst);
//   the bus only starts a burst that has room there (back-pressure).
// - Command processor: command_cycles_per_packet per packet, once its 8-byte
//   header has arrived; packets without vertex or index data are consumed
//   here. Decoded packets wait for the unpacker in a queue of
//   fifo_depth_vertices packets.
// - Fetch/unpack: unpack_bits_per_cycle stream bits, no further than the
//   bytes that have arrived; a vertex is pushed when its last bit is read.
// - Transform: per cycle simd_mac_issues_per_cycle issues of
//   simd_width_bits / LaneWidthFor(bits) MAC lanes, 12 MACs per vertex;
//   result latency 3 * multiply + add.
// - Lighting (§6): a batch with lighting work (BatchWork::lit()) sends its
//   vertices through the lighting unit, lighting_issues_per_cycle of the
//   batch's lighting_issues per cycle, spread evenly over its first
//   lit_vertices vertices (the rest pass without cost, 1 cycle); result
//   latency lighting_latency_cycles. A batch without lighting work bypasses
//   the unit when the unit is empty (no cycle, no latency: an unlit frame
//   times exactly as it did before the unit existed); behind lit vertices
//   still in the unit its vertices pass through it instead, 1 cycle each,
//   so that vertices stay in order.
// - Clip/divide: one reciprocal and three MACs per vertex inside the view
//   volume on 32-bit lanes, sharing one issue port (reciprocal_issues and
//   simd_mac_issues per cycle); clipped vertices pass without cost; result
//   latency reciprocal + multiply.
// - Output: output_vertices_per_cycle to triangle setup, which never stalls.
// - Indexed batches (vertex_fetch = indexed, FrameWorkItem::kIndexedBatch):
//   no bus transfer and no command decode of their own; they follow their
//   draw packet through the command processor, and the unpacker re-reads
//   each missed vertex's packed bits from vertex memory at
//   unpack_bits_per_cycle. Their first `divided` vertices are divided.
// - FIFOs of fifo_depth_vertices between fetch, transform, lighting, divide
//   and output.
//   A stage reserves its output slot before it starts a vertex, so a slot is
//   held from issue to the consumer's pop; it stalls when none is free.
// - A batch (one packet) never shares a cycle of a stage with the next one:
//   the last issue of a batch may be partly idle, as in PackOperations.
//
// Per cycle each stage is stalled (held up by a full output FIFO or, for the
// bus, an input buffer without room, even if it did part of its work before),
// busy (did work, not held up) or idle (nothing to do: input empty, or
// finished). A batch's bottleneck is the stage with the most busy cycles on
// it (ties to the earlier stage).
//
// Where it and the approximate model part: on a long stream of like batches
// they agree within 1% (tests/chip_model/cycle_model_test.cpp). When
// consecutive batches are bound by different stages (a vertex block, then a
// large index upload) the approximate model charges each batch's slowest
// stage in full and this one overlaps them as far as the FIFOs allow (10-18%
// apart on synthetic alternating streams). When the input buffer is smaller
// than the bus's bandwidth-delay product (bus_latency_cycles *
// bus_bytes_per_cycle()), the latency shows on every burst here and only once
// per draw there.
//
// Where it stops being accurate: the lighting unit is one pipelined stage
// with an issue rate and a latency, not the §6 dataflow (its issues come
// precounted per batch); the bus is a single in-order channel with a fixed latency and no competing
// traffic; a stage latency of 0 cycles (bus_latency_cycles = 0) acts as 1,
// because a stage sees its input one cycle after the producer made it.
#ifndef VPSIM_CHIP_MODEL_CYCLE_MODEL_H_
#define VPSIM_CHIP_MODEL_CYCLE_MODEL_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "chip_model/chip_config.h"
#include "chip_model/timing_model.h"
#include "chip_model/vertex_cache.h"

namespace vpsim {

// A FIFO of vertices between two stages. Each entry carries the cycle from
// which the consumer may pop it (producer's issue cycle + its latency).
// Capacity counts queued entries plus slots the producer has reserved for
// vertices still in its pipeline.
class VertexFifo {
 public:
  explicit VertexFifo(int capacity);
  bool CanReserve() const { return reserved_ + count_ < slots_.size(); }
  void Reserve();                    // CHECKs CanReserve()
  void Push(uint64_t ready_cycle);   // fills a reserved slot
  // Non-empty and the oldest entry is ready at `cycle`.
  bool FrontReady(uint64_t cycle) const {
    return count_ > 0 && slots_[head_] <= cycle;
  }
  void Pop();
  size_t size() const { return count_; }
  size_t reserved() const { return reserved_; }
  size_t capacity() const { return slots_.size(); }

 private:
  std::vector<uint64_t> slots_;
  size_t head_ = 0;
  size_t count_ = 0;
  size_t reserved_ = 0;
};

struct CycleTiming {
  // frame_cycles: cycles from the first packet's bus request until the last
  // vertex has left the output stage and the last packet has been consumed.
  // stage_busy_cycles, bottleneck_batches (per vertex block: the stage with
  // the most busy cycles on it). fill_cycles: cycles until the first vertex
  // left the output stage (0 if none did).
  FrameTiming timing;
  uint64_t stalled_cycles[kStageCount] = {};
  uint64_t idle_cycles[kStageCount] = {};
  uint64_t vertices_out = 0;
  uint64_t bus_bursts = 0;
};

// Runs the frame's items. clipped: the frame's per-output-vertex clip flags
// (FrameOutput::clipped, indexed by FrameWorkItem::first_vertex); empty means
// "the first `divided` vertices of each block were divided". baseline: time
// the float32 baseline items instead. Deterministic: the same items and
// config give the same result.
CycleTiming RunCycleModel(const ChipConfig& config,
                          std::span<const FrameWorkItem> items,
                          std::span<const uint8_t> clipped = {},
                          bool baseline = false);

// The cycle model's latencies, shared with the tests.
uint64_t TransformLatencyCycles(const ChipConfig& config);
uint64_t DivideLatencyCycles(const ChipConfig& config);
// Bytes of the chip's input buffer (see above).
uint64_t InputBufferBytes(const ChipConfig& config);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CYCLE_MODEL_H_
