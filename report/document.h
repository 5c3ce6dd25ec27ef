// What the report page is made of, independent of how it is written out:
// sections of tables and figures whose every number is either measured by a
// run the report made, or one of the paper's own (report/paper_numbers.h),
// and says which. index.html (report/html_writer.h) and report.json
// (report/json_export.h) are two renderings of one Document.
#ifndef VPSIM_REPORT_DOCUMENT_H_
#define VPSIM_REPORT_DOCUMENT_H_

#include <string>
#include <vector>

namespace vpsim::report {

struct Cell {
  enum class Kind {
    kText,         // a label
    kMeasured,     // from a run of this report
    kPaper,        // Hao and Varshney's number, typed in from the paper
    kUnavailable,  // not measured; `text` says why
  };
  Kind kind = Kind::kText;
  double number = 0;
  std::string text;  // label, or why unavailable; for numbers the format hint
  int digits = 4;    // significant digits when written

  static Cell Text(std::string t) { return {Kind::kText, 0, std::move(t), 0}; }
  static Cell Measured(double v, int digits = 4) { return {Kind::kMeasured, v, "", digits}; }
  static Cell Paper(double v, int digits = 4) { return {Kind::kPaper, v, "", digits}; }
  static Cell Unavailable(std::string why) { return {Kind::kUnavailable, 0, std::move(why), 0}; }
};

struct Table {
  std::string id;  // unique in the document, [a-z0-9_]
  std::string caption;
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
  std::string note;  // plain text under the table
};

// A figure drawn by the report itself (inline SVG) or a picture file beside
// index.html (relative path).
struct Figure {
  std::string caption;
  std::string svg;         // inline <svg>, or empty
  std::string image_path;  // relative to index.html, or empty
};

struct Section {
  std::string id, title;
  // Empty when built; otherwise why the section has no content yet (shown
  // instead of tables, never replaced by made-up content).
  std::string not_built;
  std::vector<std::string> paragraphs;  // plain text, escaped when written
  std::vector<Table> tables;
  std::vector<Figure> figures;
};

struct Document {
  std::string title;
  std::vector<std::string> preamble;  // plain text paragraphs
  std::vector<Section> sections;
};

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_DOCUMENT_H_
