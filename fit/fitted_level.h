// The fitted fidelity level (DESIGN.md, "Fidelity levels"): a frame's cycles
// predicted by a fitted throughput model (throughput_model.h) from what the
// driver knows once it has planned and encoded the frame (its statistics:
// vertices per width, bits sent, draws) and from the encoded stream itself
// (bus bytes, packets, index bytes, from the packet headers alone), without
// the chip: no unpacking, transform, lighting, clipping or timing.
//
// Statistics: group "fitted" (below) instead of the chip's groups; the
// frame's bus bytes are exactly the chip's (the same stream), its cycles are
// the model's. The model is as accurate as its held-out error says, on
// workloads like the ones it was fitted on; what the features omit is in
// frame_features.h.
#ifndef VPSIM_FIT_FITTED_LEVEL_H_
#define VPSIM_FIT_FITTED_LEVEL_H_

#include <cstdint>
#include <span>
#include <vector>

#include "chip_model/chip_config.h"
#include "chip_model/lighting_unit.h"
#include "core/stats.h"
#include "core/status.h"
#include "fit/frame_features.h"
#include "fit/throughput_model.h"

namespace vpsim::fit {

// What the fitted level reads off a frame's stream: header and payload sizes
// and the index fields' counts, O(packets), and the lighting state of its
// kSetLighting packet if it has one. The chip counts the same
// (bus.total_bytes, bus.packets, bus.index_bytes).
struct StreamCounts {
  uint64_t bytes = 0;
  uint64_t packets = 0;
  uint64_t index_bytes = 0;  // index fields and their count/base words
  bool has_lighting = false;
  ChipLightingSetup lighting;  // the last kSetLighting's, when has_lighting
};
// A malformed stream is an error naming the byte offset (StreamDecoder).
Status CountStream(std::span<const uint8_t> stream, StreamCounts* counts);

class FittedLevel {
 public:
  // Lighting: the driver sends its state (kSetLighting) when it changes, so
  // the level keeps the last one and plans its widths as the chip's lighting
  // unit does (PlanLightingPrecision); every vertex sent while it is enabled
  // is lit, by each enabled light. (A lit float32 stream is planned as a
  // fixed-point one: the chip lights float32 on 32-bit lanes.)
  FittedLevel(const ThroughputModel& model, const ChipConfig& config);
  FittedLevel(const FittedLevel&) = delete;
  FittedLevel& operator=(const FittedLevel&) = delete;

  // One frame: the stream the driver would send and the driver's statistics
  // of it; appends group "fitted" to *stats. Errors: a malformed stream, or
  // driver statistics without what the features read.
  Status PredictFrame(std::span<const uint8_t> stream,
                      const std::vector<StatValue>& driver_stats,
                      std::vector<StatValue>* stats);
  // The last frame's features (after PredictFrame).
  const FrameFeatures& last_features() const { return features_; }

 private:
  ThroughputModel model_;
  ChipConfig config_;
  ChipLightingSetup lighting_;
  FrameFeatures features_;
  std::vector<StatValue> scratch_;
  StatGroup group_{"fitted"};
  Counter& frame_cycles_ = group_.AddCounter(
      "frame_cycles", Unit::kCycles,
      "the fitted model's frame cycles (rounded to the nearest cycle)");
  Counter& bus_bytes_ =
      group_.AddCounter("bus_bytes", Unit::kBytes,
                        "bytes of the frame's stream (headers and payloads), "
                        "as the chip counts them");
  Counter& packets_ =
      group_.AddCounter("packets", Unit::kCount, "packets in the stream");
  Counter& index_bytes_ =
      group_.AddCounter("index_bytes", Unit::kBytes,
                        "index payload of kIndexBlock and kIndexBuffer "
                        "packets, excluding padding");
};

}  // namespace vpsim::fit

#endif  // VPSIM_FIT_FITTED_LEVEL_H_
