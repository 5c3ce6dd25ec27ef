// The workload features the throughput model (throughput_model.h) reads: one
// frame's work in the chip's own units, from the statistics the driver and
// the bus know before the chip computes anything (vertices per width, bits
// sent, bus bytes, packets, draws) and the chip configuration (lane widths,
// bus width, issue rates). Nothing here comes from the chip's timing.
//
// Where the features stop being exact: the divide stage's work is taken as
// every vertex sent (the clip test is the chip's: frames with many vertices
// outside the view volume over-count it); lighting is counted per lit vertex
// and per light evaluation at the lighting unit's planned widths (§6,
// PlanLightingPrecision), not per term (skipped terms, spot tests and
// fallbacks are not seen); vertex_fetch = indexed (cache misses) is not
// modelled.
#ifndef VPSIM_FIT_FRAME_FEATURES_H_
#define VPSIM_FIT_FRAME_FEATURES_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "chip_model/chip_config.h"
#include "core/stats.h"
#include "core/status.h"
#include "fit/results_table.h"

namespace vpsim::fit {

struct FrameFeatures {
  double draws = 0;    // driver.draws
  double packets = 0;  // bus.packets
  // The bus's fixed cost per packet in core cycles: packets *
  // (bus_transaction_overhead_cycles + 0.5), the transaction overhead
  // (arbitration, address) plus the half cycle a packet's transfer loses on
  // average to ending on a whole cycle. In the chip's units so that one
  // coefficient (nominally 1) carries over between chips whose overhead and
  // burst time differ: a coefficient per packet in plain cycles cannot be
  // told apart from bursts_per_packet on chips that share a bus.
  double packet_overhead_cycles = 0;
  // A whole burst per packet in bus cycles: packets * bus_burst_bytes /
  // bus_bytes_per_cycle. Transfers are whole bursts, so each packet (each
  // vertex block with its attributes) loses part of one to rounding, about
  // half on average; small packets (a kTemporalDraw's 16 bytes) lose more.
  double packet_burst_cycles = 0;
  // Ideal bus cycles (bytes / ChipConfig::bus_bytes_per_cycle(): no bursts,
  // no transaction overhead) of everything but indices, and of the indices
  // (bus.index_bytes: index packets cross the bus in items of their own).
  double bus_cycles = 0;
  double index_bus_cycles = 0;
  // Ideal unpack cycles: driver.coordinate_bits_sent / unpack_bits_per_cycle.
  double fetch_cycles = 0;
  // Transform SIMD issues, lane-packed: sum over n of
  // driver.vertices_at_n_bits * 12 MACs / (simd_width / LaneWidthFor(n)),
  // divided by simd_mac_issues_per_cycle (float32 vertices are counted at 32).
  double transform_issues = 0;
  // Divide and output: driver.vertices_sent * the larger of the divide unit's
  // issues per vertex (one reciprocal and three MACs on 32-bit lanes) and
  // 1 / output_vertices_per_cycle.
  double vertex_issues = 0;
  // Lighting (§6): the eye-space position and normal of each lit vertex
  // (18 MACs at the wide width, lighting.lit_vertices), and the light
  // evaluations (lighting.light_evaluations) once at the wide and once at
  // the narrow width (lighting.wide_bits_max / narrow_bits_max fraction bits
  // + sign and integer bit; 32 for float32), each as lane-packed issues
  // divided by lighting_issues_per_cycle.
  double lit_vertex_issues = 0;
  double wide_light_issues = 0;
  double narrow_light_issues = 0;
};

// The statistics FeaturesFrom* read ("group.name"), besides
// driver.vertices_at_N_bits for N in 2..32.
const std::vector<std::string>& FeatureStatistics();

// A statistic by "group.name"; false when there is none.
using StatLookup = std::function<bool(const std::string& name, double* value)>;

// From any source of statistics; a missing one is an error naming it and
// `where` ("results.csv:12", "frame statistics").
Status FeaturesFromStats(const StatLookup& stat, const ChipConfig& config,
                         const std::string& where, FrameFeatures* features);
// From a row of a results table; errors name the file, line and column.
Status FeaturesFromRow(const ResultsTable& table, size_t row,
                       const ChipConfig& config, FrameFeatures* features);
// From a frame's statistics as the driver returns them.
Status FeaturesFromStatValues(const std::vector<StatValue>& stats,
                              const ChipConfig& config,
                              FrameFeatures* features);

}  // namespace vpsim::fit

#endif  // VPSIM_FIT_FRAME_FEATURES_H_
