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
      const uint64_t bits = 96 + uint64_t(packet.aux) * ReadU32(packet.payload + 4);
      c.index_bytes += (bits + 7) / 8;
    }
  }
  *counts = c;
  return Status::Ok();
}

FittedLevel::FittedLevel(const ThroughputModel& model, const ChipConfig& config, int lights,
                         int colour_bits)
    : model_(model), config_(config), lights_(lights), colour_bits_(colour_bits) {}

Status FittedLevel::PredictFrame(std::span<const uint8_t> stream,
                                 const std::vector<StatValue>& driver_stats,
                                 std::vector<StatValue>* stats) {
  StreamCounts counts;
  if (Status s = CountStream(stream, &counts); !s.ok()) return s;
  scratch_ = driver_stats;
  auto add = [&](const char* name, uint64_t value) {
    scratch_.push_back(StatValue{"bus", name, Unit::kBytes, "", double(value), false});
  };
  add("total_bytes", counts.bytes);
  add("packets", counts.packets);
  add("index_bytes", counts.index_bytes);
  if (Status s = FeaturesFromStatValues(scratch_, config_, lights_, colour_bits_, &features_);
      !s.ok()) {
    return s;
  }
  group_.Reset();
  frame_cycles_.Set(uint64_t(std::llround(std::max(0.0, model_.PredictCycles(features_)))));
  bus_bytes_.Set(counts.bytes);
  packets_.Set(counts.packets);
  index_bytes_.Set(counts.index_bytes);
  group_.AppendTo(stats);
  return Status::Ok();
}

}  // namespace vpsim::fit
