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
  Counter& normal_bytes = group.AddCounter("normal_bytes", Unit::kBytes,
      "normal payload (kNormalBlock), excluding padding");
  Counter& colour_bytes = group.AddCounter("colour_bytes", Unit::kBytes,
      "vertex colour payload (kColorBlock), excluding padding");
  Counter& light_state_bytes = group.AddCounter("light_state_bytes", Unit::kBytes,
      "lighting state payload (kSetLighting)");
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

// The lighting unit (§6, lighting_unit.h): its SIMD issues, its float32
// baseline's, and the work it skipped.
struct LightingStats : SimdStats {
  LightingStats();
  Counter& lit_vertices = group.AddCounter("lit_vertices", Unit::kCount,
      "vertices lit");
  Counter& light_evaluations = group.AddCounter("light_evaluations", Unit::kCount,
      "vertex x enabled light evaluations");
  Counter& skipped_lights = group.AddCounter("skipped_lights", Unit::kCount,
      "vertex x disabled light: never sent, no cost");
  Counter& skipped_terms = group.AddCounter("skipped_terms", Unit::kCount,
      "ambient, diffuse or specular terms with a zero product, not evaluated");
  Counter& skipped_spot_tests = group.AddCounter("skipped_spot_tests", Unit::kCount,
      "spot tests of lights with cutoff 180, not evaluated");
  Counter& black_vertices = group.AddCounter("black_vertices", Unit::kCount,
      "lit vertices of a black material (all products zero): nothing evaluated");
  Counter& incremental_light_vectors = group.AddCounter("incremental_light_vectors",
      Unit::kCount, "light vectors formed incrementally (§6.2) instead of normalised");
  Counter& fallbacks = group.AddCounter("fallbacks", Unit::kCount,
      "decisions at a discontinuity redone on the wide fallback path");
  Counter& unguaranteed_vertices = group.AddCounter("unguaranteed_vertices",
      Unit::kCount, "vertices lit where the 1-LSB colour bound does not hold");
  Counter& wide_bits_max = group.AddCounter("wide_bits_max", Unit::kBits,
      "largest wide-path fraction bits of a batch (specular and spot powers)");
  Counter& narrow_bits_max = group.AddCounter("narrow_bits_max", Unit::kBits,
      "largest narrow-path fraction bits of a batch (diffuse, ambient)");
  Counter& float32_issues = group.AddCounter("float32_issues", Unit::kCount,
      "SIMD issues of the same lighting on 32-bit lanes (the float32 baseline)");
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
  LightingStats lighting;
  StatGroup derived{"frame"};  // cross-group formulas
  void Reset();
  std::vector<StatValue> Snapshot() const;
};

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CHIP_STATS_H_
