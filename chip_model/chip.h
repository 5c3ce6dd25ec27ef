// The simulated T&L chip: command processor -> vertex fetch/unpack ->
// transform (SIMD) -> clip/divide/viewport -> output, fed by the byte stream of
// stream_format.h. It computes every output vertex bit-exactly and counts, per
// frame, bus bytes by category, SIMD lane use and cycles per stage
// (cycle-approximate, timing_model.h, or cycle-level, cycle_model.h: see
// Fidelity), beside the float32 baseline of the same draws on the same chip.
//
// Every packet's timing work (FrameWorkItem) is recorded as it executes, so
// any timing model can be run over a completed frame without the arithmetic
// (last_frame_work()).
//
// Vertex fetch (ChipConfig::vertex_fetch): "stream" transforms each vertex a
// draw sends once, in stream order. "indexed" walks an indexed draw's
// indices through the post-transform vertex cache (vertex_cache.h) when the
// draw closes: the draw's vertex blocks are then only unpacked into vertex
// memory, and the misses are transformed, lit, divided and output in
// kIndexedBatch work items (timing_model.h); hits skip all of that. The
// arithmetic is deterministic, so each vertex is still computed once and
// the output vertices are the same bit for bit: only what is charged
// changes (transform and divide SIMD counts, timing, group vertex_cache).
//
// Frames: statistics and output vertices accumulate until kEndFrame; then the
// frame's snapshot becomes "the last frame" and the counters reset.
#ifndef VPSIM_CHIP_MODEL_CHIP_H_
#define VPSIM_CHIP_MODEL_CHIP_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "chip_model/chip_config.h"
#include "chip_model/chip_stats.h"
#include "chip_model/clip_divide_unit.h"
#include "chip_model/cycle_model.h"
#include "chip_model/fidelity.h"
#include "chip_model/lighting_unit.h"
#include "chip_model/timing_model.h"
#include "chip_model/transform_unit.h"
#include "chip_model/vertex_cache.h"
#include "core/stats.h"
#include "core/status.h"

namespace vpsim {

struct Packet;

struct DrawRecord {
  uint32_t first_vertex = 0;  // into FrameOutput's vertex arrays
  uint32_t vertex_count = 0;
  // Indices: FrameOutput::indices (index_buffer 0, relative to first_vertex)
  // or a resident buffer (Chip::ResidentIndices; index v names output vertex
  // first_vertex + v - index_base).
  uint32_t index_buffer = 0;
  uint32_t first_index = 0;
  uint32_t index_count = 0;   // 0: non-indexed
  uint32_t index_base = 0;
};

// The chip's output for one frame, structure of arrays, in draw order. The
// arrays keep their storage from frame to frame (they may be longer than
// vertex_count(); only the first vertex_count() entries are the frame's), so a
// frame does not pay for clearing and refilling them.
struct FrameOutput {
  std::vector<double> x, y, z, w;  // window x, y (pixels), z (depth), clip w
  std::vector<uint8_t> clipped;    // 1: outside the view volume
  std::vector<uint8_t> bits;       // vertex bits it was sent with, 0 = float32
  // Colour, RGBA in [0, 1]: lit (lighting_unit.h) or the vertex colour;
  // fixed-point streams give k / (2^colour_bits - 1), float32 the float.
  std::vector<double> r, g, b, a;
  std::vector<uint32_t> indices;   // relative to the draw's first vertex
  std::vector<DrawRecord> draws;
  // The frame ran timing-only (Chip::set_timing_only): clipped, bits,
  // indices and draws are the frame's, x, y, z and w were not written.
  bool timing_only = false;
  void Clear();
  // positions = false: grows only clipped and bits (a timing-only frame).
  void Resize(size_t vertices, bool positions = true);
  // Appends `count` vertices sent with `vertex_bits` bits and returns the first.
  // *window points at their window coordinates and clip flags when
  // `positions`, and is all null otherwise (a timing-only frame).
  size_t Append(size_t count, int vertex_bits, bool positions, WindowBatch* window);
  size_t vertex_count() const { return count_; }

 private:
  size_t count_ = 0;
};

class Chip {
 public:
  // config must be valid (CHECKed): validation is the caller's job, where the
  // key and the file are known.
  // The fidelity is DefaultFidelity() (approximate unless changed).
  explicit Chip(const ChipConfig& config);
  // With the approximate fidelity the statistics are exactly those of the
  // constructor above. With the cycle fidelity, at each kEndFrame the cycle
  // model runs over the frame's recorded work (and over its float32
  // baseline): timing.frame_cycles, the per-stage busy cycles, the
  // bottleneck counts, fill_cycles (cycles to the first output vertex) and
  // float32_baseline.frame_cycles are then the cycle model's, and a group
  // "cycle_model" is appended to the frame's statistics with the approximate
  // model's figures for comparison, per-stage stalled and idle cycles and the
  // frame's bottleneck stage. Output vertices are the same in both.
  Chip(const ChipConfig& config, Fidelity fidelity);
  Chip(const Chip&) = delete;
  Chip& operator=(const Chip&) = delete;

  // Executes a stream that starts with kStreamBegin. A malformed stream is the
  // sender's fault: an error naming the byte offset; packets before the bad
  // one have been executed.
  Status Execute(const uint8_t* data, size_t size);

  const ChipConfig& config() const { return config_; }
  Fidelity fidelity() const { return fidelity_; }
  // Applies at the next kEndFrame: a frame is timed with the fidelity set
  // when it ends (the work is recorded either way).
  void set_fidelity(Fidelity fidelity) { fidelity_ = fidelity; }
  // A run that asks only for cycles and bytes. Timing depends on bit widths,
  // counts, indices and which vertices are clipped, so a timing-only frame
  // still unpacks, transforms (bit-exactly, as always) and clip-tests every
  // vertex with the same exact integer test (ClipTestFixed, the code the
  // full stage runs), but skips the divide and viewport and does not store
  // window coordinates (FrameOutput::timing_only). Every statistic is the
  // same bit for bit as the full run's. Applies from the next frame: the one
  // after the next kEndFrame, or the first one.
  void set_timing_only(bool timing_only);
  bool timing_only() const { return requested_timing_only_; }
  // The last completed frame's timing work, in stream order (empty before
  // the first frame).
  const std::vector<FrameWorkItem>& last_frame_work() const { return last_work_; }
  uint64_t frames_completed() const { return frames_completed_; }
  // Of the last completed frame (empty before the first).
  const std::vector<StatValue>& last_frame_stats() const { return last_stats_; }
  const FrameOutput& last_frame_output() const { return last_output_; }
  // Counters of the frame in progress.
  const ChipStats& stats() const { return stats_; }
  // Indices held in local memory under a kIndexBuffer id; null if none.
  const std::vector<uint32_t>* ResidentIndices(uint32_t buffer_id) const;

 private:
  // The indices of an indexed draw: the frame's or a resident buffer's.
  const uint32_t* DrawIndices(const DrawRecord& record) const;
  // One decoded packet; the command packets (stream begin, transform,
  // viewport, end of frame) here, the others in their Execute* below.
  Status ExecutePacket(const Packet& packet);
  // A command packet: all its payload is command bytes, no vertices.
  void CountCommand(const Packet& packet);
  Status ExecuteVertexBlock(const Packet& packet);
  Status ExecuteSpatialBlock(const Packet& packet);
  Status ExecuteTemporal(const Packet& packet);
  Status ExecuteIndexBlock(const Packet& packet);
  Status ExecuteDraw(const Packet& packet);
  Status ExecuteIndexBuffer(const Packet& packet);
  Status ExecuteDrawResident(const Packet& packet);
  Status ExecuteLighting(const Packet& packet);
  Status ExecuteAttributeBlock(const Packet& packet);
  // Lights (or colours) the block's vertices; `values`: the positions as
  // the vertex block gives them (normalised or object coordinates), SoA.
  Status ShadeVertexBlock(const Packet& packet, size_t first, size_t count,
                          const double* px, const double* py, const double* pz,
                          bool float32, BatchWork* work, BatchWork* baseline);
  Status CloseDraw(const Packet& packet, uint32_t vertex_count,
                   const DrawRecord& record);
  void EndFrame();
  // Attribute blocks (kNormalBlock, kColorBlock) are timed as part of the
  // vertex block they precede: Fold adds their bus, command and unpack work
  // to that block's (*baseline receives the float32 baseline's attribute
  // work, to add after the baseline's vertex bytes are set); Flush times
  // any left at the end of the frame as a batch of their own.
  void FoldAttributeTiming(BatchWork* work, BatchWork* baseline);
  void RecordVertexBatch(const BatchWork& work, const BatchWork& attribute_baseline,
                         uint64_t baseline_lighting_issues, size_t first);
  void FlushAttributeTiming();
  const FixedTransform& TransformFor(int bits);
  void CountPacket(const Packet& packet, uint64_t data_bytes,
                   Counter& category);
  void AddPacketTiming(const Packet& packet, uint64_t stream_bits);
  void ApplyCycleModel();
  void WalkIndexedDraw(const DrawRecord& record, FrameWorkItem* draw_item);
  void RetimeFrameApproximate();

  ChipConfig config_;
  Fidelity fidelity_ = Fidelity::kApproximate;
  bool timing_only_ = false;            // of the frame in progress
  bool requested_timing_only_ = false;  // from the next frame
  bool frame_started_ = false;
  ChipStats stats_;
  std::vector<FrameWorkItem> work_;
  std::vector<FrameWorkItem> last_work_;
  double clip_from_normalized_[16] = {};
  bool have_transform_ = false;
  std::array<std::optional<FixedTransform>, 33> fixed_transforms_;
  FloatTransform float_transform_;
  Viewport viewport_;
  bool have_viewport_ = false;

  // Scratch for one batch (SoA), grown once to the largest batch.
  std::vector<int32_t> qx_, qy_, qz_;
  std::vector<float> fx_, fy_, fz_, fcx_, fcy_, fcz_, fcw_;
  std::vector<int64_t> cx_, cy_, cz_, cw_;

  // Local memory: resident index buffers, and the draws already checked
  // against each (a static buffer is validated once, not every frame).
  struct ResidentBuffer {
    std::vector<uint32_t> indices;
    uint64_t stored_bytes = 0;
    struct CheckedRange {
      uint32_t first, count, base, vertex_count;
    };
    std::vector<CheckedRange> checked;
  };
  std::map<uint32_t, ResidentBuffer> resident_;
  // §5.2: vertices kept for temporal coherence, by slot. A kTemporalUpload
  // slot keeps the raws q and their row sums M q; a kSpatioTemporalUpload
  // slot the centre c and its sums M c once, and per vertex the deltas d and
  // their sums M d (so q = c + d and M q = M c + M d). Sums are exact
  // (kept modulo 2^64, exact where it matters: transform_unit.h).
  struct TemporalSlot {
    int bits = 0;
    int delta_bits = -1;           // -1: a kTemporalUpload slot
    std::vector<int32_t> q[3];     // raws, or deltas
    std::vector<int64_t> sums[4];  // exact row sums under m of q[]
    int32_t centre[3] = {};
    int64_t centre_sums[4] = {};
    int64_t m[4][3] = {};
    int exponent[4] = {};
    uint64_t stored_bytes = 0;
  };
  Status ExecuteSpatioTemporalUpload(const Packet& packet);
  Status ExecuteTemporalDrawList(const Packet& packet);
  Status DrawTemporalSlot(const Packet& packet, uint32_t slot_id, int bits,
                          int64_t count, uint64_t at, const BatchWork* bus);
  // Outputs, counts and times a temporal packet's vertices from the slot's
  // kept sums (after its upload or its update to the current matrix). bus:
  // the batch's share of a kTemporalDrawList's packet (its bus counters are
  // the list's); null: the packet is the slot's own.
  void FinishTemporal(const Packet& packet, TemporalSlot& slot, bool upload,
                      int matrix_delta_bits, size_t count,
                      const BatchWork* bus);
  std::vector<uint32_t> list_slots_;  // scratch: a kTemporalDrawList's slots
  std::map<uint32_t, TemporalSlot> temporal_;

  // Lighting state (kSetLighting) and the attribute blocks waiting for the
  // next vertex block (count 0: none).
  ChipLightingSetup lighting_;
  struct PendingAttribute {
    uint32_t count = 0;
    int bits = 0;
    size_t offset = 0;  // of its packet, for errors
    std::vector<double> x, y, z;  // normals
    std::vector<double> rgba;     // colours
  };
  PendingAttribute normals_, colours_;
  // Their timing work, until the vertex block (FoldAttributeTiming).
  BatchWork attribute_work_, attribute_baseline_;
  std::vector<double> ex_, ey_, ez_, enx_, eny_, enz_, px_, py_, pz_, shaded_;
  std::vector<double> vertex_colour_;

  FrameOutput output_;
  FrameOutput last_output_;
  std::vector<StatValue> last_stats_;
  uint32_t draw_first_vertex_ = 0;
  uint32_t draw_first_index_ = 0;
  size_t draw_first_item_ = 0;      // work_ index of the draw's first item
  uint64_t indexed_draws_ = 0;      // this frame, walked through the cache
  VertexCache vertex_cache_{1};
  std::vector<uint32_t> block_of_;  // scratch: draw vertex -> its block item
  uint64_t frames_completed_ = 0;
};

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CHIP_H_
