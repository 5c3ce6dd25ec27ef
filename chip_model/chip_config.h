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

  // Lighting unit (§6), between transform and clip/divide. Its work per
  // batch comes as SIMD issues already packed by operand width
  // (BatchWork::lighting_issues).
  int lighting_issues_per_cycle = 1;
  // From a vertex's first lighting issue to its colour: normalisation
  // (table reciprocal square root, §6), the dot products and the specular
  // power table, in a pipelined unit.
  int lighting_latency_cycles = 16;
  // A vertex x light the lighting unit evaluates on its double-precision
  // fallback path (lighting_unit.h: a half vector shorter than 1/2): the
  // exact light vector, the half vector and N.H on a scalar double unit,
  // about 16 double operations of 2 issues each on 32-bit lanes. Charged
  // as this many lighting-stage issues per fallback, in both timing models.
  int lighting_fallback_issues = 32;

  // Vertex fetch / unpack and output.
  int unpack_bits_per_cycle = 128;     // stream bits the unpacker consumes
  int output_vertices_per_cycle = 1;   // to triangle setup
  int command_cycles_per_packet = 1;   // command processor decode
  int batch_vertices = 256;            // §7.1: batches of a few hundred
  int vertex_cache_entries = 16;       // post-transform FIFO (issue 5)
  // "stream": every vertex a draw sends is transformed (and lit) once, in
  // stream order. "indexed": for indexed draws the fetch walks the indices
  // through the post-transform cache of vertex_cache_entries; a miss
  // transforms and lights the vertex again, a hit skips both (the output is
  // the same; only how often the work is charged differs).
  std::string vertex_fetch = "stream";
  int fifo_depth_vertices = 32;        // between stages (issue 5)

  // Derived.
  bool indexed_fetch() const { return vertex_fetch == "indexed"; }
  double bus_bytes_per_cycle() const {
    return bus_megabytes_per_second / core_clock_mhz;
  }
  // Smallest lane that holds an n-bit operand (n itself when any_lane_width).
  // operand_bits must be in 1..32; a valid config always has a 32-bit lane, so
  // a failed lookup is a bug (CHECK), not the user's fault.
  int LaneWidthFor(int operand_bits) const;

  // The user's fault if false: *error (may be null) names the key, its value
  // and the reason, e.g. "simd_width_bits = 100: must be a multiple of every
  // lane width (lane 8 does not divide it)". Ranges are in the key table
  // (ChipConfigKeys); beyond them: doubles positive and finite,
  // bus_burst_bytes a power of two, lane_widths_bits strictly ascending in
  // 1..32 ending at 32, simd_width_bits a multiple of every lane width.
  bool Validate(std::string* error) const;

  bool operator==(const ChipConfig&) const = default;
};

// One configuration key: the member of the same name. The parser, the writer
// and the documentation all read this one table.
struct ChipConfigKey {
  std::string section;      // group heading in ChipConfigToText
  std::string name;         // key in the file == ChipConfig member name
  std::string type;         // "string", "double", "int", "bool", "int list"
  std::string unit;         // "MHz", "cycles", ... or "-" when unitless
  std::string range;        // allowed values, e.g. "1..65536"
  std::string description;  // meaning, one sentence or two
};
// In file order (ChipConfigToText's order).
const std::vector<ChipConfigKey>& ChipConfigKeys();
// | key | type | unit | range | default | meaning |, values taken from `values`
// (the built-in defaults for the README).
std::string ChipConfigKeysMarkdown(const ChipConfig& values = ChipConfig());

// key = value lines, '#' comments; every key is a ChipConfig member name.
// Unknown keys, wrong types, duplicates and impossible values are errors that
// name the source, line and key. Keys not given keep their values in *config
// (the defaults, for a fresh ChipConfig). After the last line the result must
// Validate. On any error *config is left unchanged.
Status ParseChipConfig(const std::string& text, const std::string& source_name,
                       ChipConfig* config);
Status LoadChipConfig(const std::string& path, ChipConfig* config);
// The text ParseChipConfig reads back to the same config (for any config
// that validates): every key, in table order, each under a comment giving its
// meaning and unit; doubles in shortest round-trip form.
std::string ChipConfigToText(const ChipConfig& config);

// A bare name ("geforce2") loads configs_dir/NAME.cfg; anything containing a
// '/' or ending in ".cfg" is a path. Like LoadChipConfig, keys the file does
// not give keep their values in *config, so pass a default ChipConfig to get
// the shipped config exactly. An unknown name's error lists the shipped names.
Status ResolveChipConfig(const std::string& name_or_path,
                         const std::string& configs_dir, ChipConfig* config);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CHIP_CONFIG_H_
