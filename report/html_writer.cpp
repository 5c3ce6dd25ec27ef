#include "report/html_writer.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vpsim::report {
namespace {

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; max-width: 75em; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
caption { caption-side: top; text-align: left; font-weight: bold; padding-bottom: 0.3em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }
th { background: #eee; } td.text { text-align: left; }
td.paper { font-style: italic; color: #7a3b00; background: #fff6ec; }
td.paper::after { content: " (paper)"; font-size: 0.75em; }
td.unavailable { color: #999; text-align: left; font-size: 0.85em; }
p.note { font-size: 0.85em; color: #444; max-width: 60em; }
div.notbuilt { border: 1px dashed #c00; padding: 0.5em; color: #900; }
figure { margin: 1em 0; } figcaption { font-size: 0.85em; color: #444; }
)css";

void WriteCell(const Cell& c, std::ostringstream& out) {
  switch (c.kind) {
    case Cell::Kind::kText:
      out << "<td class=\"text\">" << EscapeHtml(c.text) << "</td>";
      break;
    case Cell::Kind::kMeasured:
      out << "<td>" << FormatNumber(c.number, c.digits) << "</td>";
      break;
    case Cell::Kind::kPaper:
      out << "<td class=\"paper\">" << FormatNumber(c.number, c.digits) << "</td>";
      break;
    case Cell::Kind::kUnavailable:
      out << "<td class=\"unavailable\">n/a: " << EscapeHtml(c.text) << "</td>";
      break;
  }
}

void WriteTable(const Table& t, std::ostringstream& out) {
  out << "<table id=\"" << EscapeHtml(t.id) << "\">\n<caption>" << EscapeHtml(t.caption)
      << "</caption>\n<tr>";
  for (const std::string& c : t.columns) out << "<th>" << EscapeHtml(c) << "</th>";
  out << "</tr>\n";
  for (const std::vector<Cell>& row : t.rows) {
    out << "<tr>";
    for (const Cell& c : row) WriteCell(c, out);
    out << "</tr>\n";
  }
  out << "</table>\n";
  if (!t.note.empty()) out << "<p class=\"note\">" << EscapeHtml(t.note) << "</p>\n";
}

}  // namespace

std::string EscapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string FormatNumber(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

std::string RenderHtml(const Document& d) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << EscapeHtml(d.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>"
      << EscapeHtml(d.title) << "</h1>\n";
  for (const std::string& p : d.preamble) out << "<p>" << EscapeHtml(p) << "</p>\n";
  out << "<ul>\n";
  for (const Section& s : d.sections) {
    out << "<li><a href=\"#" << EscapeHtml(s.id) << "\">" << EscapeHtml(s.title) << "</a>"
        << (s.not_built.empty() ? "" : " (not built yet)") << "</li>\n";
  }
  out << "</ul>\n";
  for (const Section& s : d.sections) {
    out << "<h2 id=\"" << EscapeHtml(s.id) << "\">" << EscapeHtml(s.title) << "</h2>\n";
    if (!s.not_built.empty()) {
      out << "<div class=\"notbuilt\">Not built yet: " << EscapeHtml(s.not_built) << "</div>\n";
    }
    for (const std::string& p : s.paragraphs) out << "<p>" << EscapeHtml(p) << "</p>\n";
    for (const Table& t : s.tables) WriteTable(t, out);
    for (const Figure& f : s.figures) {
      out << "<figure>\n";
      if (!f.svg.empty()) out << f.svg << "\n";
      if (!f.image_path.empty()) {
        out << "<img src=\"" << EscapeHtml(f.image_path) << "\" alt=\"" << EscapeHtml(f.caption)
            << "\" style=\"max-width: 100%\">\n";
      }
      out << "<figcaption>" << EscapeHtml(f.caption) << "</figcaption>\n</figure>\n";
    }
  }
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace vpsim::report
