// The driver: takes validated draws from the API, chooses each stream's
// precision, encodes the frame's packets and submits them to the chip at the
// frame boundary.
//
// Per draw (§3, §3.5, §7.2): the geometry's bounding cube (computed once for
// static buffer geometry, per draw for client arrays), the full-precision
// matrix clip_from_normalized = P * MV * (translate(c) scale(h)), the vertex
// bits from the precision policy, the vertices quantised to those bits and
// bit-packed in batches of batch_vertices, the indices at the fewest bits that
// hold the draw's range. Unchanged transform and viewport state is not re-sent.
#ifndef VPSIM_DRIVER_DRIVER_H_
#define VPSIM_DRIVER_DRIVER_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "chip_model/chip.h"
#include "chip_model/chip_config.h"
#include "core/lighting_state.h"
#include "core/stats.h"
#include "core/status.h"
#include "driver/bounding_cube.h"
#include "driver/node_culling.h"
#include "driver/precision.h"
#include "driver/octree.h"
#include "driver/stream_encoder.h"
#include "driver/vertex_plan.h"
#include "driver/view_planner.h"

namespace vpsim {

enum class PrecisionMode {
  kFloat32,        // IEEE single precision, the baseline
  kUniformFixed,   // one width per draw (§3.5)
  kViewDependent,  // per octree node (§4); needs static geometry's octree
};

struct PrecisionPolicy {
  PrecisionMode mode = PrecisionMode::kUniformFixed;
  double tolerance_px = 1.0;  // requested screen accuracy
  int fixed_bits = 0;         // > 0: the client set the bits; 0: planned
  // §5.1: view-dependent draws of static geometry send each planned octree
  // node's vertices as deltas from a centre (kSpatialBlock); the chip's
  // output is bit for bit the same as without.
  bool spatial_coherence = false;
  // §5.2: view-dependent draws of static geometry keep each octree leaf's
  // vertices on the chip (kTemporalUpload) and, while a leaf's bits and the
  // transform's row exponents stay the same, only ask for them again
  // (kTemporalDraw, dM applied to the kept sums); bit for bit the same output.
  // With spatial_coherence too, each leaf's batch is kept as centre + deltas
  // (kSpatioTemporalUpload) and a draw applies dM to both, the combined
  // form M'x' = Mx + dMx + M dx + dM dx. A draw that cannot be temporal
  // (culled or lit) goes as spatial blocks then, else as plain blocks.
  bool temporal_coherence = false;
};

// Indices of a static element buffer, widened to 32 bits by the API. The chip
// keeps them in its local memory (kIndexBuffer); the driver uploads them once
// per `version` and later draws only reference them (kDrawResident).
struct ResidentIndexData {
  uint32_t buffer_id = 0;   // > 0, unique per buffer and index type
  uint64_t version = 0;     // changes whenever the data does
  const uint32_t* indices = nullptr;  // the whole buffer
  size_t count = 0;
  uint32_t max_index = 0;   // over the whole buffer
};

// A draw as the API hands it over: everything resolved and validated.
struct DrawCall {
  double projection[16];  // column-major
  double modelview[16];
  Viewport viewport;
  const float* positions = nullptr;  // xyz, `stride_floats` apart
  size_t stride_floats = 3;
  size_t vertex_count = 0;           // vertices positions[0 .. count) exist
  const uint32_t* indices = nullptr; // null: non-indexed, draw 0..count
  size_t index_count = 0;
  // Resident indices instead of `indices`: the draw uses
  // resident->indices[first_index, first_index + index_count), whose smallest
  // and largest values are index_min and index_max.
  const ResidentIndexData* resident = nullptr;
  uint32_t first_index = 0;
  uint32_t index_min = 0, index_max = 0;
  // Non-null for geometry from a static buffer object: the cube of the
  // vertices the draw references, computed once (api/context.h, CachedCube).
  const BoundingCube* static_cube = nullptr;
  // The octree over the same vertices from positions[0], for view-dependent
  // precision. A draw that does not send exactly its vertices falls back to
  // uniform precision.
  const Octree* octree = nullptr;
  PrecisionPolicy policy;
  // View-dependent draws only (they have the octree): skip the nodes whose
  // triangles GL would not draw (node_culling.h).
  NodeCullingPolicy culling;
  // Lighting (§6): the GL state (null: lighting off, white vertices), the
  // normals (null: current_normal for every vertex) and colours (null:
  // current_color) of the same vertices as `positions`.
  const LightingState* lighting = nullptr;
  const float* normals = nullptr;
  size_t normal_stride_floats = 3;
  float current_normal[3] = {0, 0, 1};
  const float* colors = nullptr;
  size_t color_stride_floats = 4;
  int color_size = 4;  // 3: alpha 1
  float current_color[4] = {1, 1, 1, 1};
  int colour_bits = 8;  // output colour bits per channel, 1..16
};

struct DriverStats {
  DriverStats();
  StatGroup group{"driver"};
  Counter& draws = group.AddCounter("draws", Unit::kCount, "draws submitted");
  Counter& vertices_sent = group.AddCounter("vertices_sent", Unit::kCount,
      "vertices quantised and sent");
  Counter& paper_bits_max = group.AddCounter("paper_bits_max", Unit::kBits,
      "largest §3.5 bit count of a draw in the frame");
  Counter& paper_bits_far_plane_max = group.AddCounter(
      "paper_bits_far_plane_max", Unit::kBits,
      "largest §3.5 bit count with the literal far plane as 'far'");
  Counter& bound_bits_max = group.AddCounter("bound_bits_max", Unit::kBits,
      "largest bit count the chip's own error bound asked for");
  Counter& guard_bits_max = group.AddCounter("guard_bits_max", Unit::kBits,
      "largest number of bits added to §3.5 to keep the tolerance");
  Counter& guarded_draws = group.AddCounter("guarded_draws", Unit::kCount,
      "draws that needed guard bits beyond §3.5");
  Counter& unreachable_draws = group.AddCounter("unreachable_draws", Unit::kCount,
      "draws for which even 32 bits cannot guarantee the tolerance");
  Counter& vertex_bits_min = group.AddCounter("vertex_bits_min", Unit::kBits,
      "fewest bits per coordinate sent in the frame (0 = float32 only)");
  Counter& vertex_bits_max = group.AddCounter("vertex_bits_max", Unit::kBits,
      "most bits per coordinate sent in the frame (32 for float32)");
  Counter& coordinate_bits_sent = group.AddCounter("coordinate_bits_sent",
      Unit::kBits, "sum of the bit widths of the coordinates sent");
  Counter& lighting_planned_draws = group.AddCounter("lighting_planned_draws",
      Unit::kCount, "fixed-point draws whose position bits also met the lighting bound "
      "(positional lights or a local viewer, position_lighting_bound.h)");
  Counter& lighting_position_bits_max = group.AddCounter("lighting_position_bits_max",
      Unit::kBits, "most position bits the lighting bound asked for in the frame "
      "(0: no positional lighting)");
  Counter& view_dependent_draws = group.AddCounter("view_dependent_draws",
      Unit::kCount, "draws planned per octree node (§4)");
  Counter& planner_nodes_visited = group.AddCounter("planner_nodes_visited",
      Unit::kCount, "octree nodes the §4.4 walk visited");
  Counter& spatial_draws = group.AddCounter("spatial_draws", Unit::kCount,
      "view-dependent draws sent as node centres and deltas (§5.1)");
  Counter& temporal_draws = group.AddCounter(
      "temporal_draws", Unit::kCount,
      "view-dependent draws sent with temporal coherence only (§5.2)");
  Counter& spatio_temporal_draws =
      group.AddCounter("spatio_temporal_draws", Unit::kCount,
                       "view-dependent draws sent with spatial and temporal "
                       "coherence (§5.2, combined form)");
  Counter& temporal_reused = group.AddCounter("temporal_reused", Unit::kCount,
      "vertices the chip retransformed from local memory (kTemporalDraw)");
  Counter& temporal_declined_draws = group.AddCounter("temporal_declined_draws",
      Unit::kCount, "draws asked for temporal coherence sent as blocks instead: culled "
      "(the order changes with the view), or lit or coloured (the slots keep positions "
      "only; planned as the form without temporal coherence)");
  Counter& temporal_uploaded = group.AddCounter("temporal_uploaded", Unit::kCount,
      "vertices sent again for temporal coherence: new, or their bits or the "
      "row exponents changed");
  Counter& limit_vertices =
      group.AddCounter("limit_vertices", Unit::kCount,
                       "vertices sent as their node's centre where the planner "
                       "found that within the "
                       "tolerance (§5.1 LIMIT, delta width 0)");
  Counter& spatial_fallback_blocks = group.AddCounter("spatial_fallback_blocks",
      Unit::kCount, "batches of a spatial draw whose deltas did not fit n + 1 bits, "
      "sent as plain vertex blocks");
  // Node culling (node_culling.h): what was skipped, by reason.
  Counter& culled_draws = group.AddCounter("culled_draws", Unit::kCount,
      "view-dependent draws sent with culled nodes left out");
  Counter& cull_declined_draws = group.AddCounter("cull_declined_draws", Unit::kCount,
      "draws sent whole because their per-frame indices would cost more bus "
      "bytes than the culled vertices save");
  Counter& cull_declined_triangles = group.AddCounter("cull_declined_triangles",
      Unit::kCount, "triangles the declined draws could have left out");
  Counter& cull_nodes_frustum = group.AddCounter("cull_nodes_frustum", Unit::kCount,
      "octree nodes skipped: triangle box beyond a clip plane");
  Counter& cull_nodes_back_face = group.AddCounter("cull_nodes_back_face", Unit::kCount,
      "octree nodes skipped: normal cone facing away (vpCullFace)");
  Counter& cull_triangles_frustum = group.AddCounter("cull_triangles_frustum",
      Unit::kCount, "triangles not sent: beyond a clip plane");
  Counter& cull_triangles_back_face = group.AddCounter("cull_triangles_back_face",
      Unit::kCount, "triangles not sent: culled faces");
  Counter& cull_vertices_frustum = group.AddCounter("cull_vertices_frustum",
      Unit::kCount, "vertices neither sent nor transformed; one of their "
      "triangles was beyond a clip plane");
  Counter& cull_vertices_back_face = group.AddCounter("cull_vertices_back_face",
      Unit::kCount, "vertices neither sent nor transformed; all their triangles culled faces");
  Counter& cull_vertices_unreferenced = group.AddCounter("cull_vertices_unreferenced",
      Unit::kCount, "vertices of a culled draw that no triangle uses, not sent");
  Counter& cull_nodes_visited = group.AddCounter("cull_nodes_visited", Unit::kCount,
      "octree nodes the culling walk visited");
  // Figure 9's histogram: vertices sent at n bits per coordinate, n in 2..32.
  Counter& vertices_at_bits(int bits) { return *vertices_at_bits_[bits]; }

 private:
  Counter* vertices_at_bits_[33] = {};
};

class Driver {
 public:
  explicit Driver(const ChipConfig& config);

  // Encodes one draw into the frame's stream: the vertices it references
  // ([min, max] of the indices, or all of them) are sent, and the chip outputs
  // them in order. *first and *count (may be null) say which they were. An
  // error (non-finite positions) leaves the stream as it was.
  // *order (may be null), when not null on return, gives the source vertex
  // of each sent vertex (first + order[i]); null means first + i.
  Status Draw(const DrawCall& call, uint32_t* first = nullptr,
              uint32_t* count = nullptr, const uint32_t** order = nullptr);
  // Ends the frame: sends the stream to the chip, which executes it.
  Status EndFrame();

  const Chip& chip() const { return *chip_; }
  // For the chip's simulation options (fidelity, timing-only), which change
  // no byte the driver sends.
  Chip& mutable_chip() { return *chip_; }
  // Driver and chip statistics of the last completed frame.
  const std::vector<StatValue>& last_frame_stats() const { return last_stats_; }

  // The fitted fidelity level (fit/fitted_level.h) in the chip's place: at
  // EndFrame the frame's stream and the driver's statistics go to the
  // predictor, whose statistics follow the driver's instead of the chip's,
  // and the chip executes nothing. Set it before the first frame (CHECKed)
  // and keep it: a chip that missed frames would lack their resident state.
  using FramePredictor = std::function<Status(std::span<const uint8_t> stream,
                                              const std::vector<StatValue>& driver_stats,
                                              std::vector<StatValue>* stats)>;
  void set_frame_predictor(FramePredictor predictor);
  bool has_frame_predictor() const { return bool(predictor_); }
  // Frames ended (EndFrame calls), whether the chip or the predictor ran them.
  uint64_t frames_ended() const { return frames_ended_; }
  // The planner's answer for the last draw.
  const UniformPlan& last_plan() const { return last_plan_; }
  // Per vertex of the last successful Draw (vertex_plan.h), in array order
  // relative to its first referenced vertex (*first of Draw). Empty after a
  // draw that referenced nothing. O(vertices); reads what Draw kept.
  void LastDrawVertexPlan(DrawVertexPlan* out) const;

 private:
  void EncodeVertices(int bits, uint32_t count, bool spatial);
  void EncodeTemporal(const double transform[16], uint64_t octree_id,
                      bool spatial);
  void EncodeSpatial(const PlannedRange& range, uint32_t start, uint32_t n);
  // §5.1: the centre (midpoint of the raws [start, start + n) per axis) and
  // the deltas into dx_, dy_, dz_ at the fewest bits that hold them; false
  // (nothing written) where they would need more than min(bits + 1, 32).
  // limit (the planner's PlannedRange::limit): delta width 0, no deltas.
  bool SpatialDeltas(int bits, bool limit, uint32_t start, uint32_t n,
                     int32_t centre[3], int* delta_bits);
  // The node-culling hook of a view-dependent draw: true when the culled
  // form (culled_) is to be sent.
  bool CullViewDependent(const DrawCall& call, const BoundingCube& cube,
                         const double transform[16], uint32_t count);
  // Gathers and checks the draw's normals and colours in sent order (an
  // error names the vertex); decides which blocks go with the vertices.
  // Whether a draw sends normals (lighting on) or colours (colour material,
  // or unlit with a colour array or a current colour other than white):
  // what PrepareAttributes prepares, known before the draw is planned.
  bool SendsNormals() const;
  bool SendsColours(const DrawCall& call) const;
  Status PrepareAttributes(const DrawCall& call, uint32_t first, uint32_t count,
                           const uint32_t* order, bool float32);
  void EncodeAttributes(uint32_t start, uint32_t n);

  // What LastDrawVertexPlan needs of the last draw (set by Draw).
  struct LastDraw {
    uint32_t first = 0, count = 0;
    int bits = 0;  // 0: float32 (or nothing referenced: count 0)
    const Octree* octree = nullptr;  // view-dependent draws only
    bool culled = false;
  };
  LastDraw last_draw_;

  ChipConfig config_;
  std::unique_ptr<Chip> chip_;
  FramePredictor predictor_;
  uint64_t frames_ended_ = 0;
  StreamEncoder encoder_;
  DriverStats stats_;
  std::vector<StatValue> last_stats_;
  UniformPlan last_plan_;
  bool frame_open_ = false;
  double sent_transform_[16] = {};
  bool transform_sent_ = false;
  Viewport sent_viewport_;
  bool viewport_sent_ = false;
  // Scratch, grown once.
  std::vector<int32_t> qx_, qy_, qz_;
  std::vector<int32_t> dx_, dy_, dz_;
  std::vector<float> fx_, fy_, fz_;
  std::vector<uint32_t> rebased_;
  // Resident buffer id -> what the chip holds under it (see Draw).
  std::map<uint32_t, uint64_t> uploaded_;
  std::vector<PlannedRange> ranges_;
  ViewPlan view_plan_;
  struct RemappedIndices {
    uint64_t version = 0;
    uint64_t octree_id = 0;
    std::vector<uint32_t> indices;
  };
  std::map<uint32_t, RemappedIndices> remapped_;
  NodeCuller culler_;
  CulledDraw culled_;
  // Lighting: the setup last sent (kSetLighting), and the draw's attributes.
  std::vector<uint8_t> sent_lighting_;
  ChipLightingSetup lighting_setup_;
  bool send_normals_ = false, send_colors_ = false;
  bool constant_normal_ = false, constant_color_ = false;
  int normal_bits_ = 0, color_bits_ = 0;  // 0: float32
  std::vector<float> nx_, ny_, nz_, rgba_;
  std::vector<int32_t> qnx_, qny_, qnz_;
  std::vector<uint32_t> qrgba_;
  // §5.2: what the chip keeps per slot (slot = 1 + the range's first vertex
  // in octree order), as the driver sent it.
  struct TemporalSlot {
    int bits = 0;
    uint32_t count = 0;
    bool spatial = false;  // kept as centre + deltas (kSpatioTemporalUpload)
    bool limit = false;    // ... of delta width 0 (§5.1 LIMIT)
    int exponent[4] = {};
  };
  std::map<uint32_t, TemporalSlot> temporal_slots_;
  // Held slots named together in one kTemporalDrawList, at most this many a
  // packet: 8 + 4 + 4 k bytes instead of 16 k, and short enough that its bus
  // time hides behind the first slot's transform (the packet's bytes are
  // that batch's, chip.cpp).
  static constexpr size_t kSlotsPerTemporalList = 16;
  std::vector<uint32_t> held_slots_;
  uint64_t temporal_octree_id_ = 0;
};

}  // namespace vpsim

#endif  // VPSIM_DRIVER_DRIVER_H_
