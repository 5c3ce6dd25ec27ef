#include "chip_model/chip.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "chip_model/stream_decoder.h"
#include "chip_model/stream_format.h"
#include "core/check.h"
#include "core/fixed_point.h"

namespace vpsim {
namespace {

std::string At(const Packet& packet, const std::string& reason) {
  return "stream offset " + std::to_string(packet.offset) + ": " + reason;
}

uint64_t CeilDiv(uint64_t a, uint64_t b) { return (a + b - 1) / b; }

constexpr size_t kMaxLightsInChip = stream::kMaxLightsInStream;

// Bytes the float32 form of an n-vertex block takes on the bus.
uint64_t Float32VertexBlockBytes(uint64_t count) {
  return stream::kHeaderBytes + 4 + 12 * count;
}

// Width of the widest entry of dM = M' - M over the 12 linear entries (0
// when the matrix did not change): the other operand of a temporal draw's
// multiplies (§5.2).
int MatrixDeltaBits(const FixedTransform& t, const int64_t previous[4][3]) {
  int bits = 0;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 3; ++col) {
      const int64_t d = t.m[row][col] - previous[row][col];
      if (d == 0) continue;
      bits = std::max(bits, 1);
      while (!FitsSigned(d, bits)) ++bits;
    }
  }
  return bits;
}

// Exact row sums of count vectors v under t's entries, modulo 2^64 (deltas
// may be n + 1 bits wide, where a signed product sum could overflow; the
// sums that matter, M c + M d = M q, fit int64, so they come out exact).
void ModularRowSums(const int64_t m[4][4], size_t count, const int32_t* x,
                    const int32_t* y, const int32_t* z,
                    int64_t* const sums[4]) {
  for (int row = 0; row < 4; ++row) {
    const uint64_t m0 = uint64_t(m[row][0]), m1 = uint64_t(m[row][1]),
                   m2 = uint64_t(m[row][2]);
    int64_t* out = sums[row];
    for (size_t i = 0; i < count; ++i) {
      out[i] =
          int64_t(m0 * uint64_t(int64_t(x[i])) + m1 * uint64_t(int64_t(y[i])) +
                  m2 * uint64_t(int64_t(z[i])));
    }
  }
}

// The lane a multiply of operands this wide needs; a 33-bit operand (dM or
// a delta at n = 32) is charged as the widest lane, 32.
int LaneOperandBits(int bits) { return std::clamp(bits, 2, 32); }

}  // namespace

void FrameOutput::Clear() {
  count_ = 0;
  indices.clear();
  draws.clear();
}

void FrameOutput::Resize(size_t vertices, bool positions) {
  if (positions && vertices > x.size()) {
    for (auto* v : {&x, &y, &z, &w}) v->resize(vertices);
  }
  if (vertices > clipped.size()) {
    clipped.resize(vertices);
    bits.resize(vertices);
    for (auto* v : {&r, &g, &b, &a}) v->resize(vertices);
  }
  count_ = vertices;
}

size_t FrameOutput::Append(size_t count, int vertex_bits, bool positions,
                           WindowBatch* window) {
  const size_t first = count_;
  Resize(first + count, positions);
  *window = {};
  if (positions) {
    *window = {x.data() + first, y.data() + first, z.data() + first,
               w.data() + first, clipped.data() + first};
  }
  for (size_t i = 0; i < count; ++i) bits[first + i] = uint8_t(vertex_bits);
  return first;
}

Chip::Chip(const ChipConfig& config) : Chip(config, DefaultFidelity()) {}

Chip::Chip(const ChipConfig& config, Fidelity fidelity)
    : config_(config), fidelity_(fidelity) {
  std::string error;
  VPSIM_CHECK_MSG(config_.Validate(&error), error.c_str());
  vertex_cache_ = VertexCache(config_.vertex_cache_entries);
}

void Chip::set_timing_only(bool timing_only) {
  requested_timing_only_ = timing_only;
  if (!frame_started_) timing_only_ = timing_only;
}

Status Chip::Execute(const uint8_t* data, size_t size) {
  StreamDecoder decoder(data, size);
  while (!decoder.AtEnd()) {
    Packet packet;
    if (Status s = decoder.Next(&packet); !s.ok()) return s;
    frame_started_ = true;
    if (Status s = ExecutePacket(packet); !s.ok()) return s;
  }
  return Status::Ok();
}

Status Chip::ExecutePacket(const Packet& packet) {
  switch (packet.opcode) {
    case stream::Opcode::kStreamBegin:
      CountCommand(packet);
      break;
    case stream::Opcode::kSetTransform:
      if (Status s = DecodeTransform(packet, clip_from_normalized_); !s.ok()) {
        return s;
      }
      have_transform_ = true;
      for (auto& t : fixed_transforms_) t.reset();
      float_transform_ = ToFloatTransform(clip_from_normalized_);
      CountCommand(packet);
      break;
    case stream::Opcode::kSetViewport: {
      double v[6];
      if (Status s = DecodeViewport(packet, v); !s.ok()) return s;
      for (int i = 0; i < 4; ++i) {
        if (v[i] != std::floor(v[i]) || std::fabs(v[i]) > kMaxViewportDim) {
          return Status::Error(At(packet, "viewport value " +
                                              std::to_string(v[i]) +
                                              " is not an integer in range"));
        }
      }
      if (v[2] < 1 || v[3] < 1 || !(v[4] >= 0 && v[4] <= 1) ||
          !(v[5] >= 0 && v[5] <= 1)) {
        return Status::Error(
            At(packet, "viewport size or depth range out of range"));
      }
      viewport_ = {int(v[0]), int(v[1]), int(v[2]), int(v[3]), v[4], v[5]};
      have_viewport_ = true;
      CountCommand(packet);
      break;
    }
    case stream::Opcode::kEndFrame:
      for (const PendingAttribute* p : {&normals_, &colours_}) {
        if (p->count != 0) {
          return Status::Error(
              At(packet, "frame ends with the attribute block at offset " +
                             std::to_string(p->offset) +
                             " not followed by a vertex block"));
        }
      }
      CountCommand(packet);
      EndFrame();
      break;
    case stream::Opcode::kVertexBlock:
      return ExecuteVertexBlock(packet);
    case stream::Opcode::kIndexBlock:
      return ExecuteIndexBlock(packet);
    case stream::Opcode::kDraw:
      return ExecuteDraw(packet);
    case stream::Opcode::kIndexBuffer:
      return ExecuteIndexBuffer(packet);
    case stream::Opcode::kDrawResident:
      return ExecuteDrawResident(packet);
    case stream::Opcode::kSpatialBlock:
      return ExecuteSpatialBlock(packet);
    case stream::Opcode::kTemporalUpload:
    case stream::Opcode::kTemporalDraw:
      return ExecuteTemporal(packet);
    case stream::Opcode::kSpatioTemporalUpload:
      return ExecuteSpatioTemporalUpload(packet);
    case stream::Opcode::kTemporalDrawList:
      return ExecuteTemporalDrawList(packet);
    case stream::Opcode::kSetLighting:
      return ExecuteLighting(packet);
    case stream::Opcode::kNormalBlock:
    case stream::Opcode::kColorBlock:
      return ExecuteAttributeBlock(packet);
  }
  return Status::Ok();
}

void Chip::CountCommand(const Packet& packet) {
  CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
  AddPacketTiming(packet, 0);
}

void Chip::CountPacket(const Packet& packet, uint64_t data_bytes,
                       Counter& category) {
  stats_.bus.header_bytes += stream::kHeaderBytes;
  category += data_bytes;
  stats_.bus.padding_bytes += packet.payload_bytes - data_bytes;
  ++stats_.bus.packets;
}

// A packet that carries no vertices: bus, command processor and (for index
// blocks) the unpacker. The float32 baseline pays the same.
void Chip::AddPacketTiming(const Packet& packet, uint64_t stream_bits) {
  BatchWork work;
  work.bus_bytes = stream::kHeaderBytes + packet.payload_bytes;
  work.packets = 1;
  work.stream_bits = stream_bits;
  const BatchTiming t = TimeBatch(config_, work);
  for (int s = 0; s < kStageCount; ++s) *stats_.timing.stage_cycles[s] += t.stage_cycles[s];
  stats_.timing.frame_cycles += t.cycles();
  stats_.baseline.frame_cycles += t.cycles();
  stats_.baseline.bus_bytes += work.bus_bytes;
  FrameWorkItem item;
  item.work = work;
  item.baseline = work;
  work_.push_back(item);
}

const FixedTransform& Chip::TransformFor(int bits) {
  std::optional<FixedTransform>& t = fixed_transforms_[bits];
  if (!t) t = QuantizeTransform(clip_from_normalized_, bits);
  return *t;
}

Status Chip::ExecuteVertexBlock(const Packet& packet) {
  VertexBlockView view;
  if (Status s = DecodeVertexBlockHeader(packet, &view); !s.ok()) return s;
  if (!have_transform_ || !have_viewport_) {
    return Status::Error(At(packet, "vertex block before the transform and viewport"));
  }
  const size_t count = view.count;
  WindowBatch out;
  const size_t first = output_.Append(count, view.bits, !timing_only_, &out);
  uint8_t* const clip_flags = output_.clipped.data() + first;

  size_t clipped = 0;
  uint64_t data_bits = 32;  // the count
  if (view.bits == stream::kFloat32Vertices) {
    if (fx_.size() < count) {
      for (auto* v : {&fx_, &fy_, &fz_, &fcx_, &fcy_, &fcz_, &fcw_}) v->resize(count);
    }
    if (Status s = UnpackFloatVertices(packet, fx_.data(), fy_.data(), fz_.data());
        !s.ok()) {
      output_.Resize(first);
      return s;
    }
    TransformFloat(float_transform_, count, fx_.data(), fy_.data(), fz_.data(),
                   fcx_.data(), fcy_.data(), fcz_.data(), fcw_.data());
    if (px_.size() < count) {
      for (auto* v : {&px_, &py_, &pz_}) v->resize(count);
    }
    for (size_t i = 0; i < count; ++i) {
      px_[i] = fx_[i];
      py_[i] = fy_[i];
      pz_[i] = fz_[i];
    }
    clipped = timing_only_ ? ClipTestFloat(count, fcx_.data(), fcy_.data(), fcz_.data(),
                                           fcw_.data(), clip_flags)
                           : ClipDivideViewportFloat(viewport_, count, fcx_.data(), fcy_.data(),
                                                     fcz_.data(), fcw_.data(), out);
    data_bits += 96 * uint64_t(count);
  } else {
    if (qx_.size() < count) {
      for (auto* v : {&qx_, &qy_, &qz_}) v->resize(count);
      for (auto* v : {&cx_, &cy_, &cz_, &cw_}) v->resize(count);
    }
    if (Status s = UnpackFixedVertices(packet, qx_.data(), qy_.data(), qz_.data());
        !s.ok()) {
      output_.Resize(first);
      return s;
    }
    if (px_.size() < count) {
      for (auto* v : {&px_, &py_, &pz_}) v->resize(count);
    }
    const double unit = 1.0 / (std::ldexp(1.0, view.bits - 1) - 1);
    for (size_t i = 0; i < count; ++i) {
      px_[i] = qx_[i] * unit;
      py_[i] = qy_[i] * unit;
      pz_[i] = qz_[i] * unit;
    }
    const FixedTransform& t = TransformFor(view.bits);
    const FixedClipBatch clip{cx_.data(), cy_.data(), cz_.data(), cw_.data()};
    const int64_t largest =
        TransformFixed(t, count, qx_.data(), qy_.data(), qz_.data(), clip);
    VPSIM_CHECK_MSG(FitsSigned(largest, kClipRawBits),
                    "transform output overflowed kClipRawBits");
    clipped = timing_only_ ? ClipTestFixed(t, count, clip, clip_flags)
                           : ClipDivideViewportFixed(t, viewport_, count, clip, out);
    data_bits += 3 * uint64_t(view.bits) * count;
  }

  CountPacket(packet, CeilDiv(data_bits, 8), stats_.bus.position_bytes);
  const int operand_bits = view.bits == 0 ? 32 : view.bits;
  stats_.transform.vertices += count;
  stats_.transform.coordinate_bits += 3 * uint64_t(operand_bits) * count;
  stats_.operations.coordinates += 3 * uint64_t(count);
  stats_.operations.AddMultiplies(12 * uint64_t(count), operand_bits);
  stats_.operations.AddAdds(12 * uint64_t(count), operand_bits);
  stats_.clip.divided += count - clipped;
  stats_.clip.clipped += clipped;

  BatchWork work;
  work.bits = view.bits;
  work.vertices = count;
  work.divided = count - clipped;
  work.bus_bytes = stream::kHeaderBytes + packet.payload_bytes;
  work.packets = 1;
  work.stream_bits = uint64_t(packet.payload_bytes) * 8;
  BatchWork lit_baseline;
  if (Status s = ShadeVertexBlock(packet, first, count, px_.data(), py_.data(), pz_.data(),
                                  view.bits == stream::kFloat32Vertices, &work, &lit_baseline);
      !s.ok()) {
    output_.Resize(first);
    return s;
  }
  const uint64_t baseline_lighting_issues = lit_baseline.lighting_issues;
  BatchWork attribute_baseline;
  FoldAttributeTiming(&work, &attribute_baseline);
  RecordVertexBatch(work, attribute_baseline, baseline_lighting_issues, first);
  return Status::Ok();
}

// Times a batch of output vertices [first, first + work.vertices) and its
// float32 baseline (the same vertices as a float32 kVertexBlock, with the
// attribute blocks' float32 work and lighting issues), and records both.
void Chip::RecordVertexBatch(const BatchWork& work, const BatchWork& attribute_baseline,
                             uint64_t baseline_lighting_issues, size_t first) {
  const BatchTiming t = TimeBatch(config_, work);
  for (int s = 0; s < kStageCount; ++s) *stats_.timing.stage_cycles[s] += t.stage_cycles[s];
  if (work.vertices > 0) ++*stats_.timing.bottleneck_batches[int(t.bottleneck())];
  stats_.timing.frame_cycles += t.cycles();
  ++stats_.timing.batches;
  stats_.transform.Add(t.transform);
  stats_.divide.Add(t.divide);

  // The same batch as float32, timed without computing it.
  BatchWork baseline = work;
  baseline.bits = 0;
  baseline.extra_transforms = 0;
  baseline.transform_bits = 0;
  baseline.transform_macs_per_vertex = kTransformMacsPerVertex;
  baseline.bus_bytes = Float32VertexBlockBytes(work.vertices) + attribute_baseline.bus_bytes;
  baseline.stream_bits = (Float32VertexBlockBytes(work.vertices) - stream::kHeaderBytes) * 8 +
                         attribute_baseline.stream_bits;
  baseline.lighting_issues = baseline_lighting_issues;
  stats_.baseline.frame_cycles += TimeBatch(config_, baseline).cycles();
  stats_.baseline.bus_bytes += baseline.bus_bytes;
  FrameWorkItem item;
  item.kind = FrameWorkItem::Kind::kVertexBlock;
  item.work = work;
  item.baseline = baseline;
  item.first_vertex = first;
  work_.push_back(item);
}

// §5.1: a node's vertices as its centre plus deltas. The arithmetic is the
// kVertexBlock path's, summed from the centre (TransformFixedFromCentre), so
// the outputs are the same bits; what changes is the bus (deltas of
// delta_bits instead of n-bit raws), the unpacker's bits, and one more
// transform per block (the centre). The lanes stay those of n bits (of
// max(n, d)): the matrix entries the deltas multiply are n-bit operands,
// and a lane multiplies two operands of its width.
Status Chip::ExecuteSpatialBlock(const Packet& packet) {
  SpatialBlockView view;
  if (Status s = DecodeSpatialBlockHeader(packet, &view); !s.ok()) return s;
  if (!have_transform_ || !have_viewport_) {
    return Status::Error(At(packet, "spatial block before the transform and viewport"));
  }
  const size_t count = view.count;
  if (qx_.size() < count) {
    for (auto* v : {&qx_, &qy_, &qz_}) v->resize(count);
    for (auto* v : {&cx_, &cy_, &cz_, &cw_}) v->resize(count);
  }
  if (Status s = DecodeSpatialBlock(packet, &view, qx_.data(), qy_.data(), qz_.data());
      !s.ok()) {
    return s;
  }
  WindowBatch out;
  const size_t first = output_.Append(count, view.bits, !timing_only_, &out);
  uint8_t* const clip_flags = output_.clipped.data() + first;
  const FixedTransform& t = TransformFor(view.bits);
  const FixedClipBatch clip{cx_.data(), cy_.data(), cz_.data(), cw_.data()};
  const int64_t largest = TransformFixedFromCentre(t, view.centre, count, qx_.data(),
                                                   qy_.data(), qz_.data(), clip);
  VPSIM_CHECK_MSG(FitsSigned(largest, kClipRawBits),
                  "transform output overflowed kClipRawBits");
  const size_t clipped = timing_only_ ? ClipTestFixed(t, count, clip, clip_flags)
                                      : ClipDivideViewportFixed(t, viewport_, count, clip, out);

  // Bus: count and centre are positions, the width word a precision header.
  const uint64_t position_bytes =
      CeilDiv(32 + 96 + 3 * uint64_t(view.delta_bits) * count, 8);
  stats_.bus.header_bytes += stream::kHeaderBytes;
  stats_.bus.position_bytes += position_bytes;
  stats_.bus.precision_header_bytes += 4;
  stats_.bus.padding_bytes += packet.payload_bytes - position_bytes - 4;
  ++stats_.bus.packets;
  stats_.transform.vertices += count;
  stats_.transform.coordinate_bits += 3 * uint64_t(view.bits) * count;
  stats_.clip.divided += count - clipped;
  stats_.clip.clipped += clipped;
  const int d = view.delta_bits;
  OperationStats& ops = stats_.operations;
  ops.coordinates += 3 * uint64_t(count);
  ops.AddMultiplies(12, view.bits);  // the centre, once
  ops.AddAdds(12, view.bits);
  if (d > 0) {
    ops.AddMultiplies(12 * uint64_t(count), d);
    ops.AddAdds(8 * uint64_t(count), d);
  }
  ops.AddAdds(8 * uint64_t(count), view.bits);
  ++stats_.coherence.spatial_blocks;
  stats_.coherence.spatial_vertices += count;
  stats_.coherence.delta_coordinate_bits += 3 * uint64_t(d) * count;
  if (d == 0) stats_.coherence.limit_vertices += count;

  BatchWork work;
  work.bits = view.bits;
  work.vertices = count;
  work.extra_transforms = 1;  // the centre
  work.transform_bits = LaneOperandBits(std::max(view.bits, d));
  work.divided = count - clipped;
  work.bus_bytes = stream::kHeaderBytes + packet.payload_bytes;
  work.packets = 1;
  work.stream_bits = uint64_t(packet.payload_bytes) * 8;
  // Lighting (§6) sees the same normalised positions as a kVertexBlock of
  // the same raws, so a lit spatial block shades exactly like a plain one.
  if (px_.size() < count) {
    for (auto* v : {&px_, &py_, &pz_}) v->resize(count);
  }
  const double unit = 1.0 / (std::ldexp(1.0, view.bits - 1) - 1);
  // qx_ holds the deltas: the raws are centre + delta.
  for (size_t i = 0; i < count; ++i) {
    px_[i] = (int64_t(view.centre[0]) + qx_[i]) * unit;
    py_[i] = (int64_t(view.centre[1]) + qy_[i]) * unit;
    pz_[i] = (int64_t(view.centre[2]) + qz_[i]) * unit;
  }
  BatchWork lit_baseline;
  if (Status s = ShadeVertexBlock(packet, first, count, px_.data(), py_.data(), pz_.data(),
                                  false, &work, &lit_baseline);
      !s.ok()) {
    output_.Resize(first);
    return s;
  }
  BatchWork attribute_baseline;
  FoldAttributeTiming(&work, &attribute_baseline);
  RecordVertexBatch(work, attribute_baseline, lit_baseline.lighting_issues, first);
  return Status::Ok();
}

// §5.2: an upload transforms its vertices as a kVertexBlock and keeps them
// with their exact row sums; a draw updates the sums by (M' - M) q and
// outputs from them, bit for bit a fresh transform (transform_unit.h). A
// slot a kSpatioTemporalUpload filled is updated in the combined form
// (ExecuteSpatioTemporalUpload). What the draw saves is the bus (16 bytes
// instead of the vertices), the unpacker, and the multiplies of an
// unchanged matrix; its multiplies dM q keep n-bit lanes (q is n bits).
Status Chip::ExecuteTemporal(const Packet& packet) {
  TemporalView view;
  if (Status s = DecodeTemporal(packet, &view, nullptr, nullptr, nullptr); !s.ok()) return s;
  if (!have_transform_ || !have_viewport_) {
    return Status::Error(At(packet, std::string(ToString(packet.opcode)) +
                                        " before the transform and viewport"));
  }
  if (!view.upload) {
    return DrawTemporalSlot(packet, view.slot, view.bits, view.count,
                            packet.offset, nullptr);
  }
  const FixedTransform& t = TransformFor(view.bits);
  const size_t count = view.count;
  TemporalSlot* slot = &temporal_[view.slot];
  slot->bits = view.bits;
  slot->delta_bits = -1;
  for (auto& a : slot->q) a.resize(count);
  for (auto& a : slot->sums) a.resize(count);
  if (Status s = DecodeTemporal(packet, &view, slot->q[0].data(),
                                slot->q[1].data(), slot->q[2].data());
      !s.ok()) {
    temporal_.erase(view.slot);
    return s;
  }
  int64_t* const sums[4] = {slot->sums[0].data(), slot->sums[1].data(),
                            slot->sums[2].data(), slot->sums[3].data()};
  RowSums(t, count, slot->q[0].data(), slot->q[1].data(), slot->q[2].data(),
          sums);
  FinishTemporal(packet, *slot, true, 0, count, nullptr);
  return Status::Ok();
}

// One kTemporalDraw, or one entry of a kTemporalDrawList (bits and count
// -1: the slot's own; `at`: the offset errors name; `bus`: the list's
// share of its packet for this entry, null for a kTemporalDraw packet).
Status Chip::DrawTemporalSlot(const Packet& packet, uint32_t slot_id, int bits,
                              int64_t count, uint64_t at,
                              const BatchWork* bus) {
  const std::string where = "stream offset " + std::to_string(at) + ": " +
                            ToString(packet.opcode) + " of slot " +
                            std::to_string(slot_id);
  auto it = temporal_.find(slot_id);
  if (it == temporal_.end()) {
    return Status::Error(where + ", which the chip does not hold");
  }
  TemporalSlot* slot = &it->second;
  if (bits < 0) bits = slot->bits;
  if (count < 0) count = int64_t(slot->q[0].size());
  if (slot->bits != bits || int64_t(slot->q[0].size()) != count) {
    return Status::Error(where + ": " + std::to_string(count) +
                         " vertices at " + std::to_string(bits) +
                         " bits, but it holds " +
                         std::to_string(slot->q[0].size()) + " at " +
                         std::to_string(slot->bits));
  }
  const FixedTransform& t = TransformFor(bits);
  for (int row = 0; row < 4; ++row) {
    if (slot->exponent[row] != t.exponent[row]) {
      return Status::Error(where + ": row " + std::to_string(row) +
                           " exponent changed since its sums were made (" +
                           std::to_string(slot->exponent[row]) + " -> " +
                           std::to_string(t.exponent[row]) +
                           "); dM needs the same scale");
    }
  }
  const int delta_bits =
      MatrixDeltaBits(t, slot->m);  // width of the largest |m' - m|
  int64_t* const sums[4] = {slot->sums[0].data(), slot->sums[1].data(),
                            slot->sums[2].data(), slot->sums[3].data()};
  if (delta_bits > 0) {
    UpdateRowSums(t, slot->m, size_t(count), slot->q[0].data(),
                  slot->q[1].data(), slot->q[2].data(), sums);
    if (slot->delta_bits >= 0) {
      // The combined form: dM c once for the slot (dM d per vertex above).
      int64_t* const centre_sums[4] = {
          &slot->centre_sums[0], &slot->centre_sums[1], &slot->centre_sums[2],
          &slot->centre_sums[3]};
      UpdateRowSums(t, slot->m, 1, &slot->centre[0], &slot->centre[1],
                    &slot->centre[2], centre_sums);
    }
  }
  FinishTemporal(packet, *slot, false, delta_bits, size_t(count), bus);
  return Status::Ok();
}

// The list's packet crosses the bus once: its bytes, transaction and
// unpacking go with its first entry's batch (the later entries need
// nothing more from the bus), and the bus counters count it once.
Status Chip::ExecuteTemporalDrawList(const Packet& packet) {
  if (Status s = DecodeTemporalDrawList(packet, &list_slots_); !s.ok())
    return s;
  if (!have_transform_ || !have_viewport_) {
    return Status::Error(
        At(packet, "kTemporalDrawList before the transform and viewport"));
  }
  for (size_t i = 0; i < list_slots_.size(); ++i) {
    if (!temporal_.contains(list_slots_[i])) {
      return Status::Error(
          "stream offset " +
          std::to_string(packet.offset + stream::kHeaderBytes + 4 + 4 * i) +
          ": kTemporalDrawList entry " + std::to_string(i) + ": slot " +
          std::to_string(list_slots_[i]) + ", which the chip does not hold");
    }
  }
  CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
  for (size_t i = 0; i < list_slots_.size(); ++i) {
    BatchWork bus;
    if (i == 0) {
      bus.bus_bytes = stream::kHeaderBytes + packet.payload_bytes;
      bus.packets = 1;
      bus.stream_bits = uint64_t(packet.payload_bytes) * 8;
    }
    if (Status s = DrawTemporalSlot(
            packet, list_slots_[i], -1, -1,
            packet.offset + stream::kHeaderBytes + 4 + 4 * i, &bus);
        !s.ok()) {
      return s;
    }
  }
  return Status::Ok();
}

// §5.2's combined form, M'(c + d) = M c + dM c + M d + dM d: a kSpatialBlock
// whose centre and deltas the chip keeps with their row sums. The upload
// costs what the kSpatialBlock costs; a later kTemporalDraw multiplies dM
// (narrow: the matrix changes little between frames) by the deltas (narrow:
// the node is small), so both operands of its per-vertex multiplies are
// narrow, and the lanes with them.
Status Chip::ExecuteSpatioTemporalUpload(const Packet& packet) {
  SpatialBlockView view;
  if (Status s = DecodeSpatialBlockHeader(packet, &view); !s.ok()) return s;
  if (!have_transform_ || !have_viewport_) {
    return Status::Error(
        At(packet, "kSpatioTemporalUpload before the transform and viewport"));
  }
  const FixedTransform& t = TransformFor(view.bits);
  const size_t count = view.count;
  TemporalSlot& slot = temporal_[view.slot];
  for (auto& a : slot.q) a.resize(count);
  for (auto& a : slot.sums) a.resize(count);
  if (Status s = DecodeSpatialBlock(packet, &view, slot.q[0].data(),
                                    slot.q[1].data(), slot.q[2].data());
      !s.ok()) {
    temporal_.erase(view.slot);
    return s;
  }
  slot.bits = view.bits;
  slot.delta_bits = view.delta_bits;
  std::copy(view.centre, view.centre + 3, slot.centre);
  int64_t* const sums[4] = {slot.sums[0].data(), slot.sums[1].data(),
                            slot.sums[2].data(), slot.sums[3].data()};
  ModularRowSums(t.m, count, slot.q[0].data(), slot.q[1].data(),
                 slot.q[2].data(), sums);
  int64_t* const centre_sums[4] = {&slot.centre_sums[0], &slot.centre_sums[1],
                                   &slot.centre_sums[2], &slot.centre_sums[3]};
  ModularRowSums(t.m, 1, &slot.centre[0], &slot.centre[1], &slot.centre[2],
                 centre_sums);
  FinishTemporal(packet, slot, true, 0, count, nullptr);
  return Status::Ok();
}

void Chip::FinishTemporal(const Packet& packet, TemporalSlot& slot, bool upload,
                          int matrix_delta_bits, size_t count,
                          const BatchWork* bus) {
  const FixedTransform& t = TransformFor(slot.bits);
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 3; ++col) slot.m[row][col] = t.m[row][col];
    slot.exponent[row] = t.exponent[row];
  }
  const bool combined = slot.delta_bits >= 0;
  const uint64_t n = uint64_t(slot.bits);
  const uint64_t d = combined ? uint64_t(slot.delta_bits) : 0;
  // What the slot holds (LocalMemoryStats::temporal_bytes).
  const uint64_t bytes =
      combined
          ? CeilDiv(3 * d * count, 8) +
                (d > 0 ? CeilDiv(4 * (n + d + 1) * count, 8) : 0) +
                CeilDiv(3 * n + 4 * (2 * n + 1), 8) + CeilDiv(12 * n + 64, 8)
          : CeilDiv(3 * n * count, 8) + CeilDiv(4 * (2 * n + 1) * count, 8) +
                CeilDiv(12 * n + 64, 8);
  stats_.local_memory.temporal_bytes.Set(
      stats_.local_memory.temporal_bytes.value() - slot.stored_bytes + bytes);
  slot.stored_bytes = bytes;

  if (cx_.size() < count) {
    for (auto* v : {&cx_, &cy_, &cz_, &cw_}) v->resize(count);
  }
  WindowBatch out;
  const size_t first = output_.Append(count, slot.bits, true, &out);
  const FixedClipBatch clip{cx_.data(), cy_.data(), cz_.data(), cw_.data()};
  const int64_t* const sums[4] = {slot.sums[0].data(), slot.sums[1].data(),
                                  slot.sums[2].data(), slot.sums[3].data()};
  const int64_t largest =
      combined ? ClipFromCentreRowSums(t, slot.centre_sums, count, sums, clip)
               : ClipFromRowSums(t, count, sums, clip);
  VPSIM_CHECK_MSG(FitsSigned(largest, kClipRawBits),
                  "transform output overflowed kClipRawBits");
  const size_t clipped = ClipDivideViewportFixed(t, viewport_, count, clip, out);

  // Bus: the slot (and count) is a command; an upload's raws or centre and
  // deltas are positions, a spatio-temporal upload's width word a
  // precision header.
  const uint64_t position_bytes = !upload ? 0
                                  : combined
                                      ? CeilDiv(32 + 96 + 3 * d * count, 8)
                                      : CeilDiv(3 * n * count, 8);
  const uint64_t command_bytes = combined && upload ? 4 : 8;
  const uint64_t precision_bytes = combined && upload ? 4 : 0;
  if (bus == nullptr) {
    stats_.bus.header_bytes += stream::kHeaderBytes;
    stats_.bus.command_bytes += command_bytes;
    stats_.bus.position_bytes += position_bytes;
    stats_.bus.precision_header_bytes += precision_bytes;
    stats_.bus.padding_bytes +=
        packet.payload_bytes - command_bytes - position_bytes - precision_bytes;
    ++stats_.bus.packets;
  }
  stats_.transform.vertices += count;
  stats_.transform.coordinate_bits += 3 * n * count;
  stats_.clip.divided += count - clipped;
  stats_.clip.clipped += clipped;

  // Tables 2/3 (chip_stats.h: an operation at its narrower operand) and the
  // lanes (timing_model.h: at its wider one).
  OperationStats& ops = stats_.operations;
  CoherenceStats& coherence = stats_.coherence;
  ops.coordinates += 3 * uint64_t(count);
  BatchWork work;
  work.bits = slot.bits;
  work.vertices = count;
  const int dm = matrix_delta_bits;
  if (upload && !combined) {
    ops.AddMultiplies(12 * uint64_t(count), slot.bits);
    ops.AddAdds(12 * uint64_t(count), slot.bits);
    ++stats_.local_memory.temporal_uploads;
  } else if (upload) {
    // As the kSpatialBlock of the same centre and deltas.
    ops.AddMultiplies(12, slot.bits);
    ops.AddAdds(12, slot.bits);
    if (d > 0) {
      ops.AddMultiplies(12 * uint64_t(count), int(d));
      ops.AddAdds(8 * uint64_t(count), int(d));
    }
    ops.AddAdds(8 * uint64_t(count), slot.bits);
    work.extra_transforms = 1;
    work.transform_bits = LaneOperandBits(std::max(slot.bits, int(d)));
    ++stats_.local_memory.temporal_uploads;
    ++coherence.spatial_blocks;
    coherence.spatial_vertices += count;
    coherence.delta_coordinate_bits += 3 * d * count;
    if (d == 0) coherence.limit_vertices += count;
  } else if (!combined) {
    // dM q: 3 multiplies and 3 adds onto the kept sum per row at the width
    // of dM, then the translation; none when the matrix did not change.
    if (dm > 0) {
      ops.AddMultiplies(12 * uint64_t(count), dm);
      ops.AddAdds(12 * uint64_t(count), dm);
    }
    ops.AddAdds(4 * uint64_t(count), slot.bits);
    work.transform_bits = LaneOperandBits(std::max(dm, slot.bits));
    work.transform_macs_per_vertex = dm > 0 ? kTransformMacsPerVertex : 0;
  } else {
    // dM d per vertex (both narrow) onto the kept M d, then M' c and the
    // translation; dM c once for the slot.
    const int narrow = std::min(dm, int(d));
    if (dm > 0 && d > 0) {
      ops.AddMultiplies(12 * uint64_t(count), narrow);
      ops.AddAdds(12 * uint64_t(count), narrow);
    }
    if (dm > 0) {
      ops.AddMultiplies(12, dm);
      ops.AddAdds(12, dm);
      work.extra_transforms = 1;
    }
    ops.AddAdds(8 * uint64_t(count), slot.bits);
    work.transform_bits = LaneOperandBits(std::max(dm, int(d)));
    work.transform_macs_per_vertex =
        dm > 0 && d > 0 ? kTransformMacsPerVertex : 0;
    ++coherence.spatio_temporal_draws;
    coherence.spatio_temporal_vertices += count;
  }
  if (!upload) {
    ++stats_.local_memory.temporal_draws;
    stats_.local_memory.temporal_vertices += count;
    coherence.temporal_vertices += count;
    coherence.matrix_delta_coordinate_bits += 3 * uint64_t(dm) * count;
  }
  work.divided = count - clipped;
  work.bus_bytes = bus != nullptr ? bus->bus_bytes
                                  : stream::kHeaderBytes + packet.payload_bytes;
  work.packets = bus != nullptr ? bus->packets : 1;
  work.stream_bits =
      bus != nullptr ? bus->stream_bits : uint64_t(packet.payload_bytes) * 8;
  RecordVertexBatch(work, BatchWork(), 0, first);
}

Status Chip::ExecuteIndexBlock(const Packet& packet) {
  const size_t first = output_.indices.size();
  std::vector<uint32_t> decoded;
  if (Status s = DecodeIndexBlock(packet, &decoded); !s.ok()) return s;
  output_.indices.insert(output_.indices.end(), decoded.begin(), decoded.end());
  const uint64_t bits = uint64_t(packet.aux);
  const uint64_t data_bits = 64 + bits * (output_.indices.size() - first);
  CountPacket(packet, CeilDiv(data_bits, 8), stats_.bus.index_bytes);
  AddPacketTiming(packet, uint64_t(packet.payload_bytes) * 8);
  return Status::Ok();
}

Status Chip::ExecuteDraw(const Packet& packet) {
  uint32_t vertex_count = 0, index_count = 0;
  if (Status s = DecodeDraw(packet, &vertex_count, &index_count); !s.ok()) {
    return s;
  }
  const size_t indices = output_.indices.size() - draw_first_index_;
  if (indices != index_count) {
    return Status::Error(At(packet, "draw of " + std::to_string(index_count) +
                                        " indices, but the stream sent " +
                                        std::to_string(indices)));
  }
  for (size_t i = draw_first_index_; i < output_.indices.size(); ++i) {
    if (output_.indices[i] >= vertex_count) {
      return Status::Error(At(packet, "index " + std::to_string(output_.indices[i]) +
                                          " out of range for a draw of " +
                                          std::to_string(vertex_count) +
                                          " vertices"));
    }
  }
  DrawRecord record;
  record.first_index = draw_first_index_;
  record.index_count = index_count;
  return CloseDraw(packet, vertex_count, record);
}

Status Chip::ExecuteIndexBuffer(const Packet& packet) {
  uint32_t id = 0;
  std::vector<uint32_t> indices;
  if (Status s = DecodeIndexBuffer(packet, &id, &indices); !s.ok()) return s;
  ResidentBuffer& buffer = resident_[id];
  stats_.local_memory.resident_index_bytes.Set(
      stats_.local_memory.resident_index_bytes.value() - buffer.stored_bytes +
      packet.payload_bytes);
  buffer.indices = std::move(indices);
  buffer.stored_bytes = packet.payload_bytes;
  buffer.checked.clear();
  ++stats_.local_memory.index_buffer_uploads;
  const uint64_t data_bits = 96 + uint64_t(packet.aux) * buffer.indices.size();
  CountPacket(packet, CeilDiv(data_bits, 8), stats_.bus.index_bytes);
  AddPacketTiming(packet, uint64_t(packet.payload_bytes) * 8);
  return Status::Ok();
}

Status Chip::ExecuteDrawResident(const Packet& packet) {
  DrawResidentView view;
  if (Status s = DecodeDrawResident(packet, &view); !s.ok()) return s;
  auto it = resident_.find(view.buffer_id);
  if (it == resident_.end()) {
    return Status::Error(At(packet, "draw from index buffer " +
                                        std::to_string(view.buffer_id) +
                                        ", which the chip does not hold"));
  }
  ResidentBuffer& buffer = it->second;
  if (uint64_t(view.first_index) + view.index_count > buffer.indices.size()) {
    return Status::Error(At(packet, "indices [" + std::to_string(view.first_index) +
                                        ", +" + std::to_string(view.index_count) +
                                        ") beyond index buffer " +
                                        std::to_string(view.buffer_id) + "'s " +
                                        std::to_string(buffer.indices.size())));
  }
  const ResidentBuffer::CheckedRange range{view.first_index, view.index_count,
                                           view.vertex_base, view.vertex_count};
  bool checked = false;
  for (const auto& c : buffer.checked) {
    checked |= c.first == range.first && c.count == range.count &&
               c.base == range.base && c.vertex_count == range.vertex_count;
  }
  if (!checked) {
    for (uint32_t i = 0; i < view.index_count; ++i) {
      const uint32_t v = buffer.indices[view.first_index + i];
      if (v < view.vertex_base || v - view.vertex_base >= view.vertex_count) {
        return Status::Error(At(packet, "resident index " + std::to_string(v) +
                                            " outside the draw's vertices [" +
                                            std::to_string(view.vertex_base) + ", " +
                                            std::to_string(uint64_t(view.vertex_base) +
                                                           view.vertex_count) +
                                            ")"));
      }
    }
    buffer.checked.push_back(range);
  }
  stats_.local_memory.resident_indices_read += view.index_count;
  DrawRecord record;
  record.index_buffer = view.buffer_id;
  record.first_index = view.first_index;
  record.index_count = view.index_count;
  record.index_base = view.vertex_base;
  return CloseDraw(packet, view.vertex_count, record);
}

// Checks the draw's vertex count against what the stream sent and records it.
Status Chip::CloseDraw(const Packet& packet, uint32_t vertex_count,
                       const DrawRecord& record) {
  const size_t vertices = output_.vertex_count() - draw_first_vertex_;
  if (vertices != vertex_count) {
    return Status::Error(At(packet, "draw of " + std::to_string(vertex_count) +
                                        " vertices, but the stream sent " +
                                        std::to_string(vertices)));
  }
  DrawRecord r = record;
  r.first_vertex = draw_first_vertex_;
  r.vertex_count = vertex_count;
  output_.draws.push_back(r);
  draw_first_vertex_ = uint32_t(output_.vertex_count());
  draw_first_index_ = uint32_t(output_.indices.size());
  CountCommand(packet);
  work_.back().kind = FrameWorkItem::Kind::kDraw;
  if (config_.indexed_fetch() && r.index_count > 0) {
    FrameWorkItem draw_item = work_.back();
    work_.pop_back();
    WalkIndexedDraw(r, &draw_item);
  }
  // The draw's items: it fills the lighting unit too if any was lit.
  bool lit = false, baseline_lit = false;
  for (size_t i = draw_first_item_; i < work_.size(); ++i) {
    lit |= work_[i].work.lit();
    baseline_lit |= work_[i].baseline.lit();
  }
  draw_first_item_ = work_.size();
  const uint64_t fill = DrawFillLatency(config_, lit);
  stats_.timing.fill_cycles += fill;
  stats_.timing.frame_cycles += fill;
  stats_.baseline.frame_cycles += DrawFillLatency(config_, baseline_lit);
  ++stats_.timing.draws;
  return Status::Ok();
}

// vertex_fetch = indexed: walks the draw's indices through the
// post-transform cache. The draw's vertex blocks keep their bus, command and
// unpack work (the unpacker stores them in vertex memory) and give up their
// transform, lighting, divide and output work; the misses take it, in walk
// order, after the draw packet (draw_item, pushed here): batches of at most
// batch_vertices consecutive misses of one width. A miss's lighting issues
// are its block's spread evenly over the block's vertices (rounded up per
// batch). The transform and divide SIMD counters are recharged to match;
// the frame's approximate timing is recomputed at EndFrame.
void Chip::WalkIndexedDraw(const DrawRecord& record, FrameWorkItem* draw_item) {
  const uint32_t* indices = DrawIndices(record);
  const uint32_t base = record.index_buffer == 0 ? 0 : record.index_base;
  // Which block each of the draw's vertices came in; take back the blocks'
  // charged work.
  block_of_.assign(record.vertex_count, 0);
  for (size_t i = draw_first_item_; i < work_.size(); ++i) {
    FrameWorkItem& item = work_[i];
    if (item.kind != FrameWorkItem::Kind::kVertexBlock) continue;
    VPSIM_CHECK(item.first_vertex >= record.first_vertex);
    const uint64_t first = item.first_vertex - record.first_vertex;
    VPSIM_CHECK(first + item.work.vertices <= record.vertex_count);
    for (uint64_t v = 0; v < item.work.vertices; ++v) block_of_[first + v] = uint32_t(i);
    const BatchTiming t = TimeBatch(config_, item.work);
    stats_.transform.Remove(t.transform);
    stats_.divide.Remove(t.divide);
    stats_.transform.vertices.Set(stats_.transform.vertices.value() - item.work.vertices);
    stats_.transform.coordinate_bits.Set(
        stats_.transform.coordinate_bits.value() -
        3 * uint64_t(item.work.bits == 0 ? 32 : item.work.bits) * item.work.vertices);
  }
  // The blocks' vertex counts are needed below; zero them after the walk.
  std::vector<FrameWorkItem> batches;
  FrameWorkItem batch;
  double batch_lighting = 0, baseline_lighting = 0;
  auto flush = [&] {
    if (batch.work.vertices == 0) return;
    for (BatchWork* w : {&batch.work, &batch.baseline}) {
      w->divided = batch.work.divided;
      w->lit_vertices = batch.work.lit_vertices;
      const uint64_t per_vertex = w->bits == 0 ? 96 : 3 * uint64_t(w->bits);
      w->stream_bits = per_vertex * w->vertices;
    }
    batch.work.lighting_issues = uint64_t(std::ceil(batch_lighting));
    batch.baseline.lighting_issues = uint64_t(std::ceil(baseline_lighting));
    batches.push_back(batch);
    batch = FrameWorkItem();
    batch_lighting = baseline_lighting = 0;
  };
  vertex_cache_.Clear();
  for (uint32_t i = 0; i < record.index_count; ++i) {
    const uint32_t v = indices[i] - base;
    if (vertex_cache_.Access(v)) continue;
    const FrameWorkItem& block = work_[block_of_[v]];
    const uint64_t o = record.first_vertex + uint64_t(v);
    const int bits = output_.bits[o];
    if (batch.work.vertices > 0 &&
        (batch.work.bits != bits || batch.work.vertices == uint64_t(config_.batch_vertices))) {
      flush();
    }
    batch.kind = FrameWorkItem::Kind::kIndexedBatch;
    batch.work.bits = bits;
    batch.baseline.bits = 0;
    ++batch.work.vertices;
    ++batch.baseline.vertices;
    if (output_.clipped[o] == 0) ++batch.work.divided;
    if (block.work.lit() && o - block.first_vertex < block.work.lit_vertices) {
      ++batch.work.lit_vertices;
      batch_lighting += double(block.work.lighting_issues) / double(block.work.vertices);
    }
    if (block.baseline.lit() && o - block.first_vertex < block.baseline.lit_vertices) {
      baseline_lighting +=
          double(block.baseline.lighting_issues) / double(block.baseline.vertices);
    }
  }
  flush();
  for (size_t i = draw_first_item_; i < work_.size(); ++i) {
    FrameWorkItem& item = work_[i];
    if (item.kind != FrameWorkItem::Kind::kVertexBlock) continue;
    for (BatchWork* w : {&item.work, &item.baseline}) {
      w->vertices = w->divided = w->lit_vertices = w->lighting_issues = 0;
    }
  }
  draw_item->cache_hits = vertex_cache_.hits();
  draw_item->cache_misses = vertex_cache_.misses();
  work_.push_back(*draw_item);
  for (const FrameWorkItem& b : batches) {
    const BatchTiming t = TimeBatch(config_, b.work);
    stats_.transform.Add(t.transform);
    stats_.divide.Add(t.divide);
    stats_.transform.vertices += b.work.vertices;
    stats_.transform.coordinate_bits +=
        3 * uint64_t(b.work.bits == 0 ? 32 : b.work.bits) * b.work.vertices;
    work_.push_back(b);
  }
  stats_.vertex_cache.hits += vertex_cache_.hits();
  stats_.vertex_cache.misses += vertex_cache_.misses();
  ++stats_.vertex_cache.indexed_draws;
  ++indexed_draws_;
}

// The timing counters as TimeFrameApproximate gives them over the frame's
// items: needed once an indexed draw has moved work between items after the
// items were charged.
void Chip::RetimeFrameApproximate() {
  const FrameTiming f = TimeFrameApproximate(config_, work_);
  TimingStats& t = stats_.timing;
  for (int s = 0; s < kStageCount; ++s) {
    t.stage_cycles[s]->Set(f.stage_busy_cycles[s]);
    t.bottleneck_batches[s]->Set(f.bottleneck_batches[s]);
  }
  t.fill_cycles.Set(f.fill_cycles);
  t.frame_cycles.Set(f.frame_cycles);
  stats_.baseline.frame_cycles.Set(TimeFrameApproximate(config_, work_, true).frame_cycles);
}

const std::vector<uint32_t>* Chip::ResidentIndices(uint32_t buffer_id) const {
  auto it = resident_.find(buffer_id);
  return it == resident_.end() ? nullptr : &it->second.indices;
}

const uint32_t* Chip::DrawIndices(const DrawRecord& record) const {
  if (record.index_buffer == 0)
    return output_.indices.data() + record.first_index;
  const std::vector<uint32_t>* resident = ResidentIndices(record.index_buffer);
  VPSIM_CHECK(resident != nullptr);
  return resident->data() + record.first_index;
}

// Replaces the frame's timing counters with the cycle model's and appends its
// own figures. The approximate figures it reports are the counters the chip
// accumulated while executing (TimeFrameApproximate over the same items gives
// the same numbers).
void Chip::ApplyCycleModel() {
  const std::span<const uint8_t> clipped(output_.clipped.data(), output_.vertex_count());
  const CycleTiming cycle = RunCycleModel(config_, work_, clipped);
  const CycleTiming cycle_baseline = RunCycleModel(config_, work_, clipped, true);
  const uint64_t approximate = stats_.timing.frame_cycles.value();
  const uint64_t approximate_baseline = stats_.baseline.frame_cycles.value();
  TimingStats& t = stats_.timing;
  for (int s = 0; s < kStageCount; ++s) {
    t.stage_cycles[s]->Set(cycle.timing.stage_busy_cycles[s]);
    t.bottleneck_batches[s]->Set(cycle.timing.bottleneck_batches[s]);
  }
  t.fill_cycles.Set(cycle.timing.fill_cycles);
  t.frame_cycles.Set(cycle.timing.frame_cycles);
  stats_.baseline.frame_cycles.Set(cycle_baseline.timing.frame_cycles);
  last_stats_ = stats_.Snapshot();

  const std::string group = "cycle_model";
  auto add = [&](const std::string& name, Unit unit, const std::string& description,
                 double value, bool formula = false) {
    last_stats_.push_back({group, name, unit, description, value, formula});
  };
  add("approximate_frame_cycles", Unit::kCycles,
      "frame cycles of the approximate model (timing_model.h)", double(approximate));
  add("approximate_float32_frame_cycles", Unit::kCycles,
      "float32 baseline frame cycles of the approximate model", double(approximate_baseline));
  add("approximate_error", Unit::kRatio,
      "(approximate - cycle) / cycle frame cycles",
      Ratio(double(approximate) - double(cycle.timing.frame_cycles),
            double(cycle.timing.frame_cycles)),
      true);
  for (int s = 0; s < kStageCount; ++s) {
    const std::string stage = ToString(static_cast<Stage>(s));
    add(stage + "_stalled_cycles", Unit::kCycles,
        "cycles the " + stage + " stage had work but no room downstream",
        double(cycle.stalled_cycles[s]));
    add(stage + "_idle_cycles", Unit::kCycles,
        "cycles the " + stage + " stage had nothing to do",
        double(cycle.idle_cycles[s]));
  }
  std::string stages;
  for (int s = 0; s < kStageCount; ++s) {
    stages += (s > 0 ? ", " : "") + std::to_string(s) + " " + ToString(static_cast<Stage>(s));
  }
  add("bottleneck_stage", Unit::kCount,
      "stage with the most busy cycles in the frame: " + stages,
      double(int(cycle.timing.bottleneck())));
  add("bus_bursts", Unit::kCount, "bus bursts transferred", double(cycle.bus_bursts));

  VertexCacheCounts cache;
  for (const DrawRecord& d : output_.draws) {
    if (d.index_count == 0) continue;
    const uint32_t* indices = DrawIndices(d);
    const VertexCacheCounts c = CountVertexCache(
        std::span<const uint32_t>(indices, d.index_count), config_.vertex_cache_entries);
    cache.hits += c.hits;
    cache.misses += c.misses;
  }
  add("vertex_cache_hits", Unit::kCount,
      "indices a post-transform FIFO of vertex_cache_entries hits (with "
      "vertex_fetch = stream only counted; group vertex_cache has the charged ones)",
      double(cache.hits));
  add("vertex_cache_misses", Unit::kCount,
      "indices that miss it: the transforms of an index-driven fetch",
      double(cache.misses));
}

void Chip::EndFrame() {
  FlushAttributeTiming();
  if (indexed_draws_ > 0) RetimeFrameApproximate();
  if (fidelity_ == Fidelity::kCycle) {
    ApplyCycleModel();
  } else {
    last_stats_ = stats_.Snapshot();
  }
  std::swap(last_work_, work_);
  work_.clear();
  output_.timing_only = timing_only_;
  std::swap(last_output_, output_);
  output_.Clear();
  timing_only_ = requested_timing_only_;
  frame_started_ = false;
  draw_first_vertex_ = 0;
  draw_first_index_ = 0;
  draw_first_item_ = 0;
  indexed_draws_ = 0;
  stats_.Reset();
  ++frames_completed_;
}

Status Chip::ExecuteLighting(const Packet& packet) {
  ChipLightingSetup setup;
  if (Status s = DecodeLighting(packet, &setup); !s.ok()) return s;
  lighting_ = std::move(setup);
  CountPacket(packet, packet.payload_bytes, stats_.bus.light_state_bytes);
  AddPacketTiming(packet, 0);
  return Status::Ok();
}

Status Chip::ExecuteAttributeBlock(const Packet& packet) {
  AttributeBlockView view;
  if (Status s = DecodeAttributeHeader(packet, &view); !s.ok()) return s;
  const bool normals = packet.opcode == stream::Opcode::kNormalBlock;
  PendingAttribute& pending = normals ? normals_ : colours_;
  if (pending.count != 0) {
    return Status::Error(At(packet, std::string("second ") + ToString(packet.opcode) +
                                        " before a vertex block (the first at offset " +
                                        std::to_string(pending.offset) + ")"));
  }
  if (view.count == 0) {
    return Status::Error(At(packet, std::string(ToString(packet.opcode)) + " of 0"));
  }
  uint64_t data_bits = 0;
  if (normals) {
    for (auto* v : {&pending.x, &pending.y, &pending.z}) v->resize(view.count);
    if (Status s = UnpackNormals(packet, pending.x.data(), pending.y.data(), pending.z.data());
        !s.ok()) {
      return s;
    }
    data_bits = 64 + 3 * uint64_t(view.bits == 0 ? 32 : view.bits) * view.count;
  } else {
    pending.rgba.resize(4 * size_t(view.count));
    if (Status s = UnpackColors(packet, pending.rgba.data()); !s.ok()) return s;
    data_bits = 32 + 4 * uint64_t(view.bits == 0 ? 32 : view.bits) * view.count;
  }
  pending.count = view.count;
  pending.bits = view.bits;
  pending.offset = packet.offset;
  CountPacket(packet, CeilDiv(data_bits, 8),
              normals ? stats_.bus.normal_bytes : stats_.bus.colour_bytes);
  // The float32 baseline sends the same attributes as floats.
  BatchWork work;
  work.bus_bytes = stream::kHeaderBytes + packet.payload_bytes;
  work.packets = 1;
  work.stream_bits = uint64_t(packet.payload_bytes) * 8;
  BatchWork baseline = work;
  baseline.bus_bytes = stream::kHeaderBytes + (normals ? 8 + 12 * uint64_t(view.count)
                                                       : 4 + 16 * uint64_t(view.count));
  baseline.stream_bits = (baseline.bus_bytes - stream::kHeaderBytes) * 8;
  // Timed with the vertex block it belongs to (FoldAttributeTiming): its
  // bus transfer overlaps the arithmetic of that batch as the vertices' own
  // bytes do, instead of being a batch of its own charged in full.
  for (auto [into, from] : {std::pair{&attribute_work_, &work},
                            std::pair{&attribute_baseline_, &baseline}}) {
    into->bus_bytes += from->bus_bytes;
    into->packets += from->packets;
    into->stream_bits += from->stream_bits;
  }
  return Status::Ok();
}

void Chip::FoldAttributeTiming(BatchWork* work, BatchWork* baseline) {
  work->bus_bytes += attribute_work_.bus_bytes;
  work->packets += attribute_work_.packets;
  work->stream_bits += attribute_work_.stream_bits;
  baseline->bus_bytes += attribute_baseline_.bus_bytes;
  baseline->packets = work->packets;
  baseline->stream_bits += attribute_baseline_.stream_bits;
  attribute_work_ = BatchWork();
  attribute_baseline_ = BatchWork();
}

void Chip::FlushAttributeTiming() {
  if (attribute_work_.packets == 0) return;
  const BatchTiming t = TimeBatch(config_, attribute_work_);
  for (int st = 0; st < kStageCount; ++st) *stats_.timing.stage_cycles[st] += t.stage_cycles[st];
  stats_.timing.frame_cycles += t.cycles();
  stats_.baseline.frame_cycles += TimeBatch(config_, attribute_baseline_).cycles();
  stats_.baseline.bus_bytes += attribute_baseline_.bus_bytes;
  FrameWorkItem item;
  item.work = attribute_work_;
  item.baseline = attribute_baseline_;
  work_.push_back(item);
  attribute_work_ = BatchWork();
  attribute_baseline_ = BatchWork();
}

Status Chip::ShadeVertexBlock(const Packet& packet, size_t first, size_t count,
                              const double* px, const double* py, const double* pz,
                              bool float32, BatchWork* work, BatchWork* baseline) {
  PendingAttribute normals = std::move(normals_);
  PendingAttribute colours = std::move(colours_);
  normals_ = PendingAttribute();
  colours_ = PendingAttribute();
  for (const PendingAttribute* p : {&normals, &colours}) {
    if (p->count != 0 && p->count != 1 && p->count != count) {
      return Status::Error(At(packet, "vertex block of " + std::to_string(count) +
                                          " vertices after an attribute block of " +
                                          std::to_string(p->count) + " (offset " +
                                          std::to_string(p->offset) + ")"));
    }
  }
  if (count == 0) return Status::Ok();
  // Vertex colours, RGBA per vertex (a single colour repeats).
  const double* colour = nullptr;
  if (colours.count != 0) {
    vertex_colour_.resize(4 * count);
    for (size_t i = 0; i < count; ++i) {
      const size_t from = colours.count == 1 ? 0 : i;
      for (int k = 0; k < 4; ++k) vertex_colour_[4 * i + k] = colours.rgba[4 * from + k];
    }
    colour = vertex_colour_.data();
  }
  if (shaded_.size() < 4 * count) shaded_.resize(4 * count);
  const ChipLightingSetup& L = lighting_;
  if (!L.enabled) {
    // No lighting: the vertex colour (white without one), at the colour bits
    // for fixed point.
    const double levels = std::ldexp(1.0, L.colour_bits) - 1;
    for (size_t i = 0; i < count; ++i) {
      for (int k = 0; k < 4; ++k) {
        const double c = std::clamp(colour != nullptr ? colour[4 * i + k] : 1.0, 0.0, 1.0);
        shaded_[4 * i + k] = float32 ? c : std::round(c * levels) / levels;
      }
    }
  } else {
    if (normals.count == 0) {
      return Status::Error(At(packet, "vertex block with lighting on and no kNormalBlock"));
    }
    for (auto* v : {&ex_, &ey_, &ez_, &enx_, &eny_, &enz_}) {
      if (v->size() < count) v->resize(count);
    }
    const double* m = L.eye_from_vertex;
    const double* nm = L.normal_matrix;
    for (size_t i = 0; i < count; ++i) {
      ex_[i] = m[0] * px[i] + m[4] * py[i] + m[8] * pz[i] + m[12];
      ey_[i] = m[1] * px[i] + m[5] * py[i] + m[9] * pz[i] + m[13];
      ez_[i] = m[2] * px[i] + m[6] * py[i] + m[10] * pz[i] + m[14];
      const size_t j = normals.count == 1 ? 0 : i;
      const double nx = normals.x[j], ny = normals.y[j], nz = normals.z[j];
      enx_[i] = nm[0] * nx + nm[3] * ny + nm[6] * nz;
      eny_[i] = nm[1] * nx + nm[4] * ny + nm[7] * nz;
      enz_[i] = nm[2] * nx + nm[5] * ny + nm[8] * nz;
    }
    const LightingBatch batch{ex_.data(), ey_.data(), ez_.data(), enx_.data(), eny_.data(),
                              enz_.data(), colour,     count,      shaded_.data()};
    LightingCounts counts;
    // Eye position and normal: 9 + 9 multiply-adds per vertex on the
    // transform's datapath at the lighting unit's widths.
    if (float32) {
      LightFloat(config_, L, batch, &counts);
    } else {
      LightFixed(config_, L, batch, &counts);
      const LightingPrecision p = PlanLightingPrecision(L);
      stats_.lighting.wide_bits_max.SetMax(uint64_t(p.wide));
      stats_.lighting.narrow_bits_max.SetMax(uint64_t(p.narrow));
    }
    counts.packing += PackOperations(config_, float32 ? 32 : PlanLightingPrecision(L).wide_operand_bits(),
                                     18 * uint64_t(count));
    counts.baseline_packing += PackOperations(config_, 32, 18 * uint64_t(count));
    LightingStats& st = stats_.lighting;
    st.Add(counts.packing);
    st.lit_vertices += counts.lit_vertices;
    st.light_evaluations += counts.light_evaluations;
    st.skipped_lights += uint64_t(kMaxLightsInChip - L.lights.size()) * count;
    st.skipped_terms += counts.skipped_terms;
    st.skipped_spot_tests += counts.skipped_spot_tests;
    st.black_vertices += counts.black_vertices;
    st.incremental_light_vectors += counts.incremental;
    st.fallbacks += counts.fallbacks;
    // The fallbacks' double-precision work, in the lighting stage's time.
    const uint64_t fallback_issues =
        counts.fallbacks * uint64_t(config_.lighting_fallback_issues);
    st.fallback_issues += fallback_issues;
    st.unguaranteed_vertices += counts.unguaranteed_vertices;
    st.float32_issues += counts.baseline_packing.issues;
    work->lit_vertices = count;
    work->lighting_issues = counts.packing.issues + fallback_issues;
    baseline->lit_vertices = count;
    baseline->lighting_issues = counts.baseline_packing.issues;
  }
  for (size_t i = 0; i < count; ++i) {
    output_.r[first + i] = shaded_[4 * i];
    output_.g[first + i] = shaded_[4 * i + 1];
    output_.b[first + i] = shaded_[4 * i + 2];
    output_.a[first + i] = shaded_[4 * i + 3];
  }
  return Status::Ok();
}

}  // namespace vpsim
