#include "report/sections.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "report/html_writer.h"
#include "report/paper_numbers.h"
#include "report/svg_chart.h"

namespace vpsim::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double MeanOf(const RunResult& r, const std::function<double(const FrameResult&)>& f) {
  const std::vector<const FrameResult*> frames = SteadyFrames(r);
  if (frames.empty()) return kNaN;
  double sum = 0;
  for (const FrameResult* fr : frames) sum += f(*fr);
  return sum / double(frames.size());
}

double MaxOf(const RunResult& r, const std::function<double(const FrameResult&)>& f) {
  double m = kNaN;
  for (const FrameResult* fr : SteadyFrames(r)) m = std::isnan(m) ? f(*fr) : std::max(m, f(*fr));
  return m;
}

// The paper's Table 1 column for a mesh of ours, by name; nullptr if none.
const paper::Table1Column* PaperColumn(const std::string& mesh_name) {
  std::string lower = mesh_name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  const char* model = lower.find("bunny") != std::string::npos    ? "Bunny"
                      : lower.find("dragon") != std::string::npos ? "Dragon"
                      : lower.find("dhfr") != std::string::npos   ? "DHFR"
                                                                  : nullptr;
  if (model == nullptr) return nullptr;
  for (const paper::Table1Column& c : paper::kTable1) {
    if (std::strcmp(c.model, model) == 0) return &c;
  }
  return nullptr;
}

double OtherStages(const RunResult& r) {
  double sum = 0;
  for (const char* s : {"timing.command_cycles", "timing.bus_cycles", "timing.fetch_cycles",
                        "timing.divide_cycles", "timing.output_cycles"}) {
    sum += MeanStat(r, s);
  }
  return sum;
}

Cell ImageRms(const RunResult& r) {
  for (const FrameResult* f : SteadyFrames(r)) {
    if (!f->image_error.available) return Cell::Unavailable(f->image_error.unavailable_reason);
  }
  return Cell::Measured(MeanOf(r, [](const FrameResult& f) { return f.image_error.rms; }), 3);
}

std::string Settings(const ReportSettings& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + ", " +
         FormatNumber(s.tolerance_px, 3) + " px tolerance, " + std::to_string(s.colour_bits) +
         " colour bits, chip " + s.chip + ", " + std::to_string(s.frames) + "-frame orbit";
}

}  // namespace

Section Table1Section(const Measurements& m) {
  Section s;
  s.id = "table1";
  s.title = "Table 1: float32 vs variable precision, per mesh";
  s.paragraphs.push_back(
      "Each mesh: an orbit of " + Settings(m.settings) + ", " + std::to_string(m.settings.lights) +
      " directional light(s) (the paper does not say how many it used), variable precision in " +
      m.settings.mode +
      " mode, against the same orbit in float32 mode on the same chip. Means over the "
      "steady-state frames (frame 0 also uploads the index buffer and is left out when there "
      "are more). Cycles are the modelled chip's busy cycles of a stage; the chip's stages "
      "overlap (a batch takes as long as its slowest stage), so transform + lighting + other "
      "stages exceed the frame total, while the paper's Pentium II ran them one after another "
      "and its times, in milliseconds, add up. Only the speed-ups compare directly.");
  s.paragraphs.push_back(
      "Errors are against vpsim's double-precision reference (the paper's baseline is single "
      "precision float): object space is the 3D distance in normalised device coordinates "
      "([-1, 1]); image space is the paper's e_rms over R, G, B in [0, 1] of the chip's and "
      "the reference's pictures drawn by the same rasteriser (OSMesa, 8 bits per channel, "
      "analysis/image_error.h).");
  for (const MeshRuns& mr : m.meshes) {
    const RunResult& fx = mr.fixed.result;
    const RunResult& fl = mr.float32.result;
    const paper::Table1Column* p = PaperColumn(mr.name);
    Table t;
    t.id = "table1_" + mr.name;
    t.caption = "Table 1, " + mr.name + (p ? " (paper: " + std::string(p->model) + ")" : "");
    t.columns = {"quantity", "unit (vpsim / paper)", "vpsim " + mr.name,
                 p ? std::string("paper ") + p->model : "paper"};
    auto row = [&](const std::string& q, const std::string& unit, Cell ours, double theirs,
                   int digits = 4) {
      t.rows.push_back({Cell::Text(q), Cell::Text(unit), std::move(ours),
                        p != nullptr && !std::isnan(theirs)
                            ? Cell::Paper(theirs, digits)
                            : Cell::Unavailable(p ? "not in the paper" : "no such model in the paper")});
    };
    const double f_t = MeanStat(fl, "timing.transform_cycles");
    const double f_l = MeanStat(fl, "timing.lighting_cycles");
    const double f_total = MeanStat(fl, "timing.frame_cycles");
    const double v_t = MeanStat(fx, "timing.transform_cycles");
    const double v_l = MeanStat(fx, "timing.lighting_cycles");
    const double v_total = MeanStat(fx, "timing.frame_cycles");
    row("size", "thousand triangles", Cell::Measured(double(fx.triangles) / 1000, 4),
        p ? p->triangles_thousands : kNaN);
    row("float32: transform", "cycles / ms", Cell::Measured(f_t, 6), p ? p->float_transform_ms : kNaN);
    row("float32: lighting", "cycles / ms", Cell::Measured(f_l, 6), p ? p->float_lighting_ms : kNaN);
    row("float32: other stages", "cycles / ms", Cell::Measured(OtherStages(fl), 6),
        p ? p->float_other_ms : kNaN);
    row("float32: total", "cycles / ms", Cell::Measured(f_total, 6), p ? p->float_total_ms : kNaN);
    row("variable precision: transform", "cycles / ms", Cell::Measured(v_t, 6),
        p ? p->vp_transform_ms : kNaN);
    row("variable precision: lighting", "cycles / ms", Cell::Measured(v_l, 6),
        p ? p->vp_lighting_ms : kNaN);
    row("variable precision: other stages", "cycles / ms", Cell::Measured(OtherStages(fx), 6),
        p ? p->vp_other_ms : kNaN);
    row("variable precision: total", "cycles / ms", Cell::Measured(v_total, 6),
        p ? p->vp_total_ms : kNaN);
    row("speed-up (float32 total / variable-precision total)", "x",
        Cell::Measured(f_total / v_total, 4), p ? p->speedup : kNaN, 3);
    row("speed-up against the chip's own float32 baseline (frame.speedup)", "x",
        Cell::Measured(MeanStat(fx, "frame.speedup"), 4), kNaN);
    row("transform speed-up (float32 / variable-precision transform)", "x",
        Cell::Measured(f_t / v_t, 4), p ? p->float_transform_ms / p->vp_transform_ms : kNaN, 3);
    row("lighting speed-up", "x", Cell::Measured(f_l / v_l, 4),
        p ? p->float_lighting_ms / p->vp_lighting_ms : kNaN, 3);
    row("bits per coordinate sent (kept vertices)", "bits",
        Cell::Measured(MeanOf(fx, [](const FrameResult& f) { return f.kept_bits; }), 4), kNaN);
    row("view-dependent draws per frame (driver.view_dependent_draws)", "draws",
        Cell::Measured(MeanStat(fx, "driver.view_dependent_draws"), 3), kNaN);
    row("e_rms, object space", "NDC",
        Cell::Measured(MeanOf(fx, [](const FrameResult& f) { return f.error.object_rms; }), 3),
        p ? p->object_rms : kNaN, 2);
    row("max error, object space", "NDC",
        Cell::Measured(MaxOf(fx, [](const FrameResult& f) { return f.error.object_max; }), 3),
        p ? p->object_max : kNaN, 2);
    row("e_rms, image space", "[0, 1] per channel", ImageRms(fx), p ? p->image_rms : kNaN, 2);
    row("float32 path's own e_rms, object space (against double)", "NDC",
        Cell::Measured(MeanOf(fl, [](const FrameResult& f) { return f.error.object_rms; }), 3),
        kNaN);
    row("float32 path's own e_rms, image space (against double)", "[0, 1] per channel",
        ImageRms(fl), kNaN);
    row("largest screen error", "pixels",
        Cell::Measured(MaxOf(fx, [](const FrameResult& f) { return f.error.max_px; }), 3), kNaN);
    row("vertices over the tolerance, all frames", "vertices",
        Cell::Measured(double(fx.total_violations()), 6), kNaN);
    row("largest colour error", "LSB",
        Cell::Measured(MaxOf(fx, [](const FrameResult& f) { return f.max_colour_lsb; }), 3),
        kNaN);
    s.tables.push_back(std::move(t));
  }
  return s;
}

Section CoherenceTablesSection(const Measurements& m) {
  Section s;
  s.id = "tables23";
  s.title = "Tables 2 and 3: conventional, spatial and spatio-temporal transformation";
  const std::string mesh = m.meshes.empty() ? "" : m.meshes[0].name;
  s.paragraphs.push_back(
      "On " + mesh + " (the paper used the AMR model, which we do not have), unlit, " +
      Settings(m.settings) +
      " except the tolerance: output precision n bits means positions accurate to 1 part in "
      "2^n of the window width, a tolerance of width / 2^n pixels. Conventional: one width per "
      "draw (uniform mode). Spatial: view-dependent widths with each octree node's vertices "
      "sent as deltas from its centre (§5.1). Spatio-temporal: spatial plus temporal "
      "coherence (§5.2). Per frame the chip counts operations.table2_* (bits operated on per "
      "coordinate) and operations.table3_* (equivalent 32-bit operations per coordinate); the "
      "table gives their mean over the steady-state frames.");
  auto cell = [&](const CoherenceRun& c, const char* stat) -> Cell {
    if (!c.run.status.ok()) return Cell::Unavailable(c.run.status.message());
    const RunResult& r = c.run.result;
    const double unreachable = SumStat(r, "driver.unreachable_draws");
    if (unreachable > 0) {
      return Cell::Unavailable("the driver could not reach the tolerance of " +
                               FormatNumber(c.tolerance_px, 3) +
                               " px within the chip's lanes (driver.unreachable_draws " +
                               FormatNumber(unreachable, 6) + ")");
    }
    const double spatial = SumStat(r, "driver.spatial_draws");
    const double spatio_temporal = SumStat(r, "driver.spatio_temporal_draws");
    if (c.method == "spatial" && !(spatial > 0)) {
      return Cell::Unavailable("the driver sent no spatial draws (driver.spatial_draws 0)");
    }
    if (c.method == "spatio-temporal" && !(spatio_temporal > 0)) {
      return Cell::Unavailable("the driver sent no spatio-temporal draws "
                               "(driver.spatio_temporal_draws 0)");
    }
    return Cell::Measured(MeanStat(r, stat), 4);
  };
  struct Which {
    const char* id;
    const char* caption;
    const char* add;
    const char* mult;
    const std::array<paper::CoherenceRow, 4>* paper;
  };
  const Which tables[] = {
      {"table2", "Table 2: average bits per vertex coordinate operated upon",
       "operations.table2_add_bits", "operations.table2_multiply_bits", &paper::kTable2},
      {"table3", "Table 3: average equivalent 32-bit operations per vertex coordinate",
       "operations.table3_adds_per_coordinate", "operations.table3_multiplies_per_coordinate",
       &paper::kTable3},
  };
  const std::vector<std::string> columns = {"output bits",      "conventional add",
                                            "conventional mult", "spatial add",
                                            "spatial mult",      "spatio-temporal add",
                                            "spatio-temporal mult"};
  for (const Which& w : tables) {
    Table ours;
    ours.id = std::string(w.id) + "_vpsim";
    ours.caption = std::string(w.caption) + ", vpsim on " + mesh;
    ours.columns = columns;
    for (int bits : m.settings.output_bits) {
      std::vector<Cell> row = {Cell::Text(std::to_string(bits) + " bits")};
      for (const char* method : {"conventional", "spatial", "spatio-temporal"}) {
        const CoherenceRun* run = nullptr;
        for (const CoherenceRun& c : m.coherence) {
          if (c.output_bits == bits && c.method == method) run = &c;
        }
        if (run == nullptr) {
          row.push_back(Cell::Unavailable("not run"));
          row.push_back(Cell::Unavailable("not run"));
          continue;
        }
        row.push_back(cell(*run, w.add));
        row.push_back(cell(*run, w.mult));
      }
      ours.rows.push_back(std::move(row));
    }
    ours.note = "32 output bits would need a tolerance of width / 2^32 pixels; where the cells "
                "say unavailable, the reason is the run's own.";
    s.tables.push_back(std::move(ours));
    Table theirs;
    theirs.id = std::string(w.id) + "_paper";
    theirs.caption = std::string(w.caption) + ", the paper's (AMR model)";
    theirs.columns = columns;
    for (const paper::CoherenceRow& r : *w.paper) {
      theirs.rows.push_back({Cell::Text(std::to_string(r.output_bits) + " bits"),
                             Cell::Paper(r.conventional_add), Cell::Paper(r.conventional_mult),
                             Cell::Paper(r.spatial_add), Cell::Paper(r.spatial_mult),
                             Cell::Paper(r.spatio_temporal_add),
                             Cell::Paper(r.spatio_temporal_mult)});
    }
    s.tables.push_back(std::move(theirs));
  }
  return s;
}

Section Figure8Section(const Measurements& m) {
  Section s;
  s.id = "figure8";
  s.title = "Figure 8: speed-up against the number of lights";
  const std::string mesh = m.meshes.empty() ? "" : m.meshes[0].name;
  s.paragraphs.push_back(
      "On " + mesh + " (the paper used Venus), " + Settings(m.settings) +
      ", 1 to 8 directional lights, per chip: the frame speed-up (float32 baseline frame "
      "cycles / variable-precision frame cycles, frame.speedup) and the lighting unit's own "
      "(float32 SIMD issues / fixed-point issues, lighting.issue_speedup), means over the "
      "steady-state frames. The paper's Figure 8 values are only in its plot and are not "
      "transcribed here; its text (§8) says the speed-up \"goes up with the increase of scene "
      "complexity ... and the number of light sources\". The last two columns are the "
      "fraction bits the lighting unit plans for its narrow (diffuse, ambient) and wide "
      "(specular, spot) paths (lighting.narrow_bits_max, lighting.wide_bits_max; "
      "chip_model/lighting_unit.h): they grow with the lights' summed weights, and a path "
      "whose operands no longer fit a lane width moves to the next, which is where the "
      "speed-up steps.");
  Table t;
  t.id = "figure8";
  t.caption = "Figure 8 data, " + mesh;
  t.columns = {"lights"};
  for (const std::string& chip : m.settings.figure8_chips) {
    t.columns.push_back(chip + " frame speed-up");
    t.columns.push_back(chip + " lighting speed-up");
  }
  t.columns.push_back("narrow path fraction bits");
  t.columns.push_back("wide path fraction bits");
  std::vector<Series> series;
  for (const std::string& chip : m.settings.figure8_chips) {
    series.push_back({chip + " frame", {}, {}});
    series.push_back({chip + " lighting", {}, {}});
  }
  for (int lights = 1; lights <= 8; ++lights) {
    std::vector<Cell> row = {Cell::Measured(lights, 1)};
    for (size_t k = 0; k < m.settings.figure8_chips.size(); ++k) {
      const LightsRun* run = nullptr;
      for (const LightsRun& l : m.lights) {
        if (l.chip == m.settings.figure8_chips[k] && l.lights == lights) run = &l;
      }
      if (run == nullptr || !run->run.status.ok()) {
        const std::string why = run ? run->run.status.message() : "not run";
        row.push_back(Cell::Unavailable(why));
        row.push_back(Cell::Unavailable(why));
        continue;
      }
      const double frame = MeanStat(run->run.result, "frame.speedup");
      const double lighting = MeanStat(run->run.result, "lighting.issue_speedup");
      row.push_back(Cell::Measured(frame, 4));
      row.push_back(Cell::Measured(lighting, 4));
      series[2 * k].x.push_back(lights);
      series[2 * k].y.push_back(frame);
      series[2 * k + 1].x.push_back(lights);
      series[2 * k + 1].y.push_back(lighting);
    }
    // The plan depends on the lights, not the chip: the first chip's run.
    const LightsRun* first = nullptr;
    for (const LightsRun& l : m.lights) {
      if (first == nullptr && l.lights == lights && l.run.status.ok()) first = &l;
    }
    for (const char* stat : {"lighting.narrow_bits_max", "lighting.wide_bits_max"}) {
      const double bits = first ? MeanStat(first->run.result, stat) : NAN;
      row.push_back(std::isfinite(bits) ? Cell::Measured(bits, 3)
                                        : Cell::Unavailable("no lit run"));
    }
    t.rows.push_back(std::move(row));
  }
  s.tables.push_back(std::move(t));
  s.figures.push_back({"Figure 8, vpsim: modelled speed-up against the number of lights on " +
                           mesh,
                       LineChart("lights", "speed-up (x)", series), ""});
  return s;
}

Section Figure9Section(const Measurements& m) {
  Section s;
  s.id = "figure9";
  s.title = "Figure 9: histogram of bits per vertex";
  s.paragraphs.push_back(
      "Per mesh, unlit, view-dependent mode, " + Settings(m.settings) +
      ": the share of the vertices sent at each width (driver.vertices_at_N_bits, summed over "
      "the steady-state frames). The paper's Figure 9 is for the AMR model, which we do not "
      "have; its text gives the average.");
  Table t;
  t.id = "figure9";
  t.caption = "Figure 9 data: % of vertices sent at each width";
  t.columns = {"bits"};
  for (const MeshRuns& mr : m.meshes) t.columns.push_back(mr.name + " %");
  t.columns.push_back("paper (AMR)");
  std::vector<std::vector<double>> shares(m.meshes.size(), std::vector<double>(33, 0));
  int lo = 33, hi = 1;
  for (size_t k = 0; k < m.meshes.size(); ++k) {
    const RunResult& r = m.meshes[k].histogram.result;
    double total = 0;
    for (int b = 2; b <= 32; ++b) {
      const double n = SumStat(r, "driver.vertices_at_" + std::to_string(b) + "_bits");
      shares[k][size_t(b)] = std::isnan(n) ? 0 : n;
      total += shares[k][size_t(b)];
    }
    for (int b = 2; b <= 32; ++b) {
      shares[k][size_t(b)] = total > 0 ? 100 * shares[k][size_t(b)] / total : 0;
      if (shares[k][size_t(b)] > 0) {
        lo = std::min(lo, b);
        hi = std::max(hi, b);
      }
    }
  }
  for (int b = lo; b <= hi; ++b) {
    std::vector<Cell> row = {Cell::Measured(b, 2)};
    for (size_t k = 0; k < m.meshes.size(); ++k) row.push_back(Cell::Measured(shares[k][size_t(b)], 4));
    row.push_back(Cell::Unavailable("only in the paper's plot"));
    t.rows.push_back(std::move(row));
  }
  std::vector<Cell> mean = {Cell::Text("mean bits per coordinate")};
  for (const MeshRuns& mr : m.meshes) {
    mean.push_back(Cell::Measured(MeanStat(mr.histogram.result, "driver.average_bits_per_coordinate"), 4));
  }
  mean.push_back(Cell::Paper(paper::kFigure9AverageBits, 3));
  t.rows.push_back(std::move(mean));
  s.tables.push_back(std::move(t));
  for (size_t k = 0; k < m.meshes.size(); ++k) {
    std::vector<std::string> labels;
    std::vector<double> values;
    for (int b = lo; b <= hi; ++b) {
      labels.push_back(std::to_string(b));
      values.push_back(shares[k][size_t(b)]);
    }
    s.figures.push_back({"Figure 9, vpsim: % of vertices at each width, " + m.meshes[k].name,
                         BarChart("bits per coordinate", "% of vertices", labels, values), ""});
  }
  return s;
}

Section ImageErrorPicturesSection(const Measurements& m) {
  Section s;
  s.id = "image_error_pictures";
  s.title = "Image-space error: the two pictures";
  const int frame = PictureFrame(m.settings);
  s.paragraphs.push_back(
      "Frame " + std::to_string(frame) + " of each mesh's Table 1 orbit as the image-space "
      "error sees it: the chip's output vertices and the double reference, drawn by the same "
      "rasteriser (OSMesa, window-space triangles, Gouraud shading, depth test), and their "
      "per-channel difference times 8 (clamped). Its e_rms is in the run's frames.csv.");
  for (const MeshRuns& mr : m.meshes) {
    const FrameResult* f = nullptr;
    for (const FrameResult& fr : mr.fixed.result.frames) {
      if (fr.frame == frame) f = &fr;
    }
    if (f == nullptr || !f->image_error.available) {
      s.paragraphs.push_back(mr.name + ": no pictures (" +
                             (f ? f->image_error.unavailable_reason : "frame not run") + ").");
      continue;
    }
    const std::string folder = RunFolder(mr.name, mr.fixed.options.mode);
    const std::string prefix = folder + "/frame_" + std::to_string(frame) + "_";
    const std::string e = " (e_rms " + FormatNumber(f->image_error.rms, 3) + ")";
    s.figures.push_back({mr.name + ", chip" + e, "", prefix + "chip.bmp"});
    s.figures.push_back({mr.name + ", reference", "", prefix + "reference.bmp"});
    s.figures.push_back({mr.name + ", |chip - reference| x 8", "", prefix + "difference.bmp"});
  }
  return s;
}

Section BusBytesSection(const Measurements& m) {
  Section s;
  s.id = "bus";
  s.title = "Bus bytes per frame by category";
  s.paragraphs.push_back(
      "The Table 1 runs (lit): bytes crossing the modelled bus per frame by category (group "
      "bus), mean over the steady-state frames, float32 mode vs variable precision; and the "
      "total per frame over the whole orbit, frame 0 included.");
  static const char* kCategories[] = {"header", "command", "position", "normal",
                                      "colour", "index", "precision_header", "light_state",
                                      "padding", "total"};
  std::vector<Series> series;
  for (const MeshRuns& mr : m.meshes) {
    Table t;
    t.id = "bus_" + mr.name;
    t.caption = "Bus bytes per frame, " + mr.name;
    t.columns = {"category", "float32", "variable precision", "variable / float32"};
    for (const char* c : kCategories) {
      const std::string stat = std::string("bus.") + c + "_bytes";
      const double f = MeanStat(mr.float32.result, stat);
      const double v = MeanStat(mr.fixed.result, stat);
      Cell ratio = f > 0 ? Cell::Measured(v / f, 4) : Cell::Unavailable("no float32 bytes");
      t.rows.push_back({Cell::Text(c), Cell::Measured(f, 7), Cell::Measured(v, 7), ratio});
    }
    s.tables.push_back(std::move(t));
    for (const TimedRun* run : {&mr.float32, &mr.fixed}) {
      Series line{mr.name + (run == &mr.fixed ? " variable" : " float32"), {}, {}};
      for (const FrameResult& f : run->result.frames) {
        line.x.push_back(f.frame);
        line.y.push_back(double(f.stats.bus_bytes));
      }
      series.push_back(std::move(line));
    }
  }
  s.figures.push_back({"Bus bytes per frame over the orbit", LineChart("frame", "bytes", series), ""});
  return s;
}

Section FittedModelsSection(const Measurements& m) {
  Section s;
  s.id = "fit";
  s.title = "Fitted throughput models and their held-out error";
  const FitRuns& f = m.fit;
  if (m.settings.fit_frames <= 0) {
    s.not_built = "the fit was not asked for (fit frames 0)";
    return s;
  }
  if (!f.status.ok()) {
    s.paragraphs.push_back("No fitted model: " + f.status.message());
    return s;
  }
  const fit::FitResult& r = f.result;
  s.paragraphs.push_back(
      "Frame cycles modelled as a smooth maximum of bus and compute terms plus index and draw "
      "overheads (fit/throughput_model.h), fitted with Ceres to " + FormatNumber(double(f.rows), 6) +
      " frames measured by this command at cycle fidelity: " + FormatNumber(double(f.meshes), 3) +
      " mesh(es) x " + FormatNumber(double(f.chips), 3) + " chips x " +
      FormatNumber(double(f.settings), 3) + " settings x " +
      FormatNumber(double(m.settings.fit_frames), 3) + " frames (" + FormatNumber(f.seconds, 4) +
      " s). Standard errors from ceres::Covariance, assuming the model is right (" +
      (r.covariance_ok ? r.covariance_note : "covariance not computed: " + r.covariance_note) +
      "). Prior weight toward the configuration's nominal costs: " +
      FormatNumber(r.prior_weight, 3) + ".");
  if (!f.grid.empty()) {
    std::string grid;
    for (const std::string& setting : f.grid) grid += (grid.empty() ? "" : "; ") + setting;
    s.paragraphs.push_back("The settings: " + grid + ". " + f.grid_rationale);
  }
  Table params;
  params.id = "fit_parameters";
  params.caption = "Fitted parameters";
  params.columns = {"parameter", "unit", "value", "standard error"};
  for (int k = 0; k < fit::kParameterCount; ++k) {
    const fit::ParameterInfo& info = fit::DescribeParameter(k);
    const double se = r.model.standard_errors[size_t(k)];
    params.rows.push_back(
        {Cell::Text(info.name), Cell::Text(info.unit), Cell::Measured(r.model.values[size_t(k)], 4),
         std::isfinite(se) && se > 0 ? Cell::Measured(se, 2)
                                     : Cell::Unavailable("no error: held fixed at its bound or "
                                                         "not identifiable from these runs")});
  }
  s.tables.push_back(std::move(params));
  Table splits;
  splits.id = "fit_held_out";
  splits.caption = "Error of the fitted model, percent of the cycle model's frame cycles";
  splits.columns = {"rows predicted", "MAPE %", "worst frame %", "folds"};
  splits.rows.push_back({Cell::Text("the fitted frames themselves"), Cell::Measured(r.mape_percent, 3),
                         Cell::Measured(r.max_ape_percent, 3), Cell::Text("-")});
  for (const fit::SplitResult& sp : r.splits) {
    if (!sp.not_run.empty()) {
      splits.rows.push_back({Cell::Text(sp.name), Cell::Unavailable(sp.not_run),
                             Cell::Unavailable(sp.not_run), Cell::Text("-")});
      continue;
    }
    std::string folds;
    for (const fit::FoldResult& fold : sp.folds) {
      if (!folds.empty()) folds += ", ";
      folds += fold.held_out + " " + FormatNumber(fold.mape_percent, 3) + "%";
    }
    splits.rows.push_back({Cell::Text(sp.name + " (held out)"), Cell::Measured(sp.mape_percent, 3),
                           Cell::Measured(sp.max_ape_percent, 3), Cell::Text(folds)});
  }
  splits.note = "Held out: each mesh (or chip) in turn is left out of the fit and predicted by "
                "the model fitted on the others. The issue's aim is under 3% held out.";
  s.tables.push_back(std::move(splits));
  return s;
}

Section FidelityLevelsSection(const Measurements& m) {
  Section s;
  s.id = "fidelity";
  s.title = "Fidelity levels: simulator run time against error";
  if (m.settings.fit_frames <= 0) {
    s.not_built = "the fit was not asked for (fit frames 0), so there is no fitted level";
    return s;
  }
  const FidelityRuns& f = m.fidelity;
  if (!f.status.ok()) {
    s.paragraphs.push_back("Not measured: " + f.status.message());
    return s;
  }
  const ReportSettings& rs = m.settings;
  s.paragraphs.push_back(
      "The same orbit (" + m.meshes.front().name + ", " + rs.mode + ", " + rs.chip + ", " +
      std::to_string(rs.lights) + " light(s), " + std::to_string(rs.frames) + " frames, " +
      std::to_string(rs.width) + "x" + std::to_string(rs.height) +
      ") at each fidelity level and tolerance (tools/fidelity_levels.h). cycle is the "
      "cycle-level chip model, the reference; approximate is the per-stage bottleneck model; "
      "fitted is the throughput model of the previous section, read back from fit.json, which "
      "predicts frame cycles from the driver's statistics and the stream's packet headers "
      "without simulating the chip (so it computes no vertices and has no screen error). Run "
      "time is CPU seconds of the driver and chip model per frame (draws to swap, on the "
      "simulating thread, so other work on the machine does not count), the median over the "
      "frames; cycle error is |level - cycle| / cycle frame cycles on the same frames. The "
      "fitted model was fitted on cycle-level frames of these meshes, so its error here is not "
      "a held-out one (the previous section gives those). " +
      FormatNumber(f.seconds, 3) + " s of runs.");
  Table t;
  t.id = "fidelity_levels";
  t.caption = "Run time and error of each fidelity level";
  t.columns = {"level",          "tolerance px",      "s per frame (median)",
               "x faster than cycle", "max screen error px", "cycle error % (mean)",
               "cycle error % (worst frame)"};
  std::vector<Series> series;
  for (size_t i = 0; i < f.points.size(); ++i) {
    const FidelityLevelPoint& p = f.points[i];
    double cycle_seconds = 0;
    for (const FidelityLevelPoint& q : f.points) {
      if (q.level == "cycle" && q.tolerance_px == p.tolerance_px) cycle_seconds = q.seconds_per_frame;
    }
    t.rows.push_back(
        {Cell::Text(p.level), Cell::Measured(p.tolerance_px, 3), Cell::Measured(p.seconds_per_frame, 3),
         cycle_seconds > 0 && p.seconds_per_frame > 0
             ? Cell::Measured(cycle_seconds / p.seconds_per_frame, 3)
             : Cell::Unavailable("no run time"),
         std::isnan(p.max_screen_error_px)
             ? Cell::Unavailable("the fitted level computes no vertices")
             : Cell::Measured(p.max_screen_error_px, 3),
         Cell::Measured(p.cycle_error_pct, 3), Cell::Measured(p.max_cycle_error_pct, 3)});
    auto it = std::find_if(series.begin(), series.end(),
                           [&](const Series& x) { return x.name == p.level; });
    if (it == series.end()) {
      series.push_back({p.level, {}, {}});
      it = series.end() - 1;
    }
    it->x.push_back(p.seconds_per_frame * 1e3);
    it->y.push_back(p.cycle_error_pct);
  }
  t.note = "Each level's points are in tolerance order; the timing levels share the functional "
           "model, so their screen errors are equal.";
  s.tables.push_back(std::move(t));
  s.figures.push_back({"Frame-cycle error against the cycle level, per frame of simulator run "
                       "time (one point per tolerance)",
                       LineChart("ms of simulator time per frame", "cycle error %", series), ""});
  return s;
}

Section PicturesSection(const Measurements& m, const std::string& out_dir) {
  Section s;
  s.id = "pictures";
  s.title = "Pictures: bits per vertex";
  if (out_dir.empty()) {
    s.not_built = "the report was made without an output folder, so no pictures were written";
    return s;
  }
  const int frame = PictureFrame(m.settings);
  s.paragraphs.push_back(
      "Frame " + std::to_string(frame) + " of each mesh's unlit view-dependent orbit (the Figure 9 "
      "runs), coloured by the bits per coordinate each vertex was sent with (viz/bits_picture.h; "
      "grey: not sent), and the run's per-frame charts. Each run folder also holds the frame's "
      ".vtp with per-vertex bits, screen error, cull reason and octree level, for ParaView.");
  for (const MeshRuns& mr : m.meshes) {
    const RunResult& r = mr.histogram.result;
    if (!r.picture_message.empty()) {
      s.paragraphs.push_back(mr.name + ": " + r.picture_message);
    }
    const std::string folder = RunFolder(mr.name, "view-dependent-unlit");
    for (const std::string& path : r.viz_files) {
      const std::string file = path.substr(path.find_last_of('/') + 1);
      if (file.size() < 4 || file.substr(file.size() - 4) != ".png") continue;
      s.figures.push_back({mr.name + ": " + file, "", folder + "/" + file});
    }
  }
  return s;
}

Section RunsSection(const Measurements& m, const std::string& command_line) {
  Section s;
  s.id = "runs";
  s.title = "How this page was made";
  s.paragraphs.push_back("Command: " + command_line);
  s.paragraphs.push_back("Every number not marked as the paper's comes from the runs below, "
                         "made in process by this command (vpsim::Run); total " +
                         FormatNumber(m.seconds, 4) + " s of runs.");
  Table t;
  t.id = "runs";
  t.caption = "Runs";
  t.columns = {"run", "mesh", "mode", "lights", "frames", "tolerance px", "seconds"};
  auto add = [&](const std::string& what, const TimedRun& r) {
    t.rows.push_back({Cell::Text(what), Cell::Text(r.options.mesh), Cell::Text(r.options.mode),
                      Cell::Measured(r.options.lights, 2), Cell::Measured(r.options.frames, 6),
                      Cell::Measured(r.options.tolerance_px, 4), Cell::Measured(r.seconds, 4)});
  };
  for (const MeshRuns& mr : m.meshes) {
    add("Table 1, variable precision", mr.fixed);
    add("Table 1, float32", mr.float32);
    add("Figure 9", mr.histogram);
  }
  for (const CoherenceRun& c : m.coherence) {
    add("Tables 2-3, " + c.method + ", " + std::to_string(c.output_bits) + " bits", c.run);
  }
  for (const LightsRun& l : m.lights) {
    add("Figure 8, " + l.chip + ", " + std::to_string(l.lights) + " lights", l.run);
  }
  s.tables.push_back(std::move(t));
  return s;
}

}  // namespace vpsim::report
