#include "chip_model/chip_stats.h"

#include <string>

#include "core/check.h"

namespace vpsim {

BusStats::BusStats() {
  group.AddFormula("total_bytes", Unit::kBytes, "all bytes over the bus",
                   [this] { return double(total_bytes()); });
}

uint64_t BusStats::total_bytes() const {
  return header_bytes.value() + command_bytes.value() + position_bytes.value() +
         index_bytes.value() + padding_bytes.value() + precision_header_bytes.value() +
         normal_bytes.value() + colour_bytes.value() + light_state_bytes.value();
}

namespace {

// Table 3: an operation on `bits`-bit operands in eighths of a 32-bit one.
uint64_t Eighths(int bits) {
  if (bits <= 4) return 1;
  if (bits <= 8) return 2;
  if (bits <= 16) return 4;
  return 8 * uint64_t((bits + 31) / 32);
}

}  // namespace

OperationStats::OperationStats() {
  group.AddFormula("table2_multiply_bits", Unit::kBits,
                   "average bits operated on per multiply (Table 2, Mult)",
                   [this] { return Ratio(double(multiply_bits.value()),
                                         double(multiplies.value())); });
  group.AddFormula("table2_add_bits", Unit::kBits,
                   "average bits operated on per add (Table 2, Add)",
                   [this] { return Ratio(double(add_bits.value()), double(adds.value())); });
  group.AddFormula("table3_multiplies_per_coordinate", Unit::kCount,
                   "equivalent 32-bit multiplies per coordinate (Table 3, Mult)",
                   [this] { return Ratio(double(multiply_eighths.value()) / 8.0,
                                         double(coordinates.value())); });
  group.AddFormula("table3_adds_per_coordinate", Unit::kCount,
                   "equivalent 32-bit adds per coordinate (Table 3, Add)",
                   [this] { return Ratio(double(add_eighths.value()) / 8.0,
                                         double(coordinates.value())); });
}

void OperationStats::AddMultiplies(uint64_t count, int bits) {
  multiplies += count;
  multiply_bits += count * uint64_t(bits);
  multiply_eighths += count * Eighths(bits);
}

void OperationStats::AddAdds(uint64_t count, int bits) {
  adds += count;
  add_bits += count * uint64_t(bits);
  add_eighths += count * Eighths(bits);
}

CoherenceStats::CoherenceStats() {
  group.AddFormula("average_delta_bits", Unit::kBits,
                   "delta width per coordinate over the spatial vertices",
                   [this] { return Ratio(double(delta_coordinate_bits.value()),
                                         3.0 * double(spatial_vertices.value())); });
  group.AddFormula(
      "average_matrix_delta_bits", Unit::kBits,
      "width of dM's entries per coordinate over the temporally drawn vertices",
      [this] {
        return Ratio(double(matrix_delta_coordinate_bits.value()),
                     3.0 * double(temporal_vertices.value()));
      });
}

SimdStats::SimdStats(const char* name)
    : group(name),
      operations(group.AddCounter("operations", Unit::kCount,
                                  "lane operations (multiply-adds, reciprocals)")),
      issues(group.AddCounter("issues", Unit::kCount, "SIMD datapath issues")),
      active_lanes(group.AddCounter("active_lanes", Unit::kCount,
                                    "lanes that carried an operation")),
      issued_lanes(group.AddCounter("issued_lanes", Unit::kCount,
                                    "lanes issued, active or idle")),
      operand_bits(group.AddCounter("operand_bits", Unit::kBits,
                                    "operand bits the operations needed")),
      issued_bits(group.AddCounter("issued_bits", Unit::kBits,
                                   "datapath bits issued")),
      lane_bits(group.AddCounter("lane_bits", Unit::kBits,
                                 "lane bits the operations occupied")) {
  group.AddFormula("lane_occupancy", Unit::kRatio,
                   "active lanes / lanes issued",
                   [this] { return Ratio(double(active_lanes.value()),
                                         double(issued_lanes.value())); });
  group.AddFormula("bit_utilisation", Unit::kRatio,
                   "operand bits needed / datapath bits issued",
                   [this] { return Ratio(double(operand_bits.value()),
                                         double(issued_bits.value())); });
}

void SimdStats::Add(const SimdPacking& p) {
  operations += p.active_lanes;
  issues += p.issues;
  active_lanes += p.active_lanes;
  issued_lanes += p.issued_lanes;
  operand_bits += p.operand_bits;
  issued_bits += p.issued_bits;
  lane_bits += p.lane_bits;
}

void SimdStats::Remove(const SimdPacking& p) {
  auto take = [](Counter& c, uint64_t n) {
    VPSIM_CHECK_MSG(c.value() >= n, "SimdStats::Remove of more than was added");
    c.Set(c.value() - n);
  };
  take(operations, p.active_lanes);
  take(issues, p.issues);
  take(active_lanes, p.active_lanes);
  take(issued_lanes, p.issued_lanes);
  take(operand_bits, p.operand_bits);
  take(issued_bits, p.issued_bits);
  take(lane_bits, p.lane_bits);
}

VertexCacheStats::VertexCacheStats() {
  group.AddFormula("hit_rate", Unit::kRatio, "hits / (hits + misses)", [this] {
    return Ratio(double(hits.value()), double(hits.value() + misses.value()));
  });
}

TransformStats::TransformStats() : SimdStats("transform") {
  // Table 2: average bits per vertex coordinate operated upon.
  group.AddFormula("bits_per_coordinate", Unit::kBits,
                   "average operand width per transformed coordinate (Table 2)",
                   [this] { return Ratio(double(coordinate_bits.value()),
                                         3.0 * double(vertices.value())); });
  // Table 3: one 32-bit operation = two 16-bit = four 8-bit = eight 4-bit,
  // counted by the lane each operation occupies.
  group.AddFormula("equivalent_32bit_ops_per_coordinate", Unit::kCount,
                   "lane bits / 32 per transformed coordinate (Table 3)",
                   [this] { return Ratio(double(lane_bits.value()) / 32.0,
                                         3.0 * double(vertices.value())); });
}

LightingStats::LightingStats() : SimdStats("lighting") {
  group.AddFormula("issue_speedup", Unit::kRatio,
                   "float32 lighting issues / lighting issues, fallbacks' included "
                   "(Figure 8's lighting unit)",
                   [this] { return Ratio(double(float32_issues.value()),
                                         double(issues.value() + fallback_issues.value())); });
}

TimingStats::TimingStats() {
  for (int s = 0; s < kStageCount; ++s) {
    const std::string stage = ToString(static_cast<Stage>(s));
    stage_cycles[s] = &group.AddCounter(stage + "_cycles", Unit::kCycles,
                                        "busy cycles of the " + stage + " stage");
    bottleneck_batches[s] = &group.AddCounter(
        stage + "_bound_batches", Unit::kCount,
        "batches whose slowest stage was " + stage);
  }
}

ChipStats::ChipStats() {
  derived.AddFormula("bus_bytes_ratio", Unit::kRatio,
                     "bus bytes / float32 baseline bus bytes", [this] {
                       return Ratio(double(bus.total_bytes()),
                                    double(baseline.bus_bytes.value()));
                     });
  derived.AddFormula("speedup", Unit::kRatio,
                     "float32 baseline frame cycles / frame cycles", [this] {
                       return Ratio(double(baseline.frame_cycles.value()),
                                    double(timing.frame_cycles.value()));
                     });
}

void ChipStats::Reset() {
  bus.group.Reset();
  transform.group.Reset();
  divide.group.Reset();
  clip.group.Reset();
  timing.group.Reset();
  baseline.group.Reset();
  vertex_cache.group.Reset();
  operations.group.Reset();
  coherence.group.Reset();
  // resident_index_bytes is a level, not a per-frame count: it stays.
  const uint64_t resident = local_memory.resident_index_bytes.value();
  const uint64_t temporal = local_memory.temporal_bytes.value();
  local_memory.group.Reset();
  local_memory.resident_index_bytes.Set(resident);
  local_memory.temporal_bytes.Set(temporal);
  lighting.group.Reset();
}

std::vector<StatValue> ChipStats::Snapshot() const {
  std::vector<StatValue> rows;
  bus.group.AppendTo(&rows);
  transform.group.AppendTo(&rows);
  divide.group.AppendTo(&rows);
  clip.group.AppendTo(&rows);
  timing.group.AppendTo(&rows);
  baseline.group.AppendTo(&rows);
  local_memory.group.AppendTo(&rows);
  vertex_cache.group.AppendTo(&rows);
  operations.group.AppendTo(&rows);
  coherence.group.AppendTo(&rows);
  lighting.group.AppendTo(&rows);
  derived.AppendTo(&rows);
  return rows;
}

}  // namespace vpsim
