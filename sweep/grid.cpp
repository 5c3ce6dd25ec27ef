#include "sweep/grid.h"

#include <array>
#include <set>

namespace vpsim::sweep {
namespace {

enum Axis {
  kWorkload,
  kChip,
  kMode,
  kCoherence,
  kCull,
  kLights,
  kColourBits,
  kTolerance,
  kFidelity,
  kWidth,
  kHeight,
  kDistanceScale,
  kAxisCount
};

void CountSkip(Grid* grid, const std::string& reason) {
  for (auto& [r, n] : grid->skipped) {
    if (r == reason) {
      ++n;
      return;
    }
  }
  grid->skipped.emplace_back(reason, 1);
}

}  // namespace

const std::vector<std::string>& AxisColumns() {
  static const std::vector<std::string> columns = {
      "workload", "chip",   "mode",        "coherence",
      "cull",     "lights", "colour_bits", "tolerance_px",
      "fidelity", "width",  "height",      "distance_scale"};
  return columns;
}

int64_t Grid::skipped_total() const {
  int64_t n = 0;
  for (const auto& [reason, count] : skipped) n += count;
  return n;
}

Status ExpandGrid(const Spec& spec, Grid* grid) {
  const std::array<size_t, kAxisCount> sizes = {
      spec.workloads.size(),   spec.chips.size(),
      spec.modes.size(),       spec.coherence.size(),
      spec.cull.size(),        spec.lights.size(),
      spec.colour_bits.size(), spec.tolerances_px.size(),
      spec.fidelity.size(),    spec.width.size(),
      spec.height.size(),      spec.distance_scale.size()};
  // The product, checked against the limit as it grows (no overflow).
  int64_t combinations = 1;
  std::string shape;
  for (size_t s : sizes) {
    if (s == 0) return Status::Error(spec.path + ": an axis has no values");
    shape += (shape.empty() ? "" : " x ") + std::to_string(s);
  }
  for (size_t s : sizes) {
    combinations *= int64_t(s);
    if (combinations > spec.max_points) {
      return Status::Error(
          spec.path + ": the grid (" + shape + ") has more than " +
          std::to_string(spec.max_points) +
          " combinations (max_points); shrink an axis or raise "
          "max_points (at most " +
          std::to_string(kMaxPointsLimit) + ")");
    }
  }
  Grid out;
  out.combinations = combinations;
  std::set<std::string> seen;
  std::array<size_t, kAxisCount> at{};
  for (int64_t c = 0; c < combinations; ++c) {
    // Mixed radix, the last axis fastest.
    int64_t rest = c;
    for (int a = kAxisCount - 1; a >= 0; --a) {
      at[size_t(a)] = size_t(rest % int64_t(sizes[size_t(a)]));
      rest /= int64_t(sizes[size_t(a)]);
    }
    const Workload& workload = spec.workloads[at[kWorkload]];
    const Chip& chip = spec.chips[at[kChip]];
    const std::string& mode = spec.modes[at[kMode]];
    std::string coherence = spec.coherence[at[kCoherence]];
    std::string cull = spec.cull[at[kCull]];
    std::string reason;
    if (mode != "view-dependent" && (coherence != "none" || cull != "none")) {
      reason = coherence != "none" ? "coherence needs mode view-dependent"
                                   : "cull needs mode view-dependent";
      coherence = "none";
      cull = "none";
    }
    std::vector<std::string> cells(kAxisCount);
    cells[kWorkload] = workload.text;
    cells[kChip] = chip.text;
    cells[kMode] = mode;
    cells[kCoherence] = coherence;
    cells[kCull] = cull;
    cells[kLights] = FormatNumber(spec.lights[at[kLights]]);
    cells[kColourBits] = FormatNumber(spec.colour_bits[at[kColourBits]]);
    cells[kTolerance] = FormatNumber(spec.tolerances_px[at[kTolerance]]);
    cells[kFidelity] = spec.fidelity[at[kFidelity]];
    cells[kWidth] = FormatNumber(spec.width[at[kWidth]]);
    cells[kHeight] = FormatNumber(spec.height[at[kHeight]]);
    cells[kDistanceScale] =
        FormatNumber(spec.distance_scale[at[kDistanceScale]]);
    if (workload.scene) {
      for (int a : {kCoherence, kCull, kLights, kColourBits, kTolerance, kWidth,
                    kHeight, kDistanceScale}) {
        if (at[size_t(a)] != 0 && reason.empty()) {
          reason = "a scene sets its own " + AxisColumns()[size_t(a)];
        }
        cells[size_t(a)].clear();
      }
    }
    auto part = [&](int a) {
      return cells[size_t(a)].empty() ? "-" : cells[size_t(a)];
    };
    const std::string key =
        workload.label + "/" + chip.text + "/" + mode + "/" + part(kCoherence) +
        "/cull-" + part(kCull) + "/l" + part(kLights) + "/c" +
        part(kColourBits) + "/t" + part(kTolerance) + "/" + cells[kFidelity] +
        "/" + part(kWidth) + "x" + part(kHeight) + "/d" + part(kDistanceScale);
    if (!seen.insert(key).second) {
      CountSkip(&out, reason.empty() ? "duplicate" : reason);
      continue;
    }
    Point p;
    p.index = int(out.points.size());
    p.key = key;
    p.axis_cells = cells;
    RunOptions& o = p.options;
    o.out_dir = "";
    o.quiet = true;
    o.chip = chip.name_or_path;
    o.mode = mode;
    o.fidelity = cells[kFidelity];
    o.frames = spec.frames;
    if (workload.scene) {
      o.scene = workload.path;
      // RunScene takes these from the command line over the scene's own.
      o.flags_given = {"--chip", "--mode", "--fidelity"};
      if (spec.frames_given) o.flags_given.push_back("--frames");
    } else {
      o.mesh = workload.path;
      o.spatial = coherence == "spatial" || coherence == "spatial+temporal";
      o.temporal = coherence == "temporal" || coherence == "spatial+temporal";
      o.cull = cull;
      o.lights = spec.lights[at[kLights]];
      o.colour_bits = spec.colour_bits[at[kColourBits]];
      o.tolerance_px = spec.tolerances_px[at[kTolerance]];
      o.width = spec.width[at[kWidth]];
      o.height = spec.height[at[kHeight]];
      o.distance_scale = spec.distance_scale[at[kDistanceScale]];
    }
    out.points.push_back(std::move(p));
  }
  *grid = std::move(out);
  return Status::Ok();
}

}  // namespace vpsim::sweep
