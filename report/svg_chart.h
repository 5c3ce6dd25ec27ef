// Two small inline-SVG charts for the report page (Figure 8's speed-up
// against lights, Figure 9's histogram, bus bytes per frame), drawn here so
// the page needs nothing but a browser. Axes start at 0 (or the data's
// minimum when negative); ticks are 5 even steps of the axis range, labelled
// with 3 significant digits.
#ifndef VPSIM_REPORT_SVG_CHART_H_
#define VPSIM_REPORT_SVG_CHART_H_

#include <string>
#include <vector>

namespace vpsim::report {

struct Series {
  std::string name;
  std::vector<double> x, y;  // the same length
};

// Lines with a marker per point, one colour per series, a legend.
std::string LineChart(const std::string& x_label, const std::string& y_label,
                      const std::vector<Series>& series);

// One bar per label.
std::string BarChart(const std::string& x_label, const std::string& y_label,
                     const std::vector<std::string>& labels, const std::vector<double>& values);

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_SVG_CHART_H_
