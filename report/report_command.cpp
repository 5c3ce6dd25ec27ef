#include "report/report_command.h"

#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "report/html_writer.h"
#include "report/json_export.h"
#include "report/sections.h"

#ifndef VPSIM_SOURCE_DIR
#define VPSIM_SOURCE_DIR "."
#endif

namespace vpsim::report {
namespace {

std::string SharedMeshesDir() {
  if (const char* dir = std::getenv("VPSIM_SHARED_MESHES")) return dir;
  return std::string(VPSIM_SOURCE_DIR) + "/../shared/data/meshes";
}

Status ParseCount(const std::string& flag, const std::string& value, int lo, int hi, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    return Status::Error("vpsim report: " + flag + " " + value + ": expected an integer in [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  *out = int(v);
  return Status::Ok();
}

}  // namespace

std::string ReportUsage() {
  return R"(usage: vpsim report [--meshes A,B,...] [--out DIR] [--small] [options]

Runs the paper's experiments on the chip model and writes DIR/index.html, one
self-contained page (open it in a browser), and DIR/report.json with the same
tables:
  - Table 1 per mesh: float32 vs variable-precision modelled T&L cycles
    (transform, lighting, other stages, total), speed-up, object-space RMS
    and max error, image-space e_rms (OSMesa), beside the paper's column for
    the same model;
  - Tables 2 and 3: bits operated on and equivalent 32-bit operations per
    coordinate, conventional / spatial / spatio-temporal, at output
    precisions 32, 16, 8 and 4 bits (cells that cannot be run say why);
  - Figure 8: speed-up against 1..8 lights (geforce2 and bit-sliced chips);
  - Figure 9: histogram of bits per vertex;
  - bus bytes per frame by category;
  - fitted throughput models and pictures, where those modules are built;
  - the runs it made, with their options and run times.
Every number comes from runs this command makes (in process); the paper's
numbers are the only typed-in ones and are marked as the paper's.

options:
  --meshes A,B,...  meshes to run (comma-separated paths). Default: the shared
                    meshes in ../shared/data/meshes when that folder exists
                    (Stanford bunny, dragon, DHFR surface), else the bundled
                    bunny
  --out DIR         output folder (default vpsim-report)
  --small           CI size: the bundled bunny, 2 frames, 256x256
  --frames N        frames per orbit (default 8; 2 with --small)
  --lights N        lights of the Table 1 runs, 1..8 (default 1)
  --quiet           no progress lines
  --help            this text
)";
}

std::vector<std::string> DefaultReportMeshes(bool small) {
  const std::string bundled = DataDir() + "/meshes/stanford_bunny_bun_zipper_res3.ply.xz";
  if (small) return {bundled};
  const std::string shared = SharedMeshesDir();
  std::vector<std::string> meshes;
  for (const char* name : {"stanford_bunny_bun_zipper.ply.xz", "dhfr_5dfr_blobby_surface.obj.xz",
                           "stanford_dragon_vrip_res3.ply.xz"}) {
    const std::string path = shared + "/" + name;
    if (std::filesystem::exists(path)) meshes.push_back(path);
  }
  if (meshes.empty()) meshes.push_back(bundled);
  return meshes;
}

Status ParseReportOptions(int argc, const char* const* argv, ReportOptions* options,
                          bool* help) {
  ReportOptions o;
  *help = false;
  o.command_line = "vpsim";
  for (int i = 0; i < argc; ++i) o.command_line += std::string(" ") + argv[i];
  bool frames_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return Status::Ok();
    }
    if (flag == "--small") {
      o.small = true;
      continue;
    }
    if (flag == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (!flag.starts_with("-")) {
      return Status::Error("vpsim report: unexpected argument " + flag +
                           " (meshes go in --meshes A,B,...)");
    }
    if (i + 1 >= argc) return Status::Error("vpsim report: " + flag + " needs a value");
    const std::string value = argv[++i];
    Status s;
    if (flag == "--meshes") {
      std::stringstream list(value);
      std::string mesh;
      while (std::getline(list, mesh, ',')) {
        if (mesh.empty()) {
          return Status::Error("vpsim report: --meshes " + value + ": an empty mesh name");
        }
        o.meshes.push_back(mesh);
      }
      if (o.meshes.empty()) return Status::Error("vpsim report: --meshes needs at least one mesh");
    } else if (flag == "--out") {
      if (value.empty()) return Status::Error("vpsim report: --out needs a folder");
      o.out_dir = value;
    } else if (flag == "--frames") {
      s = ParseCount(flag, value, 1, 100000, &o.settings.frames);
      frames_given = true;
    } else if (flag == "--lights") {
      s = ParseCount(flag, value, 1, 8, &o.settings.lights);
    } else {
      s = Status::Error("vpsim report: unknown option " + flag + " (see vpsim report --help)");
    }
    if (!s.ok()) return s;
  }
  if (o.small) {
    o.settings.width = o.settings.height = 256;
    if (!frames_given) o.settings.frames = 2;
    o.settings.fit_frames = 2;
  }
  *options = o;
  return Status::Ok();
}

Status Report(const ReportOptions& options, ReportResult* result) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> meshes =
      options.meshes.empty() ? DefaultReportMeshes(options.small) : options.meshes;
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    return Status::Error("vpsim report: cannot create output folder " + options.out_dir + ": " +
                         ec.message());
  }
  Measurements& m = result->measurements;
  if (Status s = Measure(meshes, options.settings, options.out_dir, !options.quiet, &m); !s.ok()) return s;

  Document d;
  d.title = "vpsim report: Variable-Precision Rendering (Hao and Varshney, I3D 2001) on the "
            "modelled chip";
  d.preamble.push_back(
      "Modelled figures of the simulated chip (cycles, bus bytes, operation counts), float32 vs "
      "variable precision on the same chip and the same frames, and errors against vpsim's "
      "double-precision reference. Numbers in shaded italics marked (paper) are Hao and "
      "Varshney's own, from their Tables 1-3 and text (Pentium II 400 MHz, milliseconds); all "
      "others come from the runs listed at the end.");
  d.sections.push_back(Table1Section(m));
  d.sections.push_back(CoherenceTablesSection(m));
  d.sections.push_back(Figure8Section(m));
  d.sections.push_back(Figure9Section(m));
  d.sections.push_back(ImageErrorPicturesSection(m));
  d.sections.push_back(BusBytesSection(m));
  d.sections.push_back(FittedModelsSection(m));
  d.sections.push_back(FidelityLevelsSection(m));
  d.sections.push_back(PicturesSection(m, options.out_dir));
  d.sections.push_back(RunsSection(m, options.command_line));

  result->index_html = options.out_dir + "/index.html";
  result->report_json = options.out_dir + "/report.json";
  {
    std::ofstream html(result->index_html);
    html << RenderHtml(d);
    if (!html) return Status::Error("vpsim report: cannot write " + result->index_html);
  }
  result->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ofstream json(result->report_json);
  WriteJson(d, result->seconds, json);
  if (!json) return Status::Error("vpsim report: cannot write " + result->report_json);
  return Status::Ok();
}

}  // namespace vpsim::report
