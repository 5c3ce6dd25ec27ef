// Cycle-approximate timing (the default fidelity): per batch, each stage's
// cycles from its issue rate, the batch takes as long as its slowest stage
// (the stages are pipelined through FIFOs), and a draw pays the pipeline's
// fill latency once. Timing depends only on counts and bit widths, never on
// the values computed, so it can run without the arithmetic.
//
// Where it stops being accurate: no stalls between batches, no FIFO
// back-pressure (the cycle-level model, cycle_model.h, has them).
#ifndef VPSIM_CHIP_MODEL_TIMING_MODEL_H_
#define VPSIM_CHIP_MODEL_TIMING_MODEL_H_

#include <cstdint>
#include <span>

#include "chip_model/chip_config.h"
#include "chip_model/simd.h"

namespace vpsim {

// In pipeline order, except that the bus feeds the command processor. The
// lighting unit (§6) sits between transform and clip/divide.
enum class Stage { kCommand, kBus, kFetch, kTransform, kLighting, kDivide, kOutput };
inline constexpr int kStageCount = 7;
const char* ToString(Stage stage);

// Transform: per vertex, 4 rows x 3 multiply-accumulates; the translation is
// the accumulator's initial value (§3.5 counts four multiplies and three adds
// per coordinate; the fourth multiply is by w = 1).
inline constexpr int kTransformMacsPerVertex = 12;
// Clip/divide/viewport: one reciprocal and three multiply-adds per vertex
// that survives the clip test, on 32-bit lanes in both modes (the divider's
// width is set by the screen, not the vertex; clip_divide_unit.h).
inline constexpr int kDivideMacsPerVertex = 3;
inline constexpr int kDivideOperandBits = 32;

struct BatchWork {
  int bits = 0;                 // vertex bits; 0 = float32
  uint64_t vertices = 0;        // transformed
  uint64_t divided = 0;         // survived the clip test
  uint64_t bus_bytes = 0;       // bytes of the batch's packets
  uint64_t packets = 0;
  uint64_t stream_bits = 0;     // payload bits the unpacker reads
  // Lighting (§6; issue 4 fills these, issue 5's timing models time them):
  // vertices lit, and the lighting unit's SIMD issues for the batch, already
  // packed by operand width (an issue is one simd_width_bits-wide operation).
  // The lighting stage takes lighting_issues_per_cycle of them per cycle;
  // lit_vertices <= vertices (the first lit_vertices of the batch are the
  // lit ones for the cycle model). A batch with lighting_issues = 0 does
  // not pass through the lighting unit at all.
  uint64_t lit_vertices = 0;
  uint64_t lighting_issues = 0;
  bool lit() const { return lighting_issues > 0 && lit_vertices > 0; }
  // Transforms of values that are not output vertices: a kSpatialBlock's
  // centre (§5.1). The approximate model times their multiply-adds; the
  // cycle model does not (one per block, at most 1/count of its transforms).
  uint64_t extra_transforms = 0;
  // The per-vertex multiply-accumulates as coherence changes them (§5):
  // their count and the width of their wider operand, which sets the lane
  // (a lane multiplies two operands of its width; bit-exactness needs every
  // bit of both). 0: `bits` (a full transform, both operands n bits). A
  // temporal draw (§5.2) multiplies dM (its entries' width) by the kept
  // n-bit raws, the spatio-temporal form dM by the kept deltas, so only
  // the combined form has both operands narrow; an unchanged matrix needs
  // no multiplies. The centre's (extra_transforms) stay at `bits`.
  int transform_bits = 0;
  uint64_t transform_macs_per_vertex = kTransformMacsPerVertex;
};

struct BatchTiming {
  uint64_t stage_cycles[kStageCount] = {};
  SimdPacking transform;  // MAC issues of the transform
  SimdPacking divide;     // reciprocal + MAC issues of the divide stage
  uint64_t cycles() const;  // the slowest stage
  Stage bottleneck() const;
};

BatchTiming TimeBatch(const ChipConfig& config, const BatchWork& work);

// Latency to fill the pipeline once per draw: bus latency plus one pass
// through the arithmetic stages; through the lighting unit too (its
// lighting_latency_cycles) when `lit`: some batch of the draw had lighting
// work. An unlit draw pays exactly what it paid before there was a lighting
// stage.
uint64_t DrawFillLatency(const ChipConfig& config, bool lit = false);

// One timed item of a frame as the chip recorded it, in stream order: every
// packet's BatchWork (packets = 1), the same packet's float32 baseline, and
// whether it closed a draw (the approximate model then pays
// DrawFillLatency). Only counts and widths: any timing model can be run over
// a recorded frame without redoing the arithmetic.
//
// With vertex_fetch = indexed, an indexed draw's vertex blocks carry only
// their bus, command and unpack work (vertices = 0: the unpacker stores them
// in vertex memory), and the draw packet is followed by kIndexedBatch items:
// the cache misses of the draw's index walk, in walk order, in batches of at
// most batch_vertices of one width. A batch has no bus bytes and no packet;
// its fetch re-reads each missed vertex's packed bits (stream_bits) from
// vertex memory, then transform, lighting, divide and output as for a
// block. Its first `divided` vertices are the ones inside the view volume
// (the misses are not contiguous in the output, so there are no clip flags
// to index).
struct FrameWorkItem {
  enum class Kind : uint8_t { kPacket, kVertexBlock, kDraw, kIndexedBatch };
  Kind kind = Kind::kPacket;
  BatchWork work;
  BatchWork baseline;
  // kVertexBlock: index of the block's first vertex in the frame's output
  // (FrameOutput), whose `clipped` flags say which vertices were divided.
  uint64_t first_vertex = 0;
  // kDraw of an indexed draw with vertex_fetch = indexed: the index walk's
  // post-transform cache hits (transform and lighting skipped) and misses
  // (transformed and lit, in the kIndexedBatch items that follow).
  uint64_t cache_hits = 0;
  uint64_t cache_misses = 0;
  // Batches the bottleneck counts see: vertex blocks and indexed batches
  // with vertices to transform.
  bool is_batch() const {
    return (kind == Kind::kVertexBlock || kind == Kind::kIndexedBatch) && work.vertices > 0;
  }
};

// A frame's timing from either model, in the chip's statistics' terms.
struct FrameTiming {
  uint64_t frame_cycles = 0;
  uint64_t stage_busy_cycles[kStageCount] = {};
  uint64_t bottleneck_batches[kStageCount] = {};  // FrameWorkItem::is_batch()
  uint64_t fill_cycles = 0;
  Stage bottleneck() const;  // most busy cycles; ties to the earlier stage
};

// The approximate model over a recorded frame: exactly the sums the chip
// accumulates while it executes (TimeBatch per item, DrawFillLatency per
// draw, lit if one of the draw's items had lighting work: those since the
// previous draw's, and its own kIndexedBatch items after it). baseline: time the float32 baseline items instead.
FrameTiming TimeFrameApproximate(const ChipConfig& config,
                                 std::span<const FrameWorkItem> items,
                                 bool baseline = false);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_TIMING_MODEL_H_
