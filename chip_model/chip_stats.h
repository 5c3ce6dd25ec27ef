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
  Counter& precision_header_bytes = group.AddCounter("precision_header_bytes",
      Unit::kBytes, "per-node width fields of kSpatialBlock (delta bits, reserved)");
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

// The paper's Tables 2 and 3 for the transform, per mode (§5, §8). An
// operation "operates on" the width of its narrower operand, the one whose
// bits set its partial products (the paper's reading: "the accuracy of the
// transformation of a vertex coordinate with a matrix is represented by the
// lower of the two accuracies", §5.1); an add at the width of the products
// it sums, the translation and kept sums at n. Per output row:
//   conventional   3 multiplies and 3 adds (2 of products, 1 of the
//                  translation) at n;
//   spatial (§5.1) 3 multiplies at the delta width d (the entry is n bits),
//                  2 adds at d, 2 at n (onto the centre's sum, and the
//                  translation); once per block the centre's 3 and 3 at n;
//   temporal (§5.2) a draw: 3 multiplies dM q and 3 adds at dM's width
//                  (none when the matrix did not change), 1 add at n;
//   spatio-temporal a draw: 3 multiplies dM d and 3 adds at min(dM, d), 2
//                  adds at n (the centre's sum, the translation); once per
//                  slot dM c, 3 and 3 at dM's width.
// Uploads count as the conventional or spatial block they are. Where these
// widths stop: the lanes the chip issues are set by the wider operand
// (timing_model.h BatchWork::transform_bits), so only the spatio-temporal
// draw's multiplies have narrow lanes too. Table 3 counts each operation
// as an equivalent 32-bit one by the paper's rule (one 32-bit = two 16-bit
// = four 8-bit = eight 4-bit: the width rounded up to 4, 8, 16 or 32, over
// 32; wider ones as several). Per coordinate means per vertex coordinate, 3
// per transformed vertex (the paper's Table 3 counts 8 multiplies and 6 adds
// per coordinate for a 4x4 transform in 32 bits; ours is 4 and 4 because
// the translation is the accumulator's initial value and w = 1 is not
// multiplied).
struct OperationStats {
  OperationStats();
  StatGroup group{"operations"};
  Counter& coordinates = group.AddCounter("coordinates", Unit::kCount,
      "vertex coordinates transformed (3 per vertex, fixed point)");
  Counter& multiplies = group.AddCounter("multiplies", Unit::kCount,
      "transform multiplies");
  Counter& multiply_bits = group.AddCounter("multiply_bits", Unit::kBits,
      "sum of the multiplies' vertex-side operand widths");
  Counter& multiply_eighths = group.AddCounter("multiply_eighths", Unit::kCount,
      "multiplies as eighths of a 32-bit operation (Table 3 rule)");
  Counter& adds = group.AddCounter("adds", Unit::kCount, "transform adds");
  Counter& add_bits = group.AddCounter("add_bits", Unit::kBits,
      "sum of the adds' vertex-dependent operand widths");
  Counter& add_eighths = group.AddCounter("add_eighths", Unit::kCount,
      "adds as eighths of a 32-bit operation (Table 3 rule)");
  // `count` operations of `bits`-bit operands.
  void AddMultiplies(uint64_t count, int bits);
  void AddAdds(uint64_t count, int bits);
};

// Spatial coherence (§5.1): blocks of node centre + deltas (kSpatialBlock
// and kSpatioTemporalUpload); temporal draws (§5.2) of either form.
struct CoherenceStats {
  CoherenceStats();
  StatGroup group{"coherence"};
  Counter& spatial_blocks = group.AddCounter("spatial_blocks", Unit::kCount,
      "kSpatialBlock packets (one centre each)");
  Counter& spatial_vertices = group.AddCounter("spatial_vertices", Unit::kCount,
      "vertices sent as deltas from their node's centre");
  Counter& delta_coordinate_bits = group.AddCounter("delta_coordinate_bits",
      Unit::kBits, "sum over delta coordinates of their width");
  Counter& limit_vertices = group.AddCounter("limit_vertices", Unit::kCount,
      "vertices in blocks of delta width 0 (§5.1 LIMIT: the centre's value)");
  // §5.2: temporal draws (kTemporalDraw), and those of slots kept in the
  // spatio-temporal form (kSpatioTemporalUpload).
  Counter& spatio_temporal_draws =
      group.AddCounter("spatio_temporal_draws", Unit::kCount,
                       "kTemporalDraw packets of spatio-temporal slots (dM d "
                       "per vertex, dM c per slot)");
  Counter& spatio_temporal_vertices =
      group.AddCounter("spatio_temporal_vertices", Unit::kCount,
                       "vertices retransformed in the spatio-temporal form");
  Counter& temporal_vertices = group.AddCounter(
      "temporal_vertices", Unit::kCount,
      "vertices retransformed from a temporal slot, either form");
  Counter& matrix_delta_coordinate_bits = group.AddCounter(
      "matrix_delta_coordinate_bits", Unit::kBits,
      "sum over temporally drawn coordinates of the width of dM's entries");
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
      "half vectors shorter than 1/2 evaluated on the double-precision fallback path");
  Counter& fallback_issues = group.AddCounter("fallback_issues", Unit::kCount,
      "lighting-stage issues charged for the fallbacks (lighting_fallback_issues "
      "each), timed with the unit's SIMD issues");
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
  // §5.2: per slot the n-bit raws (3 n bits a vertex), the exact row sums
  // (4 (2n + 1) bits a vertex) and the n-bit row entries and exponents the
  // sums were made with (12 n + 64 bits), each part rounded up to bytes.
  Counter& temporal_bytes = group.AddCounter("temporal_bytes", Unit::kBytes,
      "temporal-coherence slots held at the end of the frame (raws, row sums, matrix)");
  Counter& temporal_uploads = group.AddCounter("temporal_uploads", Unit::kCount,
      "kTemporalUpload packets: vertices sent and kept");
  Counter& temporal_draws = group.AddCounter("temporal_draws", Unit::kCount,
      "kTemporalDraw packets: kept vertices retransformed by dM");
  Counter& temporal_vertices = group.AddCounter("temporal_vertices", Unit::kCount,
      "vertices transformed from local memory by dM instead of sent");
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
  OperationStats operations;
  CoherenceStats coherence;
  LightingStats lighting;
  StatGroup derived{"frame"};  // cross-group formulas
  void Reset();
  std::vector<StatValue> Snapshot() const;
};

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CHIP_STATS_H_
