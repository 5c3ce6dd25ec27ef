#include "driver/driver.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "core/check.h"
#include "core/fixed_point.h"
#include "driver/lighting_setup.h"
#include "driver/position_lighting_bound.h"
#include "driver/view_planner.h"

namespace vpsim {
namespace {

// Column-major c = a * b.
void Multiply(const double a[16], const double b[16], double c[16]) {
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = sum;
    }
  }
}

int IndexBits(uint32_t range) {
  int bits = 1;
  while (bits < 32 && (uint64_t{1} << bits) <= range) ++bits;
  return bits;
}

// The error for a vertex range that failed the finite (and inside-the-cube)
// check: the first non-finite vertex by its index in the client's array.
Status NonFiniteVertexError(const float* base, size_t stride, uint32_t first,
                            uint32_t count) {
  for (uint32_t i = 0; i < count; ++i) {
    const float* p = base + size_t(i) * stride;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      return Status::Error("vertex array: vertex " + std::to_string(first + i) +
                           " is not finite");
    }
  }
  return Status::Error(
      "vertex array changed outside the bounding cube of its buffer");
}

}  // namespace

DriverStats::DriverStats() {
  // Figure 9: how many vertices were sent at each width.
  for (int n = 2; n <= 32; ++n) {
    vertices_at_bits_[n] = &group.AddCounter(
        "vertices_at_" + std::to_string(n) + "_bits", Unit::kCount,
        "vertices sent with " + std::to_string(n) + " bits per coordinate" +
            (n == 32 ? " (or as float32)" : ""));
  }
  group.AddFormula("average_bits_per_coordinate", Unit::kBits,
                   "bits per coordinate over the vertices sent (float32 = 32)",
                   [this] { return Ratio(double(coordinate_bits_sent.value()),
                                         3.0 * double(vertices_sent.value())); });
}

Driver::Driver(const ChipConfig& config)
    : config_(config), chip_(std::make_unique<Chip>(config)) {}

Status Driver::Draw(const DrawCall& call, uint32_t* sent_first,
                    uint32_t* sent_count, const uint32_t** sent_order) {
  VPSIM_CHECK(call.positions != nullptr || call.vertex_count == 0);
  if (sent_first != nullptr) *sent_first = 0;
  if (sent_count != nullptr) *sent_count = 0;
  if (sent_order != nullptr) *sent_order = nullptr;
  last_draw_ = LastDraw{};
  // The vertices the draw references: all of them, or the index range.
  uint32_t first = 0, last = 0;
  if (call.resident != nullptr) {
    if (call.index_count == 0) return Status::Ok();
    VPSIM_CHECK(call.index_max < call.vertex_count &&
                call.first_index + call.index_count <= call.resident->count);
    first = call.index_min;
    last = call.index_max;
  } else if (call.indices != nullptr) {
    if (call.index_count == 0) return Status::Ok();
    uint32_t lo = UINT32_MAX, hi = 0;
    for (size_t i = 0; i < call.index_count; ++i) {
      lo = std::min(lo, call.indices[i]);
      hi = std::max(hi, call.indices[i]);
    }
    VPSIM_CHECK_MSG(hi < call.vertex_count, "index beyond the vertex array");
    first = lo;
    last = hi;
  } else {
    if (call.vertex_count == 0) return Status::Ok();
    last = uint32_t(call.vertex_count - 1);
  }
  const uint32_t count = last - first + 1;
  const float* base = call.positions + size_t(first) * call.stride_floats;

  BoundingCube cube;
  if (call.static_cube != nullptr) {
    cube = *call.static_cube;
  } else if (Status s = ComputeBoundingCube(base, call.stride_floats, count, &cube);
             !s.ok()) {
    // s counts from `first`; the client knows its vertices by array index.
    return NonFiniteVertexError(base, call.stride_floats, first, count);
  }

  double clip_from_object[16];
  Multiply(call.projection, call.modelview, clip_from_object);
  double transform[16];
  int bits = 0;
  if (call.policy.mode == PrecisionMode::kFloat32) {
    std::memcpy(transform, clip_from_object, sizeof transform);
  } else {
    double object_from_normalized[16];
    cube.ObjectFromNormalized(object_from_normalized);
    Multiply(clip_from_object, object_from_normalized, transform);
    last_plan_ = PlanUniform(call.projection, transform, call.viewport,
                             call.policy.tolerance_px);
    bits = call.policy.fixed_bits > 0 ? call.policy.fixed_bits : last_plan_.bits;
  }

  // The chip's light setup (§6), before the plan: with positional lights or
  // a local viewer the positions' bits reach the colour too
  // (position_lighting_bound.h).
  {
    double eye_from_vertex[16];
    if (bits == 0) {
      std::memcpy(eye_from_vertex, call.modelview, sizeof eye_from_vertex);
    } else {
      double object_from_normalized[16];
      cube.ObjectFromNormalized(object_from_normalized);
      Multiply(call.modelview, object_from_normalized, eye_from_vertex);
    }
    const LightingState off;
    BuildChipLightingSetup(call.lighting != nullptr ? *call.lighting : off, call.modelview,
                           eye_from_vertex, &cube, call.colour_bits, &lighting_setup_);
  }
  const PositionLightingBound lighting_bound(lighting_setup_);
  const bool plan_lighting = bits != 0 && call.policy.fixed_bits == 0 && lighting_bound.active();

  // The ranges to send and their bits: one range for uniform precision, the
  // planner's octree ranges for view-dependent (§4.4), whose vertices go in
  // octree order.
  const bool view_dependent =
      bits != 0 && call.policy.mode == PrecisionMode::kViewDependent &&
      call.policy.fixed_bits == 0 && call.octree != nullptr && first == 0 &&
      count == call.octree->order.size() &&
      (call.resident == nullptr || call.resident->max_index < count);
  const uint32_t* order = nullptr;
  ranges_.clear();
  // Both switches: the spatio-temporal form (§5.2, kSpatioTemporalUpload).
  // The chip's temporal slots keep positions only (no normals or colours to
  // light), so a draw that sends either cannot be kept: it is planned and
  // sent as the non-temporal form would be, since the finer per-leaf split
  // of the temporal plan would only add packets to it.
  const bool wants_temporal = view_dependent && call.policy.temporal_coherence;
  const bool temporal = wants_temporal && !SendsNormals() && !SendsColours(call);
  if (wants_temporal && !temporal) ++stats_.temporal_declined_draws;
  const bool spatial = view_dependent && call.policy.spatial_coherence;
  int lighting_bits = 0;
  if (view_dependent) {
    PlanViewDependent(*call.octree, call.projection, transform, call.viewport,
                      call.policy.tolerance_px, &view_plan_,
                      temporal  ? RangeSplit::kLeaves
                      : spatial ? RangeSplit::kSpatial
                                : RangeSplit::kMerged,
                      plan_lighting ? &lighting_bound : nullptr);
    ranges_ = view_plan_.ranges;
    order = call.octree->order.data();
    lighting_bits = view_plan_.lighting_bits_max;
  } else {
    if (plan_lighting) {
      // One width for the draw: what its vertex nearest to a light (or the
      // eye), relative to its weights, needs.
      double allowed = INFINITY;
      for (uint32_t i = 0; i < count; ++i) {
        const float* p = base + size_t(i) * call.stride_floats;
        const double u[3] = {(p[0] - cube.center[0]) / cube.half_extent,
                             (p[1] - cube.center[1]) / cube.half_extent,
                             (p[2] - cube.center[2]) / cube.half_extent};
        const double a = lighting_bound.AllowedError(u);
        if (a < allowed) allowed = a;  // NaN positions: caught when quantised
      }
      lighting_bits = lighting_bound.BitsForError(allowed);
      if (lighting_bits > 32) {
        last_plan_.reachable = false;
        lighting_bits = 32;
      }
      bits = std::max(bits, lighting_bits);
    }
    ranges_.push_back({0, count, bits});
  }
  if (lighting_bits > 0) {
    ++stats_.lighting_planned_draws;
    stats_.lighting_position_bits_max.SetMax(uint64_t(std::min(lighting_bits, 32)));
  }
  const bool culled =
      view_dependent && call.culling.any() && CullViewDependent(call, cube, transform, count);
  if (culled) {
    ranges_ = culled_.ranges;
    order = culled_.order.data();
  }
  const uint32_t sent = culled ? uint32_t(culled_.order.size()) : count;
  last_draw_ = {first, count, bits, view_dependent ? call.octree : nullptr, culled};

  // Quantise first, so that a bad vertex leaves the stream untouched.
  if (qx_.size() < count) {
    for (auto* v : {&qx_, &qy_, &qz_}) v->resize(count);
    for (auto* v : {&fx_, &fy_, &fz_}) v->resize(count);
  }
  if (bits == 0) {
    for (uint32_t i = 0; i < count; ++i) {
      const float* p = base + size_t(i) * call.stride_floats;
      fx_[i] = p[0];
      fy_[i] = p[1];
      fz_[i] = p[2];
    }
  } else {
    const double cx = cube.center[0], cy = cube.center[1], cz = cube.center[2];
    bool finite_and_inside = true;
    for (const PlannedRange& range : ranges_) {
      // u = (p - c) / h in [-1, 1]; raw = round(u (2^(n-1) - 1)), stream_format.h.
      const double scale = (std::ldexp(1.0, range.bits - 1) - 1.0) / cube.half_extent;
      const double limit = std::ldexp(1.0, range.bits - 1) - 0.5;
      for (uint32_t i = range.first; i < range.first + range.count; ++i) {
        const uint32_t v = order != nullptr ? order[i] : i;
        const float* p = base + size_t(v) * call.stride_floats;
        const double x = (p[0] - cx) * scale, y = (p[1] - cy) * scale,
                     z = (p[2] - cz) * scale;
        // NaN fails every comparison, so it is caught here too.
        finite_and_inside &= std::fabs(x) < limit && std::fabs(y) < limit &&
                             std::fabs(z) < limit;
        qx_[i] = int32_t(RoundHalfAway(finite_and_inside ? x : 0.0));
        qy_[i] = int32_t(RoundHalfAway(finite_and_inside ? y : 0.0));
        qz_[i] = int32_t(RoundHalfAway(finite_and_inside ? z : 0.0));
      }
    }
    if (!finite_and_inside) {
      return NonFiniteVertexError(base, call.stride_floats, first, count);
    }
  }

  // The vertices' normals and colours (§6), checked before anything is
  // encoded.
  if (Status s = PrepareAttributes(call, first, sent, order, bits == 0); !s.ok()) return s;

  if (sent == 0) {  // everything culled: nothing to send
    ++stats_.draws;
    return Status::Ok();
  }
  if (!frame_open_) {
    encoder_.Begin();
    frame_open_ = true;
  }
  if (!transform_sent_ ||
      std::memcmp(transform, sent_transform_, sizeof transform) != 0) {
    encoder_.SetTransform(transform);
    std::memcpy(sent_transform_, transform, sizeof transform);
    transform_sent_ = true;
  }
  const Viewport& vp = call.viewport;
  if (!viewport_sent_ || vp.x != sent_viewport_.x || vp.y != sent_viewport_.y ||
      vp.width != sent_viewport_.width || vp.height != sent_viewport_.height ||
      vp.depth_near != sent_viewport_.depth_near ||
      vp.depth_far != sent_viewport_.depth_far) {
    encoder_.SetViewport(vp.x, vp.y, vp.width, vp.height, vp.depth_near,
                         vp.depth_far);
    sent_viewport_ = vp;
    viewport_sent_ = true;
  }
  {
    // kSetLighting when the setup changed (the chip starts with lighting off
    // and 8 colour bits, so that needs no packet).
    StreamEncoder scratch;
    scratch.SetLighting(lighting_setup_);
    const bool is_default = !lighting_setup_.enabled && lighting_setup_.colour_bits == 8;
    if (sent_lighting_.empty() ? !is_default : scratch.bytes() != sent_lighting_) {
      encoder_.SetLighting(lighting_setup_);
      sent_lighting_ = scratch.bytes();
    }
  }
  // Temporal coherence (§5.2) reuses what the chip kept per slot of the
  // octree order; a culled draw's order changes with the view, so it goes as
  // plain (or spatial) blocks (a lit or coloured one was declined above).
  if (temporal && !culled) {
    EncodeTemporal(transform, call.octree->id, spatial);
  } else {
    if (temporal) ++stats_.temporal_declined_draws;
    EncodeVertices(bits == 0 ? 0 : -1, sent, spatial);
  }

  // In octree order, index v names the vertex at position inverse[v].
  const uint32_t* inverse = view_dependent ? call.octree->inverse.data() : nullptr;
  uint32_t index_count = 0;
  if (culled) {
    // The kept triangles' indices, per frame (see CullViewDependent).
    encoder_.IndexBlock(IndexBits(sent - 1), 0, culled_.indices.size(), culled_.indices.data());
    encoder_.Draw(sent, uint32_t(culled_.indices.size()));
  } else if (call.resident != nullptr) {
    const ResidentIndexData& r = *call.resident;
    const uint32_t* upload = r.indices;
    uint32_t id = r.buffer_id;
    if (inverse != nullptr) {
      // The same static indices renamed to octree order, kept resident under
      // their own id (the high bit), built once per buffer version.
      id = r.buffer_id | 0x80000000u;
      RemappedIndices& remapped = remapped_[id];
      if (remapped.version != r.version || remapped.octree_id != call.octree->id) {
        remapped.indices.resize(r.count);
        for (size_t k = 0; k < r.count; ++k) remapped.indices[k] = inverse[r.indices[k]];
        remapped.version = r.version;
        remapped.octree_id = call.octree->id;
      }
      upload = remapped.indices.data();
    }
    // What the chip holds is named by the buffer's version and, renamed, the
    // octree's id.
    const uint64_t held = r.version * 1000003u + (inverse != nullptr ? call.octree->id : 0);
    auto it = uploaded_.find(id);
    if (it == uploaded_.end() || it->second != held) {
      encoder_.IndexBuffer(id, IndexBits(r.max_index), 0, r.count, upload);
      uploaded_[id] = held;
    }
    encoder_.DrawResident(count, id, call.first_index, uint32_t(call.index_count),
                          first);
  } else if (call.indices != nullptr) {
    rebased_.resize(call.index_count);
    for (size_t i = 0; i < call.index_count; ++i) {
      rebased_[i] = inverse != nullptr ? inverse[call.indices[i]] : call.indices[i] - first;
    }
    encoder_.IndexBlock(IndexBits(count - 1), 0, rebased_.size(), rebased_.data());
    index_count = uint32_t(call.index_count);
  } else if (inverse != nullptr) {
    // A non-indexed draw sent in octree order: consecutive triples of the
    // sent vertices are no longer the client's triangles, so the draw names
    // them by index (vertex i of the client's order went to inverse[i]).
    rebased_.resize(count);
    for (uint32_t i = 0; i < count; ++i) rebased_[i] = inverse[i];
    encoder_.IndexBlock(IndexBits(count - 1), 0, rebased_.size(), rebased_.data());
    index_count = count;
  }
  if (call.resident == nullptr && !culled) encoder_.Draw(count, index_count);
  if (sent_first != nullptr) *sent_first = first;
  if (sent_count != nullptr) *sent_count = sent;
  if (sent_order != nullptr) *sent_order = order;

  for (const PlannedRange& range : ranges_) {
    stats_.vertices_at_bits(range.bits == 0 ? 32 : range.bits) += range.count;
    stats_.coordinate_bits_sent += 3 * uint64_t(range.bits == 0 ? 32 : range.bits) * range.count;
  }
  if (spatial && !temporal) ++stats_.spatial_draws;
  if (temporal && !spatial) ++stats_.temporal_draws;
  if (temporal && spatial) ++stats_.spatio_temporal_draws;
  if (view_dependent) {
    ++stats_.view_dependent_draws;
    stats_.planner_nodes_visited += view_plan_.nodes_visited;
    if (!view_plan_.reachable) ++stats_.unreachable_draws;
  }
  ++stats_.draws;
  stats_.vertices_sent += sent;
  for (const PlannedRange& range : ranges_) {
    const uint64_t sent_bits = range.bits == 0 ? 32 : uint64_t(range.bits);
    if (stats_.vertex_bits_min.value() == 0 || sent_bits < stats_.vertex_bits_min.value()) {
      stats_.vertex_bits_min.Set(sent_bits);
    }
    stats_.vertex_bits_max.SetMax(sent_bits);
  }
  if (bits != 0) {
    stats_.paper_bits_max.SetMax(uint64_t(last_plan_.paper_bits));
    stats_.paper_bits_far_plane_max.SetMax(uint64_t(last_plan_.paper_bits_far_plane));
    stats_.bound_bits_max.SetMax(uint64_t(last_plan_.bound_bits));
    stats_.guard_bits_max.SetMax(uint64_t(last_plan_.guard_bits));
    if (last_plan_.guard_bits > 0) ++stats_.guarded_draws;
    if (!last_plan_.reachable) ++stats_.unreachable_draws;
  }
  return Status::Ok();
}

// Culled draws cannot use the resident indices: those name every vertex in
// octree order, and the kept vertices are a per-frame subset. Of the two ways
// to send the kept triangles, per-frame kIndexBlock and a resident list per
// culling state, the per-frame block is chosen: the culling state changes
// with almost every camera move (a resident list would be uploaded as often
// and cost the same bytes plus chip memory), and it needs no id space beside
// the API's. When those indices would cost more bus bytes than the skipped
// vertices save (typically back-face culling alone of a resident mesh), the
// draw is sent whole, as without culling, and counted as declined.
bool Driver::CullViewDependent(const DrawCall& call, const BoundingCube& cube,
                               const double transform[16], uint32_t count) {
  CullingSource source;
  source.positions = call.positions;
  source.stride_floats = call.stride_floats;
  source.cube = &cube;
  if (call.resident != nullptr) {
    source.indexed = true;
    source.indices = call.resident->indices + call.first_index;
    source.index_count = call.index_count;
    source.buffer_id = call.resident->buffer_id;
    source.version = call.resident->version;
    source.first_index = call.first_index;
  } else if (call.indices != nullptr) {
    source.indexed = true;
    source.indices = call.indices;
    source.index_count = call.index_count;
  } else {
    source.index_count = count;
  }
  // What the draw costs sent whole: its vertices, and its indices unless
  // they are resident.
  uint64_t whole = 0;
  for (const PlannedRange& r : ranges_) whole += VertexBlockBytes(r.bits, r.count);
  if (call.resident == nullptr) {
    // Client indices, or the octree-order indices of a non-indexed draw.
    whole += IndexBlockBytes(IndexBits(count - 1),
                             call.indices != nullptr ? call.index_count : count);
  }
  const NodeCuller::Outcome outcome =
      culler_.Cull(*call.octree, source, transform, ranges_, call.culling, whole, &culled_);
  const CullResult& r = culler_.last_result();
  stats_.cull_nodes_visited += r.nodes_visited;
  if (outcome == NodeCuller::Outcome::kNothingDropped) return false;
  if (outcome == NodeCuller::Outcome::kDeclined) {
    ++stats_.cull_declined_draws;
    stats_.cull_declined_triangles += r.triangles_frustum + r.triangles_back_face;
    return false;
  }
  ++stats_.culled_draws;
  stats_.cull_nodes_frustum += r.nodes_frustum;
  stats_.cull_nodes_back_face += r.nodes_back_face;
  stats_.cull_triangles_frustum += r.triangles_frustum;
  stats_.cull_triangles_back_face += r.triangles_back_face;
  stats_.cull_vertices_frustum += culled_.vertices_frustum;
  stats_.cull_vertices_back_face += culled_.vertices_back_face;
  stats_.cull_vertices_unreferenced += culled_.vertices_unreferenced;
  return true;
}

// §7.1: batches of batch_vertices, one vertex block each; a range's bits
// hold within its blocks. bits 0: float32 (one range), else ranges_' bits.
void Driver::EncodeVertices(int bits, uint32_t count, bool spatial) {
  const uint32_t batch = uint32_t(config_.batch_vertices);
  if (bits == 0) {
    for (uint32_t start = 0; start < count; start += batch) {
      const uint32_t n = std::min(batch, count - start);
      EncodeAttributes(start, n);
      encoder_.VertexBlockFloat(n, fx_.data() + start, fy_.data() + start,
                                fz_.data() + start);
    }
    return;
  }
  for (const PlannedRange& range : ranges_) {
    const uint32_t end = range.first + range.count;
    for (uint32_t start = range.first; start < end; start += batch) {
      const uint32_t n = std::min(batch, end - start);
      EncodeAttributes(start, n);
      if (spatial) {
        EncodeSpatial(range, start, n);
        continue;
      }
      encoder_.VertexBlockFixed(range.bits, n, qx_.data() + start,
                                qy_.data() + start, qz_.data() + start);
    }
  }
}

// §5.1: one batch of a node as its centre, the midpoint of the batch's raws
// per axis, and deltas at the fewest bits that hold them. The octree halves
// a node's extent per level, so its deltas need about one bit less per
// level than the vertices' n. The deltas are exact (q = centre + delta), so
// the chip's output is the same bits as for the plain block.
void Driver::EncodeSpatial(const PlannedRange& range, uint32_t start, uint32_t n) {
  int32_t centre[3];
  int delta_bits = 0;
  if (!SpatialDeltas(range.bits, range.limit, start, n, centre, &delta_bits)) {
    // 32-bit vertices spanning their whole range: deltas would need 33 bits.
    ++stats_.spatial_fallback_blocks;
    encoder_.VertexBlockFixed(range.bits, n, qx_.data() + start,
                              qy_.data() + start, qz_.data() + start);
    return;
  }
  encoder_.SpatialBlock(range.bits, delta_bits, centre, n, dx_.data(),
                        dy_.data(), dz_.data());
}

bool Driver::SpatialDeltas(int bits, bool limit, uint32_t start, uint32_t n,
                           int32_t centre[3], int* delta_bits_out) {
  if (dx_.size() < n) {
    for (auto* v : {&dx_, &dy_, &dz_}) v->resize(n);
  }
  const int32_t* const q[3] = {qx_.data() + start, qy_.data() + start, qz_.data() + start};
  int32_t* const d[3] = {dx_.data(), dy_.data(), dz_.data()};
  int64_t d_lo = 0, d_hi = 0;
  for (int a = 0; a < 3; ++a) {
    int64_t lo = INT64_MAX, hi = INT64_MIN;
    for (uint32_t i = 0; i < n; ++i) {
      lo = std::min<int64_t>(lo, q[a][i]);
      hi = std::max<int64_t>(hi, q[a][i]);
    }
    centre[a] = int32_t((lo + hi) >> 1);  // floor: within [lo, hi], so n bits
    d_lo = std::min(d_lo, lo - centre[a]);
    d_hi = std::max(d_hi, hi - centre[a]);
  }
  if (limit) {
    // §5.1's LIMIT: the planner found the centre alone within the
    // tolerance (NodeBound::CentreMeets), so no deltas are sent.
    *delta_bits_out = 0;
    stats_.limit_vertices += n;
    return true;
  }
  int delta_bits = 0;
  if (d_lo != 0 || d_hi != 0) {
    delta_bits = 1;
    while (!(FitsSigned(d_lo, delta_bits) && FitsSigned(d_hi, delta_bits))) ++delta_bits;
  }
  if (delta_bits > std::min(bits + 1, 32)) return false;
  // Every delta fits delta_bits <= 32 bits, so int32 holds it.
  for (int a = 0; a < 3; ++a) {
    for (uint32_t i = 0; i < n; ++i) d[a][i] = int32_t(int64_t(q[a][i]) - centre[a]);
  }
  *delta_bits_out = delta_bits;
  return true;
}

bool Driver::SendsNormals() const { return lighting_setup_.enabled; }

bool Driver::SendsColours(const DrawCall& call) const {
  const float* cc = call.current_color;
  return lighting_setup_.enabled
             ? lighting_setup_.color_material != 0
             : (call.colors != nullptr || cc[0] != 1 || cc[1] != 1 || cc[2] != 1 || cc[3] != 1);
}

Status Driver::PrepareAttributes(const DrawCall& call, uint32_t first, uint32_t count,
                                 const uint32_t* order, bool float32) {
  const ChipLightingSetup& setup = lighting_setup_;
  const float* cc = call.current_color;
  send_normals_ = SendsNormals();
  send_colors_ = SendsColours(call);
  auto source = [&](uint32_t i) { return first + (order != nullptr ? order[i] : i); };
  if (send_normals_) {
    constant_normal_ = call.normals == nullptr;
    const uint32_t n = constant_normal_ ? 1 : count;
    for (auto* v : {&nx_, &ny_, &nz_}) v->resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      const float* p = constant_normal_ ? call.current_normal
                                        : call.normals + size_t(source(i)) * call.normal_stride_floats;
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        return Status::Error(constant_normal_ ? std::string("current normal is not finite")
                                              : "normal array: normal " +
                                                    std::to_string(source(i)) + " is not finite");
      }
      float x = p[0], y = p[1], z = p[2];
      if (setup.normalize && !float32) {
        // VP_NORMALIZE: the direction is all that counts, so the host sends
        // unit normals (no range lost to a short or long one); the chip
        // normalises again after the normal matrix. Zero stays zero.
        const double len = std::sqrt(double(x) * x + double(y) * y + double(z) * z);
        if (len > 0) {
          x = float(x / len);
          y = float(y / len);
          z = float(z / len);
        }
      }
      nx_[i] = x;
      ny_[i] = y;
      nz_[i] = z;
    }
    const LightingPrecision p = PlanLightingPrecision(setup);
    normal_bits_ = float32 ? 0 : std::min(stream::kMaxVertexBits, p.wide + 1);
  }
  if (send_colors_) {
    constant_color_ = call.colors == nullptr;
    const uint32_t n = constant_color_ ? 1 : count;
    rgba_.resize(4 * size_t(n));
    for (uint32_t i = 0; i < n; ++i) {
      const float* p = constant_color_ ? cc
                                       : call.colors + size_t(source(i)) * call.color_stride_floats;
      for (int k = 0; k < 4; ++k) {
        const float v = k == 3 && !constant_color_ && call.color_size == 3 ? 1.0f : p[k];
        if (!(v >= 0 && v <= 1)) {
          return Status::Error(constant_color_ ? std::string("current colour outside [0, 1]")
                                               : "color array: colour of vertex " +
                                                     std::to_string(source(i)) +
                                                     " outside [0, 1] or not finite");
        }
        rgba_[4 * size_t(i) + k] = v;
      }
    }
    // Lit: the colour multiplies light colours on the narrow path, so it
    // goes at the format's widest; unlit: exactly the output colour bits.
    color_bits_ = float32 ? 0 : setup.enabled ? stream::kMaxColorBits : setup.colour_bits;
  }
  return Status::Ok();
}

// The normal and colour blocks of the vertex block [start, start + n) of
// the draw (sent order).
void Driver::EncodeAttributes(uint32_t start, uint32_t n) {
  if (send_normals_) {
    const uint32_t from = constant_normal_ ? 0 : start;
    const uint32_t m = constant_normal_ ? 1 : n;
    if (normal_bits_ == 0) {
      encoder_.NormalBlockFloat(m, nx_.data() + from, ny_.data() + from, nz_.data() + from);
    } else {
      float largest = 0;
      for (uint32_t i = from; i < from + m; ++i) {
        largest = std::max({largest, std::fabs(nx_[i]), std::fabs(ny_[i]), std::fabs(nz_[i])});
      }
      int exponent = 0;
      if (largest > 0) {
        std::frexp(largest, &exponent);  // largest < 2^exponent
        exponent = std::clamp(exponent, -stream::kMaxNormalExponent, stream::kMaxNormalExponent);
      }
      const double scale = std::ldexp(std::ldexp(1.0, normal_bits_ - 1) - 1, -exponent);
      for (auto* v : {&qnx_, &qny_, &qnz_}) v->resize(m);
      for (uint32_t i = 0; i < m; ++i) {
        qnx_[i] = int32_t(RoundHalfAway(nx_[from + i] * scale));
        qny_[i] = int32_t(RoundHalfAway(ny_[from + i] * scale));
        qnz_[i] = int32_t(RoundHalfAway(nz_[from + i] * scale));
      }
      encoder_.NormalBlockFixed(normal_bits_, exponent, m, qnx_.data(), qny_.data(), qnz_.data());
    }
  }
  if (send_colors_) {
    const uint32_t from = constant_color_ ? 0 : start;
    const uint32_t m = constant_color_ ? 1 : n;
    if (color_bits_ == 0) {
      encoder_.ColorBlockFloat(m, rgba_.data() + 4 * size_t(from));
    } else {
      const double levels = std::ldexp(1.0, color_bits_) - 1;
      qrgba_.resize(4 * size_t(m));
      for (size_t i = 0; i < 4 * size_t(m); ++i) {
        qrgba_[i] = uint32_t(RoundHalfAway(rgba_[4 * size_t(from) + i] * levels));
      }
      encoder_.ColorBlockFixed(color_bits_, m, qrgba_.data());
    }
  }
}

// §5.2: each planned range (one per octree leaf, in batches) is a slot of
// the chip's local memory. A slot the chip holds at the same bits, count and
// row exponents (QuantizeTransform is deterministic, so the driver knows the
// exponents the chip will use) is only named again; any other is uploaded.
void Driver::EncodeTemporal(const double transform[16], uint64_t octree_id,
                            bool spatial) {
  if (octree_id != temporal_octree_id_) {
    temporal_slots_.clear();  // a new octree: the slots mean other vertices
    temporal_octree_id_ = octree_id;
  }
  int exponents[33][4];
  bool known[33] = {};
  const uint32_t batch = uint32_t(config_.batch_vertices);
  held_slots_.clear();
  auto flush = [&] {
    if (held_slots_.empty()) return;
    encoder_.TemporalDrawList(held_slots_.data(), held_slots_.size());
    held_slots_.clear();
  };
  for (const PlannedRange& range : ranges_) {
    const int n = range.bits;
    if (!known[n]) {
      const FixedTransform t = QuantizeTransform(transform, n);
      std::copy(t.exponent, t.exponent + 4, exponents[n]);
      known[n] = true;
    }
    const uint32_t end = range.first + range.count;
    for (uint32_t start = range.first; start < end; start += batch) {
      const uint32_t count = std::min(batch, end - start);
      const uint32_t slot_id = start + 1;
      TemporalSlot& slot = temporal_slots_[slot_id];
      const bool limit = spatial && range.limit;
      const bool held =
          slot.bits == n && slot.count == count && slot.spatial == spatial &&
          slot.limit == limit &&
          std::equal(slot.exponent, slot.exponent + 4, exponents[n]);
      if (held) {
        // Named in a kTemporalDrawList with the held slots around it.
        held_slots_.push_back(slot_id);
        if (held_slots_.size() == kSlotsPerTemporalList) flush();
        stats_.temporal_reused += count;
        continue;
      }
      flush();  // the output keeps the stream's order
      // The spatio-temporal form keeps the batch as centre + deltas (§5.1);
      // where the deltas would not fit, the plain form.
      int32_t centre[3];
      int delta_bits = 0;
      if (spatial &&
          SpatialDeltas(n, limit, start, count, centre, &delta_bits)) {
        encoder_.SpatioTemporalUpload(n, slot_id, delta_bits, centre, count,
                                      dx_.data(), dy_.data(), dz_.data());
      } else {
        if (spatial) ++stats_.spatial_fallback_blocks;
        encoder_.TemporalUpload(n, slot_id, count, qx_.data() + start,
                                qy_.data() + start, qz_.data() + start);
      }
      stats_.temporal_uploaded += count;
      slot.bits = n;
      slot.count = count;
      slot.spatial = spatial;
      slot.limit = limit;
      std::copy(exponents[n], exponents[n] + 4, slot.exponent);
    }
  }
  flush();
}

Status Driver::EndFrame() {
  if (!frame_open_) encoder_.Begin();
  encoder_.EndFrame();
  frame_open_ = false;
  const std::vector<uint8_t>& bytes = encoder_.bytes();
  ++frames_ended_;
  if (predictor_) {
    last_stats_.clear();
    stats_.group.AppendTo(&last_stats_);
    std::vector<StatValue> driver_stats = last_stats_;
    Status s = predictor_(std::span<const uint8_t>(bytes.data(), bytes.size()), driver_stats,
                          &last_stats_);
    encoder_.Clear();
    stats_.group.Reset();
    if (!s.ok()) return Status::Error("the fitted level rejected the frame: " + s.message());
    return Status::Ok();
  }
  Status s = chip_->Execute(bytes.data(), bytes.size());
  encoder_.Clear();
  last_stats_.clear();
  stats_.group.AppendTo(&last_stats_);
  const std::vector<StatValue>& chip_stats = chip_->last_frame_stats();
  last_stats_.insert(last_stats_.end(), chip_stats.begin(), chip_stats.end());
  stats_.group.Reset();
  if (!s.ok()) return Status::Error("chip rejected the driver's stream: " + s.message());
  return Status::Ok();
}

void Driver::set_frame_predictor(FramePredictor predictor) {
  VPSIM_CHECK_MSG(frames_ended_ == 0, "the frame predictor is set before the first frame");
  predictor_ = std::move(predictor);
}

}  // namespace vpsim
