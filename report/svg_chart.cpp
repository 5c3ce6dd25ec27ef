#include "report/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/check.h"
#include "report/html_writer.h"

namespace vpsim::report {
namespace {

constexpr double kWidth = 640, kHeight = 320;
constexpr double kLeft = 70, kRight = 150, kTop = 15, kBottom = 45;
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#17becf", "#7f7f7f"};

struct Axis {
  double lo, hi;
  double Map(double v, double from, double to) const {
    return hi == lo ? from : from + (v - lo) / (hi - lo) * (to - from);
  }
};

Axis MakeAxis(double lo, double hi) {
  lo = std::min(lo, 0.0);
  if (!(hi > lo)) hi = lo + 1;
  return {lo, hi * 1.05};
}

std::string N(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

void Frame(std::ostringstream& out, const Axis& x, const Axis& y, const std::string& x_label,
           const std::string& y_label, bool x_ticks) {
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  out << "<line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x1 << "\" y2=\"" << y0
      << "\" stroke=\"#333\"/><line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x0
      << "\" y2=\"" << y1 << "\" stroke=\"#333\"/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double v = y.lo + (y.hi - y.lo) * i / 5;
    const double py = y.Map(v, y0, y1);
    out << "<line x1=\"" << x0 - 4 << "\" y1=\"" << N(py) << "\" x2=\"" << x1 << "\" y2=\""
        << N(py) << "\" stroke=\"#ddd\"/><text x=\"" << x0 - 6 << "\" y=\"" << N(py + 4)
        << "\" font-size=\"11\" text-anchor=\"end\">" << FormatNumber(v, 3) << "</text>\n";
    if (x_ticks) {
      const double xv = x.lo + (x.hi - x.lo) * i / 5;
      const double px = x.Map(xv, x0, x1);
      out << "<text x=\"" << N(px) << "\" y=\"" << y0 + 16
          << "\" font-size=\"11\" text-anchor=\"middle\">" << FormatNumber(xv, 3) << "</text>\n";
    }
  }
  out << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << kHeight - 8
      << "\" font-size=\"12\" text-anchor=\"middle\">" << EscapeHtml(x_label) << "</text>\n"
      << "<text transform=\"translate(14," << (y0 + y1) / 2
      << ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">" << EscapeHtml(y_label)
      << "</text>\n";
}

}  // namespace

std::string LineChart(const std::string& x_label, const std::string& y_label,
                      const std::vector<Series>& series) {
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
  bool first = true;
  for (const Series& s : series) {
    VPSIM_CHECK(s.x.size() == s.y.size());
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = first ? s.x[i] : std::min(xlo, s.x[i]);
      xhi = first ? s.x[i] : std::max(xhi, s.x[i]);
      ylo = first ? s.y[i] : std::min(ylo, s.y[i]);
      yhi = first ? s.y[i] : std::max(yhi, s.y[i]);
      first = false;
    }
  }
  const Axis x{xlo, xhi > xlo ? xhi : xlo + 1};
  const Axis y = MakeAxis(ylo, yhi);
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
      << kHeight << "\" viewBox=\"0 0 " << kWidth << " " << kHeight << "\">\n";
  Frame(out, x, y, x_label, y_label, true);
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* colour = kColours[k % 8];
    out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      out << N(x.Map(s.x[i], x0, x1)) << "," << N(y.Map(s.y[i], y0, y1)) << " ";
    }
    out << "\"/>\n";
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      out << "<circle cx=\"" << N(x.Map(s.x[i], x0, x1)) << "\" cy=\""
          << N(y.Map(s.y[i], y0, y1)) << "\" r=\"3\" fill=\"" << colour << "\"><title>"
          << EscapeHtml(s.name) << ": " << FormatNumber(s.x[i], 4) << ", "
          << FormatNumber(s.y[i], 4) << "</title></circle>\n";
    }
    out << "<rect x=\"" << x1 + 10 << "\" y=\"" << kTop + 16 * double(k) << "\" width=\"10\" "
        << "height=\"10\" fill=\"" << colour << "\"/><text x=\"" << x1 + 24 << "\" y=\""
        << kTop + 9 + 16 * double(k) << "\" font-size=\"11\">" << EscapeHtml(s.name)
        << "</text>\n";
  }
  out << "</svg>";
  return out.str();
}

std::string BarChart(const std::string& x_label, const std::string& y_label,
                     const std::vector<std::string>& labels, const std::vector<double>& values) {
  VPSIM_CHECK(labels.size() == values.size());
  double hi = 0;
  for (double v : values) {
    if (std::isfinite(v)) hi = std::max(hi, v);
  }
  const Axis y = MakeAxis(0, hi);
  const Axis x{0, double(std::max<size_t>(values.size(), 1))};
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
      << kHeight << "\" viewBox=\"0 0 " << kWidth << " " << kHeight << "\">\n";
  Frame(out, x, y, x_label, y_label, false);
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  const double step = (x1 - x0) / x.hi;
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = std::isfinite(values[i]) ? values[i] : 0;
    const double top = y.Map(v, y0, y1);
    out << "<rect x=\"" << N(x0 + step * double(i) + 1) << "\" y=\"" << N(top) << "\" width=\""
        << N(std::max(step - 2, 1.0)) << "\" height=\"" << N(y0 - top)
        << "\" fill=\"#1f77b4\"><title>" << EscapeHtml(labels[i]) << ": "
        << FormatNumber(values[i], 4) << "</title></rect>\n<text x=\""
        << N(x0 + step * (double(i) + 0.5)) << "\" y=\"" << y0 + 14
        << "\" font-size=\"9\" text-anchor=\"middle\">" << EscapeHtml(labels[i]) << "</text>\n";
  }
  out << "</svg>";
  return out.str();
}

}  // namespace vpsim::report
