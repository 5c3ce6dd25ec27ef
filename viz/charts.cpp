#include "viz/charts.h"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "viz/display.h"
#include "viz/png_output.h"

namespace vpsim::viz {
namespace {

// A fixed palette (Tableau 10), so a chart's colours are the same every run.
const unsigned char kPalette[][3] = {
    {31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
    {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
    {188, 189, 34},  {23, 190, 207}};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno != 0 || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::string StripCr(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

}  // namespace

Status WriteChart(const std::vector<ChartSeries>& series,
                  const ChartOptions& options, const std::string& png_path) {
  const std::string what = "chart " + png_path + ": ";
  if (series.empty()) return Status::Error(what + "no series");
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 ||
      options.height > 16384) {
    return Status::Error(what + "size " + std::to_string(options.width) + "x" +
                         std::to_string(options.height) + " (1..16384 each)");
  }
  for (const ChartSeries& s : series) {
    if (s.x.size() != s.y.size() || s.x.empty()) {
      return Status::Error(what + "series '" + s.name + "' has " +
                           std::to_string(s.x.size()) + " x and " +
                           std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) ||
          (options.log_x && !(s.x[i] > 0)) ||
          (options.log_y && !(s.y[i] > 0))) {
        return Status::Error(what + "series '" + s.name + "' point " +
                             std::to_string(i) + " (" + std::to_string(s.x[i]) +
                             ", " + std::to_string(s.y[i]) +
                             ") is not finite, or not > 0 on a log axis");
      }
    }
  }
  std::string why;
  if (!DisplayAvailable(&why))
    return Status::Error(what + NoDisplayMessage(why));

  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetMultiSamples(0);
  view->GetRenderWindow()->SetSize(options.width, options.height);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(options.title);
  chart->GetTitleProperties()->SetFontSize(16);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  vtkAxis* x = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* y = chart->GetAxis(vtkAxis::LEFT);
  x->SetTitle(options.x_title);
  y->SetTitle(options.y_title);
  x->SetLogScale(options.log_x);
  y->SetLogScale(options.log_y);
  // A log axis spans whole decades around the data (labelled 10^k, and no
  // marker cut in half at an edge); a linear one is left to VTK.
  for (const auto& [axis, log, of_x] : {std::tuple{x, options.log_x, true},
                                        std::tuple{y, options.log_y, false}}) {
    if (!log) continue;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const ChartSeries& s : series) {
      for (double v : of_x ? s.x : s.y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetUnscaledMinimum(std::pow(10.0, std::floor(std::log10(lo) - 0.05)));
    axis->SetUnscaledMaximum(std::pow(10.0, std::ceil(std::log10(hi) + 0.05)));
  }

  // One table per series: their x values differ.
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (size_t k = 0; k < series.size(); ++k) {
    const ChartSeries& s = series[k];
    auto table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("x");
    ys->SetName(s.name.c_str());
    for (size_t i = 0; i < s.x.size(); ++i) {
      xs->InsertNextValue(s.x[i]);
      ys->InsertNextValue(s.y[i]);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    tables.push_back(table);
    vtkPlot* plot =
        chart->AddPlot(options.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    const unsigned char* c =
        kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
    plot->SetColor(c[0], c[1], c[2], 255);
    plot->SetWidth(options.points ? 1.0f : 2.0f);
    plot->SetLabel(s.name);
    if (options.points) {
      if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
        points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        points->SetMarkerSize(10);
      }
    }
  }
  view->GetRenderWindow()->Render();
  return WriteWindowPng(view->GetRenderWindow(), png_path, what);
}

Status ReadFramesCsv(const std::string& path, FrameSeries* out) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line))
    return Status::Error(path + ": empty (no header line)");
  const std::vector<std::string> header = SplitCsv(StripCr(line));
  const char* names[] = {
      "frame",          "bus_bytes",    "float32_bus_bytes",
      "lane_occupancy", "frame_cycles", "float32_frame_cycles"};
  std::vector<double>* columns[] = {
      &out->frame,          &out->bus_bytes,    &out->float32_bus_bytes,
      &out->lane_occupancy, &out->frame_cycles, &out->float32_frame_cycles};
  size_t at[6];
  for (int k = 0; k < 6; ++k) {
    at[k] = header.size();
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == names[k]) at[k] = i;
    }
    if (at[k] == header.size()) {
      return Status::Error(path + ":1: no column '" + names[k] +
                           "' (vpsim run's frames.csv)");
    }
    columns[k]->clear();
  }
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    line = StripCr(line);
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCsv(line);
    for (int k = 0; k < 6; ++k) {
      double v = 0;
      if (at[k] >= fields.size() || !ParseNumber(fields[at[k]], &v)) {
        return Status::Error(path + ":" + std::to_string(line_number) +
                             ": column '" + names[k] + "': " +
                             (at[k] >= fields.size()
                                  ? std::string("missing")
                                  : "'" + fields[at[k]] + "' is not a number"));
      }
      columns[k]->push_back(v);
    }
  }
  if (out->frame.empty()) return Status::Error(path + ": no frames");
  return Status::Ok();
}

Status WriteFrameCharts(const FrameSeries& f, const std::string& subtitle,
                        const std::string& dir,
                        std::vector<std::string>* written) {
  const std::string suffix = subtitle.empty() ? "" : " (" + subtitle + ")";
  struct Chart {
    std::string file;
    ChartOptions options;
    std::vector<ChartSeries> series;
  };
  const Chart charts[] = {
      {"bus_bytes.png",
       {"Bus bytes per frame" + suffix, "frame", "bus bytes"},
       {{"float32", f.frame, f.float32_bus_bytes},
        {"fixed point", f.frame, f.bus_bytes}}},
      {"lane_occupancy.png",
       {"Transform SIMD lane occupancy per frame" + suffix, "frame",
        "active lanes / lanes issued"},
       {{"fixed point", f.frame, f.lane_occupancy}}},
      {"cycles.png",
       {"Modelled T&L cycles per frame" + suffix, "frame", "cycles"},
       {{"float32", f.frame, f.float32_frame_cycles},
        {"fixed point", f.frame, f.frame_cycles}}},
  };
  for (const Chart& c : charts) {
    const std::string path = dir + "/" + c.file;
    if (Status s = WriteChart(c.series, c.options, path); !s.ok()) return s;
    if (written != nullptr) written->push_back(path);
  }
  return Status::Ok();
}

Status ReadErrorTimeCsv(const std::string& path,
                        std::vector<ErrorTimePoint>* out) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line))
    return Status::Error(path + ": empty (no header line)");
  const std::vector<std::string> header = SplitCsv(StripCr(line));
  if (header.size() < 3 || header[0] != "label" || header[1] != "seconds" ||
      header[2] != "error") {
    return Status::Error(path +
                         ":1: the header must start label,seconds,error");
  }
  out->clear();
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    line = StripCr(line);
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCsv(line);
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (fields.size() < 3) return Status::Error(where + "fewer than 3 fields");
    ErrorTimePoint p;
    p.label = fields[0];
    if (p.label.empty()) return Status::Error(where + "empty label");
    if (!ParseNumber(fields[1], &p.seconds) || !(p.seconds > 0)) {
      return Status::Error(where + "seconds '" + fields[1] +
                           "' is not a number > 0");
    }
    if (!ParseNumber(fields[2], &p.error) || !(p.error > 0)) {
      return Status::Error(where + "error '" + fields[2] +
                           "' is not a number > 0 (log axis)");
    }
    out->push_back(p);
  }
  if (out->empty()) return Status::Error(path + ": no points");
  return Status::Ok();
}

Status WriteErrorTimeChart(const std::vector<ErrorTimePoint>& points,
                           const std::string& title, const std::string& y_title,
                           const std::string& png_path) {
  std::vector<ChartSeries> series;
  std::map<std::string, size_t> index;  // label -> series, in first-seen order
  for (const ErrorTimePoint& p : points) {
    auto [it, inserted] = index.emplace(p.label, series.size());
    if (inserted) series.push_back({p.label, {}, {}});
    series[it->second].x.push_back(p.seconds);
    series[it->second].y.push_back(p.error);
  }
  ChartOptions options;
  options.title = title;
  options.x_title = "simulator run time (s)";
  options.y_title = y_title;
  options.points = true;
  options.log_x = true;
  options.log_y = true;
  return WriteChart(series, options, png_path);
}

}  // namespace vpsim::viz
