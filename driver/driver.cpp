#include "driver/driver.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/check.h"
#include "core/fixed_point.h"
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
  if (view_dependent) {
    PlanViewDependent(*call.octree, call.projection, transform, call.viewport,
                      call.policy.tolerance_px, &view_plan_);
    ranges_ = view_plan_.ranges;
    order = call.octree->order.data();
  } else {
    ranges_.push_back({0, count, bits});
  }
  const bool culled =
      view_dependent && call.culling.any() && CullViewDependent(call, cube, transform, count);
  if (culled) {
    ranges_ = culled_.ranges;
    order = culled_.order.data();
  }
  const uint32_t sent = culled ? uint32_t(culled_.order.size()) : count;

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
  EncodeVertices(bits == 0 ? 0 : -1, sent);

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
  }
  if (call.resident == nullptr && !culled) encoder_.Draw(count, index_count);
  if (sent_first != nullptr) *sent_first = first;
  if (sent_count != nullptr) *sent_count = sent;
  if (sent_order != nullptr) *sent_order = order;

  for (const PlannedRange& range : ranges_) {
    stats_.vertices_at_bits(range.bits == 0 ? 32 : range.bits) += range.count;
    stats_.coordinate_bits_sent += 3 * uint64_t(range.bits == 0 ? 32 : range.bits) * range.count;
  }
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
  if (call.resident == nullptr && call.indices != nullptr) {
    whole += IndexBlockBytes(IndexBits(count - 1), call.index_count);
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
void Driver::EncodeVertices(int bits, uint32_t count) {
  const uint32_t batch = uint32_t(config_.batch_vertices);
  if (bits == 0) {
    for (uint32_t start = 0; start < count; start += batch) {
      const uint32_t n = std::min(batch, count - start);
      encoder_.VertexBlockFloat(n, fx_.data() + start, fy_.data() + start,
                                fz_.data() + start);
    }
    return;
  }
  for (const PlannedRange& range : ranges_) {
    const uint32_t end = range.first + range.count;
    for (uint32_t start = range.first; start < end; start += batch) {
      const uint32_t n = std::min(batch, end - start);
      encoder_.VertexBlockFixed(range.bits, n, qx_.data() + start,
                                qy_.data() + start, qz_.data() + start);
    }
  }
}

Status Driver::EndFrame() {
  if (!frame_open_) encoder_.Begin();
  encoder_.EndFrame();
  frame_open_ = false;
  const std::vector<uint8_t>& bytes = encoder_.bytes();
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

}  // namespace vpsim
