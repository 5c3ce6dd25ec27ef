#include "fit/frame_features.h"

#include <algorithm>
#include <unordered_map>

#include "chip_model/timing_model.h"

namespace vpsim::fit {
namespace {

// Multiply-adds per lit vertex for its eye-space position and normal
// (chip.cpp).
constexpr int kLightingMacsPerVertex = 18;

std::string VertexHistogramName(int bits) {
  return "driver.vertices_at_" + std::to_string(bits) + "_bits";
}

double LanesPerIssue(const ChipConfig& config, int operand_bits) {
  return double(config.simd_width_bits / config.LaneWidthFor(operand_bits));
}

}  // namespace

const std::vector<std::string>& FeatureStatistics() {
  static const std::vector<std::string> names = {"driver.draws",
                                                 "driver.vertices_sent",
                                                 "driver.coordinate_bits_sent",
                                                 "bus.packets",
                                                 "bus.total_bytes",
                                                 "bus.index_bytes",
                                                 "lighting.lit_vertices",
                                                 "lighting.light_evaluations",
                                                 "lighting.wide_bits_max",
                                                 "lighting.narrow_bits_max"};
  return names;
}

Status FeaturesFromStats(const StatLookup& stat, const ChipConfig& config,
                         const std::string& where, FrameFeatures* features) {
  const std::vector<std::string>& names = FeatureStatistics();
  double v[10];
  for (size_t i = 0; i < names.size(); ++i) {
    if (!stat(names[i], &v[i]))
      return Status::Error(where + ": no statistic " + names[i]);
  }
  const double draws = v[0], vertices = v[1], coordinate_bits = v[2],
               packets = v[3], bytes = v[4], index_bytes = v[5], lit = v[6],
               evaluations = v[7], wide_bits = v[8], narrow_bits = v[9];
  FrameFeatures f;
  f.draws = draws;
  f.packets = packets;
  f.packet_overhead_cycles =
      packets * (config.bus_transaction_overhead_cycles + 0.5);
  f.packet_burst_cycles =
      packets * config.bus_burst_bytes / config.bus_bytes_per_cycle();
  f.bus_cycles =
      std::max(0.0, bytes - index_bytes) / config.bus_bytes_per_cycle();
  f.index_bus_cycles = index_bytes / config.bus_bytes_per_cycle();
  f.fetch_cycles = coordinate_bits / config.unpack_bits_per_cycle;
  for (int n = 2; n <= 32; ++n) {
    double count = 0;
    const std::string name = VertexHistogramName(n);
    if (!stat(name, &count))
      return Status::Error(where + ": no statistic " + name);
    f.transform_issues +=
        count * kTransformMacsPerVertex / LanesPerIssue(config, n);
  }
  f.transform_issues /= config.simd_mac_issues_per_cycle;
  const double divide_lanes = LanesPerIssue(config, kDivideOperandBits);
  const double divide_per_vertex =
      (1.0 / config.reciprocal_issues_per_cycle +
       double(kDivideMacsPerVertex) / config.simd_mac_issues_per_cycle) /
      divide_lanes;
  f.vertex_issues = vertices * std::max(divide_per_vertex,
                                        1.0 / config.output_vertices_per_cycle);
  if (lit > 0) {
    // Fraction bits + sign + integer bit (LightingPrecision); 0: float32.
    auto operand = [](double fraction_bits) {
      return fraction_bits <= 0 ? 32 : std::min(32, int(fraction_bits) + 2);
    };
    const double rate = config.lighting_issues_per_cycle;
    const double wide_lanes = LanesPerIssue(config, operand(wide_bits));
    const double narrow_lanes = LanesPerIssue(config, operand(narrow_bits));
    f.lit_vertex_issues = lit * kLightingMacsPerVertex / wide_lanes / rate;
    f.wide_light_issues = evaluations / wide_lanes / rate;
    f.narrow_light_issues = evaluations / narrow_lanes / rate;
  }
  *features = f;
  return Status::Ok();
}

Status FeaturesFromRow(const ResultsTable& table, size_t row,
                       const ChipConfig& config, FrameFeatures* features) {
  Status bad;
  auto stat = [&](const std::string& name, double* value) {
    if (!table.HasColumn(name)) return false;
    if (Status s = table.Number(row, name, value); !s.ok()) {
      if (bad.ok()) bad = s;
      *value = 0;
    }
    return true;
  };
  const std::string where =
      table.source() + ":" + std::to_string(table.Line(row));
  Status s = FeaturesFromStats(stat, config, where, features);
  if (!bad.ok()) return bad;
  // A missing statistic is a missing column of the table.
  const std::string missing = where + ": no statistic ";
  if (!s.ok() && s.message().starts_with(missing)) {
    return Status::Error(table.source() + ": no column " +
                         s.message().substr(missing.size()));
  }
  return s;
}

Status FeaturesFromStatValues(const std::vector<StatValue>& stats,
                              const ChipConfig& config,
                              FrameFeatures* features) {
  std::unordered_map<std::string, double> by_name;
  for (const StatValue& v : stats) by_name[v.group + "." + v.name] = v.value;
  auto stat = [&](const std::string& name, double* value) {
    auto it = by_name.find(name);
    if (it == by_name.end()) return false;
    *value = it->second;
    return true;
  };
  return FeaturesFromStats(stat, config, "frame statistics", features);
}

}  // namespace vpsim::fit
