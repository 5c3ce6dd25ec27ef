#include "chip_model/chip.h"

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

// Bytes the float32 form of an n-vertex block takes on the bus.
uint64_t Float32VertexBlockBytes(uint64_t count) {
  return stream::kHeaderBytes + 4 + 12 * count;
}

}  // namespace

void FrameOutput::Clear() {
  count_ = 0;
  indices.clear();
  draws.clear();
}

void FrameOutput::Resize(size_t vertices) {
  if (vertices > x.size()) {
    for (auto* v : {&x, &y, &z, &w}) v->resize(vertices);
    clipped.resize(vertices);
    bits.resize(vertices);
  }
  count_ = vertices;
}

Chip::Chip(const ChipConfig& config) : config_(config) {
  std::string error;
  VPSIM_CHECK_MSG(config_.Validate(&error), error.c_str());
}

Status Chip::Execute(const uint8_t* data, size_t size) {
  StreamDecoder decoder(data, size);
  while (!decoder.AtEnd()) {
    Packet packet;
    if (Status s = decoder.Next(&packet); !s.ok()) return s;
    switch (packet.opcode) {
      case stream::Opcode::kStreamBegin:
        CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
        AddPacketTiming(packet, 0);
        break;
      case stream::Opcode::kSetTransform:
        if (Status s = DecodeTransform(packet, clip_from_normalized_); !s.ok()) {
          return s;
        }
        have_transform_ = true;
        for (auto& t : fixed_transforms_) t.reset();
        float_transform_ = ToFloatTransform(clip_from_normalized_);
        CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
        AddPacketTiming(packet, 0);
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
          return Status::Error(At(packet, "viewport size or depth range out of range"));
        }
        viewport_ = {int(v[0]), int(v[1]), int(v[2]), int(v[3]), v[4], v[5]};
        have_viewport_ = true;
        CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
        AddPacketTiming(packet, 0);
        break;
      }
      case stream::Opcode::kVertexBlock:
        if (Status s = ExecuteVertexBlock(packet); !s.ok()) return s;
        break;
      case stream::Opcode::kIndexBlock:
        if (Status s = ExecuteIndexBlock(packet); !s.ok()) return s;
        break;
      case stream::Opcode::kDraw:
        if (Status s = ExecuteDraw(packet); !s.ok()) return s;
        break;
      case stream::Opcode::kEndFrame:
        CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
        AddPacketTiming(packet, 0);
        EndFrame();
        break;
    }
  }
  return Status::Ok();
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
  const size_t first = output_.vertex_count();
  output_.Resize(first + count);
  const WindowBatch out{output_.x.data() + first, output_.y.data() + first,
                        output_.z.data() + first, output_.w.data() + first,
                        output_.clipped.data() + first};
  for (size_t i = 0; i < count; ++i) output_.bits[first + i] = uint8_t(view.bits);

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
    clipped = ClipDivideViewportFloat(viewport_, count, fcx_.data(), fcy_.data(),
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
    const FixedTransform& t = TransformFor(view.bits);
    const FixedClipBatch clip{cx_.data(), cy_.data(), cz_.data(), cw_.data()};
    const int64_t largest =
        TransformFixed(t, count, qx_.data(), qy_.data(), qz_.data(), clip);
    VPSIM_CHECK_MSG(FitsSigned(largest, view.bits + kTransformGuardBits),
                    "transform output overflowed its guard bits");
    clipped = ClipDivideViewportFixed(t, viewport_, count, clip, out);
    data_bits += 3 * uint64_t(view.bits) * count;
  }

  CountPacket(packet, CeilDiv(data_bits, 8), stats_.bus.position_bytes);
  const int operand_bits = view.bits == 0 ? 32 : view.bits;
  stats_.transform.vertices += count;
  stats_.transform.coordinate_bits += 3 * uint64_t(operand_bits) * count;
  stats_.clip.divided += count - clipped;
  stats_.clip.clipped += clipped;

  BatchWork work;
  work.bits = view.bits;
  work.vertices = count;
  work.divided = count - clipped;
  work.bus_bytes = stream::kHeaderBytes + packet.payload_bytes;
  work.packets = 1;
  work.stream_bits = uint64_t(packet.payload_bytes) * 8;
  const BatchTiming t = TimeBatch(config_, work);
  for (int s = 0; s < kStageCount; ++s) *stats_.timing.stage_cycles[s] += t.stage_cycles[s];
  ++*stats_.timing.bottleneck_batches[int(t.bottleneck())];
  stats_.timing.frame_cycles += t.cycles();
  ++stats_.timing.batches;
  stats_.transform.Add(t.transform);
  stats_.divide.Add(t.divide);

  // The same batch as float32, timed without computing it.
  BatchWork baseline = work;
  baseline.bits = 0;
  baseline.bus_bytes = Float32VertexBlockBytes(count);
  baseline.stream_bits = (baseline.bus_bytes - stream::kHeaderBytes) * 8;
  stats_.baseline.frame_cycles += TimeBatch(config_, baseline).cycles();
  stats_.baseline.bus_bytes += baseline.bus_bytes;
  return Status::Ok();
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
  const size_t vertices = output_.vertex_count() - draw_first_vertex_;
  const size_t indices = output_.indices.size() - draw_first_index_;
  if (vertices != vertex_count || indices != index_count) {
    return Status::Error(At(packet, "draw of " + std::to_string(vertex_count) +
                                        " vertices and " +
                                        std::to_string(index_count) +
                                        " indices, but the stream sent " +
                                        std::to_string(vertices) + " and " +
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
  output_.draws.push_back(
      {draw_first_vertex_, vertex_count, draw_first_index_, index_count});
  draw_first_vertex_ = uint32_t(output_.vertex_count());
  draw_first_index_ = uint32_t(output_.indices.size());
  CountPacket(packet, packet.payload_bytes, stats_.bus.command_bytes);
  AddPacketTiming(packet, 0);
  const uint64_t fill = DrawFillLatency(config_);
  stats_.timing.fill_cycles += fill;
  stats_.timing.frame_cycles += fill;
  stats_.baseline.frame_cycles += fill;
  ++stats_.timing.draws;
  return Status::Ok();
}

void Chip::EndFrame() {
  last_stats_ = stats_.Snapshot();
  std::swap(last_output_, output_);
  output_.Clear();
  draw_first_vertex_ = 0;
  draw_first_index_ = 0;
  stats_.Reset();
  ++frames_completed_;
}

}  // namespace vpsim
