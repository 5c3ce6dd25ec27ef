#include "fit/fitted_level.h"

#include <cmath>
#include <cstring>

#include "chip_model/stream_decoder.h"
#include "chip_model/stream_format.h"

namespace vpsim::fit {
namespace {

uint32_t ReadU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);  // the stream is little-endian, as the host
  return v;
}

}  // namespace

Status CountStream(std::span<const uint8_t> stream, StreamCounts* counts) {
  StreamCounts c;
  StreamDecoder decoder(stream.data(), stream.size());
  while (!decoder.AtEnd()) {
    Packet packet;
    if (Status s = decoder.Next(&packet); !s.ok()) return s;
    ++c.packets;
    c.bytes += uint64_t(stream::kHeaderBytes) + packet.payload_bytes;
    // The chip's bus.index_bytes: the count and base words (and the buffer
    // id) plus the packed fields, without the padding (chip.cpp).
    if (packet.opcode == stream::Opcode::kIndexBlock) {
      const uint64_t bits = 64 + uint64_t(packet.aux) * ReadU32(packet.payload);
      c.index_bytes += (bits + 7) / 8;
    } else if (packet.opcode == stream::Opcode::kIndexBuffer) {
      const uint64_t bits =
          96 + uint64_t(packet.aux) * ReadU32(packet.payload + 4);
      c.index_bytes += (bits + 7) / 8;
    } else if (packet.opcode == stream::Opcode::kSetLighting) {
      if (Status s = DecodeLighting(packet, &c.lighting); !s.ok()) return s;
      c.has_lighting = true;
    }
  }
  *counts = c;
  return Status::Ok();
}

FittedLevel::FittedLevel(const ThroughputModel& model, const ChipConfig& config)
    : model_(model), config_(config) {}

Status FittedLevel::PredictFrame(std::span<const uint8_t> stream,
                                 const std::vector<StatValue>& driver_stats,
                                 std::vector<StatValue>* stats) {
  StreamCounts counts;
  if (Status s = CountStream(stream, &counts); !s.ok()) return s;
  if (counts.has_lighting) lighting_ = counts.lighting;
  scratch_ = driver_stats;
  double vertices = 0;
  for (const StatValue& v : driver_stats) {
    if (v.group == "driver" && v.name == "vertices_sent") vertices = v.value;
  }
  double lit = 0, evaluations = 0, wide = 0, narrow = 0;
  if (lighting_.enabled && vertices > 0) {
    lit = vertices;
    evaluations = vertices * double(lighting_.lights.size());
    const LightingPrecision p = PlanLightingPrecision(lighting_);
    wide = p.wide;
    narrow = p.narrow;
  }
  auto add = [&](const char* group, const char* name, double value) {
    scratch_.push_back(StatValue{group, name, Unit::kCount, "", value, false});
  };
  add("bus", "total_bytes", double(counts.bytes));
  add("bus", "packets", double(counts.packets));
  add("bus", "index_bytes", double(counts.index_bytes));
  add("lighting", "lit_vertices", lit);
  add("lighting", "light_evaluations", evaluations);
  add("lighting", "wide_bits_max", wide);
  add("lighting", "narrow_bits_max", narrow);
  if (Status s = FeaturesFromStatValues(scratch_, config_, &features_); !s.ok())
    return s;
  group_.Reset();
  frame_cycles_.Set(
      uint64_t(std::llround(std::max(0.0, model_.PredictCycles(features_)))));
  bus_bytes_.Set(counts.bytes);
  packets_.Set(counts.packets);
  index_bytes_.Set(counts.index_bytes);
  group_.AppendTo(stats);
  return Status::Ok();
}

}  // namespace vpsim::fit
