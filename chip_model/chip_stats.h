// The chip's statistics: one group per component, counters with units and
// descriptions, ratios declared once as formulas (DESIGN.md, "Statistics").
// All counters are per frame: the chip resets them at kEndFrame after taking
// the frame's snapshot.
#ifndef VPSIM_CHIP_MODEL_CHIP_STATS_H_
#define VPSIM_CHIP_MODEL_CHIP_STATS_H_

#include <vector>

#include "chip_model/simd.h"
#include "chip_model/timing_model.h"
#include "core/stats.h"

namespace vpsim {

struct BusStats {
  StatGroup group{"bus"};
  Counter& header_bytes = group.AddCounter("header_bytes", Unit::kBytes,
      "packet headers (8 bytes each)");
  Counter& command_bytes = group.AddCounter("command_bytes", Unit::kBytes,
      "commands and state: stream begin, transforms, viewports, draws");
  Counter& position_bytes = group.AddCounter("position_bytes", Unit::kBytes,
      "vertex position payload, excluding padding");
  Counter& index_bytes = group.AddCounter("index_bytes", Unit::kBytes,
      "index payload, excluding padding");
  Counter& padding_bytes = group.AddCounter("padding_bytes", Unit::kBytes,
      "zero fill to 32-bit packet boundaries");
  Counter& packets = group.AddCounter("packets", Unit::kCount,
      "packets received");
  BusStats();
  uint64_t total_bytes() const;
};

// SIMD issue accounting for one unit (transform or divide).
struct SimdStats {
  explicit SimdStats(const char* name);
  StatGroup group;
  Counter& operations;
  Counter& issues;
  Counter& active_lanes;
  Counter& issued_lanes;
  Counter& operand_bits;
  Counter& issued_bits;
  Counter& lane_bits;
  void Add(const SimdPacking& p);
  // Takes back an Add (an indexed draw recharges its vertex blocks' work
  // as cache misses); CHECKs that it was added.
  void Remove(const SimdPacking& p);
};

struct TransformStats : SimdStats {
  TransformStats();
  Counter& vertices = group.AddCounter("vertices", Unit::kCount,
      "vertices transformed");
  Counter& coordinate_bits = group.AddCounter("coordinate_bits", Unit::kBits,
      "sum over transformed vertex coordinates of their bit width");
};

struct ClipStats {
  StatGroup group{"clip"};
  Counter& divided = group.AddCounter("divided", Unit::kCount,
      "vertices inside the view volume: divided and viewport-mapped");
  Counter& clipped = group.AddCounter("clipped", Unit::kCount,
      "vertices outside the view volume: flagged, not divided");
};

struct TimingStats {
  TimingStats();
  StatGroup group{"timing"};
  Counter* stage_cycles[kStageCount];
  Counter* bottleneck_batches[kStageCount];
  Counter& fill_cycles = group.AddCounter("fill_cycles", Unit::kCycles,
      "pipeline fill latency, once per draw");
  Counter& frame_cycles = group.AddCounter("frame_cycles", Unit::kCycles,
      "modelled T&L cycles of the frame: per batch the slowest stage, plus fill");
  Counter& batches = group.AddCounter("batches", Unit::kCount,
      "vertex batches (one vertex block each)");
  Counter& draws = group.AddCounter("draws", Unit::kCount, "draw commands");
};

// The same frame's cost had it been sent and transformed in float32 on the
// same chip: the baseline every saving is quoted against.
struct BaselineStats {
  StatGroup group{"float32_baseline"};
  Counter& bus_bytes = group.AddCounter("bus_bytes", Unit::kBytes,
      "bus bytes of the same draws as float32 vertex blocks");
  Counter& frame_cycles = group.AddCounter("frame_cycles", Unit::kCycles,
      "frame cycles of the same draws in float32");
};

// What the chip keeps in its own memory between frames.
struct LocalMemoryStats {
  StatGroup group{"local_memory"};
  Counter& resident_index_bytes = group.AddCounter("resident_index_bytes",
      Unit::kBytes, "packed index buffers held at the end of the frame");
  Counter& index_buffer_uploads = group.AddCounter("index_buffer_uploads",
      Unit::kCount, "index buffers received over the bus this frame");
  Counter& resident_indices_read = group.AddCounter("resident_indices_read",
      Unit::kCount, "indices drawn from local memory instead of the bus");
};

// The index-driven fetch's post-transform cache (vertex_fetch = indexed;
// all 0 with stream fetch).
struct VertexCacheStats {
  VertexCacheStats();
  StatGroup group{"vertex_cache"};
  Counter& hits = group.AddCounter("hits", Unit::kCount,
      "indices found in the post-transform cache: transform and lighting skipped");
  Counter& misses = group.AddCounter("misses", Unit::kCount,
      "indices not in the cache: the vertex was transformed and lit again");
  Counter& indexed_draws = group.AddCounter("indexed_draws", Unit::kCount,
      "draws whose indices were walked through the cache");
};

struct ChipStats {
  ChipStats();
  ChipStats(const ChipStats&) = delete;
  ChipStats& operator=(const ChipStats&) = delete;
  BusStats bus;
  TransformStats transform;
  SimdStats divide{"divide"};
  ClipStats clip;
  TimingStats timing;
  BaselineStats baseline;
  LocalMemoryStats local_memory;
  VertexCacheStats vertex_cache;
  StatGroup derived{"frame"};  // cross-group formulas
  void Reset();
  std::vector<StatValue> Snapshot() const;
};

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CHIP_STATS_H_
