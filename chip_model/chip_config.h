// Parameters of the simulated T&L chip, with units in the names and the
// built-in default: a 2000-era on-chip T&L part (GeForce2-class, DESIGN.md).
//
// Where the model stops being accurate: these are the knobs of a
// cycle-approximate throughput model (per-stage issue rates and latencies),
// not of any real chip's microarchitecture. Results compare float32 and
// variable precision on the same modelled chip; absolute cycles are
// indicative only.
#ifndef VPSIM_CHIP_MODEL_CHIP_CONFIG_H_
#define VPSIM_CHIP_MODEL_CHIP_CONFIG_H_

#include <string>
#include <vector>

#include "core/status.h"

namespace vpsim {

struct ChipConfig {
  std::string name = "geforce2";

  // Core.
  double core_clock_mhz = 200.0;

  // Host bus (AGP 4x: 1066 MB/s, about 5.33 bytes per core cycle at 200 MHz).
  double bus_megabytes_per_second = 1066.0;  // 10^6 bytes per second
  int bus_burst_bytes = 32;         // transfers are whole bursts
  int bus_latency_cycles = 40;      // core cycles from request to first byte
  int bus_transaction_overhead_cycles = 2;  // per packet (arbitration, address)

  // SIMD datapath.
  int simd_width_bits = 128;
  std::vector<int> lane_widths_bits = {4, 8, 16, 32};  // ascending
  // Bit-sliced lanes of any width 1..32: an n-bit operand takes n bits.
  bool any_lane_width = false;
  int simd_mac_issues_per_cycle = 1;   // multiply-accumulate issues
  int simd_add_issues_per_cycle = 1;
  int multiply_latency_cycles = 3;
  int add_latency_cycles = 1;
  int table_lookup_latency_cycles = 2;
  int reciprocal_latency_cycles = 6;
  int reciprocal_issues_per_cycle = 1;  // SIMD issues of the divide unit

  // Vertex fetch / unpack and output.
  int unpack_bits_per_cycle = 128;     // stream bits the unpacker consumes
  int output_vertices_per_cycle = 1;   // to triangle setup
  int command_cycles_per_packet = 1;   // command processor decode
  int batch_vertices = 256;            // §7.1: batches of a few hundred
  int vertex_cache_entries = 16;       // post-transform FIFO (issue 5)
  int fifo_depth_vertices = 32;        // between stages (issue 5)

  // Derived.
  double bus_bytes_per_cycle() const {
    return bus_megabytes_per_second / core_clock_mhz;
  }
  // Smallest lane that holds an n-bit operand (n itself when any_lane_width).
  int LaneWidthFor(int operand_bits) const;

  // The user's fault if false: *error names the key and the reason.
  bool Validate(std::string* error) const;
};

// key = value lines, '#' comments; every key is a ChipConfig member name.
// Unknown keys, wrong types, duplicates and impossible values are errors that
// name the source, line and key. Keys not given keep the default.
Status ParseChipConfig(const std::string& text, const std::string& source_name,
                       ChipConfig* config);
Status LoadChipConfig(const std::string& path, ChipConfig* config);
// The text ParseChipConfig reads back to the same config.
std::string ChipConfigToText(const ChipConfig& config);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CHIP_CONFIG_H_
