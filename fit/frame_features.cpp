#include "fit/frame_features.h"

#include <algorithm>
#include <unordered_map>

#include "chip_model/timing_model.h"

namespace vpsim::fit {
namespace {

// §6: the lighting unit's wide path (specular and spot powers) needs about
// n + 8..12 bits for n colour bits (lighting_unit.h's PlanLightingPrecision:
// n + 9 for 8 bits and one light, n + 10 for four); the estimate takes n + 10.
constexpr int kLightingGuardBits = 10;

std::string VertexHistogramName(int bits) {
  return "driver.vertices_at_" + std::to_string(bits) + "_bits";
}

double LanesPerIssue(const ChipConfig& config, int operand_bits) {
  return double(config.simd_width_bits / config.LaneWidthFor(operand_bits));
}

}  // namespace

const std::vector<std::string>& FeatureStatistics() {
  static const std::vector<std::string> names = {
      "driver.draws",         "driver.vertices_sent", "driver.coordinate_bits_sent",
      "bus.packets",          "bus.total_bytes",      "bus.index_bytes"};
  return names;
}

Status FeaturesFromStats(const StatLookup& stat, const ChipConfig& config, double lights,
                         double colour_bits, const std::string& where,
                         FrameFeatures* features) {
  auto get = [&](const std::string& name, double* value) {
    return stat(name, value) ? Status::Ok()
                             : Status::Error(where + ": no statistic " + name);
  };
  double draws, vertices, coordinate_bits, packets, bytes, index_bytes;
  for (auto [name, value] : {std::pair{"driver.draws", &draws},
                             {"driver.vertices_sent", &vertices},
                             {"driver.coordinate_bits_sent", &coordinate_bits},
                             {"bus.packets", &packets},
                             {"bus.total_bytes", &bytes},
                             {"bus.index_bytes", &index_bytes}}) {
    if (Status s = get(name, value); !s.ok()) return s;
  }
  if (lights < 0 || lights > 8) {
    return Status::Error(where + ": lights " + std::to_string(lights) + ": expected 0..8");
  }
  if (colour_bits < 1 || colour_bits > 16) {
    return Status::Error(where + ": colour_bits " + std::to_string(colour_bits) +
                         ": expected 1..16");
  }
  FrameFeatures f;
  f.draws = draws;
  f.packets = packets;
  f.bus_cycles = std::max(0.0, bytes - index_bytes) / config.bus_bytes_per_cycle();
  f.index_bus_cycles = index_bytes / config.bus_bytes_per_cycle();
  f.fetch_cycles = coordinate_bits / config.unpack_bits_per_cycle;
  for (int n = 2; n <= 32; ++n) {
    double count = 0;
    if (Status s = get(VertexHistogramName(n), &count); !s.ok()) return s;
    f.transform_issues += count * kTransformMacsPerVertex / LanesPerIssue(config, n);
  }
  f.transform_issues /= config.simd_mac_issues_per_cycle;
  const double divide_lanes = LanesPerIssue(config, kDivideOperandBits);
  const double divide_per_vertex =
      (1.0 / config.reciprocal_issues_per_cycle +
       double(kDivideMacsPerVertex) / config.simd_mac_issues_per_cycle) /
      divide_lanes;
  f.vertex_issues =
      vertices * std::max(divide_per_vertex, 1.0 / config.output_vertices_per_cycle);
  if (lights > 0) {
    const int wide = std::min(32, int(colour_bits) + kLightingGuardBits);
    const double per_issue = LanesPerIssue(config, wide) * config.lighting_issues_per_cycle;
    f.lit_vertex_issues = vertices / per_issue;
    f.light_issues = lights * vertices / per_issue;
  }
  *features = f;
  return Status::Ok();
}

Status FeaturesFromRow(const ResultsTable& table, size_t row, const ChipConfig& config,
                       FrameFeatures* features) {
  double lights = 0, colour_bits = 0;
  if (Status s = table.Number(row, kLightsColumn, &lights); !s.ok()) return s;
  if (Status s = table.Number(row, kColourBitsColumn, &colour_bits); !s.ok()) return s;
  Status bad;
  auto stat = [&](const std::string& name, double* value) {
    if (!table.HasColumn(name)) return false;
    if (Status s = table.Number(row, name, value); !s.ok()) {
      if (bad.ok()) bad = s;
      *value = 0;
    }
    return true;
  };
  const std::string where = table.source() + ":" + std::to_string(table.Line(row));
  Status s = FeaturesFromStats(stat, config, lights, colour_bits, where, features);
  if (!bad.ok()) return bad;
  // A missing statistic is a missing column of the table.
  const std::string missing = where + ": no statistic ";
  if (!s.ok() && s.message().starts_with(missing)) {
    return Status::Error(table.source() + ": no column " +
                         s.message().substr(missing.size()));
  }
  return s;
}

Status FeaturesFromStatValues(const std::vector<StatValue>& stats, const ChipConfig& config,
                              int lights, int colour_bits, FrameFeatures* features) {
  std::unordered_map<std::string, double> by_name;
  for (const StatValue& v : stats) by_name[v.group + "." + v.name] = v.value;
  auto stat = [&](const std::string& name, double* value) {
    auto it = by_name.find(name);
    if (it == by_name.end()) return false;
    *value = it->second;
    return true;
  };
  return FeaturesFromStats(stat, config, lights, colour_bits, "frame statistics", features);
}

}  // namespace vpsim::fit
