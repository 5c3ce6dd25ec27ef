#include "tools/fit_command.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "fit/model_file.h"
#include "tools/run_command.h"

namespace vpsim {
namespace {

std::string Text(double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

std::string Stem(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* ext : {".xz", ".ply", ".obj", ".off", ".stl"}) {
    if (name.ends_with(ext)) name.resize(name.size() - std::strlen(ext));
  }
  return name;
}

std::vector<std::string> SplitList(const std::string& value) {
  std::vector<std::string> out;
  std::stringstream in(value);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

const char* const kAxisColumns[] = {
    "point",       "workload",       "chip",   "mode",      "tolerance_px",
    "colour_bits", "coherence",      "lights", "cull",      "fidelity",
    "frame",       "distance_scale", "bits",   "light_type"};

// Per frame: the axes, the measured target, the model's prediction fitted on
// every frame and each split's held-out prediction, with their percentage
// errors: which frames, chips and settings a fold misses.
Status WriteHeldOutCsv(const fit::ResultsTable& table,
                       const fit::FitOptions& options,
                       const fit::FitResult& result, const std::string& path) {
  std::vector<fit::FrameFeatures> features;
  std::vector<double> cycles;
  if (Status s = fit::TableFeatures(table, options, &features, &cycles);
      !s.ok())
    return s;
  std::vector<std::string> axes;
  for (const char* column : kAxisColumns) {
    if (table.HasColumn(column)) axes.push_back(column);
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) return Status::Error(path + ": cannot write");
  for (const std::string& a : axes) out << a << ",";
  out << options.target << ",fitted,fitted_ape_percent";
  for (const fit::SplitResult& split : result.splits) {
    if (split.not_run.empty())
      out << "," << split.name << "," << split.name << "_ape_percent";
  }
  out << "\n";
  auto ape = [](double predicted, double measured) {
    return Text(100.0 * std::fabs(predicted - measured) / measured);
  };
  for (size_t r = 0; r < table.row_count(); ++r) {
    for (const std::string& a : axes)
      out << table.Cell(r, table.ColumnIndex(a)) << ",";
    const double fitted = result.model.PredictCycles(features[r]);
    out << Text(cycles[r]) << "," << Text(fitted) << ","
        << ape(fitted, cycles[r]);
    for (const fit::SplitResult& split : result.splits) {
      if (!split.not_run.empty()) continue;
      out << "," << Text(split.predictions[r]) << ","
          << ape(split.predictions[r], cycles[r]);
    }
    out << "\n";
  }
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

}  // namespace

std::vector<FitSetting> DefaultFitSettings() {
  std::vector<FitSetting> s;
  s.push_back({});                      // uniform, 1 px
  s.push_back({.tolerance_px = 0.25});  // more bits
  s.push_back({.tolerance_px = 4.0});   // fewer bits
  s.push_back({.mode = "view-dependent"});
  s.push_back({.mode = "view-dependent", .distance_scale = 3.0});
  s.push_back({.mode = "view-dependent", .coherence = "spatial"});
  s.push_back({.mode = "view-dependent", .cull = "all"});
  s.push_back({.mode = "view-dependent", .coherence = "temporal"});
  s.push_back({.mode = "float32"});
  s.push_back({.lights = 1});
  s.push_back({.lights = 3});
  s.push_back({.lights = 2, .colour_bits = 5});
  return s;
}

std::vector<FitSetting> ReportFitSettings() {
  std::vector<FitSetting> s;
  s.push_back({});                      // uniform, 1 px: 15 bits
  s.push_back({.tolerance_px = 0.25});  // 17 bits: 32-bit lanes
  s.push_back({.bits = 6});             // 8-bit lanes
  s.push_back({.bits = 3});             // 4-bit lanes
  s.push_back({.mode = "view-dependent"});
  s.push_back({.mode = "view-dependent", .distance_scale = 3.0});
  s.push_back({.mode = "view-dependent", .coherence = "spatial"});
  s.push_back({.mode = "view-dependent", .coherence = "temporal"});
  s.push_back({.mode = "float32"});
  s.push_back({.lights = 1});
  s.push_back({.lights = 3});
  s.push_back({.lights = 2, .colour_bits = 5});
  s.push_back({.lights = 2, .colour_bits = 3});  // wide operands: 16 bits
  s.push_back({.mode = "view-dependent", .lights = 2});
  s.push_back({.mode = "float32", .lights = 1});
  return s;
}

std::string DescribeFitSetting(const FitSetting& setting) {
  std::string out = setting.mode;
  if (setting.mode != "float32") {
    out += setting.bits > 0 ? " " + std::to_string(setting.bits) + " bits"
                            : " " + Text(setting.tolerance_px) + " px";
  }
  if (setting.distance_scale != 1.0)
    out += ", far (distance x" + Text(setting.distance_scale) + ")";
  if (setting.coherence != "none") out += ", " + setting.coherence;
  if (setting.cull != "none") out += ", culled (" + setting.cull + ")";
  if (setting.lights > 0) {
    out +=
        ", " + std::to_string(setting.lights) + " " +
        (setting.light_type == "directional" ? "" : setting.light_type + " ") +
        (setting.lights == 1 ? "light" : "lights");
    if (setting.colour_bits != 8)
      out += " at " + std::to_string(setting.colour_bits) + " colour bits";
  }
  return out;
}

std::vector<std::string> SharedFitMeshes(const std::string& shared_dir) {
  const char* const names[] = {"stanford_bunny_bun_zipper.ply.xz",
                               "ajc_fandisk.obj.xz",
                               "odedstein_spot.obj.xz",
                               "stanford_dragon_vrip_res3.ply.xz",
                               "ajc_teapot.obj.xz",
                               "ajc_cow.obj.xz",
                               "ajc_rocker-arm.obj.xz",
                               "hoppe_mechpart.recon.obj.xz",
                               "dhfr_5dfr_blobby_surface.obj.xz"};
  std::vector<std::string> out;
  for (const char* name : names) {
    const std::string path = shared_dir + "/" + name;
    if (std::filesystem::exists(path)) out.push_back(path);
  }
  return out;
}

Status GenerateFitTable(const FitDataOptions& options,
                        fit::ResultsTable* table) {
  std::vector<std::string> meshes = options.meshes;
  if (meshes.empty())
    meshes.push_back(DataDir() +
                     "/meshes/stanford_bunny_bun_zipper_res3.ply.xz");
  std::vector<std::string> columns(std::begin(kAxisColumns),
                                   std::end(kAxisColumns));
  std::map<std::string, size_t> stat_column;
  struct Row {
    std::vector<std::string> axes;
    std::vector<std::pair<std::string, double>> stats;
  };
  std::vector<Row> rows;
  int point = 0;
  for (const std::string& mesh : meshes) {
    for (const std::string& chip : options.chips) {
      for (const FitSetting& setting : options.settings) {
        RunOptions run;
        run.mesh = mesh;
        run.chip = chip;
        run.frames = options.frames;
        run.fidelity = options.fidelity;
        run.mode = setting.mode;
        run.tolerance_px = setting.tolerance_px;
        run.lights = setting.lights;
        run.colour_bits = setting.colour_bits;
        run.spatial = setting.coherence == "spatial";
        run.temporal = setting.coherence == "temporal";
        run.cull = setting.cull;
        run.distance_scale = setting.distance_scale;
        run.bits = setting.bits;
        run.light_type = setting.light_type;
        run.out_dir = "";
        run.quiet = true;
        run.timing_only = true;  // statistics only: the same bit for bit
        RunResult result;
        if (Status s = Run(run, &result); !s.ok()) {
          return Status::Error("vpsim fit --generate: " + Stem(mesh) + " on " +
                               chip + ": " + s.message());
        }
        if (options.progress) {
          std::fprintf(
              stderr, "fit data: point %d: %s, %s, %s%s%s, %d lights\n", point,
              Stem(mesh).c_str(), chip.c_str(), setting.mode.c_str(),
              setting.coherence == "none" ? ""
                                          : (" " + setting.coherence).c_str(),
              setting.cull == "none" ? "" : " culled", setting.lights);
        }
        for (const FrameResult& frame : result.frames) {
          Row row;
          row.axes = {std::to_string(point),
                      Stem(mesh),
                      chip,
                      setting.mode,
                      Text(setting.tolerance_px),
                      std::to_string(setting.colour_bits),
                      setting.coherence,
                      std::to_string(setting.lights),
                      setting.cull,
                      options.fidelity,
                      std::to_string(frame.frame),
                      Text(setting.distance_scale),
                      std::to_string(setting.bits),
                      setting.light_type};
          row.stats = frame.all_stats;
          for (const auto& [name, value] : frame.all_stats) {
            if (stat_column.emplace(name, columns.size()).second)
              columns.push_back(name);
          }
          rows.push_back(std::move(row));
        }
        ++point;
      }
    }
  }
  fit::ResultsTable out(columns, "generated");
  for (const Row& row : rows) {
    std::vector<std::string> cells(columns.size());
    for (size_t i = 0; i < row.axes.size(); ++i) cells[i] = row.axes[i];
    for (const auto& [name, value] : row.stats)
      cells[stat_column[name]] = Text(value);
    out.AddRow(std::move(cells));
  }
  *table = std::move(out);
  return Status::Ok();
}

std::string FitUsage() {
  return R"(usage: vpsim fit [RESULTS.csv] [options]

Fits a throughput model of frame cycles to measured frames with Ceres
(fit/throughput_model.h): a smooth maximum (p-norm, p fitted) of the bus,
unpack, transform, divide/output and lighting terms plus index-packet and
per-draw terms, in workload features (vertices per width -> lane-packed
issues, bits sent, bus bytes, packets, draws, lights) and the chip's
parameters (loaded by the chip column's name from configs/). Prints the
parameters with standard errors (ceres::Covariance, scaled by the residual
variance: they assume the model is right) and the mean absolute percentage
error on held-out frames per split; writes fit.json into --out, which
`vpsim run --fidelity fitted --model FILE` reads.

RESULTS.csv is a sweep results table (vpsim sweep): one row per point x
frame, columns the statistics "group.name" (timing.frame_cycles,
bus.total_bytes, driver.vertices_at_N_bits, ...) and the axes (workload,
chip, lights, colour_bits, ...). Without it, --generate makes one.

options:
  --generate           measure the data in-process: vpsim run (timing only,
                       statistics unchanged) over meshes x chips x settings
                       (uniform at 1, 0.25, 4 px; view-dependent near, far,
                       spatial, culled, temporal; float32; 1, 3 lights and 2 at 5 colour bits),
                       and write it to OUT/results.csv
  --meshes A,B,...     meshes for --generate (default: the bundled bunny)
  --grid G             settings for --generate: default (above) or report
                       (the grid vpsim report fits on: uniform at 1 and
                       0.25 px and at 6 and 3 bits; view-dependent near, far,
                       spatial, temporal; float32; 1, 3 lights, 2 at 5 and at
                       3 colour bits, 2 view-dependent, 1 float32)
  --shared-meshes      --generate on the shared meshes in ../shared/data/meshes
                       (bunny, fandisk, spot, dragon, teapot, cow, rocker-arm,
                       mechpart, dhfr; those present)
  --chips A,B,...      chips for --generate (default geforce2,pci-bus-starved,
                       wide-simd,bit-sliced)
  --frames N           frames per run for --generate (default 6)
  --fidelity F         timing recorded by --generate: cycle (the default, the
                       reference) or approximate
  --target COLUMN      the figure fitted (default timing.frame_cycles)
  --split NAME         held-out split, repeatable (default both):
                       leave-one-mesh-out (column workload),
                       leave-one-chip-out (column chip), leave-one-out:COLUMN
  --robust             Huber loss (scale 5%) on the relative residuals
  --prior-weight W     weight of the prior holding the costs the chip's
                       configuration gives (bus, unpack, transform, divide,
                       index multipliers; half a burst and the transaction
                       overhead per packet) to their nominal values, where the
                       frames leave them undecided (default 0.05; 0: none)
  --out DIR            output folder (default vpsim-fit)
  --quiet              only errors
  --help               this text
)";
}

Status ParseFitOptions(int argc, const char* const* argv,
                       FitCommandOptions* options, bool* help) {
  FitCommandOptions o;
  *help = false;
  bool splits_given = false;
  for (int i = 0; i < argc; ++i)
    o.command_line += (i ? " " : "vpsim ") + std::string(argv[i]);
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return Status::Ok();
    }
    if (!flag.starts_with("-")) {
      if (!o.results.empty()) {
        return Status::Error("vpsim fit: a second results table " + flag +
                             " (one at a time)");
      }
      o.results = flag;
      continue;
    }
    if (flag == "--generate") {
      o.generate = true;
      continue;
    }
    if (flag == "--shared-meshes") {
      o.shared_meshes = true;
      continue;
    }
    if (flag == "--robust") {
      o.fit.robust_loss = true;
      continue;
    }
    if (flag == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (i + 1 >= argc)
      return Status::Error("vpsim fit: " + flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--meshes") {
      o.data.meshes = SplitList(value);
    } else if (flag == "--chips") {
      o.data.chips = SplitList(value);
      if (o.data.chips.empty())
        return Status::Error("vpsim fit: --chips: no chip named");
    } else if (flag == "--frames") {
      int n = 0;
      const auto r =
          std::from_chars(value.data(), value.data() + value.size(), n);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size() ||
          n < 1 || n > 10000) {
        return Status::Error("vpsim fit: --frames " + value +
                             ": expected 1..10000");
      }
      o.data.frames = n;
    } else if (flag == "--fidelity") {
      if (value != "cycle" && value != "approximate") {
        return Status::Error("vpsim fit: --fidelity " + value +
                             ": expected cycle or approximate");
      }
      o.data.fidelity = value;
    } else if (flag == "--grid") {
      if (value == "default") {
        o.data.settings = DefaultFitSettings();
      } else if (value == "report") {
        o.data.settings = ReportFitSettings();
      } else {
        return Status::Error("vpsim fit: --grid " + value +
                             ": expected default or report");
      }
    } else if (flag == "--prior-weight") {
      double w = 0;
      const auto r =
          std::from_chars(value.data(), value.data() + value.size(), w);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size() ||
          !(w >= 0) || !std::isfinite(w)) {
        return Status::Error("vpsim fit: --prior-weight " + value +
                             ": expected a finite number >= 0");
      }
      o.fit.prior_weight = w;
    } else if (flag == "--target") {
      o.fit.target = value;
    } else if (flag == "--split") {
      if (!splits_given) o.fit.splits.clear();
      splits_given = true;
      o.fit.splits.push_back(value);
    } else if (flag == "--out") {
      o.out_dir = value;
    } else {
      return Status::Error("vpsim fit: unknown option " + flag +
                           " (see vpsim fit --help)");
    }
  }
  if (o.generate == !o.results.empty()) {
    return Status::Error(
        o.generate ? "vpsim fit: --generate and a results table " + o.results +
                         ": give one"
                   : "vpsim fit: no results table (give RESULTS.csv or "
                     "--generate)");
  }
  if ((o.shared_meshes || !o.data.meshes.empty()) && !o.generate) {
    return Status::Error(
        "vpsim fit: --meshes and --shared-meshes need --generate");
  }
  *options = o;
  return Status::Ok();
}

Status FitCommand(const FitCommandOptions& options, fit::FitResult* result) {
  fit::FitOptions fit_options = options.fit;
  if (fit_options.configs_dir.empty()) fit_options.configs_dir = ConfigsDir();
  fit::ResultsTable table;
  fit::FitProvenance provenance;
  provenance.command = options.command_line;
  provenance.target = fit_options.target;
  if (!options.out_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.out_dir, error);
    if (error) {
      return Status::Error("vpsim fit: cannot create output folder " +
                           options.out_dir + ": " + error.message());
    }
  }
  if (options.generate) {
    FitDataOptions data = options.data;
    if (options.shared_meshes) {
      const std::string shared = DataDir() + "/../../shared/data/meshes";
      data.meshes = SharedFitMeshes(shared);
      if (data.meshes.empty()) {
        return Status::Error(
            "vpsim fit: --shared-meshes: no shared meshes in " + shared);
      }
    }
    data.progress = !options.quiet;
    if (Status s = GenerateFitTable(data, &table); !s.ok()) return s;
    provenance.source = "vpsim fit --generate (vpsim::Run, fidelity " +
                        data.fidelity + ", " + std::to_string(data.frames) +
                        " frames per run)";
    if (!options.out_dir.empty()) {
      const std::string path = options.out_dir + "/results.csv";
      if (Status s = fit::WriteResultsCsv(table, path); !s.ok()) return s;
      provenance.source += ", written to " + path;
      // Errors name the file the user can open.
      fit::ResultsTable reread;
      if (Status s = fit::ReadResultsCsv(path, &reread); !s.ok()) return s;
      table = std::move(reread);
    }
  } else {
    if (Status s = fit::ReadResultsCsv(options.results, &table); !s.ok())
      return s;
    provenance.source = options.results;
  }
  for (const char* column : {"workload", "chip"}) {
    std::vector<std::string> values;
    if (Status s = table.Texts(column, &values); !s.ok()) return s;
    std::set<std::string> distinct(values.begin(), values.end());
    (std::string(column) == "chip" ? provenance.chips : provenance.workloads)
        .assign(distinct.begin(), distinct.end());
  }
  if (Status s = fit::FitThroughputModel(table, fit_options, result); !s.ok())
    return s;
  if (!options.out_dir.empty()) {
    if (Status s = WriteHeldOutCsv(table, fit_options, *result,
                                   options.out_dir + "/held_out.csv");
        !s.ok()) {
      return s;
    }
    if (Status s = fit::WriteFitJson(*result, provenance,
                                     options.out_dir + "/fit.json");
        !s.ok()) {
      return s;
    }
  }
  if (!options.quiet) {
    std::printf(
        "vpsim fit: %s, %zu frames, %zu workloads, %zu chips, target %s\n",
        provenance.source.c_str(), table.row_count(),
        provenance.workloads.size(), provenance.chips.size(),
        fit_options.target.c_str());
    std::fputs(result->Summary().c_str(), stdout);
    std::printf("solver: %s\n", result->solver_report.c_str());
    if (!options.out_dir.empty())
      std::printf("wrote %s/fit.json\n", options.out_dir.c_str());
  }
  return Status::Ok();
}

}  // namespace vpsim
