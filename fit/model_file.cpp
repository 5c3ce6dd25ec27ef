#include "fit/model_file.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace vpsim::fit {
namespace {

constexpr const char* kFormat = "vpsim-fit";
// 2: cycles_per_packet (per bus.packets) became packet_overhead_per_nominal
// (per packet_overhead_cycles, the chip's overhead per packet), and the bus
// term meets the compute terms' maximum in a smooth maximum of its own
// (bus_sharpness).
constexpr int kVersion = 2;

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + '"';
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

std::string List(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i)
    out += (i ? ", " : "") + Quoted(items[i]);
  return out + "]";
}

const char* kModelFormula =
    "cycles = (bus^q + compute^q)^(1/q) + index_cycles_per_ideal_cycle * "
    "index_bus_cycles + cycles_per_draw * draws; bus = "
    "bus_cycles_per_ideal_cycle * bus_cycles + bursts_per_packet * "
    "packet_burst_cycles + packet_overhead_per_nominal * "
    "packet_overhead_cycles; compute = (sum_k t_k^p)^(1/p), t = "
    "{fetch_cycles_per_ideal_cycle * fetch_cycles, cycles_per_transform_issue "
    "* transform_issues, cycles_per_vertex_issue * vertex_issues, "
    "cycles_per_lit_vertex_issue * lit_vertex_issues + "
    "cycles_per_wide_light_issue * wide_light_issues + "
    "cycles_per_narrow_light_issue * narrow_light_issues}; p = sharpness, q "
    "= bus_sharpness";

const char* kFeatures[][2] = {
    {"draws", "driver.draws"},
    {"packet_overhead_cycles",
     "bus.packets * (bus_transaction_overhead_cycles + 0.5)"},
    {"packet_burst_cycles",
     "bus.packets * bus_burst_bytes / bus_bytes_per_cycle"},
    {"bus_cycles", "(bus.total_bytes - bus.index_bytes) / bus_bytes_per_cycle"},
    {"index_bus_cycles", "bus.index_bytes / bus_bytes_per_cycle"},
    {"fetch_cycles", "driver.coordinate_bits_sent / unpack_bits_per_cycle"},
    {"transform_issues",
     "sum_n driver.vertices_at_n_bits * 12 / (simd_width_bits / "
     "LaneWidthFor(n)) / "
     "simd_mac_issues_per_cycle"},
    {"vertex_issues",
     "driver.vertices_sent * max((1/reciprocal_issues_per_cycle + "
     "3/simd_mac_issues_per_cycle) "
     "/ (simd_width_bits / 32), 1/output_vertices_per_cycle)"},
    {"lit_vertex_issues",
     "lighting.lit_vertices * 18 / (simd_width_bits / LaneWidthFor(wide)) / "
     "lighting_issues_per_cycle; wide = lighting.wide_bits_max + 2 (32 for "
     "float32)"},
    {"wide_light_issues",
     "lighting.light_evaluations / (simd_width_bits / LaneWidthFor(wide)) / "
     "lighting_issues_per_cycle"},
    {"narrow_light_issues",
     "lighting.light_evaluations / (simd_width_bits / LaneWidthFor(narrow)) / "
     "lighting_issues_per_cycle; narrow = lighting.narrow_bits_max + 2"},
};

}  // namespace

std::string FitJsonText(const FitResult& result,
                        const FitProvenance& provenance) {
  std::ostringstream o;
  o << "{\n  \"format\": " << Quoted(kFormat)
    << ",\n  \"version\": " << kVersion
    << ",\n  \"model\": " << Quoted(kModelFormula)
    << ",\n  \"target\": " << Quoted(provenance.target)
    << ",\n  \"parameters\": [\n";
  for (int k = 0; k < kParameterCount; ++k) {
    const ParameterInfo& p = DescribeParameter(k);
    o << "    {\"name\": " << Quoted(p.name)
      << ", \"value\": " << Number(result.model.values[size_t(k)])
      << ", \"standard_error\": "
      << Number(result.model.standard_errors[size_t(k)])
      << ", \"unit\": " << Quoted(p.unit)
      << ", \"description\": " << Quoted(p.description) << "}"
      << (k + 1 < kParameterCount ? "," : "") << "\n";
  }
  o << "  ],\n  \"fit\": {\"rows\": " << result.rows
    << ", \"mape_percent\": " << Number(result.mape_percent)
    << ", \"max_ape_percent\": " << Number(result.max_ape_percent)
    << ", \"residual_sigma\": " << Number(result.residual_sigma)
    << ", \"prior_weight\": " << Number(result.prior_weight)
    << ", \"covariance_ok\": " << (result.covariance_ok ? "true" : "false")
    << ", \"covariance_note\": " << Quoted(result.covariance_note)
    << ", \"jacobian\": "
    << Quoted(
           "ceres::Covariance (DENSE_SVD) of the relative residuals (pred - y) "
           "/ y at the "
           "optimum, with the prior's residuals (weight prior_weight, the "
           "costs the chip's configuration gives) beside them, parameters "
           "held fixed excluded, scaled by residual_sigma^2; assumes "
           "the model is right and the residuals independent with one variance")
    << ", \"solver\": " << Quoted(result.solver_report)
    << "},\n  \"splits\": [\n";
  for (size_t i = 0; i < result.splits.size(); ++i) {
    const SplitResult& s = result.splits[i];
    o << "    {\"name\": " << Quoted(s.name)
      << ", \"column\": " << Quoted(s.column)
      << ", \"mape_percent\": " << Number(s.mape_percent)
      << ", \"max_ape_percent\": " << Number(s.max_ape_percent)
      << ", \"not_run\": " << Quoted(s.not_run) << ", \"folds\": [\n";
    for (size_t f = 0; f < s.folds.size(); ++f) {
      const FoldResult& fold = s.folds[f];
      o << "      {\"held_out\": " << Quoted(fold.held_out)
        << ", \"train_rows\": " << fold.train_rows
        << ", \"test_rows\": " << fold.test_rows
        << ", \"mape_percent\": " << Number(fold.mape_percent)
        << ", \"max_ape_percent\": " << Number(fold.max_ape_percent) << "}"
        << (f + 1 < s.folds.size() ? "," : "") << "\n";
    }
    o << "    ]}" << (i + 1 < result.splits.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"features\": [\n";
  const size_t n = sizeof kFeatures / sizeof kFeatures[0];
  for (size_t i = 0; i < n; ++i) {
    o << "    {\"name\": " << Quoted(kFeatures[i][0])
      << ", \"definition\": " << Quoted(kFeatures[i][1]) << "}"
      << (i + 1 < n ? "," : "") << "\n";
  }
  o << "  ],\n  \"data\": {\"source\": " << Quoted(provenance.source)
    << ", \"rows\": " << result.rows
    << ", \"workloads\": " << List(provenance.workloads)
    << ", \"chips\": " << List(provenance.chips)
    << ", \"command\": " << Quoted(provenance.command) << "}\n}\n";
  return o.str();
}

Status WriteFitJson(const FitResult& result, const FitProvenance& provenance,
                    const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return Status::Error(path + ": cannot write");
  out << FitJsonText(result, provenance);
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Status ReadModelFile(const std::string& path, ThroughputModel* model) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return Status::Error(path + ": cannot open");
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ":" + std::to_string(e.mark.line + 1) +
                         ": not JSON: " + e.msg);
  }
  try {
    if (!root.IsMap()) return Status::Error(path + ": expected a JSON object");
    if (!root["format"] || root["format"].as<std::string>() != kFormat) {
      return Status::Error(path + ": key format: expected \"" +
                           std::string(kFormat) + "\"");
    }
    if (!root["version"] || root["version"].as<int>() != kVersion) {
      return Status::Error(
          path + ": key version: expected " + std::to_string(kVersion) +
          (root["version"] && root["version"].as<int>() == 1
               ? " (version 1 is the model before bus_sharpness and "
                 "packet_overhead_per_nominal; fit again with vpsim fit)"
               : ""));
    }
    const YAML::Node params = root["parameters"];
    if (!params || !params.IsSequence()) {
      return Status::Error(path + ": key parameters: expected an array");
    }
    ThroughputModel m;
    std::set<int> seen;
    for (size_t i = 0; i < params.size(); ++i) {
      const std::string where =
          path + ": parameters[" + std::to_string(i) + "]";
      const YAML::Node p = params[i];
      if (!p.IsMap() || !p["name"] || !p["value"]) {
        return Status::Error(where +
                             ": expected {\"name\": ..., \"value\": ...}");
      }
      const std::string name = p["name"].as<std::string>();
      int k = 0;
      while (k < kParameterCount && name != DescribeParameter(k).name) ++k;
      if (k == kParameterCount)
        return Status::Error(where + ": unknown parameter " + name);
      if (!seen.insert(k).second)
        return Status::Error(where + ": duplicate parameter " + name);
      double value = 0;
      if (!YAML::convert<double>::decode(p["value"], value) ||
          !std::isfinite(value)) {
        return Status::Error(where + ": key value of " + name +
                             ": not a finite number");
      }
      if (value < DescribeParameter(k).lower) {
        return Status::Error(where + ": " + name + " = " + Number(value) +
                             ": below " + Number(DescribeParameter(k).lower));
      }
      m.values[size_t(k)] = value;
      double se = 0;
      if (p["standard_error"] && !p["standard_error"].IsNull() &&
          YAML::convert<double>::decode(p["standard_error"], se)) {
        m.standard_errors[size_t(k)] = se;
      } else {
        m.standard_errors[size_t(k)] = std::nan("");
      }
    }
    for (int k = 0; k < kParameterCount; ++k) {
      if (!seen.count(k)) {
        return Status::Error(path + ": key parameters: no " +
                             std::string(DescribeParameter(k).name));
      }
    }
    *model = m;
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ":" + std::to_string(e.mark.line + 1) + ": " +
                         e.msg);
  }
  return Status::Ok();
}

}  // namespace vpsim::fit
